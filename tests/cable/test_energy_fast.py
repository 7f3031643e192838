"""The per-step energy check's compiled passes (docs/performance.md, "energy helper"):
the rope's energies in one kernel and the crane's account from one frame pass must give
the very same floats as the numpy pieces they replace (the step check compares energies
of ~1e6 J to a bound of ~1 J: its inputs may not move)."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.cable.assembly import gather
from cranedyn.cable.model import _NO_TABLE, _energy_sums, array_sum
from cranedyn.integrate.dynamics import State
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh


def _bits(x: float) -> bytes:
    return np.float64(x).tobytes()


def test_array_sum_is_numpys_sum_bit_for_bit():
    # numpy's pairwise sum: a plain loop below 8, 8 accumulators to 128, halves above;
    # magnitudes over 16 decades make every change of the order show in the bits
    rng = np.random.default_rng(3)
    for n in [*range(0, 300), 1000, 1031, 4097, 20011]:
        a = rng.standard_normal(n) * 10.0 ** rng.uniform(-8, 8, n)
        assert _bits(array_sum(a)) == _bits(float(a.sum())), n
    for a in (np.full(9, -0.0), np.full(3, -0.0), np.array([np.inf, 1.0])):
        assert _bits(array_sum(a)) == _bits(float(a.sum()))


def _crane(length_law, trolley_mass=0.0, slack=0.0, curvature="paper"):
    rope = CableSection.circular(
        radius=0.01, E=50e9, rho=7850.0, tension_only=slack > 0, slack_strain=slack or 1e-4
    )
    parts = CraneParts(
        RigidTrack(66.5), rope, ConstantSpeed(14.0, 1.0, ramp=2.0), length_law, 3103.0,
        trolley_mass=trolley_mass, rule=RemeshRule(1.0), curvature=curvature,
    )  # fmt: skip
    return CraneModel(parts, RopeMesh.initial(12.0, parts.rule, 12)).workspace()


def _hanging(rope_ws, t, stretch):
    """A straight vertical rope at t, its nodes at s stretched by (1 + stretch)."""
    s = rope_ws.material_state(t)[0]
    q = np.zeros((s.size, 6))
    q[:, 2] = -(1.0 + stretch) * (s - s[0])
    q[:, 5] = -(1.0 + stretch)
    return q.ravel()


def _random_state(ws, rng, t):
    n = ws.n_struct
    q = _hanging(ws.rope_ws, t, 1e-3 * rng.standard_normal())
    x = np.concatenate([np.zeros(n), q]) + 1e-4 * rng.standard_normal(n + q.size)
    v = 0.3 * rng.standard_normal(x.size)
    lam = 1e4 * rng.standard_normal(3)
    qdd = rng.standard_normal(x.size)
    return State(t, x, v, qdd, qdd.copy(), lam)


@pytest.mark.parametrize("curvature", ["paper", "exact"])
@pytest.mark.parametrize("slack", [0.0, 1e-3])
def test_rope_energies_in_one_pass_are_the_numpy_pieces(slack, curvature):
    # a hoisted rope (its top element moves: the convective ALE terms count), states
    # stretched and compressed about the straight rope (every branch of the slack law)
    ws = _crane(ConstantSpeed(12.0, -0.5), slack=slack, curvature=curvature).rope_ws
    model = ws.model
    rng = np.random.default_rng(11)
    for t in (0.1, 0.37):
        _, sd, _, _ = ws.material_state(t)
        tab = ws.length_tables(t)
        act = ws.moving_elements(t)
        assert act.size  # the ALE terms are exercised
        sec = model.section
        for _ in range(3):
            q = _hanging(ws, t, 2e-3 * rng.standard_normal()) + 1e-4 * rng.standard_normal(
                model.ndof
            )
            v = rng.standard_normal(model.ndof)
            T, Vg = _energy_sums(
                q, v, tab.mass4, tab.load, model.gravity, act, np.ascontiguousarray(sd),
                tab.G1, tab.G2, *tab.kinetic_matrices(), model.point_masses,
            )  # fmt: skip
            U = tab.strain_energy(gather(q, model.n_elements), sec.EA, sec.EI, curvature,
                                  slack=sec.slack)  # fmt: skip
            e = ws.energies(t, q, v)
            assert _bits(e["kinetic"]) == _bits(0.5 * sec.rhoA * T[0] + 0.5 * T[1])
            assert _bits(e["gravity"]) == _bits(-sec.rhoA * Vg[0] - Vg[1])
            assert _bits(e["strain"]) == _bits(float(U.sum()))
    # a constant rope: no moving element, the empty ALE tables
    ws = _crane(Constant(12.0)).rope_ws
    assert ws.moving_elements(0.2).size == 0
    q, v = _hanging(ws, 0.2, 1e-3), rng.standard_normal(ws.model.ndof)
    tab = ws.length_tables(0.2)
    T, _ = _energy_sums(q, v, tab.mass4, tab.load, ws.model.gravity, ws.moving_elements(0.2),
                        np.zeros(ws.model.n_nodes), tab.G1, tab.G2, _NO_TABLE, _NO_TABLE,
                        _NO_TABLE, ws.model.point_masses)  # fmt: skip
    assert _bits(ws.energies(0.2, q, v)["kinetic"]) == _bits(
        0.5 * ws.model.section.rhoA * T[0] + 0.5 * T[1]
    )


def test_rope_energies_name_a_vector_of_the_wrong_size():
    ws = _crane(Constant(12.0)).rope_ws
    with pytest.raises(ValueError, match="needs 6"):
        ws.energies(0.0, np.zeros(7), np.zeros(7))


@pytest.mark.parametrize("trolley_mass", [0.0, 850.0])
def test_crane_account_from_one_frame_pass_is_energies_and_drive_power(trolley_mass):
    # the account's one pass of the frame terms against the two separate calls of fresh
    # workspaces, bit for bit; also after the energies of the state were kept (memo hit)
    rng = np.random.default_rng(5)
    for law in (ConstantSpeed(12.0, -0.5), Constant(12.0)):
        ws = _crane(law, trolley_mass)
        for t in (0.2, 0.45):
            s = _random_state(ws, rng, t)
            E, moving, P = ws.energy_account(s)
            fresh = _crane(law, trolley_mass)
            e = fresh.energies(t, s.q, s.v)
            p = _crane(law, trolley_mass).drive_power(t, s.q, s.v, s.lam, s.qdd)
            assert _bits(E) == _bits(e["total"])
            m = e["rope_kinetic"] + e["structure_kinetic"] + e["trolley_kinetic"]
            assert _bits(moving) == _bits(m + e["rope_strain"])
            assert P.keys() == p.keys()
            assert all(_bits(P[k]) == _bits(p[k]) for k in p)
            assert ws.energies(t, s.q, s.v) == e  # kept for the recorder, the same floats
            E2, moving2, P2 = fresh.energy_account(s)  # energies kept: the other branch
            assert (_bits(E2), _bits(moving2)) == (_bits(E), _bits(moving)) and P2 == P
