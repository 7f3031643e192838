"""The stepping loop: sensors (delay, seeded noise), commands, limits, periods, outputs."""

import json
import math

import numpy as np
import pytest

from cranedyn.control import (
    ClosedLoop,
    FunctionController,
    OpenLoop,
    PDSwayDamping,
    Sensor,
    SensorSuite,
)
from cranedyn.control.metrics import METRIC_KEYS

from ._cases import RIGID_TRACK


@pytest.fixture(scope="module")
def rigid_loop():
    return ClosedLoop.from_scenario(
        "paper-straight", period=0.1, model="rigid", overrides=RIGID_TRACK, t_end=20.0
    )


def test_sensor_delay_shifts_by_exactly_the_delay():
    s = SensorSuite({"sway_angle": Sensor(delay=0.3), "tension": Sensor()})
    s.reset(period=0.1, seed=0)
    truth = [{"sway_angle": float(k) ** 1.5, "tension": float(k)} for k in range(20)]
    out = [s.measure(tr) for tr in truth]
    for k in range(3, 20):  # 0.3 s = 3 periods: exactly the value 3 instants back
        assert out[k]["sway_angle"] == truth[k - 3]["sway_angle"]
        assert out[k]["tension"] == truth[k]["tension"]
    for k in range(3):  # until the FIFO is full: the oldest value available
        assert out[k]["sway_angle"] == truth[0]["sway_angle"]


def test_sensor_delay_in_the_loop(rigid_loop):
    loop = ClosedLoop(
        rigid_loop.plant,
        0.1,
        {"sway_angle": Sensor(delay=0.5), "trolley_position": Sensor()},
        t_end=10.0,
    )
    r = loop.run(OpenLoop())
    th, m = r["sway_angle"], r["meas_sway_angle"]
    assert np.abs(th).max() > 0.01  # the signal moves
    assert np.array_equal(m[5:], th[:-5])
    assert np.array_equal(r["meas_trolley_position"], r["trolley_position"])


def test_sensor_noise_is_seeded_and_has_its_std():
    s = SensorSuite({"sway_angle": Sensor(noise=0.01)})
    n = 4000

    def draw(seed):
        s.reset(0.1, seed)
        return np.array([s.measure({"sway_angle": 0.0})["sway_angle"] for _ in range(n)])

    a, b, c = draw(5), draw(5), draw(6)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    # sample std of n normal draws: relative standard error 1/sqrt(2n) = 1.1 %; 5 sigma
    assert np.std(a) == pytest.approx(0.01, rel=5 / math.sqrt(2 * n))
    assert abs(np.mean(a)) < 5 * 0.01 / math.sqrt(n)


def test_seeded_runs_are_bit_identical_with_noise():
    """Flexible rope (rigid track, coarse), PD sway damping fed by noisy, delayed sensors."""
    sensors = {
        "trolley_position": Sensor(noise=0.005),
        "trolley_speed": Sensor(noise=0.01),
        "rope_length": Sensor(noise=0.01),
        "sway_angle": Sensor(noise=0.002, delay=0.1),
        "sway_rate": Sensor(noise=0.002),
    }
    loop = ClosedLoop.from_scenario(
        "paper-straight", 0.1, "flexible", RIGID_TRACK, sensors, t_end=8.0
    )
    r1 = loop.run(PDSwayDamping(), seed=123)
    r2 = loop.run(PDSwayDamping(), seed=123)
    r3 = loop.run(PDSwayDamping(), seed=124)
    assert r1.series.keys() == r2.series.keys()
    for k in r1.series:
        assert np.array_equal(r1[k], r2[k]), k
    assert r1.summary == r2.summary
    assert not np.array_equal(r1["meas_sway_angle"], r3["meas_sway_angle"])
    # the noise reaches the plant through the feedback: the trajectories differ too
    assert not np.array_equal(r1["payload_x"], r3["payload_x"])


def test_control_period_independent_of_the_integrator_step():
    # period 0.13 s is not a multiple of dt = 0.05 s: the last step of each period is short
    loop = ClosedLoop.from_scenario("paper-straight", 0.13, "flexible", RIGID_TRACK, t_end=3.0)
    r = loop.run(lambda t, m: {"trolley_speed": 0.3})
    k = np.arange(len(r["t"]))
    assert np.allclose(r["t"], 0.13 * k, rtol=0, atol=1e-12)
    assert r["t"][-1] >= 3.0 - 1e-9
    # three integrator steps per period (0.05, 0.05, 0.03)
    assert r.summary["integrator_steps"] == 3 * (len(k) - 1)
    # the trolley ran the drive law exactly: ramp at 0.6 m/s^2 to 0.3 m/s (0.5 s), then 0.3 m/s
    t_end = r["t"][-1]
    assert r["trolley_position"][-1] == pytest.approx(14.0 + 0.075 + 0.3 * (t_end - 0.5), abs=1e-12)


def test_plain_callable_and_tuple_commands(rigid_loop):
    seen = []

    def ctrl(t, m):
        seen.append((t, m.trolley_position))
        return (0.2, 0.0)

    r = rigid_loop.run(ctrl)
    assert seen[0] == (0.0, 14.0)
    assert r.summary["controller"] == "ctrl"
    assert r["trolley_speed"][-1] == pytest.approx(0.2, abs=1e-12)
    with pytest.raises(ValueError):
        rigid_loop.run(FunctionController(lambda t, m: {"trolley_speed": 1, "trolley_accel": 1}))
    with pytest.raises(ValueError):
        rigid_loop.run(lambda t, m: {"trolly_speed": 1})


def test_open_loop_reproduces_the_scenario_speeds(rigid_loop):
    r = rigid_loop.run(OpenLoop())
    info = rigid_loop.info
    ref = np.array([info.trolley_ref(t)[:2] for t in r["t"]])
    # exact speeds at the control instants; positions to O(j T^3) per period:
    # j = 0.5 m/s^3, T = 0.1 s -> j T^3 / 12 ~ 4e-5 m per period of jerk, 3 s of jerk
    assert np.allclose(r["trolley_speed"], ref[:, 1], rtol=0, atol=1e-12)
    assert np.abs(r["trolley_position"] - ref[:, 0]).max() < 0.5 * 30 * 4.2e-5 + 1e-9


def test_limits_are_enforced_and_reported():
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", RIGID_TRACK, t_end=60.0)
    x_max = loop.info.trolley_limits.x_max
    lo = loop.info.hoist_limits.x_min
    # full speed out and reel in for 60 s: both commands would pass their limits
    r = loop.run(lambda t, m: {"trolley_speed": 5.0, "hoist_speed": -5.0})
    x_max_seen = r["trolley_position"].max()
    assert loop.info.x0 + 1.2 * 60 > x_max and lo > loop.info.L0 - 1.2 * 60
    assert r["trolley_position"][-1] == pytest.approx(x_max, abs=1e-9)
    assert r["rope_length"][-1] == pytest.approx(lo, abs=1e-9)
    assert x_max_seen <= x_max + 1e-9
    assert r["rope_length"].min() >= lo - 1e-9
    ev = {e["event"] for e in r.summary["limit_events"]}
    assert "trolley:stop_at_x_max" in ev or "trolley:hold_at_x_max" in ev
    assert "hoist:stop_at_x_min" in ev or "hoist:hold_at_x_min" in ev


def test_summary_json_has_every_metric(tmp_path, rigid_loop):
    r = rigid_loop.run(OpenLoop())
    out = r.write(tmp_path / "run")
    s = json.loads((out / "summary.json").read_text())
    for k in METRIC_KEYS:
        assert k in s
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "sway_angle" in header and "meas_sway_angle" in header
