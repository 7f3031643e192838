"""Finite-difference checks of the drum's tangent blocks (system/winch_rope.py).

Each block is compared with central differences of the residual it differentiates.
Step sizes: 1e-6 relative in l and the coordinates; the central-difference error is
O(h^2 f''') ~ 1e-10 relative and round-off ~ eps |f| / h ~ 1e-10 relative, so 1e-6
relative bounds leave a wide margin while a missing or wrong term (of relative size
>= 1e-3 at these states) fails them.
"""

import numpy as np
import pytest

from cranedyn.cable import _generated as gen
from cranedyn.cable.element import LengthTables, Quadrature
from cranedyn.cable.section import CableSection
from cranedyn.system.rope import RemeshRule, RopeMesh
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import (
    _DEG_F,
    _DEG_G,
    _DEG_H,
    _DEG_M,
    WinchRope,
    elastic_length_derivative,
)


def _model(curvature="paper", slack=0.0, tension_only=False):
    sec = CableSection(
        EA=1e7, EI=50.0, rhoA=2.0, tension_only=tension_only, slack_strain=slack or 1e-4
    )
    mesh = RopeMesh.initial(10.0, RemeshRule(Ls=2.0), n_elements=5)
    w = WinchDrive(
        drum_radius=0.5,
        drum_inertia=400.0,
        motor_inertia=1.0,
        gear_ratio=10.0,
        rated_torque=2000.0,
        base_speed=15.0,
        kp=4000.0,
        ki=2e4,
        brake_torque=2e4,
        command=SpeedCommand((0.2, 0.4, 1.0), (0.0, 1.0, 1.0)),
    )
    return WinchRope(mesh, sec, w, hook_mass=1000.0, curvature=curvature)


@pytest.mark.parametrize("name, deg", [("mass", _DEG_M), ("G1", _DEG_G), ("H11", _DEG_H)])
def test_table_degrees_in_l(name, deg):
    f = getattr(gen, "matrix_" + name)
    for l in (0.3, 1.7):
        h = 1e-6 * l
        fd = (f(l + h) - f(l - h)) / (2 * h)
        np.testing.assert_allclose(deg * f(l) / l, fd, rtol=1e-7, atol=1e-9)
    fd = (gen.vector_load(1.7 + 1.7e-6) - gen.vector_load(1.7 - 1.7e-6)) / 3.4e-6
    np.testing.assert_allclose(_DEG_F * gen.vector_load(1.7) / 1.7, fd, rtol=1e-7)


@pytest.mark.parametrize("curvature", ["paper", "exact"])
def test_elastic_length_derivative(curvature):
    rng = np.random.default_rng(3)
    sec = CableSection(EA=1e7, EI=5e3, rhoA=2.0)
    l = 1.3
    # a bent, stretched element: nodes 1.3 m apart (+0.2 % strain), perturbed gradients
    q0 = np.array([[0, 0, 0], [0.1, 0, -1.0], [0.05, 0.02, -1.3026], [-0.1, 0.03, -1.0]])
    q0 = q0 + 1e-3 * rng.standard_normal((4, 3))

    def Q(length):
        tab = LengthTables(Quadrature()).update(np.array([length]))
        return tab.elastic_forces_only(q0[None], sec.EA, sec.EI, curvature)[0]

    tab = LengthTables(Quadrature()).update(np.array([l]))
    dQ = elastic_length_derivative(tab, q0, sec, curvature)
    h = 1e-6 * l
    fd = (Q(l + h) - Q(l - h)) / (2 * h)
    np.testing.assert_allclose(dQ, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("curvature, tension_only", [("paper", False), ("exact", True)])
def test_step_jacobian_matches_central_differences(curvature, tension_only):
    """The whole Jacobian d R / d(q'', phi'', lambda) at a random moving state, with the
    iteration's dq = bp dq'', dv = gp dq''. bp = gp = 1 here (any values are valid: the
    Jacobian is linear in them) so that the stiffness and damping blocks are not hidden
    under the mass."""
    m = _model(curvature, tension_only=tension_only)
    st, sys_ = m.static_state()
    op = sys_.step_operator(0.3)
    rng = np.random.default_rng(1)
    n = m.ndof
    x0 = st.q + 1e-3 * rng.standard_normal(n)
    x0[-1] = 0.1
    v0 = 0.1 * rng.standard_normal(n)
    v0[-1] = 0.7
    qdd0 = rng.standard_normal(n)
    lam0 = st.lam + 10 * rng.standard_normal(3)
    bp = gp = 1.0

    def R(d):
        return op.evaluate(qdd0 + d[:n], x0 + bp * d[:n], v0 + gp * d[:n], lam0 + d[n:], bp, False)[
            0
        ]

    tan = op.evaluate(qdd0, x0, v0, lam0, bp, True)[3]
    A = op.jacobian_matrix(tan, gp, bp)
    Afd = np.zeros_like(A)
    for j in range(n + 3):
        e = np.zeros(n + 3)
        e[j] = 1e-6 if j < n else 1e-2
        Afd[:, j] = (R(e) - R(-e)) / (2 * e[j])
    scale = np.abs(Afd).max()
    np.testing.assert_allclose(A, Afd, rtol=0, atol=1e-7 * scale)
    # the drum's column and row on their own (they are small next to EA / l)
    c, r = Afd[:, n - 1], Afd[n - 1]
    np.testing.assert_allclose(A[:, n - 1], c, rtol=0, atol=1e-6 * np.abs(c).max())
    np.testing.assert_allclose(A[n - 1], r, rtol=0, atol=1e-6 * np.abs(r).max())
