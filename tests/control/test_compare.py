"""`cranedyn compare` and the flexible T8063 crane against the rigid reference."""

import json
import math

import pytest

from cranedyn.cli import main
from cranedyn.control import InputShaper, OpenLoop
from cranedyn.control.compare import compare


def test_compare_cli_writes_table_and_plots(tmp_path, capsys):
    out = tmp_path / "cmp"
    rc = main(
        [
            "compare",
            "paper-straight",
            "--models",
            "rigid",
            "--controllers",
            "open-loop,zv,pd",
            "--rigid-structure",
            "--element-length",
            "6",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    table = capsys.readouterr().out
    assert "| zv | rigid |" in table
    for f in (
        "comparison.md",
        "comparison.csv",
        "comparison.json",
        "sway.png",
        "payload.png",
        "trolley_speed.png",
        "residual_sway.png",
        "rigid/zv/summary.json",
        "rigid/pd/timeseries.csv",
    ):
        assert (out / f).is_file(), f
    runs = json.loads((out / "comparison.json").read_text())["runs"]
    res = {r["controller"]: r["residual_sway_deg"] for r in runs}
    assert res["zv"] < 0.1 * res["open-loop"] and res["pd"] < 0.1 * res["open-loop"]
    # t_end 'auto': motion end (34 s) + 3 sway periods at 60 m
    assert runs[0]["t_end"] == pytest.approx(34 + 3 * 2 * math.pi * math.sqrt(60 / 9.81), abs=0.1)


@pytest.mark.parametrize(
    "args",
    [
        ["--controllers", "zz"],
        ["--models", "stiff"],
        ["--period", "0"],
        ["--t-end", "soon"],
        ["no-such-case"],
    ],
)
def test_compare_cli_errors(tmp_path, capsys, args):
    rc = main(["compare", *args, "--out", str(tmp_path / "x")])
    assert rc == 2
    assert "cranedyn compare: error:" in capsys.readouterr().err


# slow (20-45 s): the default suite must stay under 5 min on 2 cores; `make test-all` runs it
@pytest.mark.slow
def test_t8063_flexible_versus_rigid(tmp_path):
    """The one run on the flexible T8063 crane (coarse rope Ls = 6 m, dt = 0.05 s): open
    loop and ZV on the flexible crane and on the rigid reference, flexible - rigid
    differences reported. Checks: the ZV shaper still removes >= 90 % of the open
    loop's residual sway on the flexible crane; the jib tip deflects (static hook load
    ~0.1 m, tenths of a metre per docs/model.md section 3) and the member stress stays under
    the Q345 yield 345 MPa."""
    res = compare(
        "paper-straight",
        {"open-loop": OpenLoop, "zv": lambda: InputShaper("ZV")},
        tmp_path / "t8063",
        ("flexible", "rigid"),
        0.1,
        {"rope.element_length": 6.0, "solver.dt": 0.05},
        plots=False,
    )
    f, r = res["flexible"], res["rigid"]
    assert f["zv"].summary["residual_sway_deg"] < 0.1 * f["open-loop"].summary["residual_sway_deg"]
    for name in ("open-loop", "zv"):
        s = f[name].summary
        assert 0.01 < s["peak_tip_deflection"] < 1.0
        assert 0 < s["peak_stress"] < 345e6
        assert r[name].summary["peak_tip_deflection"] == 0.0
        assert math.isnan(r[name].summary["peak_stress"])
    diff = json.loads((tmp_path / "t8063" / "comparison.json").read_text())["flexible_minus_rigid"]
    assert set(diff) == {"open-loop", "zv"}
    assert "residual_sway_deg" in diff["zv"]


def _compare_slew_90(tmp_path, capsys, models):
    out = tmp_path / "cmp"
    rc = main(
        [
            "compare",
            "slew-90",
            "--models",
            models,
            "--controllers",
            "open-loop,zvd",
            "--rigid-structure",
            "--element-length",
            "8",
            "--period",
            "0.2",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    table = capsys.readouterr().out
    assert "residual tangential sway [deg]" in table
    assert (out / "sway_tangential.png").stat().st_size > 1000
    runs = json.loads((out / "comparison.json").read_text())["runs"]
    return {(r["plant"], r["controller"]): r["residual_sway_tangential_deg"] for r in runs}


def test_compare_slew_90_cli(tmp_path, capsys):
    """`cranedyn compare slew-90` on the rigid plant: the slewing columns and the
    tangential-sway plot appear; the shaped slew leaves a fifth of the open loop's
    residual tangential sway at most (test_slew_baselines: the ZVD's 0.17)."""
    res = _compare_slew_90(tmp_path, capsys, "rigid")
    assert res[("rigid", "zvd")] < 0.2 * res[("rigid", "open-loop")]


@pytest.mark.slow  # the flexible rope on 52 s of slewing twice: ~15 s on an idle core
def test_compare_slew_90_cli_both_plants(tmp_path, capsys):
    """Both plants: the shaped slew wins on each; flexible and rigid agree on the open
    loop's residual tangential sway to 0.05 deg (rope mass and discretisation;
    measured 0.007 deg)."""
    res = _compare_slew_90(tmp_path, capsys, "flexible,rigid")
    for plant in ("flexible", "rigid"):
        assert res[(plant, "zvd")] < 0.2 * res[(plant, "open-loop")]
    assert abs(res[("flexible", "open-loop")] - res[("rigid", "open-loop")]) < 0.05


def test_compare_slew_90_on_the_flexible_t8063_quick(tmp_path, capsys):
    """`cranedyn compare slew-90` on the flexible T8063 (not the rigid track), quick: a
    coarse rope (Ls = 8 m), the first 12 s of the slew (it ends at 32.2 s), so the
    residual columns are n/a with their note and the residual plot must still be drawn
    (it raised on an all-n/a log axis), and the payload plot is the 3D distance. The
    structure answers the slew: its 0.109 Hz twist mode moves the jib tip (the full run:
    0.83 m; here the 10 s acceleration phase, > 0.1 m) and the members' stress is finite."""
    out = tmp_path / "cmp"
    rc = main(
        ["compare", "slew-90", "--models", "flexible,rigid", "--controllers", "open-loop,zv",
         "--element-length", "8", "--period", "0.2", "--t-end", "12", "--out", str(out)]
    )  # fmt: skip
    assert rc == 0
    table = capsys.readouterr().out
    assert "| zv | flexible |" in table and "residual tangential sway [deg]" in table
    for f in ("sway_tangential.png", "residual_sway.png", "payload.png", "sway.png"):
        assert (out / f).stat().st_size > 1000, f
    md = (out / "comparison.md").read_text()
    assert "before the motion ends (32.22 s): no residual window" in md
    runs = {(r["plant"], r["controller"]): r for r in json.loads(
        (out / "comparison.json").read_text())["runs"]}  # fmt: skip
    for name in ("open-loop", "zv"):
        f, r = runs[("flexible", name)], runs[("rigid", name)]
        assert f["status"] == "completed" and f["t_end"] == pytest.approx(12.0)
        assert f["residual_sway_tangential_deg"] is None  # n/a (JSON null)
        assert 0.1 < f["peak_tip_deflection"] < 3.5 and 0 < f["peak_stress"] < 345e6
        assert r["peak_tip_deflection"] == 0.0
        # the slew turned the same on both plants (the same law through the same drive)
        assert f["slew_angle_final_deg"] == pytest.approx(r["slew_angle_final_deg"], abs=1e-9)
