"""A payload run through the rope's remeshing: the hoist pays out rope, the top element
splits, and the bodies ride along."""

import numpy as np

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling, run_payload

from . import rig


def test_lowering_splits_the_rope_and_keeps_the_payload_hanging():
    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
    hoist = ConstantSpeed(5.0, 0.5, ramp=1.0)  # pays out 0.5 m/s after a 1 s ramp
    p = CraneParts(RigidTrack(rig.H), rope, Constant(rig.X_T), hoist, 1000.0, rule=RemeshRule(1.0))
    crane = CraneModel(p, RopeMesh.initial(5.0, p.rule, 5))
    m = 2000.0
    body = RigidBody.box(m, (4.0, 1.0, 1.0))
    slings = tuple(Sling((sx * 2.0, sy * 0.5, 0.5), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    run = run_payload(crane, PayloadSpec(body, slings), 2.5, 0.05, generalized_alpha(0.8), 2)
    splits = [e for e in run.events if e.kind == "split"]
    assert len(splits) >= 1
    # a split restricts one cubic to two parts: exact, the energy changes by round-off
    # (|E| ~ 1e6 J here: 1e-6 of it)
    assert all(abs(e.energy_jump) < 1e-6 * abs(e.energy_before) for e in splits)
    assert run.final_system.n_c == run.final_state.q.size - 12
    # the payload came down with the hook by the rope paid out (the stretch is constant
    # at constant speed; the start-up bounce is a few mm at this sling and rope stiffness)
    paid = hoist(2.5)[0] - hoist(0.0)[0]
    np.testing.assert_allclose(run.hook[0, 2] - run.hook[-1, 2], paid, atol=5e-3)
    np.testing.assert_allclose(run.payload[0, 2] - run.payload[-1, 2], paid, atol=5e-3)
    # and hangs on its four slings (statics by angle, 1 % for the bounce)
    cos0 = np.sqrt(9.0 - 4.0 - 0.25) / 3.0
    np.testing.assert_allclose(run.sling_tension[-1], m * rig.G / (4 * cos0), rtol=1e-2)
