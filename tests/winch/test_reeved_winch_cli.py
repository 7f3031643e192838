"""`cranedyn run` of a [winch] scenario with a 4-fall reeving and sheave friction: the
runner's series equal the winch path's (``WinchRope.on_crane`` of the built parts) to the
bit, the fall tensions and the friction power are recorded with their units, and bad
[hoist] friction keys are refused with exit 2 naming the field."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.scenario import load_scenario
from cranedyn.scenario.build import build
from cranedyn.scenario.winch import winch_drive
from cranedyn.system.winch_rope import WinchRope, run

from .test_cli_run import SCENARIO

REEVED = SCENARIO.replace(
    "[winch]",
    '[hoist]\nreeving = "4-fall"\nsheave_efficiency = 0.95\nsheave_slip_speed = 0.01\n\n[winch]',
).replace("hook_mass = 1000.0", "hook_mass = 4000.0")


# slow: a cranedyn run and the winch path's run of the same scenario (~15 s); the quick
# siblings: the bad-key refusals below and tests/winch/test_cli_run.py's bitwise check
@pytest.mark.slow
def test_reeved_winch_run_records_falls_friction_and_equals_the_winch_path(tmp_path):
    path = tmp_path / "reeved.toml"
    path.write_text(REEVED)
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet", "--no-plots"])
    assert code == 0
    sc = load_scenario(path)
    setup = build(sc)
    assert setup.parts.reeving is not None and setup.parts.reeving.falls == 4
    model = WinchRope.on_crane(setup.parts, setup.mesh, winch_drive(sc.winch))
    assert model.falls == 4
    rec = run(model, sc.scenario.t_end, sc.solver.dt, setup.scheme, setup.options)
    with xr.open_dataset(out / "results.nc") as ds:
        np.testing.assert_array_equal(ds["winch_drum_speed"].values, rec.omega)
        np.testing.assert_array_equal(ds["winch_line_tension"].values, rec.tension)
        np.testing.assert_array_equal(ds["winch_friction_power"].values, rec.friction_power)
        assert ds["winch_friction_power"].attrs["units"] == "W"
        assert ds["sheave_friction_power"].attrs["units"] == "W"
        falls = np.array([ds[f"fall_tension_{k}"].values for k in range(1, 5)])
        assert ds["fall_tension_1"].attrs["units"] == "N"
        bundle = ds["rope_tension"].values
        loss = ds["sheave_friction_power"].values
    # the falls sum to the bundle's pull; while hoisting they grow towards the winch
    np.testing.assert_allclose(falls.sum(axis=0), bundle, rtol=1e-12)
    fast = rec.omega * 0.5 / 4 > 0.1  # u = r omega / n past 10 w_s
    assert fast.any()
    np.testing.assert_allclose(falls[1:, fast] / falls[:-1, fast], 1 / 0.95, rtol=1e-6)
    # the trolley stands: the sheaves' loss from the tension steps (of the recorded
    # bundle pull |lambda|) is the drum's r omega (T_w - N / n) (of the top's axial force
    # N): the two forces differ by the ALE momentum flux n rhoA s'^2 and Newton's
    # tolerance, ~1e-8 relative here
    np.testing.assert_allclose(loss, rec.friction_power, rtol=1e-6, atol=1e-9 * loss.max())
    s = json.loads((out / "summary.json").read_text())
    assert s["falls"] == 4
    # the energy balance with the sheaves' loss at the scenario's dt = 0.01 s: at the end
    # 9.9e-6 of the motor's work (1e-5 for the single fall of the same scenario, 9e-8 at
    # dt = 1e-3 s: the step's error); bound 3e-5
    assert abs(s["winch_energy_residual_J"]) < 3e-5 * s["winch_motor_work_J"]


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("sheave_slip_speed = 0.01", "sheave_slip_speed = 0.0", "hoist.sheave_slip_speed"),
        ("sheave_efficiency = 0.95", "sheave_efficiency = 0.3", "hoist.sheave_efficiency"),
        ("gear_ratio = 50.0", "gear_ratio = 50.0\nfalls = 2", "winch.falls"),
    ],
)
def test_bad_reeved_winch_keys_exit_2_naming_the_field(tmp_path, capsys, old, new, field):
    assert old in REEVED
    p = tmp_path / "bad.toml"
    p.write_text(REEVED.replace(old, new, 1))
    code = main(["run", str(p), "--out", str(tmp_path / "out"), "--quiet", "--no-plots"])
    err = capsys.readouterr().err
    assert code == 2 and field in err and "Traceback" not in err
