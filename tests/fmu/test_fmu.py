"""The crane FMU in fmpy: model description, agreement with the native ClosedLoop,
communication steps that are not multiples of the internal step, error statuses,
reset and re-instantiation.

The native reference is :class:`ClosedLoop` driven by hand with the same commands held
over the same periods (the FMU holds its inputs over each communication step, a
zero-order hold, as ClosedLoop holds a command over its period). Both run the same
code from the same state, so they must agree to round-off: the tolerance, 1e-9 m, is
the issue's, far above the ~1e-12 m that summing doubles differently could give and
far below the millimetres that one missed or extra integrator step would move the
payload.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from cranedyn.control.drives import HOIST_LIMITS, TROLLEY_LIMITS, SpeedDrive
from cranedyn.control.loop import ClosedLoop
from cranedyn.fmu import INPUTS, OUTPUTS, PARAMETERS, export_fmu
from cranedyn.fmu.variables import UNITS, select

from .helpers import HostedFMU

FMI2_DISCARD, FMI2_FATAL, FMI2_ERROR = 2, 4, 3

# the flexible check: the ALE-ANCF rope on a rigid track, coarse elements (quick)
FLEX_OV = {"structure.model": "rigid", "rope.element_length": 6.0}
# the rigid pendulum does not need the T8063's modes (its track height is the scenario's)
RIGID_OV = {"structure.model": "rigid"}


@pytest.fixture(scope="module")
def rigid_fmu(tmp_path_factory):
    return export_fmu(
        "paper-straight", tmp_path_factory.mktemp("fmu") / "rigid.fmu", "rigid", overrides=RIGID_OV
    )


@pytest.fixture(scope="module")
def flex_fmu(tmp_path_factory):
    return export_fmu(
        "paper-straight", tmp_path_factory.mktemp("fmu") / "flex.fmu", "flexible", overrides=FLEX_OV
    )


def _trolley(t):
    """Step and ramp inputs [m/s]: rest, a step to 0.8 at 0.5 s, a ramp down to -0.4
    from 3 to 5 s, then held."""
    if t < 0.5:
        return 0.0
    if t < 3.0:
        return 0.8
    if t < 5.0:
        return 0.8 - 0.6 * (t - 3.0)
    return -0.4


def _hoist(t):
    """A ramp of the rope speed from 0 to -0.6 m/s (reeling in) over 1-4 s, then a step to 0."""
    if t < 1.0:
        return 0.0
    if t < 4.0:
        return -0.2 * (t - 1.0)
    return 0.0


def _signal(t_end):
    """The inputs as fmpy's structured array: a repeated time stamp is a step."""
    ts = [0.0, 0.5, 0.5, 1.0, 3.0, 4.0, 4.0, 5.0, t_end]
    rows = []
    for i, t in enumerate(ts):
        after = i + 1 < len(ts) and ts[i + 1] == t  # the value before a step
        tt = t - 1e-12 if after else t
        rows.append((t, _trolley(tt), _hoist(tt)))
    return np.array(
        rows, dtype=[("time", float), ("trolley_speed_cmd", float), ("hoist_speed_cmd", float)]
    )


def _native(model, times, overrides=None):
    """The ClosedLoop run over the communication points ``times`` (fmpy's: its output
    grid plus the input steps, which it hits with a shorter step) with the inputs
    held from each point."""
    loop = ClosedLoop.from_scenario("paper-straight", model=model, overrides=overrides)
    loop.reset()
    rows = [dict(loop.truth)]
    for t0, t1 in itertools.pairwise(times):
        loop.step({"trolley_speed": _trolley(t0), "hoist_speed": _hoist(t0)}, until=t1)
        rows.append(dict(loop.truth))
    return {key: np.array([r[key] for r in rows]) for key in rows[0]}


def test_model_description_is_valid_and_complete(rigid_fmu):
    assert validate_fmu(str(rigid_fmu)) == []
    from fmpy import read_model_description

    md = read_model_description(str(rigid_fmu))
    assert md.fmiVersion == "2.0" and md.coSimulation.canHandleVariableCommunicationStepSize
    by_name = {v.name: v for v in md.modelVariables}
    planar = [select(rows, ()) for rows in (INPUTS, OUTPUTS, PARAMETERS)]
    for row in (*planar[0], *planar[1], *planar[2]):
        v = by_name[row.name]
        assert v.description == row.description
        if v.type == "Real" and row.unit != "1":
            assert v.unit == row.unit, row.name
    assert {u.name for u in md.unitDefinitions} <= set(UNITS)
    assert {v.name for v in md.modelVariables if v.causality == "input"} == {
        i.name for i in planar[0]
    }
    assert by_name["trolley_initial_position"].start == "14"  # paper-straight's start
    assert by_name["rope_initial_length"].start == "60"


def test_rigid_fmu_reproduces_closed_loop_with_step_and_ramp_inputs(rigid_fmu):
    h, t_end = 0.1, 8.0
    res = simulate_fmu(
        str(rigid_fmu),
        stop_time=t_end,
        output_interval=h,
        input=_signal(t_end),
        output=["payload_x", "payload_z", "trolley_position", "rope_length", "sway_angle"],
    )
    ref = _native("rigid", res["time"], overrides=RIGID_OV)
    np.testing.assert_allclose(res["time"], ref["t"], rtol=0, atol=1e-12)
    for key in ("payload_x", "payload_z", "trolley_position", "rope_length"):
        assert np.max(np.abs(res[key] - ref[key])) <= 1e-9, key
    # the inputs did something: the payload moved and swung
    assert np.ptp(res["payload_x"]) > 2.0 and np.max(np.abs(res["sway_angle"])) > 0.01


def test_flexible_fmu_with_steps_not_multiples_of_the_internal_step(flex_fmu):
    """Communication step 0.07 s against the internal 0.05 s: each step ends with a
    shorter integrator step. The FMU matches the native ClosedLoop stepped to the same
    instants, and the trolley sits exactly on its drive's closed-form law at every
    communication point (a plant rounded to the internal grid would be up to 0.8 m/s *
    0.02 s = 16 mm off)."""
    h, t_end = 0.07, 2.8
    res = simulate_fmu(
        str(flex_fmu),
        stop_time=t_end,
        output_interval=h,
        input=_signal(t_end),
        output=["payload_x", "payload_z", "trolley_position", "rope_tension", "trolley_power"],
    )
    times = res["time"]
    assert np.all(np.diff(times) > 0) and {0.5} <= set(np.round(times, 12))
    ref = _native("flexible", times, overrides=FLEX_OV)
    for key in ("payload_x", "payload_z"):
        assert np.max(np.abs(res[key] - ref[key])) <= 1e-9, key
    drive = SpeedDrive(TROLLEY_LIMITS, 14.0, name="trolley")
    for t0, t1 in itertools.pairwise(times):
        drive.command(t0, t1, speed=_trolley(t0))
    law = np.array([drive(t)[0] for t in times])
    assert np.max(np.abs(res["trolley_position"] - law)) <= 1e-12
    assert np.ptp(law) > 0.5
    # the hook's weight hangs on the rope; the trolley drive worked while accelerating
    assert 0.9 < res["rope_tension"][0] / (30440.0) < 1.1
    assert np.max(res["trolley_power"]) > 0.0


def test_out_of_range_input_is_an_fmi_status_with_a_message_and_the_step_can_be_retried(
    rigid_fmu,
):
    f = HostedFMU(rigid_fmu)
    try:
        f.init()
        f.set(trolley_speed_cmd=0.5)
        f.step(0.0, 0.1)
        before = f.get("payload_x", "trolley_position")
        for bad in (TROLLEY_LIMITS.v_max * 1.5, math.nan, math.inf):
            f.set(trolley_speed_cmd=bad)
            with pytest.raises(FMICallException) as err:
                f.step(0.1, 0.1)
            assert err.value.status == FMI2_DISCARD  # pythonfmu's "could not do the step"
            msg = f.log[-1][1]
            assert f.log[-1][0] == FMI2_ERROR
            assert "trolley_speed_cmd" in msg and "trolley_v_max = 1.2" in msg, msg
            assert f.get("payload_x", "trolley_position") == before  # nothing happened
        f.set(trolley_speed_cmd=0.5)
        f.step(0.1, 0.1)  # corrected: the same step goes through
        assert f.get("trolley_position")[0] > before[1]
        # a step that does not start where the crane is
        with pytest.raises(FMICallException):
            f.step(0.5, 0.1)
        assert "steps must follow each other" in f.log[-1][1]
    finally:
        f.close()


def test_hoist_speed_beyond_its_limit_and_accel_mode(rigid_fmu):
    f = HostedFMU(rigid_fmu)
    try:
        f.init(trolley_accel_mode=True)
        f.set(trolley_accel_cmd=0.3, trolley_speed_cmd=99.0)  # the speed input is unused
        f.step(0.0, 1.0)
        x, v = f.get("trolley_position", "trolley_speed")
        assert x == pytest.approx(14.0 + 0.5 * 0.3, abs=1e-12) and v == pytest.approx(0.3)
        f.set(hoist_speed_cmd=-(HOIST_LIMITS.v_max + 0.01))
        with pytest.raises(FMICallException):
            f.step(1.0, 0.1)
        assert "hoist_speed_cmd" in f.log[-1][1] and "hoist_v_max" in f.log[-1][1]
    finally:
        f.close()


def test_solver_failure_is_an_fmi_status_with_a_message_not_a_crash(tmp_path):
    """The hook reeled into the sheave while the trolley runs (a 3 m rope reeled in at
    1.2 m/s past its normal limit, without step halvings): the rope's last element
    degenerates and Newton's step is rejected near t = 3.9 s (the ClosedLoop run of
    this case fails there the same way). The FMU refuses the step with the solver's
    message, keeps the last good state, and refuses every later step until fmi2Reset."""
    path = export_fmu(
        "paper-straight",
        tmp_path / "fail.fmu",
        overrides={**FLEX_OV, "solver.max_step_halvings": 0},
    )
    f = HostedFMU(path)
    try:
        f.init(rope_initial_length=3.0, hoist_length_min=0.05)
        f.set(trolley_speed_cmd=1.0, hoist_speed_cmd=-1.2)
        t = 0.0
        with pytest.raises(FMICallException) as err:
            for _ in range(80):
                f.step(t, 0.1)
                t += 0.1
        assert err.value.status == FMI2_DISCARD
        msg = f.log[-1][1]
        assert "solver-failure" in msg and "ConvergenceError" in msg, msg
        assert 1.0 < t < 8.0
        last = f.get("rope_length")
        with pytest.raises(FMICallException):
            f.step(t, 0.1)
        assert "fmi2Reset" in f.log[-1][1]
        assert f.get("rope_length") == last  # the last good instant
        f.fmu.reset()  # a fresh start: the first steps go through again
        f.init()
        f.step(0.0, 0.1)
        assert f.get("rope_length")[0] == pytest.approx(60.0)
    finally:
        f.close()


def test_bad_parameter_fails_initialization_naming_it(rigid_fmu):
    f = HostedFMU(rigid_fmu)
    try:
        with pytest.raises(FMICallException) as err:
            f.init(payload_mass=-5.0)
        assert err.value.status == FMI2_FATAL
        assert any("payload_mass = -5.0: allowed >= 0" in m for _, m in f.log), f.log
    finally:
        f.close()


def test_reset_and_reinstantiation_reproduce_the_run(rigid_fmu):
    def run(f, **params):
        f.init(**params)
        out = []
        for k in range(15):
            f.set(trolley_speed_cmd=_trolley(k * 0.2), hoist_speed_cmd=_hoist(k * 0.2))
            f.step(k * 0.2, 0.2)
            out.append(f.get("payload_x", "payload_z", "sway_angle"))
        return np.array(out)

    a, b = HostedFMU(rigid_fmu), HostedFMU(rigid_fmu)
    try:
        first = run(a)
        a.fmu.reset()
        assert np.array_equal(run(a), first)  # reset: bit-identical
        assert np.array_equal(run(b), first)  # a second instance, side by side
        a.fmu.reset()
        moved = run(a, trolley_initial_position=20.0, rope_initial_length=30.0)
        assert moved[0, 0] == pytest.approx(20.0, abs=0.1)
        assert moved[0, 1] == pytest.approx(first[0, 1] + 30.0, abs=1e-6)
    finally:
        a.close()
        b.close()


def test_start_time_offset(rigid_fmu):
    f = HostedFMU(rigid_fmu)
    try:
        f.init(start_time=100.0)
        f.set(trolley_speed_cmd=0.5)
        f.step(100.0, 0.5)
        f.step(100.5, 0.5)
        # 0.5 m/s reached at 0.6 m/s^2 after 5/6 s: x = 14 + 0.25*... exactly the drive law
        d = SpeedDrive(TROLLEY_LIMITS, 14.0)
        d.command(0.0, 0.5, speed=0.5)
        d.command(0.5, 1.0, speed=0.5)
        assert f.get("trolley_position")[0] == pytest.approx(d(1.0)[0], abs=1e-12)
    finally:
        f.close()


def test_rigid_drive_powers_balance_the_pendulum_energy(rigid_fmu):
    """The drives' powers are all that changes the rigid pendulum's energy
    E = m |v_payload|^2 / 2 + m g z (massless rope, point mass m): the trapezoidal
    integral of trolley_power + hoist_power over the outputs equals E(t) - E(0).

    The quadrature is the error: the power jumps with the drives' accelerations
    (tension T = m (g cos th + L th'^2 - L'' - x'' sin th)), and a jump |dP| inside or at
    the end of a step costs at most |dP| h / 2, |dP| <= m |da| (|L'| + |x'| |sin th|) for
    each of the eight acceleration jumps of |da| = a_max = 0.6 m/s^2 below; smooth
    parts add O(h^2) (a factor 2 of margin). At rest the tension is m g exactly."""
    from cranedyn.constants import G
    from cranedyn.scenario.loadchart import HOOK_MASS as m

    h = 0.01
    sig = np.array(
        [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (0.5, 1.0, -0.5), (3.0, 1.0, -0.5), (3.0, 0.0, 0.5),
         (5.0, 0.0, 0.5)],
        dtype=[("time", float), ("trolley_speed_cmd", float), ("hoist_speed_cmd", float)],
    )  # fmt: skip
    names = ["payload_z", "trolley_speed", "rope_speed", "rope_length", "sway_angle",
             "sway_rate", "trolley_power", "hoist_power", "rope_tension"]  # fmt: skip
    r = simulate_fmu(str(rigid_fmu), stop_time=5.0, output_interval=h, input=sig, output=names)
    L, th, om = r["rope_length"], r["sway_angle"], r["sway_rate"]
    xd, Ld = r["trolley_speed"], r["rope_speed"]
    vx = xd + Ld * np.sin(th) + L * np.cos(th) * om
    vz = -Ld * np.cos(th) + L * np.sin(th) * om
    E = 0.5 * m * (vx**2 + vz**2) + m * G * r["payload_z"]
    P = r["trolley_power"] + r["hoist_power"]
    W = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(r["time"]) * (P[1:] + P[:-1]))])
    s = float(np.max(np.abs(np.sin(th))))
    bound = 2 * 8 * m * 0.6 * (0.5 + 1.0 * s) * h / 2
    assert np.max(np.abs((E - E[0]) - W)) <= bound
    assert np.max(np.abs(W)) > 100 * bound  # the drives did work
    assert r["rope_tension"][0] == pytest.approx(m * G, rel=1e-12)


@pytest.mark.slow  # builds the T8063's modes in the suite's fresh cache (~30 s on 2 cores)
def test_t8063_fmu_reproduces_closed_loop_structure_outputs(tmp_path):
    """The flexible rope on the T8063: payload, jib-tip deflection and the von Mises peak
    of the FMU against the native ClosedLoop (its plant's own stress recovery) at every
    communication point of a 0.07 s step over the 0.05 s integrator."""
    path = export_fmu("paper-straight", tmp_path / "t8063.fmu", "flexible")
    h, t_end = 0.07, 2.1
    f = HostedFMU(path)
    loop = ClosedLoop.from_scenario("paper-straight")
    loop.reset()
    try:
        f.init()
        t = 0.0
        for k in range(round(t_end / h)):
            cmd = {"trolley_speed": _trolley(t), "hoist_speed": _hoist(t)}
            f.set(trolley_speed_cmd=cmd["trolley_speed"], hoist_speed_cmd=cmd["hoist_speed"])
            f.step(t, h)
            t = (k + 1) * h
            loop.step(cmd, until=t)
            px, pz, tip, vm = f.get("payload_x", "payload_z", "jib_tip_deflection",
                                    "von_mises_peak")  # fmt: skip
            plant = loop.plant
            eta = plant.model.split(plant.state.q)[0]
            assert abs(px - loop.truth["payload_x"]) <= 1e-9
            assert abs(pz - loop.truth["payload_z"]) <= 1e-9
            assert abs(tip - loop.truth["tip_deflection"]) <= 1e-9
            assert vm == pytest.approx(plant.structure.stresses(eta).peak()[0], rel=1e-9)
        assert tip < -0.05 and 5e7 < vm < 2.3e8  # loaded jib, below the allowable stress
    finally:
        f.close()


def test_parameter_after_initialization_is_refused(rigid_fmu):
    f = HostedFMU(rigid_fmu)
    try:
        f.init()
        with pytest.raises(FMICallException) as err:
            f.fmu.setReal([f.vr["payload_mass"]], [100.0])
        assert err.value.status == FMI2_FATAL
        assert any("parameter payload_mass: fixed" in m for _, m in f.log), f.log
    finally:
        f.close()


def test_other_cranedyn_code_than_exported_runs_with_a_warning(rigid_fmu, tmp_path):
    import json
    import zipfile

    unzip = tmp_path / "x"
    with zipfile.ZipFile(rigid_fmu) as z:
        z.extractall(unzip)
    cfg_path = unzip / "resources" / "cranedyn_fmu.json"
    cfg = json.loads(cfg_path.read_text())
    cfg["runtime"]["code_digest"] = "0" * 64
    cfg_path.write_text(json.dumps(cfg))
    f = HostedFMU(rigid_fmu, unzipdir=str(unzip))
    try:
        f.init()
        f.step(0.0, 0.1)
        assert any(s == 1 and "not the code this FMU was exported with" in m for s, m in f.log)
    finally:
        f.close()
    g = HostedFMU(rigid_fmu)  # the FMU as exported: no warning
    try:
        g.init()
        assert not any(s == 1 for s, _ in g.log), g.log
    finally:
        g.close()
