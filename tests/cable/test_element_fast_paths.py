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


def test_rope_energies_equal_the_element_integrals():
    # CableModel.energies sums in one compiled pass what these einsums state (docs/model.md §1):
    # T = rhoA/2 sum_e [ve^T M ve + 2 ve^T G qe + qe^T P qe] + sum_n m_n |v_n|^2 / 2 and
    # V_g = -rhoA sum_e f_e . g q_e - sum_n m_n g . r_n, on a rope whose top element slides
    from cranedyn.cable import CableSection
    from cranedyn.cable.assembly import gather
    from cranedyn.motion.profiles import ConstantSpeed
    from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh

    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    parts = CraneParts(
        RigidTrack(66.5),
        rope,
        ConstantSpeed(14.0, 1.0),
        ConstantSpeed(20.0, 0.7),
        3000.0,
        rule=RemeshRule(2.0),
    )
    model = CraneModel(parts, RopeMesh.initial(20.0, parts.rule)).rope
    t = 3.0
    rng = np.random.default_rng(5)
    q, v = rng.normal(size=model.ndof), rng.normal(size=model.ndof)
    _, sd, _, _ = model.material_state(t)
    tab = model.length_tables(t)
    ne = model.n_elements
    qe, ve = gather(q, ne), gather(v, ne)
    s1d, s2d = sd[:-1, None, None], sd[1:, None, None]
    G = tab.G1 * s1d + tab.G2 * s2d
    P11, P12, P22 = tab.kinetic_matrices()
    P = P11 * s1d**2 + (P12 + np.swapaxes(P12, 1, 2)) * s1d * s2d + P22 * s2d**2
    T = (
        0.5
        * rope.rhoA
        * (
            np.einsum("eki,ekj,eji->", ve, tab.mass4, ve)
            + 2 * np.einsum("eki,ekj,eji->", ve, G, qe)
            + np.einsum("eki,ekj,eji->", qe, P, qe)
        )
    )
    vn, rn = v.reshape(-1, 6)[:, :3], q.reshape(-1, 6)[:, :3]
    T += 0.5 * np.sum(model.point_masses * np.sum(vn * vn, axis=1))
    g = model.gravity
    V = -rope.rhoA * np.einsum("ek,eki,i->", tab.load, qe, g) - np.sum(
        model.point_masses * (rn @ g)
    )
    e = model.energies(t, q, v)
    assert sd[0] != 0.0  # the convective terms take part
    assert e["kinetic"] == pytest.approx(T, rel=ROUND_OFF)
    assert e["gravity"] == pytest.approx(V, rel=ROUND_OFF)
