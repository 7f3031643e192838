"""The fast kernels the time stepper uses (``LengthTables``: two Gauss rules, upper block
triangle of K mirrored, integer-power bending partials) against the reference
``elastic_forces`` (one general kernel with ``gen.energy_partials`` at any m, verified
against finite differences in test_element.py)."""

import numpy as np
import pytest

from cranedyn.cable import _generated as gen
from cranedyn.cable.element import LengthTables, Quadrature, elastic_forces

from .test_element import EA_ROPE, EI_ROPE, random_state

# Both paths evaluate the same integrals with differently ordered floating-point
# operations, so they agree to a few ulps of the largest term: 1e-12 relative is
# ~5e3 eps, far below any physical or discretisation error, yet a wrong sign or a
# missing term is O(1).
ROUND_OFF = 1e-12


@pytest.mark.parametrize("curvature", ["paper", "exact"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fast_forces_tangent_and_energy_match_the_reference(curvature, seed):
    qe, l = random_state(np.random.default_rng(seed), ne=6)
    Q, K, U = elastic_forces(qe, l, EA_ROPE, EI_ROPE, curvature)
    tab = LengthTables(Quadrature()).update(l)
    Qf, Kf = tab.elastic(qe, EA_ROPE, EI_ROPE, curvature)
    assert np.abs(Qf - Q).max() <= ROUND_OFF * np.abs(Q).max()
    assert np.abs(Kf - K).max() <= ROUND_OFF * np.abs(K).max()
    # forces-only evaluation: the same expressions in the same order, so the same bits
    assert np.array_equal(tab.elastic_forces_only(qe, EA_ROPE, EI_ROPE, curvature), Qf)
    Uf = tab.strain_energy(qe, EA_ROPE, EI_ROPE, curvature)
    assert np.abs(Uf - U).max() <= ROUND_OFF * np.abs(U).max()


@pytest.mark.parametrize("curvature,m", [("paper", 2.0), ("exact", 3.0)])
def test_integer_power_bending_partials_equal_the_general_ones(curvature, m):
    fast = getattr(gen, "bending_partials_" + curvature)
    rng = np.random.default_rng(3)
    for c, d, e in zip(rng.uniform(0.5, 2.0, 50), rng.uniform(0, 5, 50), rng.normal(0, 1, 50)):
        W, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee = gen.energy_partials(c, d, e, 0.0, EI_ROPE, m)
        assert Wdd == 0.0 and Wde == 0.0
        ref = np.array([W, Wc, Wd, We, Wcc, Wcd, Wce, Wee])
        got = np.array(fast(c, d, e, EI_ROPE))
        assert np.abs(got - ref).max() <= ROUND_OFF * np.abs(ref).max()
