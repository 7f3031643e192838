"""Cross-checks of the rope-pendulum (heavy hanging string + tip mass) references."""

import math

import numpy as np
import pytest
from numpy.polynomial import legendre
from scipy.linalg import eigh
from scipy.special import jn_zeros

from cranedyn.verify import references as R

G = 9.81
L_EX = 60.0
RHOA_EX = 7850.0 * math.pi * 0.01**2
EA_EX = 50e9 * math.pi * 0.01**2
M_EX = 30440.0 / 9.81


def ritz_frequencies(L, rhoA, m_tip, EA=None, n_basis=24, g=G):
    """Independent Rayleigh-Ritz (Galerkin) solution of the same eigenproblem.

    Basis phi_k(p) = (1 - p/L) P_k(2p/L - 1), k < n_basis (pinned top built in,
    tip free with the mass as a point inertia):
      K_ij = int (T/lam) phi_i' phi_j' dp,  M_ij = m phi_i(0) phi_j(0) + int rhoA phi_i phi_j dp.
    Gauss-Legendre with 3 n_basis points integrates the polynomial parts exactly
    and the smooth T/lam to machine precision.  Upper bounds, spectral convergence.
    """
    xg, wg = legendre.leggauss(3 * n_basis)
    p = 0.5 * L * (xg + 1.0)
    w = 0.5 * L * wg
    T = g * (m_tip + rhoA * p)
    lam = 1.0 if EA is None else 1.0 + T / EA
    c = np.eye(n_basis)
    Pk = np.array([legendre.legval(xg, c[k]) for k in range(n_basis)])
    dPk = np.array([legendre.legval(xg, legendre.legder(c[k])) * 2.0 / L for k in range(n_basis)])
    s = 1.0 - p / L
    phi = s * Pk
    dphi = -Pk / L + s * dPk
    K = (dphi * (w * T / lam)) @ dphi.T
    M = (phi * (w * rhoA)) @ phi.T
    phi0 = np.array([legendre.legval(-1.0, c[k]) for k in range(n_basis)])  # s(0) = 1
    M += m_tip * np.outer(phi0, phi0)
    ev = eigh(K, M, eigvals_only=True)
    return np.sqrt(ev)


def test_bessel_vs_shooting_inextensible():
    """Bessel closed form vs shooting with EA = 1e30 (stretch 1e-26): relative 1e-9."""
    w_b = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, n=4)
    w_s = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, EA=1e30, n=4)
    np.testing.assert_allclose(w_s, w_b, rtol=1e-9)
    # values quoted in the doc
    np.testing.assert_allclose(w_b[:3], [0.405920, 5.913638, 11.785426], rtol=1e-6)


def test_bessel_vs_ritz_inextensible_and_extensible():
    """Third, independent method (Galerkin) for both models.  24 Legendre modes
    converge the first three frequencies to ~1e-12 relative; 1e-9 allows margin."""
    for EA in (None, EA_EX, 1e5):
        w = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, EA=EA, n=3)
        wr = ritz_frequencies(L_EX, RHOA_EX, M_EX, EA=EA)[:3]
        np.testing.assert_allclose(w, wr, rtol=1e-9)


def test_no_tip_mass_classic_hanging_chain():
    """m_tip = 0: omega_n = j_{0,n} / 2 sqrt(g/L) (D. Bernoulli / Euler)."""
    L = 7.0
    w = R.hanging_string_frequencies(L, 1.3, 0.0, n=3)
    np.testing.assert_allclose(w, jn_zeros(0, 3) / 2 * math.sqrt(G / L), rtol=1e-14)
    # shooting path from the singular free end (series start), and Ritz
    w_s = R.hanging_string_frequencies(L, 1.3, 0.0, EA=1e30, n=3)
    np.testing.assert_allclose(w_s, w, rtol=1e-8)
    np.testing.assert_allclose(ritz_frequencies(L, 1.3, 0.0)[:3], w, rtol=1e-8)
    # a tiny tip mass is a regular perturbation of this (checks the m_tip > 0 Bessel branch)
    np.testing.assert_allclose(R.hanging_string_frequencies(L, 1.3, 1e-9, n=3), w, rtol=1e-7)


def test_extensible_reduces_to_inextensible():
    """Relative shift of each frequency is O(1/EA): halving 1/EA halves it."""
    w_in = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, n=3)
    d1 = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, EA=EA_EX, n=3) / w_in - 1
    d2 = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, EA=2 * EA_EX, n=3) / w_in - 1
    d3 = R.hanging_string_frequencies(L_EX, RHOA_EX, M_EX, EA=1e6 * EA_EX, n=3) / w_in - 1
    assert np.all(d1 < 0)  # stretch lowers the frequencies
    np.testing.assert_allclose(d1 / d2, 2.0, rtol=5e-3)  # O(eps^2) / O(eps) ~ 2e-3
    assert np.all(np.abs(d3) < 1e-8)


def test_massless_extensible_rope_is_pendulum_of_stretched_length():
    """rhoA -> 0: exact omega^2 = g / (L (1 + m g/EA)).  rhoA = 1e-9 m/L => 1e-9."""
    L, m, EA = 10.0, 100.0, 2e4
    w = R.hanging_string_frequencies(L, 1e-9 * m / L, m, EA=EA, n=1)[0]
    assert w**2 * L * (1 + m * G / EA) / G == pytest.approx(1.0, abs=1e-9)


def _exact_period(L, rhoA, m, EA):
    return 2 * math.pi / R.hanging_string_frequencies(L, rhoA, m, EA=EA, n=1)[0]


def test_first_order_period_mass_ratio():
    """Inextensible: error of the first-order period is O(mu^2): quartered when mu halves.

    Ratio tolerance 0.1 allows the O(mu^3) part at mu <= 0.08.
    Rayleigh quotient bound: exact omega below the Rayleigh value (1 + mu/2)/(1 + mu/3) g/L.
    """
    L, m = 60.0, 3000.0
    errs = []
    for mu in [0.08, 0.04, 0.02, 0.01]:
        rhoA = mu * m / L
        T_ex = _exact_period(L, rhoA, m, None)
        T_1 = R.pendulum_period_corrected(L, rhoA, m, None)
        errs.append(T_1 / T_ex - 1)
        w_ray2 = G / L * (1 + mu / 2) / (1 + mu / 3)
        assert (2 * math.pi / T_ex) ** 2 <= w_ray2
        # without the correction the error would be first order in mu
        assert abs(2 * math.pi * math.sqrt(L / G) / T_ex - 1) > 0.5 * mu / 12
    errs = np.array(errs)
    np.testing.assert_allclose(errs[:-1] / errs[1:], 4.0, rtol=0.1)
    assert abs(errs[-1]) < 0.1 * 0.01**2  # |err| ~ c mu^2, c ~ 0.05


def test_first_order_period_stretch():
    """Stretch correction: error O(eps0^2) (mu negligible) and O(mu eps0) mixed term."""
    L, m = 60.0, 3000.0
    rhoA = 1e-8 * m / L
    errs = []
    for eps0 in [0.04, 0.02, 0.01]:
        EA = m * G / eps0
        errs.append(R.pendulum_period_corrected(L, rhoA, m, EA) / _exact_period(L, rhoA, m, EA) - 1)
    errs = np.array(errs)
    np.testing.assert_allclose(errs[:-1] / errs[1:], 4.0, rtol=0.05)
    # massless rope: T = 2 pi sqrt(L(1+e)/g) exactly, so
    # err = (1 + e/2)/sqrt(1+e) - 1 = e^2/8 - e^3/8 + O(e^4); rhoA = 1e-8 m/L adds ~1e-8 relative
    assert errs[-1] == pytest.approx(0.01**2 / 8 - 0.01**3 / 8, rel=1e-3)


def test_example_rope_pendulum_periods():
    """The paper's rope (60 m, r = 10 mm, E = 50 GPa) with the 30.44 kN trolley/hook weight.

    Values quoted in docs/verification-references.md.  The first-order formula
    must be within O(mu^2 + eps^2) ~ a few 1e-4 of the exact extensible period.
    """
    T_rigid = 2 * math.pi * math.sqrt(L_EX / G)
    T_in = _exact_period(L_EX, RHOA_EX, M_EX, None)
    T_ext = _exact_period(L_EX, RHOA_EX, M_EX, EA_EX)
    T_1 = R.pendulum_period_corrected(L_EX, RHOA_EX, M_EX, EA_EX)
    assert T_rigid == pytest.approx(15.538926, abs=1e-6)
    assert T_in == pytest.approx(15.478864, abs=1e-6)
    assert T_ext == pytest.approx(15.494212, abs=1e-6)
    assert pytest.approx(15.492232, abs=1e-6) == T_1
    mu = RHOA_EX * L_EX / M_EX
    assert abs(T_1 / T_ext - 1) < mu**2  # mu^2 = 2.3e-3; actual 1.3e-4
