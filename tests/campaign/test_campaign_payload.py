"""Campaigns with [payload] (issue 14): closed-loop cases on the flexible plant carry the
hook block and payload bodies (``payload_plant.closed_loop``); a rigid plant is refused
when the campaign is planned, naming run.plants and the payload."""

import json
import pathlib

import pytest

from cranedyn.campaign import Campaign
from cranedyn.campaign.errors import CampaignError
from cranedyn.control import OpenLoop
from cranedyn.control.payload_plant import payload_closed_loop

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload"

PAYLOAD = """\
[campaign]
name = "beam"
seed = 2

[base]
scenario = "beam-lift.toml"

[run]
plants = ["flexible"]
t_end = 0.5
controllers = ["open-loop"]

[design]
type = "grid"

[[factors]]
key = "payload.mass"
values = [3000.0]
"""


def test_payload_campaign_runs_the_bodies(tmp_path):
    r = Campaign.from_text(PAYLOAD, base_dir=EXAMPLES).run(tmp_path, serial=True, progress=False)
    assert r.counts["completed"] == 1
    for k, mass in enumerate((3000.0,)):  # the base scenario's payload is 4000 kg
        summary = json.loads((tmp_path / "cases" / f"{k:05d}" / "summary.json").read_text())
        assert summary["status"] == "completed" and "peak_payload_sway_deg" in summary
        # the case is the payload loop of its sampled scenario, to the digit
        loop = payload_closed_loop(
            EXAMPLES / "beam-lift.toml", period=0.1, t_end=0.5, overrides={"payload.mass": mass}
        )
        res = loop.run(OpenLoop())
        assert summary["tracking_rmse"] == res.summary["tracking_rmse"]
        assert summary["peak_payload_sway_deg"] == res.summary["peak_payload_sway_deg"]


def test_rigid_plant_with_a_payload_is_refused_when_planned(tmp_path):
    text = PAYLOAD.replace('plants = ["flexible"]', 'plants = ["flexible", "rigid"]')
    with pytest.raises(CampaignError, match=r"run\.plants \('rigid'\).*payload:"):
        Campaign.from_text(text, base_dir=EXAMPLES).run(tmp_path, serial=True, progress=False)
    assert not (tmp_path / "cases").exists()
