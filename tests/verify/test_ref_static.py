"""Cross-checks of the static references: hanging rope and cantilever elastica.

Every reference is checked two independent ways (closed form vs an ODE solved
with SciPy, or vs a limiting case / published number).  None of this uses
cranedyn FE code.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from cranedyn.verify import references as R

G = 9.81
# Example rope of the paper (docs/model.md, Table 2): 60 m, radius 10 mm, steel, E = 50 GPa
L_EX = 60.0
RHOA_EX = 7850.0 * math.pi * 0.01**2
EA_EX = 50e9 * math.pi * 0.01**2
M_EX = 30440.0 / 9.81


# --------------------------------------------------------------------------- rope


def test_rope_elongation_closed_form_vs_ode():
    """Closed form vs solve_ivp on dN/dp = rhoA g, dz/dp = 1 + N/EA from the top.

    Integrating from the top with the top tension g(m + rhoA L) and checking the
    bottom tension m g makes this an independent statics + kinematics check.
    rtol 1e-12 in the ODE => 1e-10 relative agreement is ample margin.
    """
    L, rhoA, m, EA = L_EX, RHOA_EX, M_EX, EA_EX
    N_top = G * (m + rhoA * L)
    sol = solve_ivp(
        lambda p, y: [-rhoA * G, 1.0 + y[0] / EA],
        (0.0, L),
        [N_top, 0.0],
        method="DOP853",
        rtol=1e-13,
        atol=1e-12,
    )
    N_bot, z_bot = sol.y[:, -1]
    assert N_bot == pytest.approx(m * G, rel=1e-12)
    d = R.hanging_rope_elongation(L, rhoA, m, EA)
    assert z_bot - L == pytest.approx(d, rel=1e-10)
    assert R.hanging_rope_position(L, L, rhoA, m, EA) == pytest.approx(L + d, rel=1e-14)
    # reference number reported in the doc
    assert d == pytest.approx(0.1190445, rel=1e-6)


def test_rope_elongation_limits_and_quadrature():
    # massless rope: Hooke's law for a bar, m g L / EA
    assert R.hanging_rope_elongation(10.0, 0.0, 100.0, 1e6) == pytest.approx(
        100 * G * 10 / 1e6, rel=1e-15
    )
    # no tip mass: textbook rhoA g L^2 / (2 EA)
    assert R.hanging_rope_elongation(10.0, 2.0, 0.0, 1e6) == pytest.approx(
        2 * G * 100 / 2e6, rel=1e-15
    )
    # quadrature of the tension law
    q, _ = quad(
        lambda p: float(R.hanging_rope_tension(p, L_EX, RHOA_EX, M_EX)) / EA_EX,
        0.0,
        L_EX,
        epsabs=0,
        epsrel=1e-13,
    )
    assert q == pytest.approx(R.hanging_rope_elongation(L_EX, RHOA_EX, M_EX, EA_EX), rel=1e-12)
    N = R.hanging_rope_tension(np.array([0.0, L_EX]), L_EX, RHOA_EX, M_EX)
    assert N[0] == pytest.approx(G * (M_EX + RHOA_EX * L_EX), rel=1e-15)
    assert N[1] == pytest.approx(30440.0, rel=1e-15)


# --------------------------------------------------------------------------- elastica


@pytest.mark.parametrize("a2", [0.03, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 30.0])
def test_elastica_elliptic_vs_shooting(a2):
    """Closed form (elliptic integrals) vs shooting (DOP853 rtol 1e-12).

    The shooting error is ~1e-12 (integrator tolerance), the elliptic root is
    solved to ~1e-15; 1e-9 of L is the agreement the brief asks for.
    """
    L, EI = 3.0, 7.0
    P = a2 * EI / L**2
    e = R.elastica_cantilever_tip(P, L, EI, method="elliptic")
    s = R.elastica_cantilever_tip(P, L, EI, method="shooting")
    assert e[0] == pytest.approx(s[0], abs=1e-9 * L)
    assert e[1] == pytest.approx(s[1], abs=1e-9 * L)


def test_elastica_published_values():
    """Bisshopp & Drucker (1945) / Mattiasson (1981) table, P L^2/EI = 1, 2, 5, 10.

    Tabulated to 5 decimals => tolerance 5e-6 (half a unit of the last digit).
    """
    table = {
        1.0: (0.05643, 0.30172),
        2.0: (0.16064, 0.49346),
        5.0: (0.38763, 0.71379),
        10.0: (0.55500, 0.81061),
    }
    for a2, (dx, dz) in table.items():
        got = R.elastica_cantilever_tip(a2, 1.0, 1.0)
        assert got[0] == pytest.approx(dx, abs=5e-6)
        assert got[1] == pytest.approx(dz, abs=5e-6)


def test_elastica_small_load_limit():
    """Linear beam theory P L^3/(3 EI) with the O(a2^2) relative correction -12/105 a2^2."""
    L, EI = 2.0, 5.0
    # tolerance: next series term 141/5775 a2^4 (< 0.03 a2^4) plus 1e-9 for the
    # shooting's rtol 1e-12 on a deflection of ~a2/3 (relative error ~3e-12/a2)
    for a2 in [1e-3, 3e-3, 1e-2]:
        P = a2 * EI / L**2
        dz_lin = P * L**3 / (3 * EI)
        for method in ("elliptic", "shooting"):
            dx, dz = R.elastica_cantilever_tip(P, L, EI, method=method)
            assert dz / dz_lin - 1.0 == pytest.approx(
                -12.0 / 105.0 * a2**2, abs=0.03 * a2**4 + 1e-9
            )
            assert dx == pytest.approx(a2**2 * L / 15.0, rel=1e-3)
    # series branch vs closed form where both are accurate (switch at a2 = 0.02)
    for a2 in [0.02, 0.03, 0.05]:
        dxs = a2**2 / 15 - 4 * a2**4 / 315 + 2126 * a2**6 / 675675
        dzs = a2 / 3 - 4 * a2**3 / 105 + 47 * a2**5 / 5775 - 21584 * a2**7 / 10135125
        dx, dz = R._elastica_elliptic(a2)
        assert dx == pytest.approx(dxs, abs=1e-13)
        assert dz == pytest.approx(dzs, abs=1e-13)
    # sign convention: negative load mirrors
    assert R.elastica_cantilever_tip(-1.0, 1.0, 1.0)[1] == pytest.approx(
        -0.30172077379981, abs=1e-12
    )


def test_elastica_tip_moment():
    """Circle arc: closed form vs Gauss quadrature of x' = cos(theta), z' = sin(theta), theta = M s/EI."""
    L, EI = 4.0, 3.0
    for phi in [1e-6, 0.3, 1.0, math.pi, 5.0]:
        M = phi * EI / L
        dx, dz = R.elastica_cantilever_tip_moment(M, L, EI)
        # 40-point Gauss-Legendre: exact to round-off for these entire integrands (phi <= 5)
        xg, wg = np.polynomial.legendre.leggauss(40)
        sg = 0.5 * L * (xg + 1)
        xq = 0.5 * L * np.sum(wg * np.cos(M * sg / EI))
        zq = 0.5 * L * np.sum(wg * np.sin(M * sg / EI))
        assert dx == pytest.approx(L - xq, abs=1e-13 * L)
        assert dz == pytest.approx(zq, abs=1e-13 * L)
    # half circle: tip at the root's x, at height 2R; small moment: M L^2/(2 EI)
    M = math.pi * EI / L
    dx, dz = R.elastica_cantilever_tip_moment(M, L, EI)
    assert dx == pytest.approx(L, rel=1e-14) and dz == pytest.approx(2 * L / math.pi, rel=1e-14)
    M = 1e-7
    assert R.elastica_cantilever_tip_moment(M, L, EI)[1] == pytest.approx(
        M * L**2 / (2 * EI), rel=1e-12
    )
