"""The closed loop's slew drive limits come from the scenario's crane data
([structure] slew_max_speed / slew_max_accel / slew_max_jerk, control/crane_limits.py):
the scenario validation, ClosedLoop and the Gymnasium environment use the same numbers,
so a crane with other limits changes what a controller may command."""

import gymnasium as gym
import numpy as np
import pytest

import cranedyn.control  # noqa: F401  (registers the ids)
from cranedyn.control import SLEW_ENV_ID
from cranedyn.control.crane_limits import scenario_slew_limits
from cranedyn.control.drives import SLEW_LIMITS, DriveLimits
from cranedyn.control.loop import ClosedLoop, scenario_variant
from cranedyn.scenario import ScenarioError, builtin_scenario

RIGID = {"structure.model": "rigid", "rope.element_length": 8.0, "solver.dt": 0.05}
# a faster crane than the T8063 model and a slower one (still >= slew-90's law: 0.8 rpm,
# 0.008 rad/s^2, so the scenario stays valid)
FAST = {"structure.slew_max_speed": 0.1, "structure.slew_max_accel": 0.02,
        "structure.slew_max_jerk": 0.01}  # fmt: skip
SLOW = {"structure.slew_max_accel": 0.008, "structure.slew_max_jerk": 0.002}


def _rate_after(v_max, a_max, j_max, t):
    """Slew rate [rad/s] at t [s] of a full-speed command from rest: jerk j_max up to
    a_max, then a_max (t before the approach to v_max starts; closed form)."""
    t_j = a_max / j_max
    if t <= t_j:
        return 0.5 * j_max * t * t
    w = 0.5 * a_max * t_j + a_max * (t - t_j)
    assert w < v_max - 0.5 * a_max * t_j  # still accelerating at a_max
    return w


def test_default_crane_data_are_the_t8063_limits():
    lim = scenario_slew_limits(builtin_scenario("slew-90"))
    assert lim == SLEW_LIMITS  # the same numbers: the built-ins' behaviour is unchanged


@pytest.mark.parametrize("limits", [{}, FAST, SLOW], ids=["t8063", "fast", "slow"])
def test_closed_loop_commands_within_the_scenarios_slew_limits(limits):
    loop = ClosedLoop.from_scenario("slew-90", 0.2, "rigid", {**RIGID, **limits}, t_end=4.0)
    lim = loop.plant.slew_limits
    sc = scenario_variant("slew-90", {**RIGID, **limits})
    assert lim == scenario_slew_limits(sc) and loop.info.slew_limits == lim
    assert (lim.v_max, lim.a_max, lim.j_max) == (
        sc.structure.slew_max_speed,
        sc.structure.slew_max_accel,
        sc.structure.slew_max_jerk,
    )
    loop.reset()
    # a slew command far above any crane's speed: the drive holds it to the limits
    for _ in range(20):
        loop.step({"trolley_speed": 0.0, "hoist_speed": 0.0, "slew_speed": 1.0})
    w = loop.truth["slew_rate"]
    # exact piecewise law (SpeedDrive): round-off only; the three variants differ by
    # far more than that (0.0275, 0.06, 0.016 rad/s)
    assert w == pytest.approx(_rate_after(lim.v_max, lim.a_max, lim.j_max, 4.0), abs=1e-12)


def test_env_action_scale_follows_the_scenarios_slew_limits():
    out = {}
    for name, limits in (("t8063", {}), ("fast", FAST)):
        env = gym.make(SLEW_ENV_ID, model="rigid", overrides={**RIGID, **limits}, t_end=4.0)
        env.reset(seed=0)
        for _ in range(20):  # 0.2 s periods: full slew action for 4 s
            env.step(np.array([0.0, 0.0, 1.0], np.float32))
        u = env.unwrapped
        lim = u.loop.info.slew_limits
        assert lim == scenario_slew_limits(scenario_variant("slew-90", {**RIGID, **limits}))
        out[name] = u.loop.truth["slew_rate"]
        assert out[name] == pytest.approx(_rate_after(lim.v_max, lim.a_max, lim.j_max, 4.0))
    assert out["t8063"] == pytest.approx(0.0275, abs=1e-12)  # tests/control/test_env_slew.py
    assert out["fast"] == pytest.approx(0.06, abs=1e-12)


def test_explicit_slew_limits_still_override_the_scenarios():
    mine = DriveLimits(v_max=0.05, a_max=0.004, j_max=0.001)
    loop = ClosedLoop.from_scenario("slew-90", 0.2, "rigid", RIGID, slew_limits=mine)
    assert loop.plant.slew_limits == mine and loop.info.slew_limits == mine


def test_a_slew_law_over_the_scenarios_crane_limits_is_refused_naming_the_key():
    # slew-90 accelerates at 0.008 rad/s^2 at 0.8 rpm: a crane limited to 0.005 rad/s^2
    # and 0.5 rpm refuses it, naming the crane data key and its value
    with pytest.raises(ScenarioError) as err:
        scenario_variant(
            "slew-90",
            {"structure.slew_max_accel": 0.005, "structure.slew_max_speed": 0.05236},
        )
    msg = str(err.value)
    assert "exceeds the crane's limit structure.slew_max_accel; allowed: <= 0.005 rad/s^2" in msg
    assert "exceeds the crane's limit structure.slew_max_speed; allowed: <= 0.05236 rad/s" in msg
    with pytest.raises(ScenarioError, match=r"structure.slew_max_jerk"):
        scenario_variant("slew-90", {"structure.slew_max_jerk": 0.0})
