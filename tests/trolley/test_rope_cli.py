"""`cranedyn run` with the trolley driven through its rope ([trolley_drive] transmission
= "rope", docs/trolley.md §9): the trolley rope's series and summary keys, the recorded
series equal to the driven trolley's own path bit for bit, the runs taut, bad rope keys
refused with exit 2 naming the key, "wheel" the default."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.scenario import load_scenario, load_scenario_text
from cranedyn.scenario.build import build
from cranedyn.scenario.trolley_drive import trolley_drive
from cranedyn.system.trolley_crane import TrolleyCrane, run

from .test_cli_run import SCENARIO as WHEEL

ROPE_KEYS = """\
transmission = "rope"
rope_ea = 4.0e6
rope_pretension = 5000.0
rope_drum_position = 0.0
rope_head_position = 40.0
rope_damping = 0.002
"""
SCENARIO = WHEEL.replace("command = {", ROPE_KEYS + "command = {", 1)
EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "trolley"


@pytest.fixture(scope="module")
def rope_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("trolley_rope_cli")
    path = base / "rope.toml"
    path.write_text(SCENARIO)
    out = base / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"])
    return path, out, code


def test_rope_run_writes_the_tensions_and_the_drum_speed(rope_run):
    _path, out, code = rope_run
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    assert s["trolley_rope_slack_rows"] == 0.0
    assert 0.0 < s["trolley_rope_min_tension_N"] < 5000.0 < s["trolley_rope_max_tension_N"]
    assert s["trolley_peak_drum_speed_rad_s"] > 2.5  # 0.5+ m/s on the 0.2 m drum
    assert s["trolley_rope_damping_work_J"] > 0.0
    assert abs(s["trolley_energy_residual_rel"]) < 1e-3
    with xr.open_dataset(out / "results.nc") as ds:
        for name, unit in (
            ("trolley_drum_angle", "rad"),
            ("trolley_drum_speed", "rad/s"),
            ("trolley_rope_tension_in", "N"),
            ("trolley_rope_tension_out", "N"),
            ("trolley_work_rope_damping", "J"),
        ):
            assert ds[name].attrs["units"] == unit
    assert 'transmission = "rope"' in (out / "scenario.toml").read_text()


def test_rope_series_equal_the_driven_trolley_path(rope_run):
    path, out, _ = rope_run
    setup = build(load_scenario(path))
    assert setup.scenario.trolley_drive is not None
    model = TrolleyCrane(setup.parts, setup.mesh, trolley_drive(setup.scenario.trolley_drive))
    assert model.drive.transmission == "rope" and model.ndof == model.i_s + 2
    rec = run(model, setup.scenario.scenario.t_end, 0.01, setup.scheme, setup.options)
    with xr.open_dataset(out / "results.nc") as ds:
        np.testing.assert_array_equal(ds["trolley_drive_position"].values, rec.s)
        np.testing.assert_array_equal(ds["trolley_drum_speed"].values, rec.drum_speed)
        np.testing.assert_array_equal(ds["trolley_rope_tension_in"].values, rec.tension_in)
        np.testing.assert_array_equal(ds["trolley_rope_tension_out"].values, rec.tension_out)


def test_wheel_is_the_default_transmission():
    d = load_scenario_text(WHEEL).trolley_drive
    assert d is not None and d.transmission == "wheel"
    assert trolley_drive(d).rope is None


@pytest.mark.parametrize(
    "old, new, field",
    [
        ('transmission = "rope"', 'transmission = "chain"', "trolley_drive.transmission"),
        ("rope_ea = 4.0e6\n", "", "trolley_drive.rope_ea"),
        ("rope_ea = 4.0e6", "rope_ea = -1.0", "trolley_drive.rope_ea"),
        ("rope_pretension = 5000.0\n", "", "trolley_drive.rope_pretension"),
        ("rope_damping = 0.002", "rope_damping = 5.0", "trolley_drive.rope_damping"),
        ("rope_head_position = 40.0", "rope_head_position = -1.0", "trolley_drive.rope_head"),
        (
            "rope_head_position = 40.0",
            "rope_head_position = 14.5",  # the command runs the trolley past the sheave
            "trolley_drive.command.speeds",
        ),
        ('model = "rigid"\ntrack_height = 20.0', 'model = "T8063"', "trolley_drive.transmission"),
    ],
)
def test_bad_rope_input_exits_2_naming_the_field(tmp_path, capsys, old, new, field):
    assert old in SCENARIO
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO.replace(old, new, 1))
    code = main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet", "--no-plots"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert field in err
    assert "Traceback" not in err
    assert not (tmp_path / "out" / "results.nc").exists()


@pytest.mark.slow  # 2000 steps of the example (~25 s); test_rope_run_... is its quick sibling
def test_the_rope_example_runs_slack_free(tmp_path):
    """examples/trolley/rigid-trolley-rope.toml: 1.5 t trolley out 20 m at 1 m/s, 5.1 t
    hook, 8 kN pretension: both runs taut at every recorded row (measured: least
    tension 4.48 kN, largest 10.1 kN), the energy residual small (measured 6.0e-5 of
    the largest term; bound 1e-3 as the wheel's CLI test)."""
    out = tmp_path / "out"
    code = main(["run", str(EXAMPLE / "rigid-trolley-rope.toml"), "--out", str(out), "--quiet",
                 "--no-plots"])  # fmt: skip
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["trolley_rope_slack_rows"] == 0.0
    assert s["trolley_rope_min_tension_N"] > 1000.0
    assert abs(s["trolley_energy_residual_rel"]) < 1e-3
    assert abs(s["trolley_end_position_m"] - 34.0) < 0.1


def test_plot_draws_the_trolley_rope_figure(rope_run, tmp_path):
    """`cranedyn plot` of a rope run draws figures/trolley_rope.png (the runs' tensions,
    drum speed); a wheel run's results have no such figure (None: no rope columns)."""
    import shutil
    from dataclasses import replace

    from cranedyn.io.results import load_results
    from cranedyn.viz.trolley import trolley_rope

    _path, out, _ = rope_run
    folder = tmp_path / "plot"
    shutil.copytree(out, folder)
    assert main(["plot", str(folder)]) == 0
    assert (folder / "figures" / "trolley_rope.png").stat().st_size > 10_000
    assert (folder / "figures" / "trolley_drive.png").stat().st_size > 10_000
    r = load_results(folder)
    assert trolley_rope(r) is not None
    assert trolley_rope(replace(r, ds=r.ds.drop_vars(["trolley_rope_tension_in"]))) is None
