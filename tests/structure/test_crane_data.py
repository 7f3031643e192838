"""Crane data in the scenario: presets, ballast keys, P-Delta switch, and the warning
for a hung load over the members' allowable (scenario/build.py, schema.py)."""

import numpy as np
import pytest

from cranedyn.constants import G
from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario_text
from cranedyn.scenario.build import build, crane_params
from cranedyn.structure import assemble, build_tower_crane, gravity_load, static_solve, von_mises
from cranedyn.structure.check import trolley_load
from cranedyn.structure.crane import T8063_BALANCED, T8063_PAPER

STRAIGHT = builtin_toml("paper-straight")


def _scenario(text):
    return load_scenario_text(text, ".")


def test_builtins_use_the_paper_preset_first_order():
    s = _scenario(STRAIGHT)
    assert s.structure.preset == "T8063-paper"
    assert crane_params(s) == T8063_PAPER and not crane_params(s).p_delta


def test_default_preset_is_the_balanced_crane_with_p_delta():
    s = _scenario(STRAIGHT.replace('preset = "T8063-paper"', ""))
    assert s.structure.preset == "T8063"
    p = crane_params(s)
    assert p == T8063_BALANCED and p.p_delta


def test_ballast_and_p_delta_keys_override_the_preset():
    text = STRAIGHT.replace(
        'preset = "T8063-paper"',
        'preset = "T8063-paper"\np_delta = true\ncounterweight_mass = 52000.0\n'
        "counterweight_blocks = 8\ncounterweight_frames = 3",
    )
    p = crane_params(_scenario(text))
    assert p.p_delta and p.counterweight == pytest.approx(52000.0 * G, rel=1e-15)
    assert p.counterweight_blocks == 8 and p.counterweight_frames == 3
    m = build_tower_crane(p)
    cw = [mm for (_, mm), lab in zip(m.point_masses, m.point_mass_labels) if lab == "counterweight"]
    assert len(cw) == 6 and sum(cw) == pytest.approx(52000.0, rel=1e-12)


@pytest.mark.parametrize(
    ("line", "words"),
    [
        ("counterweight_mass = -1.0", ["structure.counterweight_mass", "0 .. 200000"]),
        ("counterweight_blocks = 0", ["structure.counterweight_blocks", "1 .. 100"]),
        ('preset = "T7000"', ["structure.preset", "'T8063' or 'T8063-paper'"]),
    ],
)
def test_bad_crane_data_is_refused_naming_the_key(line, words):
    text = STRAIGHT.replace('preset = "T8063-paper"', line)
    with pytest.raises(ScenarioError) as e:
        _scenario(text)
    msg = str(e.value)
    assert all(w in msg for w in words), msg


def _far_out(payload_kg):
    """paper-straight with the trolley out to 78 m and a payload (20 modes: quick)."""
    return (
        STRAIGHT.replace("end = [44.0, -40.0]", "end = [78.0, -40.0]")
        .replace("t_end = 45.0", "t_end = 80.0")
        .replace("payload_mass = 0.0", f"payload_mass = {payload_kg}")
        .replace("n_modes = 100", "n_modes = 20")
    )


@pytest.mark.slow  # builds two reduced models (20 modes each, cold cache ~15 s on one core)
def test_hung_load_over_the_allowable_is_warned():
    """The paper crane with 3.5 t (inside its chart out to 80 m) out to 78 m: the static
    stress passes 230 MPa (the full FE model: 249.4 MPa at 78 m), so the build warns,
    naming hook.payload_mass and the preset; the hook alone does not. The warning's
    stress is the reduced model's, which is exact for a vertical track load (static
    corrections): it equals the full FE figure to 1e-6."""
    su = build(_scenario(_far_out(3500.0)))
    assert len(su.warnings) == 1
    w = su.warnings[0]
    assert "hook.payload_mass" in w and "'T8063-paper'" in w and "over the allowable 230" in w
    m = build_tower_crane(T8063_PAPER)
    K, M = assemble(m)
    W = (su.scenario.hook.hook_mass + 3500.0) * G
    f = gravity_load(m, M=M) + trolley_load(m, 78.0, W)
    full = von_mises(m, static_solve(m, f, K).u, 1.0).peak()[0]
    assert f"{full / 1e6:.1f} MPa" in w
    assert build(_scenario(_far_out(0.0))).warnings == ()
    assert np.isfinite(full)


def test_chart_keys_make_the_scenario_chart_and_validate_the_payload():
    """A scenario's own chart (chart_* keys) is the crane data of its build and the
    payload check's chart; an inconsistent chart or a payload over it is refused
    naming the keys."""
    text = STRAIGHT.replace(
        'preset = "T8063-paper"',
        'preset = "T8063-paper"\nchart_max_load = 100e3\nchart_rated_moment = 3000e3\n'
        "chart_tip_load = 20e3",
    )
    s = _scenario(text)
    ch = crane_params(s).load_chart
    assert ch.full_load_radius == pytest.approx(30.0) and ch.capacity(80.0) == pytest.approx(20e3)
    with pytest.raises(ScenarioError) as e:  # 49 kN > this chart's 47.2 kN at 44 m
        _scenario(text.replace("payload_mass = 0.0", "payload_mass = 5000.0"))
    assert "hook.payload_mass" in str(e.value) and "structure.chart_*" in str(e.value)
    bad = text.replace("chart_tip_load = 20e3", "chart_tip_load = 200e3")
    with pytest.raises(ScenarioError) as e:
        _scenario(bad)
    assert "structure.chart_tip_load" in str(e.value)
