"""The [wind] scenario table: validation messages, the in-service limit, the round trip
and what it builds (docs/wind.md)."""

import numpy as np
import pytest

from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario_text, scenario_to_toml
from cranedyn.scenario.build import build
from cranedyn.scenario.wind import gust_at, rope_aero, wind_field

# the rigid-track straight lift, 45 s, with a wind table appended
BASE = builtin_toml("paper-straight").replace('model = "T8063"', 'model = "rigid"')


def _with(wind: str):
    return BASE + "\n[wind]\n" + wind


def _errors(text, base_dir="."):
    with pytest.raises(ScenarioError) as ei:
        load_scenario_text(text, base_dir)
    return "\n".join(ei.value.errors)


@pytest.mark.parametrize(
    "line, needles",
    [
        ("speed = -1.0", ["wind.speed", "0 <= v <= 60"]),
        ("turbulence = 0.9", ["wind.turbulence", "0 .. 0.5"]),
        ('profile = "cubic"', ["wind.profile", "'power' or 'log'"]),
        ("CdA = 1e4", ["wind.CdA", "0 .. 200"]),
        ("gusts = 3", ["wind.gusts"]),
        ('table = "missing.csv"', ["wind.table", "missing.csv"]),
    ],
)
def test_bad_wind_keys_name_the_field_and_range(line, needles):
    msg = _errors(_with(line))
    for n in needles:
        assert n in msg, (n, msg)


def test_in_service_limit_is_an_error_unless_studied():
    # 18 m/s at 10 m, power law 0.2: 18 (68/10)^0.2 = 26.41 m/s at the 68 m jib height
    msg = _errors(_with("speed = 18.0\nreference_height = 10.0"))
    assert "in-service limit" in msg and "wind.exceedance = true" in msg and "26.41" in msg
    s = load_scenario_text(_with("speed = 18.0\nreference_height = 10.0\nexceedance = true"))
    assert s.wind is not None and s.wind.exceedance
    # the limit is a crane-data parameter
    load_scenario_text(_with("speed = 18.0\nreference_height = 10.0\nin_service_limit = 27.0"))


def test_gust_table_and_round_trip(tmp_path):
    (tmp_path / "u.csv").write_text("t,U\n0,5\n20,12\n45,8\n")
    s = load_scenario_text(_with('table = "u.csv"\nreference_height = 68.0\nCdA = 3.0'), tmp_path)
    f = wind_field(s)
    assert f is not None
    np.testing.assert_allclose(f.speed(10.0, [68.0]), 8.5, rtol=1e-14)
    # the 3-s gust of the tent (rise 0.35 m/s^2, fall 0.16 m/s^2, peak 12 m/s at 20 s):
    # the best window [a, a + 3] has equal ends, 0.35 (20 - a) = 0.16 (a + 3 - 20), so
    # a = 9.72 / 0.51, and its mean is 12 - 0.35 (20 - a) / 2 (both ramps are linear)
    a = 9.72 / 0.51
    g, t = gust_at(f, 68.0, 45.0, 0.01)
    assert g == pytest.approx(12 - 0.35 * (20 - a) / 2, abs=1e-4)  # sampling at 0.01 s
    assert t == pytest.approx(a + 1.5, abs=0.01)
    text = scenario_to_toml(s)
    assert "[wind]" in text
    assert load_scenario_text(text, tmp_path) == s
    aero = rope_aero(s, f)
    assert aero is not None and aero.hook_CdA == 3.0 and aero.d == pytest.approx(0.02)


def test_no_wind_table_builds_no_air():
    s = load_scenario_text(BASE)
    assert s.wind is None and "[wind]" not in scenario_to_toml(s)
    assert build(s, use_cache=False).parts.aero is None


# slow (~15 s: synthesises the built-in's 600 s box at 30 heights): make test-all runs it
@pytest.mark.slow
def test_builtin_paper_straight_wind_is_seeded():
    from cranedyn.scenario import builtin_scenario

    s = builtin_scenario("paper-straight-wind")
    w = s.wind
    assert w is not None and (w.speed, w.turbulence, w.seed) == (15.0, 0.15, 3)
    f = wind_field(s)
    assert f is not None and f.turbulence is not None
    g, _ = gust_at(f, s.structure.track_height, s.scenario.t_end, 0.1)
    assert g == pytest.approx(18.29, abs=0.01)  # as its comment says (reproducible)
