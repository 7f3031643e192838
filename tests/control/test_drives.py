"""Speed drives: acceleration limit, lag, speed clip and position limits (exact laws)."""

import itertools
import math

import numpy as np
import pytest

from cranedyn.control.drives import DriveLimits, SpeedDrive, speed_variation


def _dense(drive, t0, t1, n=2001):
    t = np.linspace(t0, t1, n)
    return t, *drive.sample(t)


def test_speed_step_ramps_at_the_acceleration_limit():
    lim = DriveLimits(v_max=1.0, a_max=0.5)
    d = SpeedDrive(lim, x0=10.0)
    for k in range(40):  # a 0.8 m/s command held for 4 s in 0.1 s periods
        d.command(0.1 * k, 0.1 * (k + 1), speed=0.8)
    t, _x, v, a = _dense(d, 0.0, 4.0)
    # the ramp takes v/a_max = 1.6 s at exactly a_max, then constant speed
    assert np.all(np.abs(a) <= lim.a_max * (1 + 1e-12))
    ramp = t < 1.6 - 1e-9
    assert np.allclose(a[ramp], 0.5, rtol=0, atol=1e-12)
    assert np.allclose(v[t > 1.6 + 1e-9], 0.8, rtol=0, atol=1e-12)
    # x(4) = x0 + v^2/(2a) + v (4 - 1.6): closed form of the ramp + cruise
    assert d(4.0)[0] == pytest.approx(10.0 + 0.64 + 0.8 * 2.4, abs=1e-12)
    # effort = total speed variation
    assert speed_variation(d, 0.0, 4.0) == pytest.approx(0.8, abs=1e-12)


def test_speed_and_acceleration_commands_are_clipped():
    lim = DriveLimits(v_max=1.0, a_max=0.5)
    d = SpeedDrive(lim, x0=0.0)
    d.command(0.0, 5.0, speed=3.0)  # speed clipped at v_max
    assert d(5.0)[1] == pytest.approx(1.0, abs=1e-12)
    d2 = SpeedDrive(lim, x0=0.0)
    d2.command(0.0, 1.0, accel=2.0)  # acceleration clipped at a_max
    assert d2(0.5)[2] == pytest.approx(0.5, abs=1e-15)
    d2.command(1.0, 4.0, accel=0.5)  # runs into v_max at t = 2 s, then holds it
    assert d2(3.0)[1:] == pytest.approx((1.0, 0.0), abs=1e-12)


def test_first_order_lag_is_the_exact_exponential():
    lim = DriveLimits(v_max=2.0, a_max=1.0, tau=0.5)
    d = SpeedDrive(lim, x0=0.0)
    d.command(0.0, 6.0, speed=1.5)
    # saturated while |v_c - v| > a_max tau = 0.5: up to v = 1.0 at t = 1.0 s,
    # then v = 1.5 - 0.5 exp(-(t - 1)/0.5), whose slope at t = 1 s is a_max (continuous)
    t, _x, v, a = _dense(d, 0.0, 6.0, 6001)
    assert np.all(np.abs(a) <= lim.a_max * (1 + 1e-12))
    late = t > 1.0
    assert np.allclose(v[late], 1.5 - 0.5 * np.exp(-(t[late] - 1.0) / 0.5), atol=1e-12, rtol=0)
    assert np.allclose(v[~late], t[~late], atol=1e-12, rtol=0)
    # position: 0.5 + 1.5 (t - 1) - 0.25 (1 - exp(-(t - 1)/0.5))
    assert d(6.0)[0] == pytest.approx(0.5 + 1.5 * 5 - 0.25 * (1 - math.exp(-10)), abs=1e-12)


def test_position_limit_brakes_and_stops_exactly_at_the_limit():
    lim = DriveLimits(v_max=1.0, a_max=0.5, x_min=0.0, x_max=20.0)
    d = SpeedDrive(lim, x0=15.0, name="trolley")
    T = 0.1
    for k in range(200):  # keep commanding full speed outward for 20 s
        d.command(k * T, (k + 1) * T, speed=1.0)
    _t, x, _v, a = _dense(d, 0.0, 20.0, 20001)
    assert x.max() <= 20.0 + 1e-12
    assert d(20.0)[0] == pytest.approx(20.0, abs=1e-9)
    assert d(20.0)[1] == 0.0
    assert np.all(np.abs(a) <= lim.a_max * (1 + 1e-12))
    kinds = [e[1] for e in d.events]
    assert "brake_to_x_max" in kinds and "stop_at_x_max" in kinds
    assert d.at_limit
    # braking starts where x + v^2/(2a) = x_max: x = 19 m at v = 1 m/s
    tb = next(e for e in d.events if e[1] == "brake_to_x_max")
    assert tb[2] == pytest.approx(19.0, abs=1e-9)
    # commanded away from the limit it moves again
    d.command(20.0, 21.0, speed=-0.5)
    assert d(21.0)[1] < 0 and not d.at_limit


def test_commands_must_follow_on():
    d = SpeedDrive(DriveLimits(), x0=0.0)
    d.command(0.0, 0.1, speed=0.1)
    with pytest.raises(ValueError):
        d.command(0.2, 0.3, speed=0.1)
    with pytest.raises(ValueError):
        d.command(0.1, 0.2, speed=math.nan)
    with pytest.raises(ValueError):
        DriveLimits(v_max=-1.0)


def test_jerk_limited_speed_drive():
    """A jerk limit (the slew drive's 0.004 rad/s^3): from rest to v_max in the
    closed-form time a_max/j_max + v_max/a_max, the acceleration continuous at every
    breakpoint (1e-12) and |jerk| <= j_max; a reversal mid-ramp stays jerk-limited and
    ends exactly at the new speed; the position is the speed's integral (Simpson on a
    fine grid, 1e-9)."""
    import math

    import numpy as np

    from cranedyn.control.drives import DriveLimits, SpeedDrive

    lim = DriveLimits(v_max=0.08, a_max=0.01, j_max=0.004)
    d = SpeedDrive(lim, 0.0, name="slew")
    T = 0.1
    for k in range(150):  # 15 s of full speed
        d.command(k * T, (k + 1) * T, speed=1.0)
    t_reach = lim.a_max / lim.j_max + lim.v_max / lim.a_max
    assert d(t_reach + 1e-9)[1] == pytest.approx(0.08, abs=1e-12)
    assert d(t_reach - 0.1)[1] == pytest.approx(0.08 - 0.5 * lim.j_max * 0.1**2, abs=1e-12)
    for k in range(150, 300):  # then back to -0.02 rad/s: 12.5 s more
        d.command(k * T, (k + 1) * T, speed=-0.02)
    assert d(15.0 + 12.5 + 1e-9)[1] == pytest.approx(-0.02, abs=1e-12)
    assert d(15.0 + 12.4)[1] > -0.02 + 1e-6
    segs = d.segments
    for s0, s1 in itertools.pairwise(segs):
        assert abs(s0.eval(s1.t0)[2] - s1.eval(s1.t0)[2]) < 1e-12
        assert abs(s0.eval(s1.t0)[1] - s1.eval(s1.t0)[1]) < 1e-12
        assert abs(s0.eval(s1.t0)[0] - s1.eval(s1.t0)[0]) < 1e-12
    assert all(abs(s.j) <= lim.j_max * (1 + 1e-12) for s in segs)
    assert max(abs(d(t)[2]) for t in np.linspace(0, 30, 3001)) <= lim.a_max + 1e-12
    from scipy.integrate import simpson

    ts = np.linspace(0.0, 30.0, 300001)
    v = d.sample(ts)[1]
    assert d(30.0)[0] == pytest.approx(simpson(v, x=ts), abs=1e-9)
    with pytest.raises(ValueError, match="jerk limit"):
        DriveLimits(tau=0.5, j_max=1.0)
    assert math.isinf(DriveLimits().j_max)
