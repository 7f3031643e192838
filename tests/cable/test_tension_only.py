"""The tension-only (slack) axial law of the rope (``cable.element.axial_force``,
docs/cable.md "Tension-only axial law"): the law, its energy and its tangent against
central differences in tension, in the blend |eps| < delta and in compression; the
linear law (tension_only = false) unchanged; the fast kernels against the reference."""

import numpy as np
import pytest

from cranedyn.cable import _generated as gen
from cranedyn.cable.element import (
    LengthTables,
    Quadrature,
    _axial_partials,
    axial_force,
    axial_forces,
    damping_forces,
    elastic_forces,
    energy_partials,
)

from .test_element import EA_ROPE, EI_ROPE, fd_jacobian, random_state

DELTA = 1e-4  # the default rope.slack_strain


def _straight_element(eps0, amp, rng, l=1.0):
    """One element along a random direction with r' = (1 + eps0) t plus perturbations of
    relative size amp (so the strain stays within eps0 +- ~amp)."""
    t = rng.normal(size=3)
    t /= np.linalg.norm(t)
    qe = np.zeros((1, 4, 3))
    qe[0, 0] = rng.normal(size=3)
    qe[0, 1] = (1 + eps0) * t + amp * rng.normal(size=3)
    qe[0, 2] = qe[0, 0] + l * (1 + eps0) * t + amp * l * rng.normal(size=3)
    qe[0, 3] = (1 + eps0) * t + amp * rng.normal(size=3)
    return qe, np.array([l])


# (eps0, amp): the regime, with perturbations keeping every Gauss point in it
REGIMES = {"tension": (2e-3, 2e-4), "blend": (0.0, 1e-5), "slack": (-5e-3, 5e-4)}


def test_the_law_is_c1_with_the_stated_values():
    EA = EA_ROPE
    # eps >= delta: linear; eps <= -delta: zero; the blend meets both with value and slope
    assert axial_force(2e-3, EA, DELTA) == (EA * 2e-3, EA)
    assert axial_force(-2e-3, EA, DELTA) == (0.0, 0.0)
    for e in (DELTA, -DELTA):
        inside = axial_force(e * (1 - 1e-12), EA, DELTA)
        outside = axial_force(e * (1 + 1e-12), EA, DELTA)
        # across a joint N and N' change by O(EA 1e-12 delta) and O(EA 1e-12): C1
        assert abs(inside[0] - outside[0]) <= 1e-10 * EA * DELTA
        assert abs(inside[1] - outside[1]) <= 1e-10 * EA
    # at zero strain: N = EA delta / 4, the largest deviation from max(EA eps, 0)
    n0 = axial_force(0.0, EA, DELTA)[0]
    assert n0 == pytest.approx(EA * DELTA / 4, rel=1e-15)
    eps = np.linspace(-3 * DELTA, 3 * DELTA, 601)
    dev = axial_forces(eps, EA, DELTA) - EA * np.maximum(eps, 0.0)
    assert dev.min() >= 0.0 and dev.max() <= EA * DELTA / 4 * (1 + 1e-12)
    # the linear law (slack = 0) is EA eps everywhere, compression included
    assert np.array_equal(axial_forces(eps, EA, 0.0), EA * eps)


@pytest.mark.parametrize("eps", [3e-3, 5e-5, -3e-5, -4e-3])
def test_energy_density_partials_match_central_differences(eps):
    # W(c), W_c, W_cc in c = (1 + eps)^2; steps h = 1e-9 in c keep c +- h inside one
    # branch (distance to the joints >= 2e-5 in eps, 4e-5 in c); the truncation error
    # O(h^2 W''') is ~1e-18 relative, round-off eps_mach |W| / h: 1e-6 relative of the
    # largest term leaves a margin and catches any wrong factor.
    EA = EA_ROPE
    c = (1 + eps) ** 2
    h = 1e-9
    _W, Wc, Wcc = _axial_partials(c, EA, DELTA)
    Wp, Wcp, _ = _axial_partials(c + h, EA, DELTA)
    Wm, Wcm, _ = _axial_partials(c - h, EA, DELTA)
    scale = EA * max(abs(eps), DELTA)
    assert abs((Wp - Wm) / (2 * h) - Wc) <= 1e-6 * scale
    assert abs((Wcp - Wcm) / (2 * h) - Wcc) <= 1e-6 * EA
    # W_c = N / (2 sqrt c): the force of the law
    assert Wc == pytest.approx(
        axial_force(eps, EA, DELTA)[0] / (2 * np.sqrt(c)), rel=1e-9, abs=1e-9
    )


def test_energy_values_of_the_three_branches():
    EA = EA_ROPE
    for eps, W in (
        (-2e-3, 0.0),
        (0.0, EA * DELTA**2 / 12),
        (3e-3, EA * 3e-3**2 / 2 + EA * DELTA**2 / 6),
    ):
        got = _axial_partials((1 + eps) ** 2, EA, DELTA)[0]
        # (1 + eps)^2 then sqrt - 1 round eps to ~1e-16 absolute: relative 1e-9 suffices
        assert got == pytest.approx(W, rel=1e-9, abs=1e-12 * EA * DELTA**2)


@pytest.mark.parametrize("regime", list(REGIMES))
@pytest.mark.parametrize("seed", [0, 1])
def test_element_tangent_and_energy_match_central_differences(regime, seed):
    # forces and tangent of the axial rule (EI = 0) and of the full element, with the
    # law. h = 1e-8 m changes the strain by ~1e-8, far inside the regime's margin to the
    # joints (>= 5e-5); round-off eps_mach |Q| / h ~ 1e-4 |Q| of an absolute error on K
    # of size >= EA: 1e-6 relative of max |K| is a safe bound that a missing term breaks.
    eps0, amp = REGIMES[regime]
    qe, l = _straight_element(eps0, amp, np.random.default_rng(seed))
    for EI in (0.0, EI_ROPE):
        Q, K, U = elastic_forces(qe, l, EA_ROPE, EI, slack=DELTA)
        h = 1e-8
        Kfd = fd_jacobian(lambda x: elastic_forces(x, l, EA_ROPE, EI, slack=DELTA)[0], qe, h)
        scale = max(np.abs(K).max(), EA_ROPE / l[0] * (1e-3 if regime == "slack" else 1.0))
        assert np.abs(K - Kfd).max() <= 1e-6 * scale
        # energy vs forces: dU/dq = Q (central differences of U)
        dU = np.zeros(12)
        for i in range(12):
            dq = np.zeros(12)
            dq[i] = h
            dq = dq.reshape(1, 4, 3)
            dU[i] = (
                elastic_forces(qe + dq, l, EA_ROPE, EI, slack=DELTA)[2][0]
                - elastic_forces(qe - dq, l, EA_ROPE, EI, slack=DELTA)[2][0]
            ) / (2 * h)
        qscale = max(np.abs(Q).max(), EA_ROPE * DELTA)
        # U ~ EA eps^2 l: round-off eps_mach U / h ~ 1e-4 of EA delta at most
        assert np.abs(dU - Q.ravel()).max() <= 1e-5 * qscale
        if regime == "slack" and EI == 0.0:
            # a slack rope stores nothing and pulls nothing
            assert np.all(Q == 0.0) and np.all(K == 0.0) and U[0] == 0.0


def test_linear_law_reproduces_the_previous_element_exactly():
    # tension_only = false (slack = 0): the axial partials are the previous expressions
    # (W = EA/2 (sqrt c - 1)^2, W_c = EA/2 - EA/(2 sqrt c), W_cc = EA/(4 c sqrt c)), so
    # the production kernels give bit-identical forces; and with the law on, a rope in
    # tension everywhere (eps >= delta) gets the same bits too (its energy differs by
    # the constant EA delta^2/6 per unit length only).
    rng = np.random.default_rng(5)
    for c in rng.uniform(0.8, 1.2, 20):
        W, Wc, Wcc = _axial_partials(c, EA_ROPE, 0.0)
        sc = np.sqrt(c)
        assert (W, Wc, Wcc) == (
            0.5 * EA_ROPE * (sc - 1.0) ** 2,
            0.5 * EA_ROPE - 0.5 * EA_ROPE / sc,
            0.25 * EA_ROPE / (c * sc),
        )
        ref = gen.energy_partials(c, 0.0, 0.0, EA_ROPE, 0.0, 2.0)
        assert ref[0] == W and Wc == ref[1]
        assert Wcc == pytest.approx(ref[4], rel=4e-16)  # c**1.5 vs c*sqrt(c): one ulp
    qe, l = _straight_element(3e-3, 2e-4, np.random.default_rng(6))
    tab = LengthTables(Quadrature()).update(l)
    Q0, K0 = tab.elastic(qe, EA_ROPE, EI_ROPE, slack=0.0)
    Q1, K1 = tab.elastic(qe, EA_ROPE, EI_ROPE, slack=DELTA)
    assert np.array_equal(Q0, Q1) and np.array_equal(K0, K1)
    U0 = tab.strain_energy(qe, EA_ROPE, EI_ROPE, slack=0.0)
    U1 = tab.strain_energy(qe, EA_ROPE, EI_ROPE, slack=DELTA)
    assert U1[0] - U0[0] == pytest.approx(EA_ROPE * DELTA**2 / 6 * l[0], rel=1e-6)


@pytest.mark.parametrize("curvature", ["paper", "exact"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fast_kernels_match_the_reference_with_slack(curvature, seed):
    # random states with strains of +-30 %: all three branches occur. Tolerance as in
    # test_element_fast_paths (differently ordered floating-point sums: a few ulps).
    qe, l = random_state(np.random.default_rng(seed), ne=6)
    slack = 0.05  # wide enough that some Gauss points fall into the blend
    Q, K, U = elastic_forces(qe, l, EA_ROPE, EI_ROPE, curvature, slack=slack)
    tab = LengthTables(Quadrature()).update(l)
    Qf, Kf = tab.elastic(qe, EA_ROPE, EI_ROPE, curvature, slack=slack)
    assert np.abs(Qf - Q).max() <= 1e-12 * np.abs(Q).max()
    assert np.abs(Kf - K).max() <= 1e-12 * np.abs(K).max()
    assert np.array_equal(tab.elastic_forces_only(qe, EA_ROPE, EI_ROPE, curvature, slack=slack), Qf)
    Uf = tab.strain_energy(qe, EA_ROPE, EI_ROPE, curvature, slack=slack)
    assert np.abs(Uf - U).max() <= 1e-12 * np.abs(U).max()
    # the general reference is axial law + generated bending partials (EA = 0)
    c, d, e = 1.01, 0.3, 0.02
    ref = energy_partials(c, d, e, EA_ROPE, EI_ROPE, 2.0, slack)
    ax = _axial_partials(c, EA_ROPE, slack)
    be = gen.energy_partials(c, d, e, 0.0, EI_ROPE, 2.0)
    assert ref[0] == ax[0] + be[0] and ref[1] == ax[1] + be[1] and ref[4] == ax[2] + be[4]


@pytest.mark.parametrize("regime", ["tension", "blend"])
def test_gated_damping_tangents_match_central_differences(regime):
    # the Kelvin-Voigt force D g(eps) eps_dot with the gate g = N'/EA; h = 1e-8 as above
    eps0, amp = REGIMES[regime]
    rng = np.random.default_rng(7)
    qe, l = _straight_element(eps0, amp, rng)
    qde = 0.1 * rng.normal(size=qe.shape)
    D = np.array([EA_ROPE * 0.01])
    s1d, s2d = [0.3], [0.0]
    _Q, K, C = damping_forces(qe, qde, l, D, s1d, s2d, slack=DELTA)
    Kfd = fd_jacobian(lambda x: damping_forces(x, qde, l, D, s1d, s2d, slack=DELTA)[0], qe, 1e-8)
    Cfd = fd_jacobian(lambda x: damping_forces(qe, x, l, D, s1d, s2d, slack=DELTA)[0], qde, 1e-6)
    assert np.abs(K - Kfd).max() <= 1e-5 * np.abs(K).max()
    assert np.abs(C - Cfd).max() <= 1e-6 * np.abs(C).max()


def test_slack_rope_has_no_damping_force():
    eps0, amp = REGIMES["slack"]
    rng = np.random.default_rng(8)
    qe, l = _straight_element(eps0, amp, rng)
    qde = rng.normal(size=qe.shape)
    Q, K, C = damping_forces(qe, qde, l, np.array([1e5]), [0.0], [0.0], slack=DELTA)
    assert np.all(Q == 0) and np.all(K == 0) and np.all(C == 0)
    Q0, _, _ = damping_forces(qe, qde, l, np.array([1e5]), [0.0], [0.0])  # linear: it acts
    assert np.abs(Q0).max() > 0
