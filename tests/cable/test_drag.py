"""Aerodynamic drag on rope and hook (``cable.drag``): tangents against central
differences, the drag's power, and still-air checks."""

import numpy as np
import pytest

from cranedyn.cable.drag import DragShapes, RopeAero, hook_drag, rope_drag


def _sheared_wind(t, pts):
    # a smooth wind with a height gradient in every component (dV/dz exact)
    z = pts[:, 2]
    V = np.column_stack([8.0 + 0.3 * z + 0.01 * z**2, -2.0 + 0.2 * z, 0.5 - 0.05 * z])
    dV = np.column_stack([0.3 + 0.02 * z, np.full_like(z, 0.2), np.full_like(z, -0.05)])
    return V, dV


def _state(rng, ne=3):
    # a curved, stretched rope hanging from z = 30 m with random velocities
    qe = np.zeros((ne, 4, 3))
    for e in range(ne):
        for k, x in enumerate((e, e + 1)):
            qe[e, 2 * k] = [0.5 * np.sin(x), 0.3 * x, 30.0 - 4.0 * x]
            qe[e, 2 * k + 1] = np.array([0.4 * np.cos(x), 0.3, -4.0]) / 4.0 * 1.002
    qe += 0.01 * rng.standard_normal(qe.shape)
    ve = 1.5 * rng.standard_normal(qe.shape)
    return qe, ve


@pytest.mark.parametrize("sliding", [False, True])
def test_rope_drag_tangents_match_central_differences(sliding):
    rng = np.random.default_rng(3)
    aero = RopeAero(d=0.03, wind=_sheared_wind, Cdn=1.2, Cdt=0.05)
    qe, ve = _state(rng)
    ne = qe.shape[0]
    l = np.full(ne, 4.0)
    sd = np.array([0.7, 0.0, 0.0, 0.0]) if sliding else np.zeros(ne + 1)
    shapes = DragShapes.of(l, sd[:-1], sd[1:], 5)

    def force(q, v):
        Q = np.zeros((ne, 4, 3))
        rope_drag(aero, 0.0, q, v, shapes, 1.0, Q, None, None)
        return Q

    Q = np.zeros((ne, 4, 3))
    K = np.zeros((ne, 12, 12))
    C = np.zeros((ne, 12, 12))
    rope_drag(aero, 0.0, qe, ve, shapes, 1.0, Q, K, C)
    np.testing.assert_allclose(Q, force(qe, ve), rtol=1e-15)
    # central differences, h = 1e-6 (m or m/s): truncation ~h^2 |Q'''| ~ 1e-10, round-off
    # ~1e-16 |Q| / h ~ 1e-9 relative to K; bound 1e-6 relative to max |K|
    h = 1e-6
    for which, M in (("q", K), ("v", C)):
        fd = np.zeros_like(M)
        for j in range(12):
            dq = np.zeros((ne, 4, 3))
            dq.reshape(ne, 12)[:, j] = h
            if which == "q":
                d = force(qe + dq, ve) - force(qe - dq, ve)
            else:
                d = force(qe, ve + dq) - force(qe, ve - dq)
            fd[:, :, j] = d.reshape(ne, 12) / (2 * h)
        err = np.abs(fd - M).max() / np.abs(M).max()
        assert err < 1e-6, (which, err)


def test_hook_drag_tangent_and_power():
    aero = RopeAero(d=0.0, wind=_sheared_wind, hook_CdA=2.5)
    r, v = np.array([1.0, 2.0, 12.0]), np.array([0.4, -0.3, 0.1])
    F, K, C, P = hook_drag(aero, 0.0, r, v, 1.0)
    V, _ = _sheared_wind(0.0, r[None])
    w = V[0] - v
    f = 0.5 * 1.25 * 2.5 * np.linalg.norm(w) * w  # 1/2 rho CdA |w| w
    np.testing.assert_allclose(-F, f, rtol=1e-14)
    np.testing.assert_allclose(P, f @ v, rtol=1e-14)
    h = 1e-6
    for j in range(3):
        e = np.eye(3)[j] * h
        dK = (hook_drag(aero, 0.0, r + e, v, 1.0)[0] - hook_drag(aero, 0.0, r - e, v, 1.0)[0]) / (
            2 * h
        )
        dC = (hook_drag(aero, 0.0, r, v + e, 1.0)[0] - hook_drag(aero, 0.0, r, v - e, 1.0)[0]) / (
            2 * h
        )
        np.testing.assert_allclose(K[:, j], dK, rtol=1e-6, atol=1e-8 * np.abs(K).max())
        np.testing.assert_allclose(C[:, j], dC, rtol=1e-6, atol=1e-8 * np.abs(C).max())


def test_cross_flow_on_a_straight_rope_in_uniform_wind():
    # a straight vertical rope of stretched length L(1 + eps) at rest in a uniform
    # horizontal wind U: the drag resultant is c_n U^2 L (1 + eps) horizontally (the
    # cross-flow principle per stretched length; no tangential component)
    U, L, eps = 12.0, 8.0, 0.003
    aero = RopeAero(d=0.02, wind=lambda t, p: (np.tile([U, 0, 0], (len(p), 1)), np.zeros_like(p)))
    ne = 2
    qe = np.zeros((ne, 4, 3))
    for e in range(ne):
        qe[e, 0] = [0, 0, -e * L / ne * (1 + eps)]
        qe[e, 2] = [0, 0, -(e + 1) * L / ne * (1 + eps)]
        qe[e, 1] = qe[e, 3] = [0, 0, -(1 + eps)]
    shapes = DragShapes.of(np.full(ne, L / ne), np.zeros(ne), np.zeros(ne), 5)
    Q = np.zeros((ne, 4, 3))
    P = rope_drag(aero, 0.0, qe, np.zeros_like(qe), shapes, 1.0, Q, None, None)
    total = -Q[:, [0, 2], :].sum(axis=(0, 1))
    np.testing.assert_allclose(total, [aero.cn * U**2 * L * (1 + eps), 0, 0], rtol=1e-13)
    assert P == 0.0
