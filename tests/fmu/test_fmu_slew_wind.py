"""The FMU of a slewing scenario (the slew drive in, the slewing outputs out) and of a
windy one (the wind as parameters), and the planar FMU's interface unchanged.

The slewing reference is the native :class:`ClosedLoop` on the same scenario with the
same commands held over the same communication steps: the same code from the same
state, so the tolerance is the issue's 1e-9 m (round-off is ~1e-12 m; one step of the
slew drive's law missed would move the payload by millimetres).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from cranedyn.control.drives import SLEW_LIMITS
from cranedyn.control.loop import ClosedLoop
from cranedyn.fmu import INPUTS, OUTPUTS, PARAMETERS, export_fmu
from cranedyn.fmu.slave import export_defaults
from cranedyn.fmu.variables import select
from cranedyn.scenario import builtin_scenario

from .helpers import HostedFMU

RIGID_OV = {"structure.model": "rigid"}
# the wind check: the ALE-ANCF rope (drag acts on it) on a rigid track, coarse elements
WIND_OV = {"structure.model": "rigid", "rope.element_length": 10.0}

# the interface of a planar FMU before slewing and wind (main at b9a88b0): it must not change
PLANAR_INPUTS = ["trolley_speed_cmd", "trolley_accel_cmd", "hoist_speed_cmd", "hoist_accel_cmd"]
PLANAR_OUTPUTS = [
    "trolley_position",
    "trolley_speed",
    "rope_length",
    "rope_speed",
    "payload_x",
    "payload_z",
    "sway_angle",
    "sway_rate",
    "rope_angle",
    "rope_tension",
    "jib_tip_deflection",
    "von_mises_peak",
    "trolley_power",
    "hoist_power",
    "rope_elements",
]
PLANAR_PARAMETERS = [
    "payload_mass",
    "trolley_initial_position",
    "rope_initial_length",
    "structure_damping_ratio",
    "trolley_v_max",
    "trolley_a_max",
    "trolley_tau",
    "trolley_x_min",
    "trolley_x_max",
    "hoist_v_max",
    "hoist_a_max",
    "hoist_tau",
    "hoist_length_min",
    "hoist_length_max",
    "internal_step",
    "trolley_accel_mode",
    "hoist_accel_mode",
]


def _names(fmu, causality):
    md = read_model_description(str(fmu))
    return [v.name for v in md.modelVariables if v.causality == causality]


@pytest.fixture(scope="module")
def slew_fmu(tmp_path_factory):
    return export_fmu(
        "slew-90", tmp_path_factory.mktemp("fmu") / "slew.fmu", "rigid", overrides=RIGID_OV
    )


def test_planar_fmu_keeps_exactly_its_variables(tmp_path):
    fmu = export_fmu("paper-straight", tmp_path / "p.fmu", "rigid", overrides=RIGID_OV)
    assert _names(fmu, "input") == PLANAR_INPUTS
    assert _names(fmu, "output") == PLANAR_OUTPUTS
    assert _names(fmu, "parameter") == PLANAR_PARAMETERS
    assert [r.name for r in select(INPUTS, ())] == PLANAR_INPUTS
    assert [r.name for r in select(OUTPUTS, ())] == PLANAR_OUTPUTS
    assert [r.name for r in select(PARAMETERS, ())] == PLANAR_PARAMETERS


def test_slewing_fmu_description(slew_fmu):
    assert validate_fmu(str(slew_fmu)) == []
    md = read_model_description(str(slew_fmu))
    by_name = {v.name: v for v in md.modelVariables}
    for row in select(INPUTS, ("slew",)) + select(OUTPUTS, ("slew",)):
        assert by_name[row.name].description == row.description
    assert [n for n in _names(slew_fmu, "input") if n.startswith("slew")] == [
        "slew_speed_cmd",
        "slew_accel_cmd",
    ]
    for key in ("slew_angle", "slew_rate", "sway_tangential", "payload_y", "slew_torque"):
        assert key in by_name and by_name[key].causality == "output"
    # the drive limits of ClosedLoop's slew drive as defaults
    assert float(by_name["slew_v_max"].start) == SLEW_LIMITS.v_max
    assert float(by_name["slew_j_max"].start) == SLEW_LIMITS.j_max
    assert not any(n.startswith("wind_") for n in by_name)  # slew-90 has no [wind]


def _slew(t):
    """[rad/s]: a step to 0.06 at 0.5 s, a ramp to -0.03 over 4-7 s, then held."""
    if t < 0.5:
        return 0.0
    if t < 4.0:
        return 0.06
    if t < 7.0:
        return 0.06 - 0.03 * (t - 4.0)
    return -0.03


def _trolley(t):
    return 0.0 if t < 1.0 else (0.5 if t < 5.0 else -0.3)


def _hoist(t):
    return 0.0 if t < 2.0 else -0.2


def test_slewing_fmu_reproduces_closed_loop(slew_fmu):
    h, t_end = 0.25, 10.0
    ts = [0.0, 0.5, 0.5, 1.0, 1.0, 2.0, 2.0, 4.0, 5.0, 5.0, 7.0, t_end]
    rows = []
    for i, t in enumerate(ts):
        tt = t - 1e-12 if i + 1 < len(ts) and ts[i + 1] == t else t  # the value before a step
        rows.append((t, _slew(tt), _trolley(tt), _hoist(tt)))
    signal = np.array(
        rows,
        dtype=[
            ("time", float),
            ("slew_speed_cmd", float),
            ("trolley_speed_cmd", float),
            ("hoist_speed_cmd", float),
        ],
    )
    keys = ["payload_x", "payload_y", "payload_z", "slew_angle", "slew_rate", "sway_tangential"]
    res = simulate_fmu(str(slew_fmu), stop_time=t_end, output_interval=h, input=signal, output=keys)
    loop = ClosedLoop.from_scenario("slew-90", model="rigid", overrides=RIGID_OV)
    loop.reset()
    ref = [dict(loop.truth)]
    for t0, t1 in itertools.pairwise(res["time"]):
        cmd = {"slew_speed": _slew(t0), "trolley_speed": _trolley(t0), "hoist_speed": _hoist(t0)}
        loop.step(cmd, until=t1)
        ref.append(dict(loop.truth))
    for key in ("payload_x", "payload_y", "payload_z"):
        assert np.max(np.abs(res[key] - [r[key] for r in ref])) <= 1e-9, key
    for key in ("slew_angle", "slew_rate", "sway_tangential"):
        assert np.max(np.abs(res[key] - [r[key] for r in ref])) <= 1e-12, key
    # the slew did something: the jib turned and the payload swung out of the jib's plane
    assert res["slew_angle"][-1] > 0.2 and np.max(np.abs(res["sway_tangential"])) > 1e-3


def test_slew_accel_mode_and_limit(slew_fmu):
    """slew_accel_mode: theta = a t^2 / 2 exactly (a <= slew_a_max, the speed under
    slew_v_max over 4 s); a speed command beyond slew_v_max is an fmi2Discard."""
    f = HostedFMU(slew_fmu)
    try:
        f.init(slew_accel_mode=True)
        a = 0.008
        f.set(slew_accel_cmd=a)
        for k in range(8):
            f.step(0.5 * k, 0.5)
        theta, w = f.get("slew_angle", "slew_rate")
        assert abs(theta - a * 4.0**2 / 2) <= 1e-12 and abs(w - a * 4.0) <= 1e-12
        f.set(slew_accel_cmd=2 * SLEW_LIMITS.a_max)
        with pytest.raises(FMICallException) as err:
            f.step(4.0, 0.5)
        assert err.value.status == 2  # fmi2Discard
        assert "slew_accel_cmd" in f.log[-1][1] and "slew_a_max" in f.log[-1][1]
    finally:
        f.close()


@pytest.fixture(scope="module")
def wind_fmu(tmp_path_factory):
    return export_fmu(
        "paper-straight-wind",
        tmp_path_factory.mktemp("fmu") / "wind.fmu",
        "flexible",
        overrides=WIND_OV,
    )


def _wind_run(fmu, **params):
    f = HostedFMU(fmu)
    try:
        f.init(**params)
        f.set(trolley_speed_cmd=0.5)
        out = []
        for k in range(8):
            f.step(0.25 * k, 0.25)
            out.append(f.get("payload_x", "payload_z", "rope_tension"))
        return np.array(out)
    finally:
        f.close()


def test_wind_parameters_set_the_scenarios_wind(wind_fmu):
    """The defaults are the scenario's [wind] (paper-straight-wind: 15 m/s, seed 3); the
    seed parameter changes the turbulence and so the run, and the same seed reproduces
    it: the FMU with wind_seed = 7 is the native ClosedLoop with wind_seed = 7 to 1e-9 m
    (each windy build synthesises its turbulence box: ~3-6 s, three builds here)."""
    md = read_model_description(str(wind_fmu))
    by_name = {v.name: v for v in md.modelVariables}
    assert float(by_name["wind_speed"].start) == 15.0
    assert by_name["wind_seed"].type == "Integer" and by_name["wind_seed"].start == "3"
    a = _wind_run(wind_fmu, wind_seed=7)
    c = _wind_run(wind_fmu, wind_seed=8)
    # the turbulence moves the hook by millimetres in 2 s; 1e-6 m is far above round-off
    assert np.max(np.abs(a[:, :2] - c[:, :2])) > 1e-6
    loop = ClosedLoop.from_scenario(
        "paper-straight-wind", model="flexible", overrides=WIND_OV, wind_seed=7
    )
    loop.reset()
    ref = []
    for k in range(len(a)):
        loop.step({"trolley_speed": 0.5}, until=0.25 * (k + 1))
        ref.append([loop.truth["payload_x"], loop.truth["payload_z"], loop.truth["tension"]])
    assert np.max(np.abs(a[:, :2] - np.array(ref)[:, :2])) <= 1e-9


@pytest.mark.slow  # two more windy builds (~10 s): the bit-for-bit repeat in the FMU itself
def test_same_wind_seed_repeats_the_fmu_run_bit_for_bit(wind_fmu):
    assert np.array_equal(_wind_run(wind_fmu, wind_seed=7), _wind_run(wind_fmu, wind_seed=7))


def test_wind_parameter_out_of_range_fails_initialization(wind_fmu):
    f = HostedFMU(wind_fmu)
    try:
        with pytest.raises(FMICallException):
            f.init(wind_turbulence=0.9)
        assert any("wind_turbulence" in m and "<= 0.5" in m for _, m in f.log)
    finally:
        f.close()


def test_flexible_slewing_fmu_reproduces_closed_loop(tmp_path):
    """The ALE-ANCF rope (rigid track, coarse elements) turned by the slew drive, with
    communication steps of 0.3 s over the 0.05 s internal step: payload x, y, z within
    1e-9 m of the native ClosedLoop; the slew torque and power are the plant's."""
    ov = {"structure.model": "rigid", "rope.element_length": 10.0}
    fmu = export_fmu("slew-90", tmp_path / "slew_flex.fmu", "flexible", overrides=ov)
    loop = ClosedLoop.from_scenario("slew-90", model="flexible", overrides=ov)
    loop.reset()
    f = HostedFMU(fmu)
    keys = ["payload_x", "payload_y", "payload_z", "slew_angle", "slew_torque", "slew_power"]
    try:
        f.init()
        for k in range(8):
            cmd = {"slew_speed": 0.08 if k < 5 else 0.0, "trolley_speed": 0.3}
            f.set(slew_speed_cmd=cmd["slew_speed"], trolley_speed_cmd=cmd["trolley_speed"])
            f.step(0.3 * k, 0.3)
            loop.step(cmd, until=0.3 * (k + 1))
            got = dict(zip(keys, f.get(*keys), strict=True))
            for key in ("payload_x", "payload_y", "payload_z"):
                assert abs(got[key] - loop.truth[key]) <= 1e-9, (k, key)
            for key in ("slew_angle", "slew_torque", "slew_power"):
                assert got[key] == pytest.approx(loop.truth[key], rel=1e-12, abs=1e-12), key
        assert (
            got["slew_angle"] > 5e-3 and abs(got["payload_y"]) > 0.01
        )  # the jib turned (y = 0 when planar)
    finally:
        f.close()


def test_rigid_slewing_drive_powers_balance_the_pendulum_energy(slew_fmu):
    """trolley_power + hoist_power + slew_power is all that changes the rigid slewing
    pendulum's energy E = m |v|^2 / 2 + m g z (v: central differences of the payload
    position outputs). The balance is checked by convergence: the mismatch of
    E(t) - E(t1) against the trapezoidal integral of the powers is the quadrature's
    O(h^2) error (the slew is jerk-limited, its power smooth; the trolley's acceleration
    jumps change P_trolley by m a_max n_r^2 x', n_r ~ 1e-3, negligible) and the
    differences' O(h^2); halving h must divide it by ~4 (> 3 asserted) and leave it
    under 1e-4 of the work done. A wrong power (e.g. sin of the radial sway for n_r,
    or a missing slew power) leaves a mismatch that does not shrink."""
    from cranedyn.constants import G

    m = 3102.9561671763504 + 5000.0  # slew-90's hook + payload [kg]
    sig = np.array(
        [(0.0, 0.06, 0.5), (6.0, 0.06, 0.5)],
        dtype=[("time", float), ("slew_speed_cmd", float), ("trolley_speed_cmd", float)],
    )
    names = ["payload_x", "payload_y", "payload_z", "trolley_power", "hoist_power", "slew_power"]

    def mismatch(h):
        r = simulate_fmu(str(slew_fmu), stop_time=6.0, output_interval=h, input=sig, output=names)
        p = np.stack([r["payload_x"], r["payload_y"], r["payload_z"]], axis=1)
        v = (p[2:] - p[:-2]) / (2 * h)
        E = 0.5 * m * np.sum(v**2, axis=1) + m * G * p[1:-1, 2]
        P = (r["trolley_power"] + r["hoist_power"] + r["slew_power"])[1:-1]
        W = np.concatenate([[0.0], np.cumsum(0.5 * h * (P[1:] + P[:-1]))])
        return float(np.max(np.abs((E - E[0]) - W))), float(np.max(np.abs(W)))

    e1, _ = mismatch(0.02)
    e2, w2 = mismatch(0.01)
    assert w2 > 1e3  # the drives did work [J]
    assert e2 < e1 / 3 and e2 < 1e-4 * w2, (e1, e2, w2)


def test_slew_limit_defaults_come_from_the_scenarios_crane_data() -> None:
    """A crane with other slewing data (structure.slew_max_*) exports those as the slew
    drive's parameter defaults, not the T8063's SLEW_LIMITS (exact: copied values)."""
    sc = builtin_scenario("slew-90")
    st = sc.structure.model_copy(
        update={"slew_max_speed": 0.05, "slew_max_accel": 0.006, "slew_max_jerk": 0.002}
    )
    d = export_defaults(sc.model_copy(update={"structure": st}))
    assert (d["slew_v_max"], d["slew_a_max"], d["slew_j_max"]) == (0.05, 0.006, 0.002)
    assert export_defaults(sc)["slew_v_max"] == SLEW_LIMITS.v_max
