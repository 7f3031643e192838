"""``payload.path_point = "payload"`` (docs/payload.md §5, "Planning"): the scenario's
path is the payload's centre of mass, and the drives are planned for the rope's end d
(the rigging's drop, ``payload.rigging_drop``) above it. The trolley and slew laws are
those of the same path for the rope's end; the rope-length law is d shorter; the
payload's ideal path (what ``path_error`` and the RMSE measure against) is the path given."""

import pathlib

import numpy as np
import pytest

from cranedyn.runner import run_scenario
from cranedyn.scenario.build import motion_laws, payload_path, slew_law
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.payload import payload_centre_path, payload_spec, planned_rise
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.system.payload import rigging_drop

from .test_payload_ground import pick_and_place

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
# beam-lift (a 4 t beam on a lifting beam under a rigid hook block) moved along a straight
# path: 10 m out and 4 m up, the path's z at 36 m (the rope end's 32 m below the track)
STRAIGHT = """
[motion.path]
type = "straight"
start = [20.0, 36.0]
end = [30.0, 40.0]
v_max = 1.0
a_max = 0.5
t_start = 0.5
"""


def beam_lift(point: str | None) -> str:
    text = EXAMPLE.read_text()
    head, tail = text.split("[motion.trolley]", 1)
    tail = tail.split("[payload]", 1)[1]
    text = head + STRAIGHT + "\n[payload]" + tail
    if point is not None:
        text = text.replace("sling_EA = 5e7 ", f'path_point = "{point}"\nsling_EA = 5e7 ', 1)
    return text


T = np.linspace(0.0, 20.0, 401)


def test_the_drives_are_the_rope_ends_with_the_rope_d_shorter():
    s_r = load_scenario_text(beam_lift(None))
    s_p = load_scenario_text(beam_lift("payload"))
    d = rigging_drop(payload_spec(s_p))
    assert d == pytest.approx(0.15 + 0.15 + 2.0 + 0.2, abs=1e-12)  # docs/payload.md §5
    assert planned_rise(s_p) == d and planned_rise(s_r) == 0.0
    (xr, Lr), (xp, Lp) = motion_laws(s_r), motion_laws(s_p)
    np.testing.assert_array_equal(xp.sample(T)[0], xr.sample(T)[0])
    np.testing.assert_allclose(Lp.sample(T)[0], Lr.sample(T)[0] - d, rtol=0, atol=1e-12)
    for k in (1, 2):  # the rope's rate and acceleration are the same
        np.testing.assert_allclose(Lp.sample(T)[k], Lr.sample(T)[k], rtol=0, atol=1e-12)
    # the payload's ideal path is the path given; the rope end's is d above it
    ideal = payload_centre_path(s_p, payload_path(s_p)).sample(T)[0]
    np.testing.assert_allclose(ideal, payload_path(s_r).sample(T)[0], rtol=0, atol=1e-12)
    rope_end = payload_path(s_p).sample(T)[0]
    np.testing.assert_allclose(rope_end[:, 1] - ideal[:, 1], d, rtol=0, atol=1e-12)


def test_a_3d_path_for_the_payload_clears_the_site_the_rope_ends_path_did_not():
    # pick-and-place's path with 0.8 m of rigging: planned for the rope's end, the
    # payload hangs 0.8 m lower and comes within 1.2 m of the 20 m building (refused:
    # test_payload_ground.py); planned for the payload, it follows the path itself and
    # clears it by the path's own 2 m
    text = pick_and_place(np.hypot(0.5, 0.3))
    with pytest.raises(ScenarioError, match="building"):
        load_scenario_text(text)
    text_p = text.replace("[payload]\n", '[payload]\npath_point = "payload"\n', 1)
    s_p = load_scenario_text(text_p)
    s_r = load_scenario_text(pick_and_place(np.hypot(0.5, 0.3), site=False))
    d = planned_rise(s_p)
    assert d == pytest.approx(0.8, abs=1e-12)
    t = np.linspace(0.0, s_p.scenario.t_end, 301)
    (xr, Lr), (xp, Lp) = motion_laws(s_r), motion_laws(s_p)
    np.testing.assert_allclose(xp.sample(t)[0], xr.sample(t)[0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(Lp.sample(t)[0], Lr.sample(t)[0] - d, rtol=0, atol=1e-9)
    np.testing.assert_allclose(slew_law(s_p).sample(t)[0], slew_law(s_r).sample(t)[0], atol=1e-12)
    ideal = payload_centre_path(s_p, payload_path(s_p))
    for ti in (0.0, 30.0, 60.0):
        np.testing.assert_allclose(
            ideal.position3d(ti), payload_path(s_r).position3d(ti), rtol=0, atol=1e-9
        )


def test_payload_point_without_a_path_is_refused_naming_the_key():
    text = EXAMPLE.read_text().replace("sling_EA = 5e7 ", 'path_point = "payload"\nsling_EA = 5e7 ')
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text)
    assert "payload.path_point: 'payload' without motion.path or motion.path3d" in str(err.value)
    with pytest.raises(ScenarioError, match="path_point"):
        load_scenario_text(beam_lift("hook"))


def test_a_run_planned_for_the_payload_puts_it_on_the_path(tmp_path):
    # the static start of both plans (rigid track): planned for the rope's end the
    # payload's centre starts the drop d below the path given, planned for the payload
    # it starts on it, each less the rope's and the slings' static stretch. The two
    # stretches differ only by the rope's d shorter free length: T d / EA with T the
    # hung weight (5.5 t) and EA the rope's (E pi r^2), to the rope's own weight over d
    # and the start's second-order terms (the stretch ~1e-2 of itself): 5 %
    z_start = 36.0
    res = {}
    for point in ("rope_end", "payload"):
        sc = load_scenario_text(beam_lift(point))
        r = run_scenario(sc, tmp_path / point, t_stop=0.2, warn=print)
        assert r.status == "completed", r.message
        res[point] = r.summary
    import xarray as xr

    z0 = {}
    for point in res:
        with xr.open_dataset(tmp_path / point / "results.nc", engine="h5netcdf") as ds:
            z0[point] = float(ds["payload_z"][0])
            ideal = float(ds["ideal_z"][0])
        assert ideal == pytest.approx(z_start - (2.5 if point == "rope_end" else 0.0), abs=1e-12)
    stretch_r = z_start - 2.5 - z0["rope_end"]
    stretch_p = z_start - z0["payload"]
    # ~0.1 m: 5.5 t on ~30 m of rope of EA = 1.6e7 N (the slings' 2 m at 5e7 N: 1 mm)
    assert 0.05 < stretch_p < stretch_r < 0.2
    rope = load_scenario_text(beam_lift(None)).rope
    EA = rope.E * np.pi * rope.radius**2
    assert stretch_r - stretch_p == pytest.approx(2.5 * 5.5e3 * 9.81 / EA, rel=0.05)
