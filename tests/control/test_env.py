"""The Gymnasium environment cranedyn/TowerCrane-v0."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import cranedyn.control  # noqa: F401  (registers the id)
from cranedyn.control import ENV_ID

from ._cases import RIGID_TRACK


def _make(model="flexible", **kw):
    kw.setdefault("overrides", RIGID_TRACK)
    kw.setdefault("t_end", 6.0)
    return gym.make(ENV_ID, model=model, **kw)


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_env_passes_check_env(model):
    env = _make(
        model, noise={"sway_angle": 0.002, "trolley_position": 0.01}, delay={"sway_angle": 0.2}
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # check_env's warnings are failures too
        check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (8,)
    assert env.action_space.shape == (2,)


def _rollout(env, seed, n=20):
    obs, _ = env.reset(seed=seed)
    out, rewards = [obs], []
    for k in range(n):
        a = np.array([0.6 * np.sin(0.3 * k), 0.0], np.float32)
        obs, r, term, trunc, _info = env.step(a)
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(out), np.array(rewards)


def test_env_seeded_rollouts_are_bit_identical_with_noise():
    env = _make(noise={"sway_angle": 0.01, "trolley_speed": 0.05})
    o1, r1 = _rollout(env, 3)
    o2, r2 = _rollout(env, 3)
    o3, _ = _rollout(env, 4)
    assert np.array_equal(o1, o2) and np.array_equal(r1, r2)
    assert not np.array_equal(o1, o3)
    assert np.all(r1 <= 0)


def test_env_terminates_on_a_limit():
    env = _make("rigid", t_end=80.0, control_hoist=False)
    env.reset(seed=0)
    for _ in range(800):  # full speed out: the trolley reaches x_max = 80 m
        _obs, _r, term, trunc, info = env.step(np.array([1.0], np.float32))
        if term or trunc:
            break
    assert term and not trunc
    assert any("x_max" in e[1] for e in info["limit_events"])


def test_env_reward_is_documented():
    """Reward = -(w_track e^2 + w_sway theta^2 + w_effort ((aT/aTmax)^2 + (aH/aHmax)^2)) T."""
    env = _make("rigid", w_track=0.0, w_sway=0.0, w_effort=1.0)
    env.reset(seed=0)
    _, r, *_ = env.step(np.array([1.0, 0.0], np.float32))
    # from rest to 1.2 m/s at 0.6 m/s^2: 0.2 s period -> mean acceleration a_max
    assert r == pytest.approx(-1.0 * 0.2, rel=1e-12)
