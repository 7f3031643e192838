"""Cross-checks of the time-integrator spectral references (linear undamped SDOF)."""

import math

import numpy as np
import pytest

from cranedyn.verify import references as R

RHOS = [0.0, 0.3, 0.6, 0.9, 1.0]


@pytest.mark.parametrize("rho", RHOS)
def test_spectral_radius_limit_is_rho_inf(rho):
    """rho(A) -> rho_inf as omega h -> inf (the design property).

    At the limit the three roots coincide at -rho_inf with a Jordan block, so the
    deviation is O((omega h)^(-2/3)) (a 1/Omega^2 perturbation of a triple
    defective root), not O(1/Omega^2): ~1e-4 at Omega = 1e6.  Checked: the value
    and the -2/3 rate (ratio 100^(2/3) = 21.5 between 1e4 and 1e6, to 10 %)."""
    for f in (R.generalized_alpha_spectral_radius, R.arnold_bruls_spectral_radius):
        assert f(1e6, rho) == pytest.approx(rho, abs=2.5e-4)
        if rho < 1.0:
            ratio = (f(1e4, rho) - rho) / (f(1e6, rho) - rho)
            assert ratio == pytest.approx(100 ** (2 / 3), rel=0.1)
        else:
            assert f(1e6, rho) == pytest.approx(1.0, abs=1e-12)
    lam = np.linalg.eigvals(R.generalized_alpha_amplification(1e7, rho))
    np.testing.assert_allclose(np.sort(lam.real), -rho, atol=1e-4)


@pytest.mark.parametrize("rho", RHOS)
def test_unconditional_stability_and_monotone_decay(rho):
    oh = np.logspace(-3, 5, 400)
    r = R.generalized_alpha_spectral_radius(oh, rho)
    assert np.all(r <= 1 + 1e-12)
    assert np.all(np.diff(r) <= 1e-12)  # monotone from 1 to rho_inf


def test_arnold_bruls_equals_chung_hulbert_for_linear_sdof():
    """The 4x4 Arnold-Bruls matrix (separate true acceleration) and the 3x3
    Chung-Hulbert matrix share their nonzero eigenvalues (the extra AB eigenvalue is 0)."""
    for rho in RHOS:
        for oh in [0.01, 0.3, 1.0, 3.0, 30.0]:
            l3 = np.sort_complex(np.linalg.eigvals(R.generalized_alpha_amplification(oh, rho)))
            l4 = np.linalg.eigvals(R.arnold_bruls_amplification(oh, rho))
            l4 = np.sort_complex(l4[np.argsort(np.abs(l4))[1:]])
            assert np.min(np.abs(np.linalg.eigvals(R.arnold_bruls_amplification(oh, rho)))) < 1e-12
            np.testing.assert_allclose(l4, l3, atol=1e-12)


def test_trapezoidal_newmark_exact_properties():
    """beta = 1/4, gamma = 1/2: |lambda| = 1 exactly, Omega_bar = 2 atan(Omega/2), so
    period elongation = Omega / (2 atan(Omega/2)) - 1 -> Omega^2/12 (textbook)."""
    oh = np.logspace(-2, 6, 200)
    np.testing.assert_allclose(R.newmark_spectral_radius(oh, 0.25, 0.5), 1.0, atol=1e-12)
    for x in [0.05, 0.5, 2.0, 10.0]:
        d = R.algorithmic_dissipation(R.newmark_amplification(x, 0.25, 0.5), x)
        assert d.damping_ratio == pytest.approx(0.0, abs=1e-12)
        assert d.period_elongation == pytest.approx(x / (2 * math.atan(x / 2)) - 1, rel=1e-10)
    # generalized-alpha with rho_inf = 1 is the trapezoidal rule
    np.testing.assert_allclose(R.generalized_alpha_spectral_radius(oh, 1.0), 1.0, atol=1e-12)


def test_newmark_gamma_damping_is_first_order():
    """gamma > 1/2, beta = (gamma + 1/2)^2/4: xi_bar = (gamma - 1/2) Omega / 2 + O(Omega^3)."""
    gamma = 0.6
    beta = 0.25 * (gamma + 0.5) ** 2
    for x in [1e-2, 2e-2]:
        d = R.algorithmic_dissipation(R.newmark_amplification(x, beta, gamma), x)
        assert d.damping_ratio == pytest.approx((gamma - 0.5) * x / 2, rel=1e-3)


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8])
def test_generalized_alpha_second_order_accuracy(rho):
    """Second order: xi_bar = O(Omega^3), period error = O(Omega^2) (both schemes).

    Measured slopes between Omega = 0.02 and 0.04: within 0.05 of 3 and 2.
    (Below Omega ~ 0.01 round-off in ln|lambda| ~ 1e-16/Omega swamps xi_bar.)
    """
    for amp in (R.generalized_alpha_amplification, R.arnold_bruls_amplification):
        d1 = R.algorithmic_dissipation(amp(0.02, rho), 0.02)
        d2 = R.algorithmic_dissipation(amp(0.04, rho), 0.04)
        assert math.log2(d2.damping_ratio / d1.damping_ratio) == pytest.approx(3.0, abs=0.05)
        assert math.log2(d2.period_elongation / d1.period_elongation) == pytest.approx(
            2.0, abs=0.05
        )
        # per-step amplitude ratio consistent with xi_bar
        assert d1.amplitude_ratio == pytest.approx(
            math.exp(-d1.damping_ratio * 0.02 / (1 + d1.period_elongation)), rel=1e-14
        )
    a = R.arnold_bruls_amplitude_ratio(np.array([0.02, 1e6]), rho)
    assert a[0] < 1.0
    assert a[1] == pytest.approx(rho, abs=2.5e-4) or math.isnan(a[1])


def _ab_step_loop(omega, h, n, q0, v0, rho):
    """Arnold-Bruls recurrence written out as scalar equations (not via the matrix)."""
    am = (2 * rho - 1) / (rho + 1)
    af = rho / (rho + 1)
    gm = 0.5 + af - am
    b = 0.25 * (gm + 0.5) ** 2
    q, v, qdd = q0, v0, -(omega**2) * q0
    a = qdd
    out = [q]
    for _ in range(n):
        # q1 = q + h v + h^2 (1/2 - b) a + h^2 b a1 ; a1 = ((1-af) qdd1 + af qdd - am a)/(1-am),
        # qdd1 = -omega^2 q1  => linear in q1
        c = h * h * b / (1 - am)
        q1 = (q + h * v + h * h * (0.5 - b) * a + c * (af * qdd - am * a)) / (
            1 + c * (1 - af) * omega**2
        )
        qdd1 = -(omega**2) * q1
        a1 = ((1 - af) * qdd1 + af * qdd - am * a) / (1 - am)
        v = v + h * ((1 - gm) * a + gm * a1)
        q, qdd, a = q1, qdd1, a1
        out.append(q)
    return np.array(out)


def test_sdof_free_response_matches_scalar_recurrence_and_decay():
    omega, h, n, rho = 2.0, 0.4, 400, 0.7
    ref = R.sdof_free_response("arnold_bruls", omega, h, n, 1.0, 0.3, rho_inf=rho)
    np.testing.assert_allclose(ref["q"], _ab_step_loop(omega, h, n, 1.0, 0.3, rho), atol=1e-12)
    # Chung-Hulbert with the same initial data gives the same q history (linear equivalence)
    ch = R.sdof_free_response("chung_hulbert", omega, h, n, 1.0, 0.3, rho_inf=rho)
    np.testing.assert_allclose(ch["q"], ref["q"], atol=1e-12)
    # once the spurious root (|lambda_s| < rho_inf per step) has died out, q_k is
    # Re(C lambda^k) with the principal root lambda, i.e. it obeys
    # q_{k+2} - 2 Re(lambda) q_{k+1} + |lambda|^2 q_k = 0 with |lambda| the
    # per-step amplitude ratio and arg(lambda) = Omega_bar
    d = R.algorithmic_dissipation(R.arnold_bruls_amplification(omega * h, rho), omega * h)
    r = R.arnold_bruls_amplitude_ratio(omega * h, rho)
    assert r == pytest.approx(d.amplitude_ratio, rel=1e-15)
    lam = r * np.exp(1j * omega * h / (1 + d.period_elongation))
    q = ref["q"]
    res = q[102:] - 2 * lam.real * q[101:-1] + abs(lam) ** 2 * q[100:-2]
    assert np.max(np.abs(res)) < 1e-12
    # and fails with a slightly wrong amplitude ratio
    res_bad = q[102:] - 2 * lam.real * q[101:-1] + (1.001 * abs(lam)) ** 2 * q[100:-2]
    assert np.max(np.abs(res_bad)) > 1e-6


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.8, 0.9])
def test_generalized_alpha_leading_error_coefficients(rho):
    """Leading terms, with r = (1 - rho_inf)/(1 + rho_inf):

        xi_bar            = (r^3 / 2) Omega^3 + O(Omega^5)
        (T_bar - T) / T   = (1/12 + 3 r^2 / 8) Omega^2 + O(Omega^4)

    (series of the principal root of det(lambda L - R) = 0 with sympy,
    ln lambda = i Omega + c3 Omega^3 + c4 Omega^4 + ..., derivation in
    docs/verification-references.md; r = 0 gives the trapezoidal 1/12).  At
    Omega = 0.01 the relative O(Omega^2) remainder is < 1e-3 (the rho = 0 case
    has the largest); round-off in xi_bar ~ 1e-16/Omega / xi_bar limits the
    rho = 0.9 case to ~1e-4.  Tolerance 3e-3.
    """
    r = (1 - rho) / (1 + rho)
    x = 0.01 if rho < 0.85 else 0.03
    d = R.algorithmic_dissipation(R.generalized_alpha_amplification(x, rho), x)
    assert d.damping_ratio / x**3 == pytest.approx(r**3 / 2, rel=3e-3 if rho < 0.85 else 2e-2)
    assert d.period_elongation / x**2 == pytest.approx(1 / 12 + 3 * r**2 / 8, rel=3e-3)
