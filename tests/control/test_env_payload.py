"""The Gymnasium environment with [payload] (issue 14): the crane with its hook block and
payload bodies (``payload_plant.PayloadPlant``), the bodies' observations, their
plausibility limits ending an episode, and the bad-input errors."""

import math
import pathlib

import numpy as np
import pytest

from cranedyn.control.drives import HOIST_LIMITS, TROLLEY_LIMITS
from cranedyn.control.env import (
    PAYLOAD_OBSERVATIONS,
    TowerCraneEnv,
)
from cranedyn.control.payload_plant import payload_closed_loop
from cranedyn.scenario import ScenarioError

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
# a fixed action sequence (trolley, hoist) in [-1, 1]: the trolley out and back, the
# hoist paying out and hauling in, so both drives and both bodies move
ACTIONS = [(0.8, 0.0), (0.8, 0.3), (0.5, 0.3), (0.0, -0.2), (-0.4, -0.2), (-0.4, 0.0)] * 2


def test_episode_is_the_payload_closed_loop_bitwise():
    # the env's step is ClosedLoop.step on the same plant (payload_closed_loop's
    # PayloadPlant) with the action times the drives' v_max: the same code path, so
    # the states and the truths are bitwise equal, not merely close
    env = TowerCraneEnv(EXAMPLE, period=0.1, t_end=1.2)
    obs, _ = env.reset(seed=0)
    assert type(env.loop.plant).__name__ == "PayloadPlant"
    assert set(PAYLOAD_OBSERVATIONS) <= set(env.observation_keys)
    assert obs.shape == env.observation_space.shape == (len(env.observation_keys),)
    units = dict(zip(env.observation_keys, env.observation_units, strict=True))
    assert units["payload_vx"] == units["hook_vz"] == "m/s"
    assert units["hook_x"] == units["payload_z"] == "m"
    assert units["payload_sway_angle"] == "rad" and units["payload_sway_rate"] == "rad/s"
    truths = []
    for k, a in enumerate(ACTIONS):
        obs, r, term, trunc, info = env.step(np.array(a))
        assert env.observation_space.contains(obs) and math.isfinite(r)
        assert not term and trunc == (k == len(ACTIONS) - 1)
        truths.append(dict(env.loop.truth))
    assert info["reason"] == "time-limit"

    loop = payload_closed_loop(EXAMPLE, period=0.1, t_end=1.2)
    loop.reset()
    for a, tr in zip(ACTIONS, truths, strict=True):
        loop.step(
            {"trolley_speed": a[0] * TROLLEY_LIMITS.v_max, "hoist_speed": a[1] * HOIST_LIMITS.v_max}
        )
        assert loop.truth == tr  # every key, bitwise
    np.testing.assert_array_equal(loop.plant.full.q, env.loop.plant.full.q)
    np.testing.assert_array_equal(loop.plant.full.v, env.loop.plant.full.v)
    # the observation is the truth (no noise) as float32, the references appended
    last = dict(zip(env.observation_keys, obs, strict=True))
    for key in PAYLOAD_OBSERVATIONS:
        assert last[key] == np.float32(truths[-1][key])
    # the bodies hang below the hook, the payload's centre below the block's, by about
    # the rigging's drop d = 2.5 m (slings 2 m + attach 0.2 m + block half-height 0.15 m
    # + rope point 0.15 m; the swing and the slings' stretch change it by < 1 %)
    tr = truths[-1]
    assert tr["hook_z"] - tr["payload_z"] == pytest.approx(2.5 - 0.15, rel=0.01)
    assert loop.info.payload_drop == pytest.approx(2.5, abs=1e-12)
    assert loop.info.hook_mass == 1500.0 + 4000.0  # block + payload (point mass 0)


def test_body_velocities_are_the_rates_of_their_positions():
    # the velocities are the state's rates mapped as the positions are; checked against
    # central differences of the positions at the control instants (period h = dt =
    # 0.05 s): the difference errs by h^2/6 x''' (Newmark's positions and rates agree to
    # that order), bounded here by the samples' own third differences (x 2 for the
    # estimate) plus Newton's tolerance 1e-6 m / h
    h = 0.05
    env = TowerCraneEnv(EXAMPLE, period=h, t_end=1.5)
    env.reset(seed=0)
    rows = [dict(env.loop.truth)]
    for k in range(30):
        env.step(np.array([1.0 if k < 10 else -1.0, 0.5 if k < 15 else -0.5]))
        rows.append(dict(env.loop.truth))
    for body in ("hook", "payload"):
        for ax in "xz":
            x = np.array([r[f"{body}_{ax}"] for r in rows])
            v = np.array([r[f"{body}_v{ax}"] for r in rows])
            fd = (x[2:] - x[:-2]) / (2 * h)
            jerk = np.max(np.abs(np.diff(x, 3))) / h**3
            tol = 2 * h**2 / 6 * jerk + 2e-6 / h
            assert np.max(np.abs(v[1:-1] - fd)) <= tol, (body, ax)
            assert np.max(np.abs(v)) > 10 * tol  # the bodies move: the check has teeth


def _variant(tmp_path, text_edit):
    text = text_edit(EXAMPLE.read_text())
    path = tmp_path / "variant.toml"
    path.write_text(text)
    return path


def test_payload_on_ground_terminates_the_episode(tmp_path):
    # the payload hung 0.4 m over the ground (rope 64.9 m from the 68 m track: rope end
    # at 3.1 m, lowest point 2.7 m below it), the hoist paying out at full speed: the
    # payload's lowest corner reaches z = 0 after about 1.2 s, the run's plausibility
    # limit (payload-on-ground) ends the episode as terminated
    path = _variant(tmp_path, lambda t: t.replace("value = 30.0", "value = 64.9"))
    env = TowerCraneEnv(path, period=0.1, t_end=5.0)
    obs0, _ = env.reset(seed=0)
    for _k in range(50):
        _obs, r, term, trunc, info = env.step(np.array([0.0, 1.0]))
        if term or trunc:
            break
    assert term and not trunc
    assert info["reason"] == "plausibility-limit" and info["status"] == "payload-on-ground"
    assert "payload" in info["message"] and info["error"] == "LimitReached"
    assert 0.5 < info["t_failed"] < 2.5 and info["t"] <= info["t_failed"]
    assert r == 0.0  # -terminal_penalty
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.array([0.0, 0.0]))
    assert np.array_equal(env.reset(seed=0)[0], obs0)  # a fresh start, bit-identical


def test_overloaded_sling_terminates_the_episode(tmp_path):
    # each of the two slings carries half the payload's weight at rest, 4000 * 9.81 / 2
    # = 19.6 kN (up to the block's slight tilt); a breaking load of 15 kN is reached at
    # the start: the first step ends the episode, the observation the reset's
    def edit(text):
        return text.replace("hook_point = 0", "hook_point = 0\nbreaking_load = 15000.0").replace(
            "hook_point = 1", "hook_point = 1\nbreaking_load = 15000.0"
        )

    env = TowerCraneEnv(_variant(tmp_path, edit), period=0.1, t_end=1.0)
    obs0, _ = env.reset(seed=0)
    obs, _r, term, trunc, info = env.step(np.array([0.5, 0.0]))
    assert term and not trunc
    assert info["reason"] == "plausibility-limit" and info["status"] == "sling-overloaded"
    assert np.array_equal(obs, obs0) and info["t"] == 0.0


def test_a_sling_that_breaks_stays_broken_and_the_episode_goes_on(tmp_path):
    # payload.sling_break = "drop" with a breaking load of 19.64 kN on the first sling
    # (19.62 kN at rest; the trolley's start loads it past that, docs/payload.md §5): it
    # breaks inside one control interval and must stay broken in the later ones (each
    # interval is a run_with_payload call of its own), the episode going on
    def edit(text):
        text = text.replace("hook_point = 0", "hook_point = 0\nbreaking_load = 19640.0", 1)
        return text.replace("sling_EA = 5e7", 'sling_EA = 5e7\nsling_break = "drop"', 1)

    env = TowerCraneEnv(_variant(tmp_path, edit), period=0.1, t_end=1.5)
    env.reset(seed=0)
    broken_at = None
    for k in range(15):
        _obs, _r, term, trunc, info = env.step(np.array([1.0, 0.0]))
        plant = env.loop.plant
        if plant.system.spec.broken:
            broken_at = k if broken_at is None else broken_at
            assert plant.system.spec.broken == {0}
            assert plant.system.sling_tensions(plant.full.q)[0] == 0.0
        assert broken_at is None or plant.system.spec.broken  # never restored
        if term:
            break
    assert broken_at is not None and broken_at < k  # it broke, and steps followed
    # to the time limit: a sling restored in the next interval would be over its
    # breaking load at that interval's start and end the episode sling-overloaded
    assert trunc and not term and info["reason"] == "time-limit"
    (b,) = env.loop.plant.sling_breaks  # once: the next intervals start from it broken
    assert b.sling == 0 and b.tension > 19640.0


def test_bad_input_is_a_clear_error():
    env = TowerCraneEnv(EXAMPLE, period=0.1, t_end=0.5)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3,\).*expected shape \(2,\)"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="NaN or infinite"):
        env.step(np.array([np.nan, 0.0]))
    env.step(np.zeros(2))  # the errors left the episode running
    # the bodies' observations without bodies, and the rigid reference with [payload]
    with pytest.raises(ValueError, match=r"\['payload_vx'\].*\[payload\]"):
        TowerCraneEnv("paper-straight", observations=["payload_vx"], t_end=1.0)
    with pytest.raises(ScenarioError, match="payload"):
        TowerCraneEnv(EXAMPLE, model="rigid", t_end=1.0)


def test_slewing_payload_observations_are_the_geometry():
    # slewing=True on beam-lift (rigid track: the trolley point is (x_T cos th,
    # x_T sin th, 68 m)): the payload's radial and tangential sway are the angles of
    # the line trolley point -> payload centre in the jib's frame, d_r = c dx + s dy,
    # d_t = -s dx + c dy, atan2(d, 68 - z_P), to round-off; the slew moves the payload
    # off the x-z plane
    env = TowerCraneEnv(EXAMPLE, period=0.1, t_end=1.0, slewing=True)
    env.reset(seed=0)
    assert {"payload_y", "hook_vy", "payload_sway_tangential"} <= set(env.observation_keys)
    for _ in range(8):
        _obs, _r, term, _trunc, _info = env.step(np.array([0.5, 0.0, 1.0]))
        assert not term
        tr = env.loop.truth
        th, x_t = tr["slew_angle"], tr["trolley_position"]
        dx = tr["payload_x"] - x_t * math.cos(th)
        dy = tr["payload_y"] - x_t * math.sin(th)
        d_r = math.cos(th) * dx + math.sin(th) * dy
        d_t = -math.sin(th) * dx + math.cos(th) * dy
        dz = 68.0 - tr["payload_z"]
        assert tr["payload_sway_angle"] == pytest.approx(math.atan2(d_r, dz), abs=1e-9)
        assert tr["payload_sway_tangential"] == pytest.approx(math.atan2(d_t, dz), abs=1e-9)
    assert th > 1e-4 and abs(tr["payload_y"]) > 1e-5
