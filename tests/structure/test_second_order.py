"""Second-order (P-Delta) statics, buckling and modes under axial load (second_order.py).

References: Gauss quadrature of the Timoshenko shape functions (the element matrix),
Euler/Engesser buckling loads, the exact Euler-Bernoulli beam-column deflection, the
exact frequency of an axially loaded pinned-pinned beam, the spectral identity between
the buckling eigenproblem and the second-order static solve, OpenSees' P-Delta analysis
of the same T8063 model (issue 15), and the full model for the reduced one.
"""

from dataclasses import replace

import numpy as np
import pytest

from cranedyn.scenario.loadchart import HOOK_SELF_WEIGHT
from cranedyn.structure import assemble, beam, gravity_load, point_load, reduce, static_solve
from cranedyn.structure.assembly import nodal_load
from cranedyn.structure.material import Q345
from cranedyn.structure.second_order import (
    axial_forces,
    buckling,
    geometric_stiffness,
    second_order_static,
)
from cranedyn.structure.sections import box, solid_round
from cranedyn.structure.solve import modes

from .helpers import line_model

E, G = Q345.E, Q345.G
STUBBY = box("b", 0.5, 0.3, 0.01, 0.02)  # shear parameter Phi ~ 0.1-0.5 on short elements
SLENDER = solid_round("r", 0.05)


def _shape_derivatives(x, L, P):
    """d/dx of the Timoshenko interpolation of v [v1, th1, v2, th2] (x-y plane)."""
    xi = x / L
    d = 1 + P
    return (
        np.array(
            [
                (-6 * xi + 6 * xi**2 - P) / L,
                1 - 4 * xi + 3 * xi**2 + P / 2 * (1 - 2 * xi),
                (6 * xi - 6 * xi**2 + P) / L,
                -2 * xi + 3 * xi**2 + P / 2 * (-1 + 2 * xi),
            ]
        )
        / d
    )


def test_element_matrix_is_the_quadrature_of_the_shape_functions():
    """k_G = N int N'^T N' dx, 4-point Gauss (exact for the quadratic N'), in both
    planes (x-z with the rotation sign flipped) and the torsion term; to 1e-12."""
    sec, L, Nax = STUBBY, 0.9, -2.5e5
    kg = beam.local_geometric_stiffness(Nax, E, G, sec.A, sec.Iy, sec.Iz, sec.Avy, sec.Avz, L)[0]
    xg, wg = np.polynomial.legendre.leggauss(4)
    x, w = L / 2 * (xg + 1), L / 2 * wg
    for idx, EI, GA, sign in (
        ((1, 5, 7, 11), E * sec.Iz, G * sec.Avy, 1.0),
        ((2, 4, 8, 10), E * sec.Iy, G * sec.Avz, -1.0),
    ):
        P = 12 * EI / (GA * L**2)
        assert P > 0.05  # the shear terms are exercised
        B = _shape_derivatives(x, L, P) * np.array([1, sign, 1, sign])[:, None]
        ref = Nax * (B * w) @ B.T
        got = kg[np.ix_(idx, idx)]
        assert np.allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    Ip = sec.Iy + sec.Iz
    assert kg[3, 3] == pytest.approx(Nax * Ip / (sec.A * L), rel=1e-14)
    assert np.all(kg[0] == 0) and np.all(kg[:, 6] == 0)  # nothing on the axial DOFs


@pytest.mark.parametrize(("sec", "L", "tol"), [(SLENDER, 5.0, 1e-5), (STUBBY, 3.0, 1e-4)])
def test_cantilever_buckling_load_is_euler_with_engesser_shear(sec, L, tol):
    """Clamped-free column, 10 elements: P_cr = P_e / (1 + P_e / (G A_s)) (Engesser),
    P_e = pi^2 E I / (4 L^2). The discretisation error is O(h^2): 1e-6 (slender) and
    5e-5 (stubby, where shear takes 2.5 % off P_e) at 10 elements, measured by
    refinement; the tolerances are twice that, rounded up."""
    n = 10
    m = line_model(L, n, sec, direction=(0, 0, 1), vecxz=(1, 0, 0))
    lam, _ = buckling(m, np.full(n, -1.0), 2)
    I, As = min(sec.Iy, sec.Iz), min(sec.Avy, sec.Avz)
    Pe = np.pi**2 * E * I / (4 * L**2)
    assert lam[0] == pytest.approx(Pe / (1 + Pe / (G * As)), rel=tol)


def test_beam_column_deflection_matches_the_closed_form():
    """Cantilever column, axial P = P_cr/2 and lateral H at the top: the exact
    Euler-Bernoulli tip deflection H/(P k) (tan kL - kL), k^2 = P/(EI), is 1.986 times
    the linear one (the 1/(1 - P/P_cr) estimate: 2). 20 elements: the mesh error is
    < 1e-5 (refinement), the shear flexibility of the L/D = 100 bar adds 5.5e-5 to the
    linear deflection and ~1e-4 to the amplified one; tolerance 2e-4."""
    sec, L, n = SLENDER, 5.0, 20
    m = line_model(L, n, sec, direction=(0, 0, 1), vecxz=(1, 0, 0))
    Pcr = np.pi**2 * E * sec.Iy / (4 * L**2)
    P, H = 0.5 * Pcr, 1e3
    k = np.sqrt(P / (E * sec.Iy))
    exact = H / (P * k) * (np.tan(k * L) - k * L)
    res = second_order_static(m, nodal_load(m, n, force=(H, 0, -P)))
    assert res.u.reshape(-1, 6)[n, 0] == pytest.approx(exact, rel=2e-4)
    assert exact / (H * L**3 / (3 * E * sec.Iy)) == pytest.approx(1.98629, rel=1e-5)
    # OpenSees' chord-rotation form converges to the same, O(h^2) slower (P-delta missed)
    pd = second_order_static(m, nodal_load(m, n, force=(H, 0, -P)), kind="pdelta")
    assert pd.u.reshape(-1, 6)[n, 0] == pytest.approx(exact, rel=1e-3)


def test_axial_load_lowers_the_pinned_beam_frequency_exactly():
    """Pinned-pinned Euler-Bernoulli beam under compression P: the sine mode stays a
    mode and omega^2(P) = omega_0^2 (1 - P / P_e), P_e = pi^2 E I / L^2 (exact for the
    continuous beam). 20 elements of a slender bar: discretisation and shear < 1e-4
    on omega^2 (their effect on omega_0 and P_e largely cancels in the ratio)."""
    sec, L, n = SLENDER, 6.0, 20
    m = line_model(L, n, sec, fixed_nodes=())
    m = replace(m, supports=[(0, (1, 1, 1, 1, 0, 0)), (n, (0, 1, 1, 0, 0, 0))])
    K, M = assemble(m)
    Pe = np.pi**2 * E * sec.Iy / L**2
    P = 0.4 * Pe
    KG = geometric_stiffness(m, np.full(n, -P))
    w0, _ = modes(m, 1, K, M)
    wP, _ = modes(m, 1, (K + KG).tocsr(), M)
    assert (wP[0] / w0[0]) ** 2 == pytest.approx(1 - P / Pe, rel=1e-4)


def test_t8063_p_delta_matches_opensees(crane):
    """Self-weight + 36 kN at the jib tip: OpenSees' P-Delta analysis of the exported
    model (issue 15) puts the mast-top deflection 5.7 % and the jib tip 2.4 % above
    linear (values quoted to 0.1 %; displacement magnitudes). Ours, with OpenSees'
    chord-rotation form and with the consistent one (which adds the members'
    curvature, < 0.01 % here: the lattice members are short)."""
    m, K, M = crane
    f = point_load(m, "jib_tip", (0.0, 0.0, -36e3), f=gravity_load(m, M=M))
    for kind in ("pdelta", "consistent"):
        r = second_order_static(m, f, self_weight=1.0, K=K, kind=kind)
        for name, ref in (("mast_top", 5.7), ("jib_tip", 2.4)):
            nd, w = m.point(name)
            a, b = (
                np.linalg.norm(np.asarray(w) @ u.reshape(-1, 6)[list(nd), :3])
                for u in (r.u, r.u_linear)
            )
            assert 100 * (a / b - 1) == pytest.approx(ref, abs=0.05 + 1e-9), (kind, name)


def test_t8063_buckling_and_second_order_solve_agree(crane):
    """Under self-weight: the buckling eigenproblem K phi = -lambda K_G phi and the
    second-order solve (K + K_G) u = f obey phi_1^T K u (1 - 1/lambda_1) = phi_1^T f
    exactly (K_G phi_1 = -K phi_1 / lambda_1); to the solvers' 1e-8. The lowest factor
    is far above 1 (the crane stands): lambda_1 = 11.7 (docs/structure.md)."""
    m, K, M = crane
    fg = gravity_load(m, M=M)
    N = axial_forces(m, static_solve(m, fg, K).u, 1.0)
    lam, Phi = buckling(m, N, 2, K=K)
    u = static_solve(m, fg, (K + geometric_stiffness(m, N)).tocsr()).u
    p = Phi[:, 0]
    assert (p @ (K @ u)) * (1 - 1 / lam[0]) == pytest.approx(p @ fg, rel=1e-8)
    assert 8 < lam[0] < 20


def _trolley_load(m, x, W):
    nodes, w, _ = m.track.point_weights(x)
    f = np.zeros(m.ndof)
    for nd, wk in zip(nodes, w):
        f[6 * nd + 2] -= wk * W
    return f


@pytest.mark.slow  # an eigen-solve of K + K_G and four second-order solves: ~20 s on one core
def test_reduced_model_with_geometric_stiffness_against_the_full_solution(crane):
    """Reduced model (20 modes + static corrections) with K_G of self-weight and the
    hung load W (36 kN + hook, 66.4 kN) at the reference radius 44 m, against the full
    second-order solution with the hung load at 14, 44 and 80 m. At 44 m the two solve
    the same equations: equal to 1e-8. Elsewhere the reduced K_G keeps the hung load's
    axial forces at 44 m; that changes the P-Delta increment (5.6 % at the mast top,
    2.5-2.8 % at the jib tip) by ~1/50 of itself: < 0.15 % of the deflections (measured
    0.05 % and 0.1 %). Without the hung load in K_G the error is ~0.37 %."""
    m, K, M = crane
    W = 36e3 + HOOK_SELF_WEIGHT
    red = reduce(m, 20, K=K, M=M, geometric_load=_trolley_load(m, 44.0, W))
    fg = gravity_load(m, M=M)
    for x in (14.0, 44.0, 80.0):
        f = fg + _trolley_load(m, x, W)
        full = second_order_static(m, f, self_weight=1.0, K=K)
        u = red.full_displacement(red.static_response(red.modal_force(f)))
        for name in ("mast_top", "jib_tip"):
            nd, w = m.point(name)
            a, b = (np.asarray(w) @ v.reshape(-1, 6)[list(nd), :3] for v in (u, full.u))
            tol = 1e-8 if x == 44.0 else 1.5e-3
            assert np.linalg.norm(a - b) <= tol * np.linalg.norm(b), (x, name)


def test_docs_sympy_derivation_is_the_coded_matrix():
    """The SymPy block of docs/structure.md sec. 10, run as printed, gives the matrix
    coded in beam._bending_geometric (at L = 0.8 m, Phi = 0.3, N = 1 N; to 1e-12)."""
    import pathlib
    import re

    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "structure.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", doc, re.S) if "kG = sp.Matrix" in b)
    ns: dict = {}
    exec(compile(block, "docs/structure.md k_G derivation", "exec"), ns)
    sp = ns["sp"]
    vals = {ns["L"]: sp.Rational(4, 5), ns["Ph"]: sp.Rational(3, 10), ns["P"]: 1}
    ref = np.array(ns["kG"].subs(vals).evalf(), dtype=float)
    got = beam._bending_geometric(np.array([0.8]), np.array([0.3]))[0]
    assert np.allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
