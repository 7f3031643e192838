"""The commanded drive (motion.speed_drive.CommandedDrive): a table of speed commands
through the drive's limits, against closed forms and a tightly solved ODE."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.control import drives as control_drives
from cranedyn.motion import PlannedLaw
from cranedyn.motion.profiles import JerkLimited, Trapezoidal
from cranedyn.motion.speed_drive import SETTLE_TRAVEL, CommandedDrive, DriveLimits, SpeedDrive

W = 0.8 * 2 * math.pi / 60  # [rad/s] the T8063's top slewing speed


def _samples(law, t):
    return np.array(law.sample(t))  # (3, n): x, v, a


def test_one_drive_for_the_closed_loop_and_the_scenario():
    # the closed loop's drive is this module's, not a copy
    assert control_drives.SpeedDrive is SpeedDrive
    assert control_drives.DriveLimits is DriveLimits
    assert isinstance(CommandedDrive(DriveLimits(), 0.0, [0.0], [0.5]), PlannedLaw)


@pytest.mark.parametrize("j_max", [0.004, 0.02, math.inf])
def test_speed_step_up_and_down_is_the_jerk_limited_trapezoid(j_max):
    # command W at t0 and 0 at t1: the drive ramps up (jerk +-j, acceleration a_max),
    # cruises and ramps down symmetrically, so it covers W (t1 - t0): the 7-phase
    # S-curve of that distance (Trapezoidal for j = inf), the same closed form
    lim = DriveLimits(v_max=W, a_max=0.01, j_max=j_max)
    t0, t1 = 1.5, 21.0
    law = CommandedDrive(lim, 0.3, [t0, t1], [W, 0.0])
    D = W * (t1 - t0)
    ref = (
        Trapezoidal(0.3, 0.3 + D, W, 0.01, t_start=t0)
        if math.isinf(j_max)
        else JerkLimited(0.3, 0.3 + D, W, 0.01, j_max, t_start=t0)
    )
    t = np.linspace(0.0, 45.0, 9001)
    # the two evaluate the same cubics from different phase origins: round-off only
    assert np.abs(_samples(law, t) - _samples(ref, t)).max() < 1e-12
    assert law.t_end == pytest.approx(ref.t_end, abs=1e-12)
    assert law.accel_phases == pytest.approx(ref.accel_phases, abs=1e-12)


def test_lag_step_response_is_the_exponential():
    # a step to V = W/2 with a_max tau = 0.05 >= V: never saturated,
    # v = V (1 - e^(-s/tau)), x = V (s - tau (1 - e^(-s/tau))), s = t - t0
    tau, t0, V = 5.0, 1.0, 0.5 * W
    law = CommandedDrive(DriveLimits(v_max=W, a_max=0.01, tau=tau), 0.0, [t0], [V])
    t = np.linspace(0.0, 40.0, 4001)
    s = np.maximum(t - t0, 0.0)
    e = np.exp(-s / tau)
    ref = np.array([V * (s - tau * (1 - e)), V * (1 - e), np.where(t >= t0, V / tau * e, 0.0)])
    # the same expressions but for the order of operations: round-off, ~1e-16 of x <= 1.6
    assert np.abs(_samples(law, t) - ref).max() < 1e-14
    assert law.t_end == math.inf  # it keeps turning at W


def test_saturated_lag_against_a_tightly_solved_ode():
    # dv/dt = clip((v_c(t) - v)/tau, -a_max, a_max), v_c stepping W -> -W/2 -> 0: the
    # drive's ramps and exponentials against RK45 at rtol 1e-11 (independent of the
    # drive's planning; the steps are integrated piecewise so that RK45 sees no jump)
    tau, A = 1.5, 0.01
    times, speeds = [1.0, 15.0, 32.0], [W, -0.5 * W, 0.0]
    law = CommandedDrive(DriveLimits(v_max=W, a_max=A, tau=tau), 0.2, times, speeds)
    y = np.array([0.2, 0.0])
    bounds = [*times, 60.0]
    for k, vc in enumerate(speeds):

        def rhs(_t, yy, vc=vc):
            return [yy[1], float(np.clip((vc - yy[1]) / tau, -A, A))]

        t_eval = np.linspace(bounds[k], bounds[k + 1], 400)
        sol = solve_ivp(rhs, (bounds[k], bounds[k + 1]), y, rtol=1e-11, atol=1e-13, t_eval=t_eval)
        x, v, _ = law.sample(sol.t)
        # RK45's error at rtol 1e-11 over the ~60 s: below 1e-9 rad and rad/s
        assert np.abs(x - sol.y[0]).max() < 1e-9 and np.abs(v - sol.y[1]).max() < 1e-9
        y = sol.y[:, -1]
    # the move ends when the travel still to come, |v| tau, is SETTLE_TRAVEL
    assert abs(law(law.t_end)[1]) * tau == pytest.approx(SETTLE_TRAVEL, rel=1e-9)
    # the saturated ramps have |a| = a_max exactly, the lag's time constant counts as
    # an acceleration phase (dt <= tau / 20)
    assert np.abs(law.sample(np.linspace(0, 60, 6001))[2]).max() == pytest.approx(A, rel=1e-12)
    assert tau in law.accel_phases


def test_call_equals_sample_and_holds_before_the_first_command():
    law = CommandedDrive(DriveLimits(v_max=W, a_max=0.01, j_max=0.004), 1.0, [3.0, 9.0], [W, 0.0])
    t = np.linspace(0.0, 25.0, 501)
    one = np.array([law(float(ti)) for ti in t]).T
    assert np.abs(one - _samples(law, t)).max() < 1e-14
    assert law(2.9) == (1.0, 0.0, 0.0) and law.t_start == 3.0
    assert set(law.breakpoints) >= {3.0, 9.0, law.t_end}


@pytest.mark.parametrize(
    "times, speeds, match",
    [([0.0, 0.0], [1.0, 0.0], "increase strictly"), ([0.0], [1.0, 2.0], "as many"),
     ([0.0], [math.nan], "finite")],
)  # fmt: skip
def test_bad_commands_are_refused(times, speeds, match):
    with pytest.raises(ValueError, match=match):
        CommandedDrive(DriveLimits(), 0.0, times, speeds)
