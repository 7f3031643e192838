"""The winch drive law (system/winch.py): torque-speed curve, speed loop, brake, command.

References are the stated forms (W2)-(W4) of the module docstring, written out here
again, and central differences for the derivatives the coupled Newton iteration uses.
"""

import numpy as np
import pytest
from scipy.integrate import quad

from cranedyn.system.winch import SpeedCommand, WinchDrive, speed_command

CMD = SpeedCommand((1.0, 2.0, 4.0, 5.0, 6.0), (0.0, 2.0, 2.0, 0.0, 0.0))


def drive(**kw):
    base = dict(
        drum_radius=0.5,
        drum_inertia=400.0,
        motor_inertia=1.0,
        gear_ratio=10.0,
        rated_torque=2000.0,
        base_speed=15.0,
        kp=1e4,
        ki=2e4,
        brake_torque=3e4,
        command=CMD,
    )
    base.update(kw)
    return WinchDrive(**base)


def test_inertia_reflected_through_the_gear():
    assert drive().inertia == 400.0 + 10.0**2 * 1.0


def test_torque_speed_curve_is_constant_torque_then_constant_power():
    d = drive()
    # drum side: G tau_rated = 20 kN m up to the base speed 15/G = 1.5 rad/s
    for w in (0.0, 0.7, -1.5, 1.5):
        assert d.torque_limit(w)[0] == 20000.0
    for w in (1.6, 3.0, -4.0):
        lim = d.torque_limit(w)[0]
        # constant power: lim * |omega| = G tau_r * omega_base / G = 2000 * 15 W
        assert lim * abs(w) == pytest.approx(2000.0 * 15.0, rel=1e-14)


def test_torque_limit_derivative_matches_central_differences():
    d = drive()
    for w in (-3.0, 0.4, 2.2):
        h = 1e-6
        fd = (d.torque_limit(w + h)[0] - d.torque_limit(w - h)[0]) / (2 * h)
        # round-off of a 2e4 N m torque over 2e-6 rad/s: ~1e-5 absolute
        assert d.torque_limit(w)[1] == pytest.approx(fd, rel=1e-7, abs=1e-4)


def test_command_integral_is_exact():
    for t in (0.5, 1.0, 1.3, 2.0, 3.1, 4.5, 5.5, 7.0):
        w, theta, _ = CMD(t)
        ref = quad(lambda s: CMD(s)[0], 1.0, max(t, 1.0), points=[2.0, 4.0, 5.0], limit=200)[0]
        # piecewise-linear integrand: quad is exact to its own round-off
        assert theta == pytest.approx(ref, abs=1e-12)
        assert w == pytest.approx(float(np.interp(t, CMD.times, CMD.speeds)), abs=1e-14)


def test_brake_engages_only_where_the_command_is_zero():
    d = drive()
    engaged = [d.torques(t, 0.0, 0.01, 0.0, 0.0).brake for t in (0.5, 1.5, 3.0, 4.8, 5.5, 9.0)]
    assert engaged == [True, False, False, False, True, True]
    tq = d.torques(5.5, 0.0, 0.01, 0.0, 0.0)
    # regularised Coulomb (W4): tau_hold tanh(omega / omega_slip)
    assert tq.tau_brake == pytest.approx(3e4 * np.tanh(0.01 / 1e-3), rel=1e-14)


def test_fault_removes_the_motor_and_engages_the_brake():
    d = drive(fault_time=3.0)
    tq = d.torques(3.5, 0.1, 1.0, 0.0, 500.0)
    assert tq.brake and tq.tau == 0.0 and tq.tau_brake > 0
    assert not d.torques(2.9, 0.1, 1.0, 0.0, 500.0).brake


def test_speed_loop_and_its_derivatives():
    d = drive()
    t, phi, w = 1.5, 0.2, 0.8
    w_cmd, theta, _ = CMD(t)
    tq = d.torques(t, phi, w, 0.05, 4000.0)
    # unclipped: tau = kp (w_cmd - w) + ki (theta - (phi - phi0)) + tau0
    ref = 1e4 * (w_cmd - w) + 2e4 * (theta - 0.15) + 4000.0
    assert not tq.clipped and tq.tau == pytest.approx(ref, rel=1e-14)
    h = 1e-6
    for x0, name, deriv in ((phi, "phi", tq.dtau_dphi), (w, "omega", tq.dtau_domega)):
        args_p = (t, x0 + h, w) if name == "phi" else (t, phi, x0 + h)
        args_m = (t, x0 - h, w) if name == "phi" else (t, phi, x0 - h)
        fd = (d.torques(*args_p, 0.05, 4000.0).tau - d.torques(*args_m, 0.05, 4000.0).tau) / (2 * h)
        assert deriv == pytest.approx(fd, rel=1e-6)
    # the loop's commanded-angle reference (a reset at the brake, W2)
    tq3 = d.torques(t, phi, w, 0.05, 4000.0, theta0=0.1)
    assert tq3.tau == pytest.approx(ref - 2e4 * 0.1, rel=1e-14)
    # clipped by the curve at 2.5 rad/s (constant power: 20 kN m * 1.5 / 2.5)
    tq = d.torques(2.5, -5.0, 2.5, 0.0, 0.0)
    assert tq.clipped and tq.tau == pytest.approx(12000.0, rel=1e-14)
    fd = (
        d.torques(2.5, -5.0, 2.5 + h, 0.0, 0.0).tau - d.torques(2.5, -5.0, 2.5 - h, 0.0, 0.0).tau
    ) / (2 * h)
    assert tq.dtau_domega == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize(
    "key, value",
    [
        ("drum_radius", 0.0),
        ("drum_inertia", -1.0),
        ("gear_ratio", 0.5),
        ("rated_torque", float("nan")),
        ("base_speed", 0.0),
        ("kp", -1.0),
        ("brake_torque", -5.0),
        ("brake_slip_speed", 0.0),
    ],
)
def test_bad_data_names_the_field(key, value):
    with pytest.raises(ValueError, match=f"winch.{key}"):
        drive(**{key: value})


def test_bad_command_is_refused():
    with pytest.raises(ValueError, match="increase strictly"):
        speed_command([0.0, 0.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="same length"):
        speed_command([0.0, 1.0], [1.0])
