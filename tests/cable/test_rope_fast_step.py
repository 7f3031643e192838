"""The rope's per-step fast paths (the pendulum bench's step, docs/performance.md, "rope
helper"): the forces-only Gauss loop, the chain data kept while the material state is the
same bits, the plain-tuple kernel argument, the rigid track's one look-up and the constant
law. Each must give the very same floats as the path it short-cuts."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.cable.element import LengthTables, Quadrature, chain_forces_kernel, kernel_tuple
from cranedyn.cable.model import _same_bits
from cranedyn.motion.profiles import Constant, ConstantSpeed, SampledLaw
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh
from cranedyn.system.protocols import track_frame

from .test_element import EA_ROPE, EI_ROPE, random_state


@pytest.mark.parametrize("slack", [0.0, 1e-4])
@pytest.mark.parametrize("curvature", ["paper", "exact"])
def test_forces_only_loop_gives_the_bits_of_the_tangent_loop(slack, curvature):
    # strains of every branch of the tension-only law: taut, blend (|eps| < delta), slack
    qe, l = random_state(np.random.default_rng(7), ne=9, amp=0.3)
    for e, eps in enumerate([2e-3, 5e-5, -5e-5, -3e-3] * 2 + [0.0]):
        t = qe[e, 2] - qe[e, 0]
        qe[e, 2] = qe[e, 0] + t / np.linalg.norm(t) * l[e] * (1.0 + eps)
    tab = LengthTables(Quadrature()).update(l)
    Q_tangent_path = tab.elastic(qe, EA_ROPE, EI_ROPE, curvature, slack=slack)[0]
    Q = tab.elastic_forces_only(qe, EA_ROPE, EI_ROPE, curvature, slack=slack)
    assert np.array_equal(Q, Q_tangent_path)


def crane_workspace(length_law):
    """A 12-element rope on a rigid track with the trolley moving and the rope length
    given by ``length_law`` (the workspace; tests/system/test_remesher_kept.py too)."""
    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    parts = CraneParts(
        RigidTrack(66.5), rope, ConstantSpeed(14.0, 1.0, ramp=2.0), length_law, 3103.0,
        rule=RemeshRule(1.0),
    )  # fmt: skip
    return CraneModel(parts, RopeMesh.initial(12.0, parts.rule, 12)).workspace()


def test_constant_rope_keeps_its_chain_data_and_a_hoisted_one_does_not():
    ws = crane_workspace(Constant(12.0)).rope_ws
    m0, d0 = ws.material_state(0.1), ws.chain_data(0.1)
    m1, d1 = ws.material_state(0.2), ws.chain_data(0.2)
    assert m1 is m0 and d1 is d0  # the same bits at a new t: nothing rebuilt
    fresh = ws.model.material_state(0.2)
    assert all(np.array_equal(a, b) for a, b in zip(m1, fresh))
    hoisted = crane_workspace(ConstantSpeed(12.0, -0.5)).rope_ws
    m0, d0 = hoisted.material_state(0.1), hoisted.chain_data(0.1)
    m1, d1 = hoisted.material_state(0.2), hoisted.chain_data(0.2)
    assert m1 is not m0 and d1 is not d0
    assert m1[0][0] != m0[0][0] and d1.ale.sd is not d0.ale.sd


def test_same_bits_tells_signed_zeros_and_nans_apart():
    a = np.array([0.0, 1.5])
    assert _same_bits(a, a.copy())
    assert not _same_bits(a, np.array([-0.0, 1.5]))
    assert not _same_bits(np.array([np.nan]), np.array([np.nan]))
    assert not _same_bits(a, a[:1])


def test_kernel_on_the_plain_tuple_gives_the_forces_of_the_chain_path():
    ws = crane_workspace(ConstantSpeed(12.0, -0.5)).rope_ws  # a sliding top element: ALE terms on
    t = 0.3
    rng = np.random.default_rng(5)
    q = ws.model.q0 + 1e-3 * rng.standard_normal(ws.ndof)
    v = 1e-2 * rng.standard_normal(ws.ndof)
    data = ws.chain_data(t)
    assert data.ale.act.size == 1
    F, K, C = LengthTables.chain_forces(q, v, data, True)
    Fr = np.empty(ws.ndof)
    none = np.zeros((0, 12, 12))
    chain_forces_kernel(q, v, kernel_tuple(data), Fr, none, none)
    assert np.array_equal(Fr, F)  # forces only: the same bits as with the tangents
    assert K is not None and C is not None and np.abs(C).max() > 0.0


def test_rigid_track_frame_is_its_jacobian_and_tangent():
    track = RigidTrack(66.5)
    X, J, dJ, dX = track_frame(track, 14.25)
    X2, J2, dJ2 = track.track_jacobian(14.25)
    for a, b in [(X, X2), (J, J2), (dJ, dJ2), (dX, track.track_tangent(14.25))]:
        assert a.shape == b.shape and np.array_equal(a, b)
    with pytest.raises(ValueError, match="outside the track"):
        track.track_frame(81.0)


def test_constant_law_call_is_its_sample():
    law = Constant(12.5)
    for t in (0.0, 3.3, 1e9):
        assert law(t) == SampledLaw.__call__(law, t) == (12.5, 0.0, 0.0)
