"""The slewing Gymnasium environment cranedyn/TowerCraneSlew-v0 (slew-90, rigid and
flexible plants on a rigid track with a coarse rope)."""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import cranedyn.control  # noqa: F401  (registers the ids)
from cranedyn.control import ENV_ID, SLEW_ENV_ID

RIGID = {"structure.model": "rigid", "rope.element_length": 8.0, "solver.dt": 0.05}


def _make(model="rigid", **kw):
    kw.setdefault("overrides", RIGID)
    kw.setdefault("t_end", 4.0)
    return gym.make(SLEW_ENV_ID, model=model, **kw)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_slew_env_passes_check_env(model):
    env = _make(model, noise={"sway_tangential": 0.002}, delay={"slew_angle": 0.2})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    # 6 planar + 4 slewing measurements + 3 reference errors; trolley, hoist, slew
    assert env.observation_space.shape == (13,)
    assert env.action_space.shape == (3,)
    assert env.unwrapped.obs_keys[-1] == "ref_slew_error"


def test_slew_env_follows_the_slew_command_and_is_seeded():
    env = _make(t_end=6.0, noise={"sway_tangential": 0.01})

    def roll(seed):
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for _ in range(20):
            obs, r, term, trunc, _ = env.step(np.array([0.0, 0.0, 1.0], np.float32))
            out.append(obs)
            assert r <= 0
            if term or trunc:
                break
        return np.array(out)

    a, b, c = roll(1), roll(1), roll(2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    k = env.unwrapped.obs_keys.index("slew_rate")
    # full slew speed command from rest, jerk 0.004 rad/s^3 to a_max = 0.01 rad/s^2
    # (2.5 s), then a_max: 0.5 j 2.5^2 + 0.01 * 1.5 = 0.0275 rad/s after 4 s
    tr = env.unwrapped.loop.truth
    assert tr["slew_rate"] == pytest.approx(0.0275, abs=1e-12)
    assert a[-1][k] == pytest.approx(0.0275, abs=1e-6)  # float32 observation
    assert tr["sway_tangential"] < 0  # the payload lags behind the turning jib


def test_slew_env_hostile_actions():
    env = _make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3,\) \(trolley, hoist, slew\)"):
        env.step(np.zeros(2, np.float32))
    with pytest.raises(ValueError, match="NaN or infinite"):
        env.step(np.array([0.0, 0.0, math.nan]))
    obs, *_ = env.step(np.array([0.0, 0.0, 50.0]))  # clipped to 1: the drive saturates
    assert env.observation_space.contains(obs)
    # one 0.2 s period at the jerk limit: 0.5 * 0.004 * 0.2^2
    assert env.unwrapped.loop.truth["slew_rate"] == pytest.approx(8e-5, abs=1e-15)


def test_planar_env_is_unchanged_and_refuses_slewing_observations():
    env = gym.make(ENV_ID, model="rigid", overrides=RIGID, t_end=2.0)
    assert env.observation_space.shape == (8,) and env.action_space.shape == (2,)
    with pytest.raises(ValueError, match=r"\['slew_angle'\]: slewing measurements need"):
        gym.make(ENV_ID, model="rigid", overrides=RIGID, observations=["slew_angle"])
