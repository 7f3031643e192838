"""The driven trolley on the rigid track as the classic cart-pendulum (docs/trolley.md §5):
the rope's pull along the track pushes the trolley back (rig.py: the rig and its own ODE)."""

import numpy as np

from . import rig


def _trap(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


def test_free_cart_pendulum_frequency_is_the_closed_form():
    """A 0.1 m/s push, then the motor off (fault at 0.7 s, no brake, no rolling
    resistance): cart and hook swing at w = sqrt(g/L (1 + m/M)), M = m_T + J/R^2 = 600 kg,
    m = 1000 kg, L = 10.006 m (the stretched rope): 1.6169 rad/s, against 0.990 rad/s
    for a fixed trolley. Sway 6e-3 rad (nonlinear shift th^2/16 = 2.3e-6). The
    trapezoidal rule's period error is known, w_h = w (1 - (w h)^2/12) (8.7e-5 at h =
    0.02 s), and taken off. Measured after it: 1.1e-5 at h = 0.02 s and at 0.01 s (the
    same: the modelling floor of the elastic rope with its 0.25 kg, not the time step).
    Bound 5e-5."""
    h = 0.02
    dr = rig.drive((0.2, 0.7), (0.0, 0.1), 2000.0, 0.0, fault_time=0.7)
    rec = rig.simulate(dr, 0.7 + 4 * 3.8, h)
    L = rig.pendulum_length(rec)
    th = rig.sway(rec.hook_x, rec.hook_z, rec.s)
    sel = rec.t > 0.8
    t, y = rec.t[sel], th[sel]
    i = np.nonzero(np.sign(y[1:]) != np.sign(y[:-1]))[0]
    tz = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    assert tz.size >= 6
    w = np.pi * (tz.size - 1) / (tz[-1] - tz[0])
    w0 = np.sqrt(rig.GRAV / L * (1.0 + rig.M_HOOK / rig.cart_mass(dr)))
    w_h = w0 * (1.0 - (w0 * h) ** 2 / 12.0)
    assert abs(w / w_h - 1.0) < 5e-5, (w, w_h, w0)
    assert abs(w / np.sqrt(rig.GRAV / L) - 1.0) > 0.5  # the coupling is what is measured
    # the motor is off: the horizontal momentum of cart, drive and hook stays (it moves
    # only with the rope's own 0.25 kg and the hook's finite-difference velocity here)
    p = rig.cart_mass(dr) * rec.v + rig.M_HOOK * np.gradient(rec.hook_x, rec.t)
    assert np.ptp(p[sel][2:-2]) < 2e-3 * np.abs(p[sel]).max()


def test_driven_cart_pendulum_against_dop853():
    """The trolley run out 5.5 m at 1 m/s by the PI loop (k_p = 2000 N m s/rad, k_i =
    4000 N m/rad at the drum; 2 s ramps), with rolling resistance c_rr = 0.01 on the
    wheel load m_T g + T cos(th), 12 s: sway up to 0.089 rad. cranedyn (ALE rope, 5
    elements, trapezoidal rule, h = 0.01 s) against the ODE of rig.py (cart + hook on an
    elastic string, DOP853, rtol 1e-11). Measured: trolley 3.2e-6 m, speed 1.4e-4 m/s
    (4.0e-5 at h = 0.005 s: second order), sway 7.3e-6 rad, hook 7.3e-5 m (1.1e-5 rad,
    1.1e-4 m at h = 0.005 s: the floor of the rope's 0.25 kg and bending stiffness).
    Bounds 3e-5 m, 5e-4 m/s, 5e-5 rad, 3e-4 m (3-10x)."""
    times, speeds = (0.5, 2.5, 6.0, 8.0), (0.0, 1.0, 1.0, 0.0)
    kp, ki, crr = 2000.0, 4000.0, 0.01
    dr = rig.drive(times, speeds, kp, ki, rolling=crr)
    rec = rig.simulate(dr, 12.0, 0.01)
    Y = rig.reference(times, speeds, kp, ki, rec.t, rolling=crr)
    th = rig.sway(rec.hook_x, rec.hook_z, rec.s)
    assert np.abs(th).max() > 0.05 and rec.s.max() > 15.0 and rec.rolling_force.max() > 100
    assert np.abs(rec.s - Y[0]).max() < 3e-5
    assert np.abs(rec.v - Y[1]).max() < 5e-4
    assert np.abs(th - rig.sway(Y[2], Y[3], Y[0])).max() < 5e-5
    assert np.abs(rec.hook_x - Y[2]).max() < 3e-4


def test_speed_step_response_against_the_motor_cart_ode():
    """A speed command step 0 -> 2.5 m/s (ramped over 0.5 s; k_p = k_i = 1000 at the
    drum): the motor clips at its rated torque (600 N m at the drum: 3 kN on the
    trolley) and runs into the constant-power range above 2 m/s (motor base speed 100
    rad/s), the hook swinging behind (0.25 rad). Against rig.py's ODE (cart + elastic
    pendulum + the speed loop and torque curve written out again), the rope 100x lighter
    (rig.LIGHT). Measured: speed 1.6e-4 m/s, position 3.2e-5 m at h = 0.005 s; 5.0e-5,
    9.5e-6 at h = 0.0025 s (second order). Bounds 5e-4 m/s, 1e-4 m (3x). A sharper step
    (the torque jumping to its limit within one step) converges at first order only: the
    trapezoidal rule averages a jump of the force over the step it falls in."""
    times, speeds = (0.2, 0.7), (0.0, 2.5)
    kp, ki = 1000.0, 1000.0
    dr = rig.drive(times, speeds, kp, ki)
    rec = rig.simulate(dr, 3.0, 0.005, section=rig.LIGHT)
    Y = rig.reference(times, speeds, kp, ki, rec.t)
    lim = rig.GEAR * rig.TAU_R
    assert np.isclose(np.abs(rec.drum_torque).max(), lim)  # clipped
    assert rec.motor_speed.max() > 1.2 * rig.W_BASE  # into the constant-power range
    assert np.abs(rec.v - Y[1]).max() < 5e-4
    assert np.abs(rec.s - Y[0]).max() < 1e-4


def test_energy_balance_with_the_motor_work_and_the_rolling_loss():
    """dE = W_motor - W_brake - W_rolling + W_hoist - D over a run out and back with the
    brake holding at the end (brake 800 N m, slip 0.05 rad/s) and rolling resistance
    c_rr = 0.02 (v_eps = 0.05 m/s), trapezoidal rule (no numerical dissipation), h =
    0.01 s; E: rope, hook, trolley and drive kinetic, gravity and strain energy. Work:
    motor 3402 J (4480 J positive), rolling loss 1690 J, brake 3.0 J; the hook ends
    swinging (dE = 1709 J). Measured |dE - W| = 7.1e-6 of the positive motor work at
    h = 0.01 s, 1.2e-6 at h = 0.005 s (second order: the integrator's energy error on
    the nonlinear forces and the trapezoidal metering of kinked powers); bound 3e-5."""
    from dataclasses import replace

    times, speeds = (0.3, 1.8, 4.0, 5.5, 6.0, 7.5, 8.5, 10.0), (0, 1.0, 1.0, 0, 0, -0.8, -0.8, 0)
    dr = rig.drive(times, speeds, 3000.0, 5000.0, rolling=0.02)
    dr = replace(dr, motor=replace(dr.motor, brake_torque=800.0, brake_slip_speed=0.05))
    rec = rig.simulate(dr, 12.0, 0.01)
    t = rec.t
    W_m = _trap(rec.motor_power, t)
    W_b = _trap(rec.brake_torque * rec.v / rig.R, t)
    W_r = _trap(rec.rolling_power, t)
    W_h = _trap(rec.hoist_power, t)
    W_pos = _trap(np.maximum(rec.motor_power, 0.0), t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_r > 100.0 and rec.brake.any() and W_pos > 1e3
    err = dE - (W_m - W_b - W_r + W_h)
    assert abs(err) < 3e-5 * W_pos, (err, W_pos, W_m, W_b, W_r)
