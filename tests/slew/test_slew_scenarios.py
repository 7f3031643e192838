"""Slewing in scenario files: the [motion.slew] and [motion.path3d] keys, their
validation against the crane's slewing limits, the built-ins slew-90 and pick-and-place,
and the slewing outputs of a run (results columns, summary keys)."""

import json

import numpy as np
import pandas as pd
import pytest

from cranedyn.runner import run_scenario
from cranedyn.scenario import ScenarioError, builtin_scenario, builtin_toml, load_scenario_text
from cranedyn.scenario import loadchart as lc
from cranedyn.scenario.build import build, slew_law

SLEW = """[motion.slew]
type = "trapezoidal"
start = 0.0
end = 1.5
v_max = {v}
a_max = {a}
t_start = 1.0

[motion.path]"""


def _with_slew(v, a, name="paper-straight"):
    return builtin_toml(name).replace("[motion.path]", SLEW.format(v=v, a=a))


def test_slew_over_the_crane_limits_is_refused_naming_the_key_and_the_limit():
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(_with_slew(0.2, 0.05))
    msg = str(err.value)
    assert "motion.slew: the slew speed |0.2 rad/s|" in msg
    assert f"allowed: <= {lc.SLEW_MAX_SPEED:.6g} rad/s (0.8 rpm)" in msg
    assert "motion.slew: the slew acceleration |0.05 rad/s^2|" in msg
    assert f"allowed: <= {lc.SLEW_MAX_ACCEL:g} rad/s^2" in msg


def test_a_slew_within_the_limits_is_accepted_and_built():
    s = load_scenario_text(_with_slew(0.08, 0.01))
    law = slew_law(s)
    assert law is not None and law(40.0)[0] == pytest.approx(1.5)


def test_path3d_excludes_the_other_motion_keys():
    text = builtin_toml("pick-and-place").replace(
        "[motion.path3d]\n", '[motion.slew]\ntype = "constant"\nvalue = 0.0\n\n[motion.path3d]\n'
    )
    with pytest.raises(ScenarioError, match=r"path3d .* not both \(also given: slew\)"):
        load_scenario_text(text)


def test_paper_builtins_do_not_slew():
    for name in ("paper-straight", "paper-curve"):
        s = builtin_scenario(name)
        assert s.motion.slew is None and s.motion.path3d is None
        assert slew_law(s) is None


@pytest.mark.parametrize("name", ["slew-90", "pick-and-place"])
def test_slew_builtins_validate_and_stay_within_the_limits(name):
    s = builtin_scenario(name)
    law = slew_law(s)
    assert law is not None
    t = np.linspace(0.0, s.scenario.t_end, 20001)
    th, w, wd = law.sample(t)
    assert np.max(np.abs(w)) <= lc.SLEW_MAX_SPEED * (1 + 1e-9)
    assert np.max(np.abs(wd)) <= lc.SLEW_MAX_ACCEL * (1 + 1e-9)
    assert abs(th[-1]) > 1.5  # a real slew (90 and 115 degrees)


def test_slew_90_on_the_rigid_structure_records_the_slewing_outputs(tmp_path):
    text = builtin_toml("slew-90").replace('model = "T8063"', 'model = "rigid"')
    s = load_scenario_text(text)
    res = run_scenario(s, tmp_path, t_stop=12.0, handle_signals=False)
    assert res.status == "completed"
    d = pd.read_csv(tmp_path / "timeseries.csv")
    d.columns = [c.split(" ")[0] for c in d.columns]
    for c in (
        "slew_angle",
        "slew_rate",
        "slew_torque",
        "slew_power",
        "sway_radial",
        "sway_tangential",
        "payload_ideal_x",
        "payload_ideal_y",
        "payload_ideal_z",
    ):
        assert c in d.columns, c  # fmt: skip
    su = build(s)
    th = np.array([su.parts.slew_law(t)[0] for t in d["time"]])
    np.testing.assert_allclose(d["slew_angle"], th, atol=1e-8)
    # the ideal payload turns with the jib: 40 m radius, 28 m high
    np.testing.assert_allclose(
        np.hypot(d["payload_ideal_x"], d["payload_ideal_y"]), 40.0, rtol=1e-8
    )
    # the hook lags the slew: tangential sway against the turning direction while it speeds up
    accel = (d["time"] > 3.0) & (d["time"] < 6.0)
    assert (d["sway_tangential"][accel] < 0).all()
    # the power is the torque times the rate; path error in 3D (the CSV's 9 digits)
    np.testing.assert_allclose(d["slew_power"], d["slew_torque"] * d["slew_rate"], rtol=2e-8)
    hook = d[["payload_x", "payload_y", "payload_z"]].to_numpy()
    ideal = d[["payload_ideal_x", "payload_ideal_y", "payload_ideal_z"]].to_numpy()
    np.testing.assert_allclose(d["path_error"], np.linalg.norm(hook - ideal, axis=1), atol=1e-6)
    summary = json.loads((tmp_path / "summary.json").read_text())
    for k in (
        "rmse_3d_m",
        "peak_sway_radial_deg",
        "peak_sway_tangential_deg",
        "residual_sway_radial_deg",
        "residual_sway_tangential_deg",
    ):
        assert k in summary, k  # fmt: skip
    assert summary["peak_sway_tangential_deg"] == pytest.approx(
        np.degrees(np.abs(d["sway_tangential"]).max()), rel=1e-8
    )
    # the path measures are to the 3D path (not its x-z view): Pythagoras per point,
    # RMSE^2 = RMSE_h^2 + RMSE_z^2 (to round-off), and d_j <= e_j (the ideal point
    # is on the path; up to the polyline's chord error, < 1e-4 m for 2 cm chords on
    # a 40 m radius)
    assert summary["rmse_m"] ** 2 == pytest.approx(
        summary["rmse_horizontal_m"] ** 2 + summary["rmse_height_m"] ** 2, rel=1e-9
    )
    dh = np.hypot(hook[:, 0] - ideal[:, 0], hook[:, 1] - ideal[:, 1])
    assert summary["rmse_horizontal_m"] == pytest.approx(np.sqrt(np.mean(dh**2)), rel=1e-6)
    assert summary["rmse_closest_m"] <= summary["rmse_m"] + 1e-4
    assert summary["max_closest_distance_m"] <= summary["max_path_error_m"] + 1e-4


def test_slew_from_a_table_and_its_csv(tmp_path):
    # a slew law as a CSV table (column x = theta [rad]), as the trolley's and hoist's
    t = np.linspace(0.0, 40.0, 41)
    th = 1.2 * (1 - np.cos(np.pi * t / 40.0)) / 2  # 0 -> 1.2 rad, rest to rest
    (tmp_path / "slew.csv").write_text(
        "t,x\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, th))
    )
    text = builtin_toml("paper-straight").replace(
        "[motion.path]", '[motion.slew]\ntype = "table"\ncsv = "slew.csv"\n\n[motion.path]'
    )
    s = load_scenario_text(text, base_dir=tmp_path)
    law = slew_law(s)
    assert law is not None
    np.testing.assert_allclose(law.sample(t)[0], th, atol=1e-12)  # through the knots
    assert law(40.0)[1] == pytest.approx(0.0, abs=1e-12)  # "rest": at rest at the end
