"""`cranedyn run` of a scenario with a [winch] table (the standard runner, results.nc,
summary.json) against the winch's own path, and bad [winch] input refused with exit 2.

The runner's loop (system/winch_run.py) steps winch_rope's system with the same static
start, remeshing and speed-loop reset as ``winch_rope.run``: the same floating-point
operations, so the recorded series must equal that path's to the bit (float64 in the
file). The energy residual of the summary is recomputed here from the winch path's
powers with numpy's trapezoid: the same sums in another order (round-off, ~1e-12 of the
motor's work)."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.scenario import load_scenario
from cranedyn.scenario.build import build
from cranedyn.scenario.winch import winch_drive
from cranedyn.system.winch_rope import WinchRope, run

# a 10 m rope (Ls = 1 m) with a 1000 kg hook on the rigid track; the drum (r = 0.5 m)
# is braked until 0.1 s, hoists at up to 4 rad/s, so the top element (1 m) is merged
# once (below 0.5 Ls) within the 0.6 s
SCENARIO = """\
[scenario]
name = "winch-short"
t_end = 0.6

[structure]
model = "rigid"
track_height = 20.0

[rope]
element_length = 1.0

[hook]
hook_mass = 1000.0

[trolley]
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

[winch]
drum_radius = 0.5
drum_inertia = 100.0
motor_inertia = 0.5
gear_ratio = 50.0
rated_torque = 1000.0
base_speed = 300.0
kp = 2e4
ki = 6e4
brake_torque = 2.5e4
command = { times = [0.1, 0.3], speeds = [0.0, 4.0] }
"""


@pytest.fixture(scope="module")
def winch_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("winch_cli")
    path = base / "winch.toml"
    path.write_text(SCENARIO)
    out = base / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"])
    return path, out, code


def test_run_writes_the_winch_outputs(winch_run):
    _path, out, code = winch_run
    assert code == 0
    for name in ("results.nc", "timeseries.csv", "summary.json", "scenario.toml"):
        assert (out / name).is_file(), name
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    assert s["remeshes"] == 1  # the merge the scenario is made for
    for key in (
        "winch_peak_motor_torque_Nm",
        "winch_peak_motor_power_W",
        "winch_peak_line_tension_N",
        "winch_energy_residual_J",
    ):
        assert np.isfinite(s[key]), key
    with xr.open_dataset(out / "results.nc") as ds:
        units = {
            "winch_motor_torque": "N m",
            "winch_motor_power": "W",
            "winch_drum_speed": "rad/s",
            "winch_brake_torque": "N m",
            "winch_line_tension": "N",
        }
        for name, unit in units.items():
            assert ds[name].attrs["units"] == unit, name
    header = (out / "timeseries.csv").read_text().splitlines()[0]
    assert "winch_line_tension" in header
    # the scenario written next to the results is the run's: [winch] included
    assert load_scenario(out / "scenario.toml").winch == load_scenario(_path).winch


def test_recorded_series_equal_the_winch_path(winch_run):
    path, out, _ = winch_run
    sc = load_scenario(path)
    setup = build(sc)
    model = WinchRope.on_crane(setup.parts, setup.mesh, winch_drive(sc.winch))
    rec = run(model, sc.scenario.t_end, sc.solver.dt, setup.scheme, setup.options)
    assert rec.remeshes == 1
    with xr.open_dataset(out / "results.nc") as ds:
        t = ds["time"].values
        tension = ds["winch_line_tension"].values
        omega = ds["winch_drum_speed"].values
        torque = ds["winch_motor_torque"].values
        L = ds["rope_length"].values
        residual = ds["winch_energy_residual"].values
        e_total = ds["energy_total"].values
    np.testing.assert_array_equal(t, rec.t)
    np.testing.assert_array_equal(tension, rec.tension)
    np.testing.assert_array_equal(omega, rec.omega)
    np.testing.assert_array_equal(torque, rec.motor_torque)
    np.testing.assert_array_equal(L, rec.rope_length)
    np.testing.assert_array_equal(e_total, rec.energy)
    # the energy balance of docs/winch.md from the winch path's powers
    inflow = (
        rec.motor_power
        - rec.brake_torque * rec.omega
        + rec.hoist_flux
        + rec.trolley_power
        - rec.structure_damping
    )
    work = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(rec.t) * (inflow[1:] + inflow[:-1]))])
    expected = rec.energy - rec.energy[0] - work
    scale = float(np.max(np.abs(np.cumsum(np.abs(rec.motor_power))) * 0.01))
    np.testing.assert_allclose(residual, expected, rtol=0, atol=1e-12 * scale)
    s = json.loads((out / "summary.json").read_text())
    assert s["winch_peak_line_tension_N"] == float(np.max(np.abs(rec.tension)))
    assert s["winch_peak_motor_torque_Nm"] == float(np.max(np.abs(rec.motor_torque)))
    assert s["winch_energy_residual_J"] == pytest.approx(expected[-1], abs=1e-12 * scale)


def _write(tmp_path: pathlib.Path, text: str) -> str:
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("drum_radius = 0.5", "drum_radius = 0.0", "winch.drum_radius"),
        ("gear_ratio = 50.0", "gear_ratio = 50.0\nfalls = 2", "winch.falls"),
        ("[trolley]\n", "[trolley]\nmass = 500.0\n", "trolley.mass"),
        ("element_length = 1.0", "element_length = 1.0\ndamping_time = 0.01", "rope.damping_time"),
        (
            "[solver]",
            '[motion.slew]\ntype = "constant"\nvalue = 0.0\n\n[solver]',
            "motion.slew",
        ),
    ],
)
def test_bad_winch_input_exits_2_naming_the_field(tmp_path, capsys, old, new, field):
    assert old in SCENARIO
    path = _write(tmp_path, SCENARIO.replace(old, new, 1))
    code = main(["run", path, "--out", str(tmp_path / "out"), "--quiet", "--no-plots"])
    err = capsys.readouterr().err
    assert code == 2
    assert field in err
    assert "Traceback" not in err
    assert not (tmp_path / "out" / "results.nc").exists()


def test_recover_of_a_killed_winch_run_keeps_the_winch_summary(winch_run, tmp_path):
    """A run killed outright leaves results.nc.part; `cranedyn recover` rebuilds the
    summary from it, the winch's keys included (read from the same columns)."""
    _path, out, _ = winch_run
    folder = tmp_path / "killed"
    folder.mkdir()
    (folder / "results.nc.part").write_bytes((out / "results.nc").read_bytes())
    (folder / "scenario.toml").write_text((out / "scenario.toml").read_text())
    (folder / "summary.json").write_text(json.dumps({"status": "running"}))
    assert main(["recover", str(folder)]) == 0
    done = json.loads((out / "summary.json").read_text())
    got = json.loads((folder / "summary.json").read_text())
    assert got["status"] == "killed"
    for key in ("winch_peak_line_tension_N", "winch_peak_motor_power_W", "winch_energy_residual_J"):
        assert got[key] == done[key], key


def test_a_stopped_winch_run_ends_interrupted_with_its_results(tmp_path):
    """The stop flag (what SIGINT sets) is asked between the winch's steps: the run ends
    "interrupted" after the first step that follows the flag (raised at the output of
    0.1 s, seen after the step to 0.11 s: simulation.run's order, checks before the
    output), with readable results up to there."""
    import tomllib

    from cranedyn.runner import run_scenario
    from cranedyn.scenario import validate_scenario

    sc = validate_scenario(tomllib.loads(SCENARIO.replace("t_end = 0.6", "t_end = 0.3")))
    seen: list[float] = []
    outcome = run_scenario(
        sc,
        tmp_path / "out",
        progress=lambda p: seen.append(p.t),
        should_stop=lambda: "SIGINT" if seen and seen[-1] >= 0.1 - 1e-9 else None,
        handle_signals=False,
    )
    assert outcome.status == "interrupted"
    with xr.open_dataset(tmp_path / "out" / "results.nc") as ds:
        t = ds["time"].values
        assert t[-1] == pytest.approx(0.11, abs=1e-9)
        assert np.diff(t).min() > 0
        assert np.isfinite(ds["winch_line_tension"].values).all()
    assert np.isfinite(outcome.summary["winch_peak_line_tension_N"])


# slow: the whole paper-straight (900 steps, 100 modes + static corrections) on the
# winch's dense path, ~1 min on one core
@pytest.mark.slow
def test_paper_straight_winch_example(tmp_path):
    """examples/winch/paper-straight-winch.toml through `cranedyn run`: the drive follows
    the paper's hoisting law (command -L'(t)/r) so closely that the payload path's RMSE is
    the prescribed run's (1.4437808592 m) to 1 mm, as the Python path's slow test
    (test_on_crane.py) bounds it (measured 1.3e-5 m); the energy balance closes to 1e-5 of
    the largest energy term (measured 1.8e-6: the generalized-alpha dissipation and the
    convected-flux quadrature at dt = 0.05 s)."""
    import runpy

    gen = pathlib.Path(__file__).resolve().parents[2] / "examples" / "winch"
    toml = tmp_path / "paper-straight-winch.toml"
    mod = runpy.run_path(str(gen / "make_paper_straight_winch.py"))
    toml.write_text(mod["text"]())
    assert toml.read_text() == (gen / "paper-straight-winch.toml").read_text()
    out = tmp_path / "out"
    assert main(["run", str(toml), "--out", str(out), "--quiet", "--no-plots"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert abs(s["rmse_m"] - 1.4437808592286934) < 1e-3
    assert s["winch_energy_residual_rel"] < 1e-5
    assert s["winch_peak_motor_torque_Nm"] <= 400.0 + 1e-9  # within the motor's rating
