"""Scenario files: built-ins, round trips, and every class of bad input."""

import math
import re

import numpy as np
import pytest
from pydantic import ValidationError

from cranedyn.motion import JerkLimited, MotionLaw
from cranedyn.scenario import (
    Scenario,
    ScenarioError,
    builtin_names,
    builtin_scenario,
    builtin_toml,
    load_scenario,
    load_scenario_text,
    loadchart,
    scenario_to_toml,
)
from cranedyn.scenario.build import motion_laws, payload_path

STRAIGHT = builtin_toml("paper-straight")

LAWS = """
[scenario]
name = "laws"
t_end = 40.0

[structure]
model = "rigid"

[motion.trolley]
type = "jerk_limited"
start = 14.0
end = 34.0
v_max = 1.0
a_max = 0.5
j_max = 0.5

[motion.hoist]
type = "table"
csv = "hoist.csv"
"""

HOIST_CSV = "# free rope length\nt,x\n0,60\n10,55\n20,50\n30,50\n"


def _errors(text, base_dir="."):
    with pytest.raises(ScenarioError) as ei:
        load_scenario_text(text, base_dir)
    assert isinstance(ei.value, ValueError)
    return ei.value.errors


def _one(text, *needles, base_dir="."):
    errs = _errors(text, base_dir)
    joined = "\n".join(errs)
    for n in needles:
        assert n in joined, (n, errs)
    return errs


# --- built-ins ----------------------------------------------------------------------
def test_builtin_names():
    assert builtin_names() == [
        "paper-straight",
        "paper-curve",
        "slew-90",
        "pick-and-place",
        "paper-straight-wind",
    ]
    with pytest.raises(KeyError, match="available"):
        builtin_toml("nope")


@pytest.mark.parametrize("name", ["paper-straight", "paper-curve"])
def test_builtin_loads_and_round_trips(name, tmp_path):
    s = builtin_scenario(name)
    assert isinstance(s, Scenario) and s.scenario.name == name
    assert s.rope.element_length == 1.0
    # builtin_toml is commented and loads back to an equal scenario
    text = builtin_toml(name)
    assert "#" in text
    assert load_scenario_text(text, s.base_dir) == s
    # the written-out TOML loads back to an equal scenario
    out = scenario_to_toml(s)
    assert load_scenario_text(out, s.base_dir) == s
    f = tmp_path / "used.toml"
    f.write_text(out)
    s2 = load_scenario(f)
    assert s2.model_dump() == s.model_dump()
    with pytest.raises(ValidationError):
        s.scenario = None  # frozen


def test_paper_straight_motion():
    s = builtin_scenario("paper-straight")
    trolley, rope = motion_laws(s)
    assert isinstance(trolley, MotionLaw)
    assert trolley(0.0) == pytest.approx((14.0, 0.0, 0.0))
    assert rope(0.0) == pytest.approx((60.0, 0.0, 0.0))
    assert trolley(20.0)[1] == pytest.approx(1.0)  # 1 m/s
    assert rope(s.scenario.t_end)[0] == pytest.approx(40.0)  # 60 -> 40 m
    assert trolley.t_end == pytest.approx(34.0)
    assert s.scenario.t_end - trolley.t_end >= 10.0
    # rope shortens monotonically
    L = rope.sample(np.linspace(0, s.scenario.t_end, 1000))[0]
    assert np.all(np.diff(L) <= 1e-12)
    # another track height: the rope still starts at 60 m (heights relative to track)
    _t2, r2 = motion_laws(s, z_track=67.8)
    assert r2(0.0)[0] == pytest.approx(60.0)
    p = payload_path(s, 67.8)
    assert p(0.0)[0] == pytest.approx([14.0, 7.8])


def test_paper_curve_motion():
    s = builtin_scenario("paper-curve")
    trolley, rope = motion_laws(s, lambda x: (66.5 - 1e-4 * x, -1e-4, 0.0))
    assert rope(0.0)[0] == pytest.approx(60.0)
    L = rope.sample(np.linspace(0, s.scenario.t_end, 1000))[0]
    assert L[-1] == pytest.approx(65.0 + 1e-4 * (14.0 - 50.0))
    trolley, rope = motion_laws(s)
    L = rope.sample(np.linspace(0, s.scenario.t_end, 1000))[0]
    assert np.all(np.diff(L) >= -1e-12) and L[-1] == pytest.approx(65.0)
    assert trolley(20.0)[1] == pytest.approx(1.0)
    assert s.scenario.t_end - trolley.t_end >= 10.0


def test_law_style_with_csv(tmp_path):
    (tmp_path / "hoist.csv").write_text(HOIST_CSV)
    f = tmp_path / "s.toml"
    f.write_text(LAWS)
    s = load_scenario(f)
    trolley, rope = motion_laws(s)
    assert isinstance(trolley, JerkLimited)
    assert rope(10.0)[0] == pytest.approx(55.0)
    assert payload_path(s)(10.0)[0][1] == pytest.approx(68.0 - 55.0)
    # round trip, relative CSV and inline
    assert load_scenario_text(scenario_to_toml(s), tmp_path) == s
    inline = scenario_to_toml(s, inline_tables=True)
    assert "csv" not in inline
    s3 = load_scenario_text(inline, "/nonexistent")
    assert motion_laws(s3)[1](10.0) == pytest.approx(rope(10.0))


# --- bad inputs -------------------------------------------------------------------------
def test_unknown_key():
    errs = _one(
        STRAIGHT.replace("radius = 0.01", "radius = 0.01\nfoo = 3"),
        "rope.foo",
        "unknown key",
        "element_length",
    )
    assert len(errs) == 1
    _one(
        STRAIGHT.replace('type = "straight"', 'type = "straight"\nspeed = 2'),
        "motion.path.speed",
        "unknown key",
    )
    _one(STRAIGHT + "\n[extra]\na = 1\n", "extra: unknown key")


def test_wrong_type():
    _one(
        STRAIGHT.replace("radius = 0.01", 'radius = "thick"'),
        "rope.radius",
        "valid number",
        "'thick'",
        "0 < r <= 0.1",
    )
    _one(STRAIGHT.replace("n_modes = 100", "n_modes = 10.5"), "structure.n_modes", "1 .. 400")
    _one(
        STRAIGHT.replace('model = "T8063"', 'model = "T7000"'),
        "structure.model",
        "'T8063' or 'rigid'",
    )


def test_negative_lengths():
    _one(
        STRAIGHT.replace("radius = 0.01", "radius = -0.01"),
        "rope.radius",
        "-0.01",
        "greater than 0",
    )
    _one(
        STRAIGHT.replace("element_length = 1.0", "element_length = -1.0"),
        "rope.element_length",
        "0.05 .. 10",
    )
    # a negative rope length in a hoist law
    text = LAWS.replace('type = "table"\ncsv = "hoist.csv"', 'type = "constant"\nvalue = -5.0')
    _one(text, "motion.hoist", "rope length", "-5", "allowed: 2.0 m .. 70.0 m")


def test_rope_too_short_along_path():
    _one(
        STRAIGHT.replace("end = [44.0, -40.0]", "end = [44.0, -1.0]"),
        "motion.path",
        "rope length",
        "2.0 m .. 70.0 m",
    )


def test_payload_below_ground():
    text = LAWS.replace('type = "table"\ncsv = "hoist.csv"', 'type = "constant"\nvalue = 69.0')
    _one(text, "motion.hoist", "below the ground")


def test_payload_above_load_chart():
    # 9000 kg = 88.3 kN: fine up to 40.6 m, but the path runs out to 44 m
    q44 = loadchart.capacity(44.0)
    assert q44 < 88.29e3 and loadchart.capacity(32.0) == 125e3
    _one(
        STRAIGHT.replace("payload_mass = 0.0", "payload_mass = 9000.0"),
        "hook.payload_mass",
        "load chart",
        "radius 44 m",
        f"{q44 / 1e3:.6g} kN",
    )
    # the same payload on a path that stays inside 30 m is allowed
    ok = (
        STRAIGHT.replace("payload_mass = 0.0", "payload_mass = 9000.0")
        .replace("end = [44.0, -40.0]", "end = [30.0, -40.0]")
        .replace("t_end = 45.0", "t_end = 35.0")
    )
    load_scenario_text(ok, ".")


def test_trolley_outside_jib():
    _one(
        STRAIGHT.replace("end = [44.0, -40.0]", "end = [84.0, -40.0]").replace(
            "t_end = 45.0", "t_end = 90.0"
        ),
        "motion.path",
        "leaves the jib",
        "2.5 m .. 80.0 m",
    )
    laws = LAWS.replace('type = "table"\ncsv = "hoist.csv"', 'type = "constant"\nvalue = 50.0')
    _one(
        laws.replace("start = 14.0", "start = 1.0"), "motion.trolley", "leaves the jib", "x_T = 1 m"
    )
    # constant speed forever: leaves the jib before t_end
    text = laws.replace(
        'type = "jerk_limited"\nstart = 14.0\nend = 34.0\nv_max = 1.0\na_max = 0.5\nj_max = 0.5',
        'type = "constant_speed"\nstart = 60.0\nspeed = 1.0',
    )
    _one(text, "motion.trolley", "leaves the jib")


def test_dt_too_coarse():
    fast = STRAIGHT.replace("a_max = 0.5", "a_max = 2.0").replace("j_max = 0.5", "j_max = 8.0")
    load_scenario_text(fast.replace("dt = 0.05", "dt = 0.01"), ".")  # dt = 0.01 is fine
    _one(fast, "solver.dt", "acceleration phase", "dt <= phase/20")  # the built-in 0.05 is not
    _one(STRAIGHT.replace("dt = 0.05", "dt = 0.5"), "solver.dt", "1e-05 <= dt <= 0.1")


def test_dt_pendulum_rule():
    text = LAWS.replace('type = "table"\ncsv = "hoist.csv"', 'type = "constant"\nvalue = 2.0')
    text = text.replace(
        "[motion.trolley]", "[solver]\ndt = 0.1\n\n[output]\nevery = 0.1\n\n[motion.trolley]"
    ).replace("a_max = 0.5\nj_max = 0.5", "a_max = 0.1\nj_max = 0.1")
    text = text.replace("t_end = 40.0", "t_end = 60.0")
    _one(text, "solver.dt", "pendulum", "period/40")


def test_t_end_shorter_than_motion():
    _one(
        STRAIGHT.replace("t_end = 45.0", "t_end = 30.0"),
        "scenario.t_end",
        "shorter than the motion",
        "t_end >= 34 s",
    )
    _one(STRAIGHT.replace("t_end = 45.0", "t_end = -1.0"), "scenario.t_end", "greater than 0")


def test_both_or_neither_motion_style():
    both = STRAIGHT.replace(
        "[solver]", '[motion.trolley]\ntype = "constant"\nvalue = 14.0\n\n[solver]'
    )
    _one(both, "motion:", "not both")
    start = STRAIGHT.index("[motion.path]")
    end = STRAIGHT.index("[solver]")
    neither = STRAIGHT[:start] + "[motion]\n\n" + STRAIGHT[end:]
    _one(neither, "motion:", "missing trolley and hoist")
    only = LAWS[: LAWS.index("[motion.hoist]")]
    _one(only, "motion:", "missing hoist")
    _one(STRAIGHT[:start] + STRAIGHT[end:], "motion: missing required key")


def test_bad_csv(tmp_path):
    (tmp_path / "hoist.csv").write_text("t,length\n0,60\n10,55\n20,50\n")
    _one(LAWS, "motion.hoist", "missing column", "'t', 'x'", base_dir=tmp_path)
    (tmp_path / "hoist.csv").write_text("t,x\n0,60\n10,55\n5,50\n")
    _one(LAWS, "motion.hoist", "strictly", base_dir=tmp_path)
    _one(LAWS, "motion.hoist", "cannot be read", base_dir=tmp_path / "nowhere")
    _one(
        LAWS.replace(
            'csv = "hoist.csv"', 'csv = "hoist.csv"\nt = [0.0, 1.0, 2.0]\nx = [60.0, 59.0, 58.0]'
        ),
        "motion.hoist",
        "either csv",
        base_dir=tmp_path,
    )


def test_dt_vs_table_spacing(tmp_path):
    (tmp_path / "hoist.csv").write_text("t,x\n0,60\n0.005,60\n10,55\n20,50\n")
    _one(LAWS, "solver.dt", "motion table", base_dir=tmp_path)


def test_unknown_law_type_and_missing_parameter():
    _one(
        STRAIGHT.replace('type = "straight"', 'type = "zigzag"'),
        "motion.path",
        "'straight', 'curve', 'table'",
    )
    _one(STRAIGHT.replace("v_max = 1.0", ""), "motion.path.v_max", "missing")


def test_newmark_and_rope_relations():
    nm = STRAIGHT.replace('scheme = "generalized-alpha"', 'scheme = "newmark"')
    load_scenario_text(nm, ".")
    _one(nm.replace("beta = 0.3025", "beta = 0.25"), "solver.beta", "(gamma + 0.5)^2/4")
    _one(nm.replace("gamma = 0.6", "gamma = 0.4"), "solver.gamma", "0.5 .. 1")
    _one(
        STRAIGHT.replace("split_factor = 1.5", "split_factor = 1.2"),
        "rope.split_factor",
        "merge_factor + 1",
    )
    _one(STRAIGHT.replace("merge_factor = 0.5", "merge_factor = 1.5"), "rope.merge_factor")


def test_output_and_initial_position():
    _one(STRAIGHT.replace("every = 0.05", "every = 0.001"), "output.every", "solver.dt")
    _one(
        STRAIGHT.replace("initial_position = 14.0", "initial_position = 15.0"),
        "trolley.initial_position",
        "15 m",
        "14 m",
    )


def test_toml_syntax_error_and_missing_file(tmp_path):
    _one("[scenario\nname=", "TOML syntax error")
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "none.toml")


def test_several_errors_reported_together():
    bad = STRAIGHT.replace("radius = 0.01", "radius = -1.0").replace("rho = 7850.0", "rho = 0")
    errs = _errors(bad)
    assert len(errs) == 2


# --- load chart ---------------------------------------------------------------------
def test_load_chart():
    q = loadchart.capacity
    assert q(10.0) == 125e3 and q(loadchart.R_FULL_LOAD) == pytest.approx(125e3)
    assert q(80.0) == pytest.approx(36e3)
    assert pytest.approx(32.8) == loadchart.R_FULL_LOAD
    assert q(50.0) == pytest.approx(2386.5169e3 / (50.0 - 13.70787), rel=1e-6)
    r = np.linspace(2.5, 80, 500)
    Q = q(r)
    assert np.all(np.diff(Q) <= 1e-9)  # non-increasing
    assert np.all(Q * r <= loadchart.RATED_MOMENT * (1 + 1e-12))  # never above the moment
    assert q(85.0) == 0.0 and q(1.0) == 0.0
    assert pytest.approx(30440 / 9.81) == loadchart.HOOK_MASS
    assert math.isclose(loadchart.capacity_mass(80.0), 36e3 / 9.81)


# --- docs and CLI ---------------------------------------------------------------------
def test_docs_cover_every_key():
    import pathlib

    from cranedyn.scenario.reference import keys_markdown

    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "scenarios.md").read_text()
    for line in keys_markdown().splitlines():
        if line.startswith("| `"):
            assert line in doc, line


def test_cli(capsys, tmp_path):
    import argparse

    from cranedyn.cli import scenario as cli

    p = argparse.ArgumentParser()
    cli.add_parser(p.add_subparsers())
    a = p.parse_args(["scenarios"])
    assert a.func(a) == 0 and "paper-curve" in capsys.readouterr().out
    a = p.parse_args(["scenarios", "show", "paper-straight"])
    assert a.func(a) == 0
    out = capsys.readouterr().out
    assert out == builtin_toml("paper-straight")
    f = tmp_path / "s.toml"
    f.write_text(out)
    a = p.parse_args(["scenarios", "check", str(f)])
    assert a.func(a) == 0 and "valid scenario" in capsys.readouterr().out
    f.write_text(out.replace("dt = 0.05", "dt = 1.0"))
    assert a.func(a) == 2 and "solver.dt" in capsys.readouterr().err
    a = p.parse_args(["scenarios", "show", "nope"])
    assert a.func(a) == 2


def test_no_silent_coercion():
    _one(STRAIGHT.replace("radius = 0.01", 'radius = "0.01"'), "rope.radius", "valid number")
    _one(STRAIGHT.replace("paraview = false", 'paraview = "no"'), "output.paraview", "boolean")
    s = load_scenario_text(STRAIGHT.replace("t_end = 45.0", "t_end = 45"), ".")
    assert s.scenario.t_end == 45.0  # an integer is a valid float


def test_table_path_scenario(tmp_path):
    (tmp_path / "path.csv").write_text("t,x,z\n0,14,-60\n10,20,-55\n20,30,-50\n30,30,-50\n")
    start = STRAIGHT.index("[motion.path]")
    end = STRAIGHT.index("[solver]")
    text = (
        STRAIGHT[:start] + '[motion.path]\ntype = "table"\ncsv = "path.csv"\n'
        'heights = "track"\n\n' + STRAIGHT[end:]
    ).replace("t_end = 45.0", "t_end = 40.0")
    s = load_scenario_text(text, tmp_path)
    trolley, rope = motion_laws(s, 70.0)
    assert trolley(10.0)[0] == pytest.approx(20.0) and rope(10.0)[0] == pytest.approx(55.0)
    inline = scenario_to_toml(s, inline_tables=True)
    s2 = load_scenario_text(inline, tmp_path / "elsewhere")
    assert motion_laws(s2, 70.0)[1](15.0) == pytest.approx(rope(15.0))
    assert load_scenario_text(scenario_to_toml(s), tmp_path) == s


def test_a_key_inside_a_path_table_gets_its_own_allowed_range():
    """A key of a tagged path table (an ``A | B`` union of models) is told its own range,
    not the parent table's ("a path table; or trolley + hoist")."""
    text = re.sub(r"v_max = [0-9.]+", "v_max = -1.0", STRAIGHT, count=1)
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text)
    msg = str(info.value)
    assert "motion.path.v_max" in msg and "allowed: > 0 [m/s]" in msg, msg
