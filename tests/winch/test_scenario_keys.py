"""The [winch] table: validated with messages naming the key, the value and the range."""

import pytest

from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.winch import winch_drive, winch_section

GOOD = {
    "drum_radius": 0.3,
    "drum_inertia": 100.0,
    "motor_inertia": 0.5,
    "gear_ratio": 50.0,
    "rated_torque": 240.0,
    "base_speed": 157.0,
    "kp": 2e4,
    "ki": 6e4,
    "brake_torque": 2.5e4,
    "command": {"times": [0.5, 1.5, 6.0], "speeds": [0.0, 4.0, 4.0]},
}


def test_good_table_builds_the_drive():
    d = winch_drive(GOOD)
    assert d.inertia == 100.0 + 50.0**2 * 0.5
    assert d.command(1.0)[0] == pytest.approx(2.0)
    assert winch_section(GOOD).falls == 1


@pytest.mark.parametrize(
    "change, message",
    [
        ({"drum_radius": 0.0}, "winch.drum_radius"),
        ({"gear_ratio": 0.5}, "winch.gear_ratio"),
        ({"brake_slip_speed": 5.0}, "winch.brake_slip_speed"),
        ({"falls": 9}, "winch.falls"),
        ({"drum_radius": float("nan")}, "winch.drum_radius"),
        ({"motor_power": 3.0}, "allowed keys here"),
        ({"command": {"times": [0.0, 0.0], "speeds": [0.0, 1.0]}}, "must increase strictly"),
        ({"command": {"times": [0.0, 1.0], "speeds": [0.0]}}, "same length"),
    ],
)
def test_bad_key_is_named(change, message):
    with pytest.raises(ScenarioError, match=message) as err:
        winch_drive({**GOOD, **change}, "my.toml")
    assert "my.toml" in str(err.value)


def test_missing_key_and_all_problems_at_once():
    bad = {k: v for k, v in GOOD.items() if k != "kp"}
    bad["drum_inertia"] = -1.0
    with pytest.raises(ScenarioError) as err:
        winch_drive(bad)
    msgs = err.value.errors
    assert any(m.startswith("winch.kp") and "missing" in m for m in msgs)
    assert any(m.startswith("winch.drum_inertia") and "0 .. 1e6" in m for m in msgs)


def test_the_docs_table_is_valid():
    import pathlib
    import re
    import tomllib

    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "winch.md").read_text()
    block = re.search(r"```toml\n(.*?)```", doc, re.S).group(1)
    d = winch_drive(tomllib.loads(block)["winch"])
    assert d.gear_ratio == 50.0 and d.command.speeds == (0.0, 4.0, 4.0, 0.0)
