"""`cranedyn compare` with [payload] (issue 14): the controllers on the crane with its
hook block and payload bodies, the payload's sway in the summaries and tables."""

import csv
import json
import math
import pathlib

import numpy as np
import pytest

from cranedyn.cli import main
from cranedyn.control import InputShaper, OpenLoop
from cranedyn.control.compare import compare

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
# the trolley's move cut to 2 m (4 s at 1 m/s, 0.5 m/s^2) for a quick run
SHORT = {"motion.trolley.end": 22.0}
G = 9.81


def test_compare_runs_the_payload_plant_and_reports_the_payload_sway(tmp_path, capsys):
    out = tmp_path / "cmp"
    rc = main(
        [
            "compare",
            str(EXAMPLE),
            "--controllers",
            "open-loop",
            "--t-end",
            "6",
            "--no-plots",
            "--out",
            str(out),
        ]
    )  # 6 s of the scenario's 12 s move: the table, the plants and the payload's sway
    assert rc == 0
    table = capsys.readouterr().out
    assert "residual payload sway [deg]" in table and "| open-loop | flexible |" in table
    assert "| rigid |" not in table  # with [payload] the default models are flexible only
    rows = list(csv.DictReader((out / "comparison.csv").open()))
    assert [r["plant"] for r in rows] == ["flexible"]
    summary = json.loads((out / "flexible" / "open-loop" / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["t_end"] == pytest.approx(6.0)

    # the payload's sway from the recorded positions (rigid track: the trolley point is
    # (x_T, 0, 68 m) exactly): atan2(x_P - x_T, 68 - z_P), the same as the plant's
    # payload_sway_angle to round-off; the hook's sway_angle is the rope's chord
    with (out / "flexible" / "open-loop" / "timeseries.csv").open() as f:
        series = {k: np.array(v, float) for k, v in zip(next(csv.reader(f)), zip(*csv.reader(f)))}
    geom = np.arctan2(series["payload_x"] - series["trolley_position"], 68.0 - series["payload_z"])
    np.testing.assert_allclose(series["payload_sway_angle"], geom, rtol=0, atol=1e-9)
    assert summary["peak_payload_sway_deg"] == pytest.approx(
        np.degrees(np.abs(geom).max()), rel=1e-8
    )
    # the double pendulum: the payload's line and the rope's chord are not one line
    assert summary["peak_payload_sway_deg"] != pytest.approx(summary["peak_sway_deg"], rel=1e-3)
    assert summary["peak_payload_sway_deg"] > 0.5  # the move swings it


def test_compare_refuses_the_rigid_reference_with_a_payload(tmp_path, capsys):
    rc = main(["compare", str(EXAMPLE), "--models", "rigid", "--out", str(tmp_path / "x")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "payload:" in err and "rigid reference pendulum" in err and "flexible" in err


# slow (about 40 s on one core): the default suite must stay under 5 min on 2 cores
@pytest.mark.slow
def test_zv_shaper_cuts_the_payload_residual_sway(tmp_path):
    # a ZV shaper tuned on the controller's model (the rigid pendulum of the rope
    # length L = 30 m, the whole hung mass) against the double pendulum: its first mode
    # is the pendulum of about L + d (d = 2.5 m, the rigging's drop) at
    # sqrt(30 / 32.5) = 0.96 of the designed frequency, where a ZV shaper leaves
    # |cos(pi w / (2 w_d))| ~ 6 % of the unshaped residual; the lower mode's (the payload
    # under the block, ~ sqrt(g / 2.5 m)) share is small for a move this slow. Both the
    # hook's and the payload's residual sway fall to well under a third of the open loop's
    res = compare(
        EXAMPLE,
        {"open-loop": OpenLoop, "zv": lambda: InputShaper("ZV")},
        tmp_path,
        period=0.1,
        overrides=SHORT,
        plots=False,
    )
    assert list(res) == ["flexible"]
    ol, zv = res["flexible"]["open-loop"].summary, res["flexible"]["zv"].summary
    assert ol["status"] == zv["status"] == "completed"
    w_design = math.sqrt(G / 30.0)
    assert zv["t_end"] >= 4.0 + 3 * 2 * math.pi / w_design - 0.1  # 'auto': 3 periods on
    for key in ("residual_sway_deg", "residual_payload_sway_deg"):
        assert zv[key] < ol[key] / 3, key
