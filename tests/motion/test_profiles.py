"""Closed-form motion profiles: consistency of x, xd, xdd, limits, continuity."""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from cranedyn.motion import Constant, ConstantSpeed, JerkLimited, Trapezoidal


def _consistency(law, t0, t1, n=40001, tol_x=1e-6, tol_v=1e-6):
    """x from integrating xd, xd from integrating xdd (trapezoid, fine grid)."""
    t = np.linspace(t0, t1, n)
    x, xd, xdd = law.sample(t)
    x_int = x[0] + cumulative_trapezoid(xd, t, initial=0.0)
    v_int = xd[0] + cumulative_trapezoid(xdd, t, initial=0.0)
    assert np.max(np.abs(x_int - x)) < tol_x
    assert np.max(np.abs(v_int - xd)) < tol_v
    return t, x, xd, xdd


def _continuity(law, times, which=(0, 1, 2), eps=1e-9, tol=1e-6):
    for tb in times:
        a = law.sample(np.array([tb - eps]))
        b = law.sample(np.array([tb + eps]))
        for k in which:
            assert abs(a[k][0] - b[k][0]) < tol, (tb, k, a[k][0], b[k][0])


def test_constant():
    c = Constant(3.5)
    assert c(10.0) == (3.5, 0.0, 0.0)
    x, xd, xdd = c.sample(np.linspace(0, 1, 5))
    assert np.all(x == 3.5) and np.all(xd == 0) and np.all(xdd == 0)


@pytest.mark.parametrize(
    "start,end,v,a", [(0.0, 10.0, 1.0, 0.5), (5.0, -3.0, 2.0, 1.0), (0.0, 0.5, 1.0, 0.5)]
)
def test_trapezoidal_consistency_and_limits(start, end, v, a):
    law = Trapezoidal(start, end, v, a, t_start=1.0)
    # xdd jumps: the trapezoid rule errs by up to a*h/2 at each jump
    _t, _x, xd, xdd = _consistency(law, 0.0, law.t_end + 2.0, tol_v=1e-3)
    assert np.max(np.abs(xd)) <= v + 1e-12
    assert np.max(np.abs(xdd)) <= a + 1e-12
    assert law(0.5) == (start, 0.0, 0.0)
    assert law(law.t_end + 5) == (end, 0.0, 0.0)
    assert math.isclose(law.duration, law.t_end - 1.0)
    _continuity(law, law.breakpoints, which=(0, 1))


def test_trapezoidal_durations():
    law = Trapezoidal(0.0, 10.0, 1.0, 0.5)
    assert math.isclose(law.duration, 10.0 / 1.0 + 1.0 / 0.5)  # D/V + V/A
    tri = Trapezoidal(0.0, 0.5, 1.0, 0.5)  # v_max not reached
    assert math.isclose(tri.duration, 2 * math.sqrt(0.5 / 0.5))
    assert math.isclose(tri.v_peak, math.sqrt(0.5 * 0.5))


@pytest.mark.parametrize(
    "D,v,a,j",
    [
        (30.0, 1.0, 0.5, 0.5),  # full 7 phases
        (30.0, 1.0, 0.5, 0.2),  # a_max not reached (v*j < a^2)
        (1.0, 1.0, 0.5, 0.5),  # v_max not reached, a_max just reached (boundary)
        (5.0, 2.0, 0.5, 0.5),  # v_max not reached, a_max reached
        (0.2, 1.0, 0.5, 0.5),  # neither reached
        (-12.0, 2.0, 1.0, 3.0),  # moving backwards
    ],
)
def test_jerk_limited_consistency_limits_continuity(D, v, a, j):
    law = JerkLimited(10.0, 10.0 + D, v, a, j, t_start=0.5)
    t, _x, xd, xdd = _consistency(law, 0.0, law.t_end + 1.0)
    assert np.max(np.abs(xd)) <= v * (1 + 1e-12)
    assert np.max(np.abs(xdd)) <= a * (1 + 1e-12)
    jerk = np.diff(xdd) / np.diff(t)
    assert np.max(np.abs(jerk)) <= j * (1 + 1e-6)
    _continuity(law, law.breakpoints)
    x_end = law(law.t_end)
    assert abs(x_end[0] - (10.0 + D)) < 1e-12 and abs(x_end[1]) < 1e-9
    assert abs(x_end[2]) < 1e-9
    assert law(0.0) == (10.0, 0.0, 0.0)
    # the peak velocity is reached exactly when the distance allows it
    if abs(D) >= v * (2 * min(a / j, math.sqrt(v / j)) + max(v / a - a / j, 0)):
        assert math.isclose(np.max(np.abs(xd)), v, rel_tol=1e-9)


def test_jerk_limited_degenerate_case_phases():
    full = JerkLimited(0, 30, 1.0, 0.5, 0.5)
    assert full.Tj == pytest.approx(1.0) and full.Ta == pytest.approx(1.0)
    assert full.Tv == pytest.approx(27.0) and full.duration == pytest.approx(33.0)
    no_a = JerkLimited(0, 30, 1.0, 0.5, 0.2)
    assert no_a.Ta == 0.0 and no_a.a_peak < 0.5
    short = JerkLimited(0, 0.2, 1.0, 0.5, 0.5)
    assert short.Tv == 0.0 and short.Ta == 0.0 and short.v_peak < 1.0


def test_jerk_limited_tends_to_trapezoidal():
    trap = Trapezoidal(0.0, 10.0, 1.0, 0.5)
    t = np.linspace(0.0, trap.t_end + 1, 2001)
    xt, vt, _ = trap.sample(t)
    errs = []
    for j in (1.0, 10.0, 100.0, 1000.0):
        xj, vj, _ = JerkLimited(0.0, 10.0, 1.0, 0.5, j).sample(t)
        errs.append(max(np.max(np.abs(xj - xt)), np.max(np.abs(vj - vt))))
    assert all(e2 < e1 for e1, e2 in itertools.pairwise(errs))
    assert errs[-1] < 1e-3
    jl = JerkLimited(0.0, 10.0, 1.0, 0.5, 1e6)
    assert jl.duration == pytest.approx(trap.duration, rel=1e-5)


def test_constant_speed_ramp():
    law = ConstantSpeed(14.0, 1.0, t_start=1.0, ramp=2.0)
    assert math.isinf(law.t_end)
    _t, _x, _xd, xdd = _consistency(law, 0.0, 20.0)
    assert law(0.0) == (14.0, 0.0, 0.0)
    assert xdd[0] == 0.0  # no infinite start acceleration
    assert np.max(np.abs(xdd)) == pytest.approx(1.0, rel=1e-3)  # 2 V / ramp
    x10, v10, a10 = law(10.0)
    assert v10 == pytest.approx(1.0) and a10 == 0.0
    assert x10 == pytest.approx(14.0 + 1.0 + (10.0 - 3.0))  # ramp covers V T/2
    _continuity(law, law.breakpoints)


def test_constant_speed_with_distance_stops():
    law = ConstantSpeed(14.0, -1.0, t_start=0.0, ramp=2.0, distance=10.0)
    _consistency(law, 0.0, law.t_end + 2)
    assert law.t_end == pytest.approx(12.0)
    assert law(20.0) == pytest.approx((4.0, 0.0, 0.0))
    _continuity(law, law.breakpoints)
    with pytest.raises(ValueError, match="shorter than the two ramps"):
        ConstantSpeed(0.0, 1.0, ramp=4.0, distance=2.0)


@pytest.mark.parametrize("bad", [dict(v_max=0.0), dict(a_max=-1.0), dict(v_max=math.nan)])
def test_invalid_parameters(bad):
    kw = dict(start=0.0, end=1.0, v_max=1.0, a_max=1.0)
    kw.update(bad)
    with pytest.raises(ValueError, match="must be a finite number > 0"):
        Trapezoidal(**kw)
    with pytest.raises(ValueError):
        JerkLimited(**kw, j_max=1.0)


def test_scalar_call_matches_sample():
    law = JerkLimited(0, 5, 1, 1, 2)
    t = np.array([0.3, 1.7, 4.2])
    x, xd, xdd = law.sample(t)
    for i, ti in enumerate(t):
        assert law(ti) == pytest.approx((x[i], xd[i], xdd[i]))
        assert all(isinstance(v, float) for v in law(ti))
