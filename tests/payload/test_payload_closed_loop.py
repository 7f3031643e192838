"""The closed loop with [payload] (``control.payload_plant.payload_closed_loop``: the
closed loop on ``PayloadPlant``): the plant steps the crane with its hook block and
payload bodies, the sensors read the payload's centre as the payload point and the rope
at the trolley; the rigid plant and the default loop still refuse [payload]."""

import pathlib

import numpy as np
import pytest

from cranedyn.control import ClosedLoop, OpenLoop
from cranedyn.control.payload_plant import payload_closed_loop
from cranedyn.scenario import ScenarioError, load_scenario
from cranedyn.system.payload_loop import crane_share, run_with_payload

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"


def test_closed_loop_runs_the_payload_plant_as_the_payload_run_does():
    # the scenario's open-loop motion through the loop for 1 s (10 periods of 0.1 s, the
    # trolley starting out): the plant's final state equals one run_with_payload over the
    # same drive laws from the same static start (the loop's pieces are whole steps of
    # the same dt: the same equations and steps; each period starts with a fresh
    # Jacobian where the single run reuses its own (modified Newton), so the iterates
    # agree to Newton's tolerance tol_q = 1e-6 m, measured 5e-8 m), and the
    # measurements are its payload centre and rope
    sc = load_scenario(EXAMPLE)
    loop = payload_closed_loop(sc, period=0.1, model="flexible", t_end=1.0)
    plant = loop.plant
    loop.reset()
    first = plant.truth()
    s0 = plant.full
    c0 = plant.system.payload_pose(s0.q)[0]
    assert first["payload_x"] == c0[0] and first["payload_z"] == c0[2]
    # at rest: the rope carries the hung weight, hook block + payload + rope (1e-9: the
    # static solve), and hangs plumb
    m_rope = plant.setup.parts.section.rhoA * plant.setup.parts.rope_length(0.0)[0]
    W = (1500.0 + 4000.0 + m_rope) * 9.81
    assert first["tension"] == pytest.approx(W, rel=1e-6)
    assert abs(first["sway_angle"]) < 1e-9
    r = loop.run(OpenLoop())
    assert loop.t == pytest.approx(1.0)
    assert np.max(np.abs(np.diff(r["trolley_position"]))) > 0.0  # the trolley moved
    ref = run_with_payload(
        plant.parts, plant.setup.mesh, 1.0, plant.dt, plant.setup.scheme, 10**9,
        plant.setup.options, spec=plant.spec, state=s0,
    )  # fmt: skip
    np.testing.assert_allclose(plant.full.q, ref.final_state.q, rtol=0, atol=1e-6)
    last = plant.truth()
    c = plant.system.payload_pose(plant.full.q)[0]  # the measurement is the plant's centre
    assert last["payload_x"] == c[0] and last["payload_z"] == c[2]
    c_ref = ref.final_system.payload_pose(ref.final_state.q)[0]
    np.testing.assert_allclose(c, c_ref, atol=1e-6)
    share = crane_share(ref.final_system, ref.final_state)
    hook = share.q[plant.model.n_struct :].reshape(-1, 6)[-1, :3]
    assert last["payload_z"] < hook[2] - 2.0  # the payload, not the rope's end


def test_rigid_and_default_loops_still_refuse_a_payload():
    sc = load_scenario(EXAMPLE)
    for make in (
        lambda: payload_closed_loop(sc, model="rigid"),
        lambda: ClosedLoop.from_scenario(sc, model="flexible"),
    ):
        with pytest.raises(ScenarioError) as err:
            make()
        assert [e for e in err.value.errors if e.startswith("payload:")]
