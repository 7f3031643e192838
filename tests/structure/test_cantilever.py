"""Cantilever verification: static tip deflection with shear, bending frequencies vs
Euler-Bernoulli (slender) and the exact Timoshenko solution (stubby), convergence."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from cranedyn.structure.assembly import nodal_load
from cranedyn.structure.material import Q345
from cranedyn.structure.sections import box, solid_round
from cranedyn.structure.solve import modes, static_solve

from .helpers import line_model

E, G, RHO = Q345.E, Q345.G, Q345.rho
BETA_L = np.array([1.8751040687, 4.6940911330, 7.8547574382])  # roots of cos(bL) cosh(bL) = -1


@pytest.mark.parametrize("n", [1, 3, 20])
def test_tip_deflection_includes_shear(n):
    """The Timoshenko element is exact for end loads: PL^3/3EI + PL/(kGA) to round-off (1e-9)."""
    sec = box("b", 0.5, 0.3, 0.01, 0.02)  # stubby: shear part ~10 % of the total
    L, P = 2.0, 1e5
    m = line_model(L, n, sec)
    f = nodal_load(m, n, force=(0.0, 0.0, -P))
    f = nodal_load(m, n, force=(0.0, P, 0.0), f=f)
    u = static_solve(m, f).u.reshape(-1, 6)[n]
    dz = P * L**3 / (3 * E * sec.Iy) + P * L / (G * sec.Avz)
    dy = P * L**3 / (3 * E * sec.Iz) + P * L / (G * sec.Avy)
    assert P * L / (G * sec.Avz) / dz > 0.05
    assert -u[2] == pytest.approx(dz, rel=1e-9)
    assert u[1] == pytest.approx(dy, rel=1e-9)
    # tip rotations PL^2/(2EI) (shear adds none at the tip of an end-loaded cantilever)
    assert u[4] == pytest.approx(P * L**2 / (2 * E * sec.Iy), rel=1e-9)
    # axial and torsion
    f = nodal_load(m, n, force=(2e5, 0, 0), moment=(3e4, 0, 0))
    u = static_solve(m, f).u.reshape(-1, 6)[n]
    assert u[0] == pytest.approx(2e5 * L / (E * sec.A), rel=1e-10)
    assert u[3] == pytest.approx(3e4 * L / (G * sec.J), rel=1e-10)  # torsion vs T L / (G J)


def _bending_freqs(sec, L, n, k=3):
    """Lowest k distinct bending frequencies in the x-z plane [Hz] of a clamped-free member.

    Modes are classified by their translational content; for a section with Iy = Iz the
    x-y and x-z modes are degenerate (any mix may come back), so both planes count and
    equal frequencies are merged.
    """
    m = line_model(L, n, sec)
    w, Phi = modes(m, min(3 * k + 3, m.ndof - 6))
    ex, ey, ez = (np.sum(Phi[c::6] ** 2, 0) for c in range(3))
    if sec.Iy == sec.Iz:
        sel = w[(ey + ez) > 10 * ex]
        sel = sel[np.concatenate([[True], np.diff(sel) > 1e-6 * sel[1:]])]
    else:
        sel = w[ez > 10 * (ey + ex)]  # x-z bending (Iy); excludes axial, torsion, the other plane
    return sel[:k] / (2 * np.pi)


def test_slender_cantilever_vs_euler_bernoulli():
    sec = solid_round("r", 0.05)  # L/r = 800: shear and rotary inertia shift f3 by < 0.02 %
    L = 10.0
    f_eb = BETA_L**2 / L**2 * np.sqrt(E * sec.Iy / (RHO * sec.A)) / (2 * np.pi)
    f = _bending_freqs(sec, L, 40)
    # 40 elements: discretisation error of f3 ~1e-5; shear/rotary-inertia effect ~1.5e-4
    assert len(f) == 3 and np.abs(f / f_eb - 1).max() < 5e-4


def timoshenko_cantilever_freqs(sec, L, k=3):
    """Exact clamped-free frequencies [Hz] of the Timoshenko beam equations (bending in x-z)

        kGA (w'' - psi') + rho A w^2 w = 0,   EI psi'' + kGA (w' - psi) + rho I w^2 psi = 0,

    by the transfer matrix expm(A L) of the first-order system y = [w, w', psi, psi'],
    with w = psi = 0 at x = 0 and EI psi' = kGA (w' - psi) = 0 at x = L; roots of the
    2x2 boundary determinant by scanning and Brent's method. Independent of the FE code.
    """
    EI, kGA, rA, rI = E * sec.Iy, G * sec.Avz, RHO * sec.A, RHO * sec.Iy

    def det(om):
        A = np.array(
            [
                [0, 1, 0, 0],
                [-rA * om**2 / kGA, 0, 0, 1],
                [0, 0, 0, 1],
                [0, -kGA / EI, (kGA - rI * om**2) / EI, 0],
            ]
        )
        Y = expm(A * L)
        return Y[3, 1] * (Y[1, 3] - Y[2, 3]) - Y[3, 3] * (Y[1, 1] - Y[2, 1])

    om_eb1 = BETA_L[0] ** 2 / L**2 * np.sqrt(EI / rA)
    grid = np.linspace(0.3 * om_eb1, 40 * om_eb1, 400)
    vals = np.array([det(o) for o in grid])
    roots = [
        brentq(det, a, b, xtol=1e-12 * b)
        for a, b, va, vb in zip(grid, grid[1:], vals, vals[1:])
        if va * vb < 0
    ]
    return np.array(roots[:k]) / (2 * np.pi)


def test_stubby_cantilever_vs_timoshenko_equation_and_convergence():
    sec = box("stub", 0.6, 0.4, 0.02, 0.03)
    L = 3.0  # L/h = 5: Timoshenko f1..f3 lie 4-30 % below Euler-Bernoulli
    f_ex = timoshenko_cantilever_freqs(sec, L)
    f_eb = BETA_L**2 / L**2 * np.sqrt(E * sec.Iy / (RHO * sec.A)) / (2 * np.pi)
    assert np.all(f_ex < 0.97 * f_eb)  # the check is not an Euler-Bernoulli one in disguise
    errs = []
    for n in (2, 4, 8, 16, 32):
        errs.append(np.abs(_bending_freqs(sec, L, n) / f_ex - 1))
    errs = np.array(errs)
    # the required accuracy with a fine mesh (32 elements: f3 within 0.12 %, f1 within 2e-5)
    assert errs[-1].max() < 5e-3
    # monotone convergence with refinement, second order: halving h cuts f3's error ~4x.
    # Two elements carry only four bending DOFs in the plane, so their third mode is
    # pre-asymptotic (its error happens to fall below the 4-element one); from 4 on it is monotone.
    assert np.all(np.diff(errs[1:], axis=0) < 0)
    assert np.all(errs[1:-1, 2] / errs[2:, 2] > 3.5)


@pytest.mark.parametrize("direction", [(1.0, 0.0, 0.0), (0.6, 0.8, 0.0)])
def test_uniform_load_tip_deflection(direction):
    """Uniform load w on a cantilever: w L^4/(8EI) + w L^2/(2 kGA) at the tip. The element's
    interpolation solves the homogeneous beam equations exactly, so with work-equivalent
    loads the nodal values are exact for any mesh (Tong 1969): tolerance 1e-9."""
    sec = box("b", 0.5, 0.3, 0.01, 0.02)
    L, w, n = 2.5, 2e4, 4
    m = line_model(L, n, sec, direction=direction, vecxz=(0.0, 0.0, 1.0))
    from cranedyn.structure.assembly import distributed_load

    f = distributed_load(m, np.arange(n), (0.0, 0.0, -w))
    u = static_solve(m, f).u.reshape(-1, 6)[n]
    ref = w * L**4 / (8 * E * sec.Iy) + w * L**2 / (2 * G * sec.Avz)
    assert -u[2] == pytest.approx(ref, rel=1e-9)
