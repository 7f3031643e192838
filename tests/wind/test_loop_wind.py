"""ClosedLoop with wind settings and a wind seed (issue 16)."""

import pytest

from cranedyn.control import ClosedLoop

RIGID = {
    "structure.model": "rigid",
    "rope.element_length": 5.0,
    "solver.dt": 0.1,
    "output.every": 0.1,
}


def _hold(t, meas):
    return {"trolley_speed": 0.0}


# slow (~30 s: builds, validates and runs a windy crane): make test-all runs it
@pytest.mark.slow
def test_closed_loop_takes_wind_and_seed():
    loop = ClosedLoop.from_scenario(
        "paper-straight",
        0.5,
        "flexible",
        RIGID,
        t_end=3.0,
        wind={
            "speed": 12.0,
            "direction": 90.0,
            "reference_height": 68.0,
            "CdA": 4.0,
            "turbulence": 0.1,
            "sample_dt": 0.5,
            "grid_dz": 10.0,
        },
        wind_seed=4,
    )
    sc = loop.plant.setup.scenario
    assert sc.wind is not None and sc.wind.seed == 4 and sc.wind.speed == 12.0
    res = loop.run(_hold)
    assert res.status == "completed", res.failure
    # the static start is the equilibrium in the wind at t = 0: the hook hangs downwind
    # (+y), by about the drag over the weight times the rope length (60 m, 30 kN hook,
    # ~0.5 kN of drag: ~1 m)
    plant = loop.plant
    y = plant.model.split(plant.state.q)[1].reshape(-1, 6)[-1, 1]  # the hook's y [m]
    assert 0.3 < y < 3.0
    with pytest.raises(Exception, match=r"wind\.speed"):
        ClosedLoop.from_scenario("paper-straight", 0.5, "flexible", RIGID, wind={"speed": -1.0})


# slow (~40 s: two flexible runs, one in a turbulent wind): make test-all runs it
@pytest.mark.slow
def test_compare_has_a_windy_plant(tmp_path):
    from cranedyn.control.compare import BASELINES, compare

    wind = {"speed": 12.0, "reference_height": 68.0, "direction": 90.0, "CdA": 4.0}
    res = compare(
        "paper-straight",
        {"open-loop": BASELINES["open-loop"]},
        tmp_path,
        models=("flexible", "windy"),
        overrides=RIGID,
        plots=False,
        t_end=3.0,
        wind=wind,
    )
    assert res["windy"]["open-loop"].status == "completed"
    assert res["windy"]["open-loop"].summary["plant"] == "windy"
    table = (tmp_path / "comparison.md").read_text()
    assert "windy" in table and "flexible" in table


# slow (~60 s: two builds of a windy crane, one episode step each): make test-all runs it
@pytest.mark.slow
def test_env_takes_wind_and_randomises_its_seed():
    from cranedyn.control.env import TowerCraneEnv

    wind = {
        "speed": 10.0,
        "reference_height": 68.0,
        "turbulence": 0.1,
        "sample_dt": 0.5,
        "grid_dz": 10.0,
    }
    env = TowerCraneEnv("paper-straight", overrides=RIGID, t_end=2.0, wind=wind, wind_seed=1)
    assert env.loop.plant.setup.scenario.wind.seed == 1
    obs, _ = env.reset(seed=0, options={"wind_seed": 9})
    assert env.loop.plant.setup.scenario.wind.seed == 9
    obs, _, terminated, _, _ = env.step(env.action_space.sample() * 0)
    assert obs.shape == env.observation_space.shape and not terminated
