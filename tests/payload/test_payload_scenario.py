"""The [payload] scenario keys: validated with errors naming the key and the allowed
range, built into the PayloadSpec, and without [payload] nothing changes (`cranedyn run` of a
[payload] scenario: test_payload_cli_run.py)."""

import pathlib

import pytest

from cranedyn.scenario.build import build
from cranedyn.scenario.builtin import builtin_scenario
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.payload import hung_mass, payload_spec, rope_end_mass
from cranedyn.scenario.toml_io import load_scenario_text

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"


def test_example_scenario_builds_the_bodies():
    s = load_scenario_text(EXAMPLE.read_text())
    spec = payload_spec(s)
    assert spec is not None and spec.hook is not None
    assert spec.body.mass == 4000.0 and spec.hook.body.mass == 1500.0  # the block: hook_mass
    assert [sg.hook_point for sg in spec.slings] == [0, 1]
    assert all(sg.EA == 5e7 for sg in spec.slings)  # payload.sling_EA
    assert rope_end_mass(s) == 0.0  # the block carries its own mass, not the rope's node
    assert hung_mass(s) == 5500.0
    assert s.payload_weight == pytest.approx(4000.0 * 9.81)  # against the load chart
    setup = build(s)
    assert setup.parts.hook_mass == 0.0 and setup.payload == spec


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("box = [6.0, 0.4, 0.4]       # m", "", "payload: give exactly one of box"),
        ("hook_point = 1", "hook_point = 2", "payload.slings[1].hook_point: 2; allowed: 0 .. 1"),
        ("length = 2.0\nhook_point = 0", "length = -2.0\nhook_point = 0", "length"),
        ("payload_mass = 0.0 ", "payload_mass = 100.0 ", "hook.payload_mass: 100 kg"),
        ("mass = 4000.0", "mass = 4000.0\ncolour = 'red'", "colour"),
        (
            "box = [4.0, 0.3, 0.3]",
            "inertia = [1.0, 1.0, 5.0]",
            "payload.hook_block.inertia: [1.0, 1.0, 5.0] kg m^2; allowed: each > 0 and smaller",
        ),
    ],
)
def test_bad_payload_keys_name_the_field(old, new, message):
    text = EXAMPLE.read_text()
    assert old in text
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text.replace(old, new, 1))
    assert message in str(err.value)


def test_without_payload_the_builtin_crane_is_unchanged():
    # the point-mass hook is the default: no [payload], the same hook mass on the rope's
    # node as before (hook + point payload) and no bodies
    s = builtin_scenario("paper-straight")
    assert s.payload is None and payload_spec(s) is None
    assert rope_end_mass(s) == s.hook.hook_mass + s.hook.payload_mass
    assert s.payload_weight == s.hook.payload_mass * 9.81


def test_wind_with_a_payload_builds_the_bodies_drag():
    # [wind] + [payload] (refused before the bodies had drag): the payload's Cd A on its
    # points; the hook block's drag stays wind.CdA on the rope's end unless the block has
    # its own area, which then needs wind.CdA = 0 (else the hook's drag counts twice)
    wind = "\n[wind]\nspeed = 10.0\n"
    text = EXAMPLE.read_text().replace(
        "sling_EA = 5e7              # N",
        "sling_EA = 5e7              # N\ndrag_coefficient = 1.5\ndrag_area = 2.4",
    )
    s = load_scenario_text(text + wind)
    spec = payload_spec(s)
    assert spec is not None and spec.payload_CdA == pytest.approx(3.6) and spec.hook_CdA == 0.0
    assert build(s).parts.aero is not None
    block = text.replace(
        "rope_point = [0.0, 0.0, 0.15]", "rope_point = [0.0, 0.0, 0.15]\ndrag_area = 1.2"
    )
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(block + wind)
    assert "payload.hook_block.drag_area: 1.2 m^2 with wind.CdA = 1 m^2" in str(err.value)
    s2 = load_scenario_text(block + wind + "CdA = 0.0\n")
    assert payload_spec(s2).hook_CdA == pytest.approx(1.2)
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text.replace("drag_area = 2.4", "drag_area = -1") + wind)
    assert "payload.drag_area" in str(err.value) and "0 .. 200" in str(err.value)
