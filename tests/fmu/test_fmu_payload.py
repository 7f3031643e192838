"""The FMU of a scenario with [payload] (issue 14): the flexible model carries the hook
block and payload bodies (``payload_plant.PayloadPlant``), its outputs are the native
loop's on that plant; the rigid model's FMU is refused at export.

Tolerance 1e-9 m as in test_fmu.py: the FMU and the native loop run the same code from
the same state with the same commands over the same instants (round-off only)."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from cranedyn.control.payload_plant import closed_loop
from cranedyn.fmu import OUTPUTS, export_fmu
from cranedyn.fmu.variables import select
from cranedyn.scenario import ScenarioError

from .helpers import HostedFMU

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
KEYS = ("payload_x", "payload_y", "payload_z", "hook_x", "hook_z", "hook_vx", "payload_vx")
SWAY = ("sway_angle", "payload_sway_angle", "payload_sway_tangential")
# (trolley speed [m/s], hoist speed [m/s]) held over each 0.1 s communication step
COMMANDS = [(0.8, 0.0)] * 4 + [(0.8, -0.3)] * 3 + [(0.0, -0.3)] * 3


def test_payload_fmu_is_the_payload_closed_loop(tmp_path):
    fmu = export_fmu(EXAMPLE, tmp_path / "beam.fmu", "flexible")
    assert validate_fmu(str(fmu)) == []
    host = HostedFMU(fmu)
    names = {v.name for v in host.md.modelVariables if v.causality == "output"}
    payload_rows = {r.name for r in select(OUTPUTS, ("payload",))} - {
        r.name for r in select(OUTPUTS, ())
    }
    assert payload_rows <= names and "payload_sway_angle" in payload_rows
    assert "slew_angle" not in names  # planar: no slewing rows
    loop = closed_loop(EXAMPLE, period=0.1)
    assert type(loop.plant).__name__ == "PayloadPlant"
    loop.reset()
    try:
        host.init()
        t = 0.0
        for v_t, v_h in COMMANDS:
            host.set(trolley_speed_cmd=v_t, hoist_speed_cmd=v_h)
            host.step(t, 0.1)
            loop.step({"trolley_speed": v_t, "hoist_speed": v_h}, until=t + 0.1)
            t += 0.1
            got = dict(zip(KEYS + SWAY, host.get(*KEYS, *SWAY), strict=True))
            for k in KEYS:
                assert abs(got[k] - loop.truth[k]) <= 1e-9, (t, k)
            for k in SWAY:
                assert abs(got[k] - loop.truth[k]) <= 1e-12, (t, k)
        # the payload's centre hangs about the rigging's drop (2.5 m) below the rope end
        assert loop.truth["hook_z"] - got["payload_z"] == pytest.approx(2.35, rel=0.01)
        assert np.hypot(got["payload_vx"], got["hook_vx"]) > 0.05  # the bodies moved
    finally:
        host.close()


def test_rigid_payload_fmu_is_refused_at_export(tmp_path):
    with pytest.raises(ScenarioError, match=r"payload: .*rigid reference pendulum.*flexible"):
        export_fmu(EXAMPLE, tmp_path / "rigid.fmu", "rigid")
    assert not (tmp_path / "rigid.fmu").exists()
