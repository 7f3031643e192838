"""`cranedyn run` of a scenario with a [trolley_drive] table (the standard runner,
results.nc, summary.json, the figure) against the driven trolley's own path
(``trolley_crane.run``), bad [trolley_drive] input refused with exit 2 naming the key,
and the prescribed trolley law untouched without the table.

The runner's loop (system/trolley_run.py) steps trolley_crane's system with the same
static start, remeshing and speed-loop reset as ``trolley_crane.run``: the same
floating-point operations, so the recorded series must equal that path's to the bit
(float64 in the file)."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.scenario import load_scenario, scenario_to_toml
from cranedyn.scenario.build import build
from cranedyn.scenario.trolley_drive import trolley_drive
from cranedyn.system.simulation import run as crane_run
from cranedyn.system.trolley_crane import TrolleyCrane, run

# 10 m of rope (Ls = 1 m), a 1000 kg hook, a 500 kg trolley on the rigid track: the
# drive holds it (brake) until 0.1 s, then runs it out at up to 1 m/s; 1.5 s
SCENARIO = """\
[scenario]
name = "trolley-drive-short"
t_end = 1.5

[structure]
model = "rigid"
track_height = 20.0

[rope]
element_length = 1.0

[hook]
hook_mass = 1000.0

[trolley]
mass = 500.0
initial_position = 14.0

[motion.trolley]
type = "constant"
value = 14.0

[motion.hoist]
type = "constant"
value = 10.0

[solver]
dt = 0.01

[output]
every = 0.01

[trolley_drive]
wheel_radius = 0.2
drum_inertia = 2.0
motor_inertia = 0.02
gear_ratio = 10.0
rated_torque = 60.0
base_speed = 100.0
kp = 2000.0
ki = 4000.0
brake_torque = 800.0
brake_slip_speed = 0.05
rolling_resistance = 0.01
rolling_speed = 0.05
command = { times = [0.1, 1.1], speeds = [0.0, 1.0] }
"""


def _write(tmp_path: pathlib.Path, text: str) -> str:
    p = tmp_path / "s.toml"
    p.write_text(text)
    return str(p)


@pytest.fixture(scope="module")
def trolley_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("trolley_cli")
    path = base / "trolley.toml"
    path.write_text(SCENARIO)
    out = base / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet"])
    return path, out, code


def test_run_writes_the_trolley_outputs(trolley_run):
    _path, out, code = trolley_run
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    assert 0.5 < s["trolley_peak_speed_m_s"] < 1.1
    assert s["trolley_motor_work_J"] > 0 and s["trolley_rolling_work_J"] > 0
    assert abs(s["trolley_energy_residual_rel"]) < 1e-3
    with xr.open_dataset(out / "results.nc") as ds:
        for name, unit in (
            ("trolley_drive_position", "m"),
            ("trolley_drive_speed", "m/s"),
            ("trolley_motor_torque", "N m"),
            ("trolley_motor_power", "W"),
            ("trolley_drive_force", "N"),
            ("trolley_rope_force", "N"),
        ):
            assert ds[name].attrs["units"] == unit
        # the standard trolley_x series is the driven s_T, not the reference law's 14 m
        np.testing.assert_array_equal(ds["trolley_x"].values, ds["trolley_drive_position"].values)
        assert float(ds["trolley_x"][-1]) > 14.3
    assert (out / "figures" / "trolley_drive.png").stat().st_size > 10_000
    assert "[trolley_drive]" in (out / "scenario.toml").read_text()


def test_recorded_series_equal_the_driven_trolley_path(trolley_run):
    path, out, _ = trolley_run
    setup = build(load_scenario(path))
    assert setup.scenario.trolley_drive is not None
    model = TrolleyCrane(setup.parts, setup.mesh, trolley_drive(setup.scenario.trolley_drive))
    rec = run(model, setup.scenario.scenario.t_end, 0.01, setup.scheme, setup.options)
    with xr.open_dataset(out / "results.nc") as ds:
        np.testing.assert_array_equal(ds["trolley_drive_position"].values, rec.s)
        np.testing.assert_array_equal(ds["trolley_drive_speed"].values, rec.v)
        np.testing.assert_array_equal(ds["trolley_motor_torque"].values, rec.motor_torque)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("wheel_radius = 0.2", "wheel_radius = 0.0", "trolley_drive.wheel_radius"),
        (
            "rolling_resistance = 0.01",
            "rolling_resistance = 0.5",
            "trolley_drive.rolling_resistance",
        ),
        ("speeds = [0.0, 1.0]", "speeds = [0.0, 9.0]", "trolley_drive.command"),
        ("speeds = [0.0, 1.0]", "speeds = [0.0, -100.0]", "trolley_drive.command"),
        ("element_length = 1.0", "element_length = 1.0\ndamping_time = 0.01", "rope.damping_time"),
        (
            "[solver]",
            '[motion.slew]\ntype = "constant"\nvalue = 0.0\n\n[solver]',
            "motion.slew",
        ),
        (
            "[solver]",
            '[hoist]\nreeving = "2-fall"\n\n[solver]',
            "hoist.reeving",
        ),
        (
            "[solver]",
            "[winch]\ndrum_radius = 0.5\ndrum_inertia = 100.0\nrated_torque = 1000.0\n"
            "base_speed = 300.0\nkp = 2e4\ncommand = { times = [0.1], speeds = [0.0] }\n\n"
            "[solver]",
            "winch",
        ),
        (
            "times = [0.1, 1.1], speeds = [0.0, 1.0]",
            "times = [0.1, 1.1, 50.0], speeds = [0.0, 3.0, 3.0]",
            "trolley_drive.command.speeds",  # runs the trolley off the jib
        ),
    ],
)
def test_bad_trolley_drive_input_exits_2_naming_the_field(tmp_path, capsys, old, new, field):
    assert old in SCENARIO
    path = _write(tmp_path, SCENARIO.replace(old, new, 1))
    code = main(["run", path, "--out", str(tmp_path / "out"), "--quiet", "--no-plots"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert field in err
    assert "Traceback" not in err
    assert not (tmp_path / "out" / "results.nc").exists()


def test_without_the_table_the_prescribed_law_runs_unchanged():
    """No [trolley_drive]: the runner's time loop is ``simulation.run`` itself (the
    prescribed trolley law, the same operations as before: paper-straight's rmse_m
    1.44378085922 m on this branch as on its base), and the scenario's file has no
    [trolley_drive] table."""
    from cranedyn.runner import _time_loop
    from cranedyn.scenario import load_scenario_text

    text = SCENARIO[: SCENARIO.index("[trolley_drive]")].replace("mass = 500.0\n", "")
    setup = build(load_scenario_text(text))
    assert setup.scenario.trolley_drive is None
    assert _time_loop(setup) is crane_run
    assert "trolley_drive" not in scenario_to_toml(setup.scenario)
    with_table = build(load_scenario_text(SCENARIO))
    assert _time_loop(with_table) is not crane_run


def test_a_reference_law_moving_at_the_start_is_refused():
    from cranedyn.motion.profiles import ConstantSpeed
    from cranedyn.scenario import load_scenario_text
    from cranedyn.scenario.trolley_drive import check_trolley_drive

    s = load_scenario_text(SCENARIO)
    moving = ConstantSpeed(14.0, 0.5, t_start=-1.0, ramp=0.5)
    errors = check_trolley_drive(s, moving)
    assert len(errors) == 1 and errors[0].startswith("motion.trolley: moving at 0.5 m/s")
    assert check_trolley_drive(s, ConstantSpeed(14.0, 0.5, t_start=1.0, ramp=0.5)) == []


def test_docs_list_every_trolley_drive_key():
    """docs/trolley.md §6 has a row per key of the schema, with its unit and range."""
    from cranedyn.scenario.schema import TrolleyCommand, TrolleyDriveSection

    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "trolley.md").read_text()
    for model in (TrolleyDriveSection, TrolleyCommand):
        for name, f in model.model_fields.items():
            extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
            row = f"| `{name}` | {extra.get('unit', '-')} |"
            assert row in doc, row
            allowed = str(extra.get("allowed", "") or "any").replace("|", "\\|")
            assert allowed in doc, (name, allowed)


def test_recover_of_a_killed_run_keeps_the_trolley_summary(trolley_run, tmp_path):
    """A run killed outright leaves results.nc.part; `cranedyn recover` rebuilds the
    summary from it, the trolley drive's keys included (read from the same columns)."""
    from cranedyn.io.trolley_summary import TROLLEY_SUMMARY_KEYS

    _path, out, _ = trolley_run
    folder = tmp_path / "killed"
    folder.mkdir()
    (folder / "results.nc.part").write_bytes((out / "results.nc").read_bytes())
    (folder / "scenario.toml").write_text((out / "scenario.toml").read_text())
    (folder / "summary.json").write_text(json.dumps({"status": "running"}))
    assert main(["recover", str(folder)]) == 0
    done = json.loads((out / "summary.json").read_text())
    got = json.loads((folder / "summary.json").read_text())
    assert got["status"] == "killed"
    for key in TROLLEY_SUMMARY_KEYS:
        assert got[key] == done[key], key
