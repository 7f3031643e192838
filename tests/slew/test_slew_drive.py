"""The slewing drive of a scenario ([motion.slew] type = "drive"): the law it gives the
physics, the energy balance with its work, its torque and power outputs, validation."""

import re

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import newmark
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.motion.speed_drive import CommandedDrive
from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario_text
from cranedyn.scenario.build import slew_law
from cranedyn.system import CraneParts, RemeshRule, RigidTrack, RopeMesh, run

W = 0.8 * 2 * np.pi / 60  # [rad/s] the T8063's top slewing speed
ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)

DRIVE = """[motion.slew]
type = "drive"
start = 0.2                # rad
v_max = 0.08377580409572781
a_max = 0.01
tau = 1.5
t = [0.5, 6.0]
speed = [0.08, -0.02]
"""


def _slew90(drive: str = DRIVE) -> str:
    """slew-90 with its [motion.slew] table replaced by ``drive``."""
    txt = builtin_toml("slew-90")
    i = txt.index("[motion.slew]")
    j = txt.index("\n[", i + 5)
    return txt[:i] + drive + txt[j + 1 :]


def test_scenario_drive_is_the_commanded_drive():
    law = slew_law(load_scenario_text(_slew90()))
    assert isinstance(law, CommandedDrive)
    assert law.limits.tau == 1.5 and law.limits.a_max == 0.01 and law.x0 == 0.2
    # first second: saturated at a_max while |0.08 - v| > a_max tau = 0.015
    assert law(1.0) == pytest.approx((0.2 + 0.5 * 0.01 * 0.25, 0.005, 0.01), abs=1e-15)


def test_lagged_slew_drive_energy_equals_the_drives_work():
    # tests/slew/test_slew_energy.py's rigid run (trapezoidal Newmark, no damping), the
    # slew now the scenario's lagged drive: saturated ramps (the acceleration jumps at
    # the commands, t = 0.5 s and 6 s, step boundaries at dt = 0.01 s) and exponentials
    slew = slew_law(load_scenario_text(_slew90()))
    p = CraneParts(
        RigidTrack(66.5), ROPE, ConstantSpeed(14.0, 1.0, ramp=2.0),
        ConstantSpeed(30.0, 0.5, ramp=1.0), 3102.96, rule=RemeshRule(1.0), slew_law=slew,
    )  # fmt: skip
    r = run(p, RopeMesh.initial(30.0, p.rule, 30), 10.0, 0.01, newmark(), output_every=100)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    Wk = np.array([w["trolley"] + w["hoist"] + w["slew"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    err, scale = np.abs((E - E[0]) - Wk - jumps).max(), np.abs(Wk).max()
    assert abs(r.work[-1]["slew"]) > 1e3  # 4.7e3 J: the drive turns the swinging hook
    # the jerk-limited slew of test_slew_energy balances to 2.8e-7 of the work; the
    # lagged drive's acceleration jumps (at step boundaries) leave the same trapezoidal
    # metering: measured 1.8e-7 of the work (0.024 J of 1.3e5 J); bound 1e-5, as there
    assert err < 1e-5 * scale, (err, scale)


@pytest.mark.parametrize(
    "edit, key, allowed",
    [
        ("v_max = 0.1", "motion.slew.v_max", "<= 0.0837758 rad/s"),
        ("a_max = 0.02", "motion.slew.a_max", "<= 0.01 rad/s^2"),
        ("tau = -1.0", "motion.slew.tau", "0 <= tau <= 60"),
        ("tau = 61.0", "motion.slew.tau", "<= 60"),
        ("speed = [0.09, 0.0]", "motion.slew.speed[0]", "|speed| <= v_max"),
        ("t = [1.0, 0.5]", "motion.slew.t[1]", "strictly increasing"),
        ("t = [-1.0, 0.5]", "motion.slew.t[0]", ">= 0"),
        ("j_max = 0.004", "motion.slew", "one of them"),
        ("csv = 'x.csv'", "motion.slew", "either csv"),
    ],
)
def test_bad_drive_keys_name_the_key_and_the_range(edit, key, allowed):
    name = edit.split(" =")[0]
    text = re.sub(rf"^{name} = .*$", edit, DRIVE, flags=re.M)
    if text == DRIVE:
        text = DRIVE + edit + "\n"
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(_slew90(text))
    msgs = [m for m in err.value.errors if m.startswith(key)]
    assert msgs and allowed in msgs[0], err.value.errors


def test_cli_check_exits_2_on_a_bad_drive(tmp_path, capsys):
    from cranedyn.cli import main

    f = tmp_path / "bad.toml"
    f.write_text(_slew90(DRIVE.replace("a_max = 0.01", "a_max = 0.05")))
    assert main(["scenarios", "check", str(f)]) == 2
    assert "motion.slew.a_max" in capsys.readouterr().err
    f.write_text(_slew90())
    assert main(["scenarios", "check", str(f)]) == 0


def test_drive_commands_from_csv(tmp_path):
    (tmp_path / "cmd.csv").write_text("# slew speed commands\nt,speed\n0.5,0.08\n6.0,-0.02\n")
    f = tmp_path / "s.toml"
    f.write_text(_slew90(re.sub(r"^(t|speed) = .*\n", "", DRIVE, flags=re.M) + "csv = 'cmd.csv'\n"))
    from cranedyn.scenario import load_scenario

    a = slew_law(load_scenario(f))
    b = slew_law(load_scenario_text(_slew90()))
    tt = np.linspace(0, 40, 801)
    assert np.array_equal(np.array(a.sample(tt)), np.array(b.sample(tt)))
    # written with the commands inlined, the same drive
    from cranedyn.scenario import scenario_to_toml

    c = slew_law(load_scenario_text(scenario_to_toml(load_scenario(f), inline_tables=True)))
    assert np.array_equal(np.array(c.sample(tt)), np.array(a.sample(tt)))
    (tmp_path / "cmd.csv").write_text("t,speed\n0.5,0.08\n0.4,0.0\n")
    with pytest.raises(ScenarioError, match=r"motion\.slew\.csv\.t\[1\]"):
        load_scenario(f)
