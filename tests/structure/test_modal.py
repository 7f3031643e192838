"""Reduced model vs full model: frequencies, diagonal form, static track deflections,
the track Jacobian and its x-derivative, gravity."""

import numpy as np
import pytest

from cranedyn.structure import gravity_load, static_solve
from cranedyn.structure.model import NDOF_NODE

X_TEST = (3.0, 14.0, 27.35, 40.0, 61.7, 80.0)


def _track_load(m, x, P=36e3):
    nodes, w, _ = m.track.point_weights(x)
    f = np.zeros(m.ndof)
    for n, wk in zip(nodes, w):
        f[NDOF_NODE * n + 2] -= P * wk
    return f, nodes, w


def test_lowest_frequencies_equal_full(crane, full_modes, reduced, truncated):
    w, _ = full_modes
    # Rayleigh-Ritz in a span containing the exact modes: equal up to the eigensolver tolerance
    assert np.allclose(reduced.omega[:100], w, rtol=1e-8)
    assert np.allclose(truncated.omega, w, rtol=1e-8)
    assert reduced.n > 100 and np.all(reduced.omega[100:] > w[-1])  # pseudo-modes lie above


def test_diagonal_form(crane, reduced):
    _m, K, M = crane
    P = reduced.Phi
    assert np.allclose(P.T @ (M @ P), np.eye(reduced.n), atol=1e-9)
    KK = P.T @ (K @ P)
    assert np.allclose(KK, np.diag(reduced.omega**2), atol=1e-9 * reduced.omega.max() ** 2)
    assert np.allclose(reduced.damping(), 2 * 0.01 * reduced.omega)


@pytest.mark.parametrize("x", X_TEST)
def test_track_static_deflection_vs_full(crane, reduced, truncated, x):
    m, K, _ = crane
    f, nodes, w = _track_load(m, x)
    u = static_solve(m, f, K).u.reshape(-1, 6)
    uP = w @ u[nodes, :3]
    tip_n, tip_w = m.point("jib_tip")
    u_tip = np.asarray(tip_w) @ u[list(tip_n), :3]
    eta = reduced.static_response(reduced.modal_force(f))
    _, J, _ = reduced.track_jacobian(x)
    # the unit station loads span any vertical track load: exact up to round-off
    assert J @ eta == pytest.approx(uP, rel=1e-7, abs=1e-9)
    assert reduced.node_displacement("jib_tip", eta) == pytest.approx(u_tip, rel=1e-7, abs=1e-9)
    # plain truncation: not exact; its error grows towards the jib root, where the
    # deflection is small and local (about 11 % at x = 3 m, 0.05 % at the tip)
    eta0 = truncated.static_response(truncated.modal_force(f))
    err = abs((truncated.track_jacobian(x)[1] @ eta0)[2] / uP[2] - 1)
    print(f"plain truncation error at x = {x} m: {100 * err:.3f} %")
    assert 1e-6 < err < 0.5


def test_gravity_static_response(crane, reduced):
    m, K, M = crane
    u = static_solve(m, gravity_load(m, M=M), K).u
    ur = reduced.full_displacement(reduced.eta_gravity)
    for p in ("jib_tip", "cab", "mast_top", "counter_jib_end"):
        n, w = m.point(p)
        assert np.asarray(w) @ ur.reshape(-1, 6)[list(n), :3] == pytest.approx(
            np.asarray(w) @ u.reshape(-1, 6)[list(n), :3], rel=1e-7, abs=1e-9
        )


def test_track_jacobian_derivative_and_continuity(reduced):
    m = reduced.model
    for x in (5.3, 33.3, 79.1):
        X, _J, dJ = reduced.track_jacobian(x)
        h = 1e-4  # inside one segment J is linear in x: central differences are exact
        Xp, Jp, _ = reduced.track_jacobian(x + h)
        Xm, Jm, _ = reduced.track_jacobian(x - h)
        assert np.allclose((Jp - Jm) / (2 * h), dJ, rtol=1e-6, atol=1e-9 * np.abs(dJ).max())
        assert np.allclose((Xp - Xm) / (2 * h), reduced.track_tangent(x), atol=1e-8)
        assert X[0] == pytest.approx(x)
    # continuity at a station: both sides give the station's own Jacobian
    xs = m.track.x[10]
    _, Jl, _ = reduced.track_jacobian(xs - 1e-12)
    _, Jr, _ = reduced.track_jacobian(xs + 1e-12)
    assert np.allclose(Jl, Jr, atol=1e-9 * np.abs(Jl).max())
    with pytest.raises(ValueError, match="outside the track"):
        reduced.track_jacobian(81.0)


def test_track_jacobian_equals_the_weighted_node_rows(reduced):
    # the station interpolation against the definition: r_P = sum_k w_k(x) r_node_k with
    # the point weights of the track (docs/model.md sec. 4); the same sums in another order
    tr = reduced.model.track
    P = reduced.Phi.reshape(reduced.model.n_nodes, 6, -1)[:, :3]
    for x in np.linspace(tr.x_min, tr.x_max, 37):
        nodes, w, dw = tr.point_weights(x)
        X, J, dJ = reduced.track_jacobian(x)
        np.testing.assert_allclose(X, w @ reduced.model.nodes[nodes], rtol=1e-14, atol=1e-12)
        np.testing.assert_allclose(
            J, np.einsum("k,kij->ij", w, P[nodes]), rtol=0, atol=1e-14 * np.abs(P).max()
        )
        np.testing.assert_allclose(
            dJ, np.einsum("k,kij->ij", dw, P[nodes]), rtol=0, atol=1e-12 * np.abs(dJ).max()
        )
        np.testing.assert_allclose(
            reduced.track_tangent(x), dw @ reduced.model.nodes[nodes], atol=1e-12
        )


def test_locate_gives_element_and_weight(crane):
    m = crane[0]
    a, xi, l = m.track.locate(40.0)
    assert m.track.x[a] <= 40.0 <= m.track.x[a + 1] and 0 <= xi <= 1
    assert l == pytest.approx(m.track.x[a + 1] - m.track.x[a])
    # the chord elements of that segment join the segment's station nodes
    for k in range(2):
        e = m.track.chord_elements[a, k]
        assert set(m.elements[e]) == {m.track.nodes[a, k], m.track.nodes[a + 1, k]}


def test_static_correction_exact_with_few_modes(crane):
    """With only 20 modes the correction vectors carry most of the static response, and
    neighbouring stations' responses are nearly parallel: all must be kept (exact to 1e-7)."""
    from cranedyn.structure import reduce

    m, K, M = crane
    r = reduce(m, n_modes=20, K=K, M=M)
    assert r.n_static == len(m.track.x) + 1  # every station + gravity kept
    for x in (2.0, 33.3, 80.0):
        f, nodes, w = _track_load(m, x)
        uP = w @ static_solve(m, f, K).u.reshape(-1, 6)[nodes, :3]
        eta = r.static_response(r.modal_force(f))
        assert r.track_jacobian(x)[1] @ eta == pytest.approx(uP, rel=1e-7, abs=1e-9)
