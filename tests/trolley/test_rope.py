"""The trolley driven through its rope (transmission "rope", system/trolley_drive.py
``TrolleyRope``, docs/trolley.md §9): the step Jacobian against central differences,
the drum-trolley oscillation against the closed form of the runs' parallel stiffness,
the energy balance with the motor's work and the runs' damping, and the example's runs
taut throughout."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import least_squares

from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.trolley_crane import TrolleyStepOperator, run
from cranedyn.system.trolley_drive import TrolleyDrive, trolley_speed_command
from cranedyn.system.winch import WinchDrive

from . import rig, rope_rig


def _trap(y, t):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def test_rope_tangent_against_central_differences():
    """Every block of the step Jacobian with the drum angle theta as a coordinate (the
    runs' Hessian with the stiffness' dependence on s_T, their damping, the drum's
    inertia and the motor's torque derivatives, the rolling resistance), at a random
    state with the brake engaged and the speed loop active. Central differences,
    relative step 1e-6: round-off ~ eps |R| / h = 2e-10 of the largest entry (the hoist
    rope's 1.9e7 N/m). Measured 5e-10 (x''), 2e-11 (x'), 2e-10 (x), the (s_T, theta)
    rows 6e-11 of their largest entry; bound 1e-8."""
    motor = WinchDrive(
        drum_radius=0.2, drum_inertia=1.0, motor_inertia=0.01, gear_ratio=10.0,
        rated_torque=500.0, base_speed=100.0, kp=300.0, ki=900.0, brake_torque=100.0,
        brake_slip_speed=0.05, command=trolley_speed_command((1.0, 2.0), (0.0, 0.6), 0.2),
    )  # fmt: skip
    m = rig.model(TrolleyDrive(motor, 0.02, 0.05, rope_rig.rope(damping=0.01)))
    state, sys_ = m.static_state()
    n, i = m.ndof, m.i_s
    rng = np.random.default_rng(1)
    x = state.q + 1e-3 * rng.standard_normal(n)
    v = 0.1 * rng.standard_normal(n)
    v[i] = 0.03  # on the rolling law's slope (v_eps = 0.05 m/s)
    qdd = rng.standard_normal(n)
    lam = state.lam + 10.0 * rng.standard_normal(3)
    op = TrolleyStepOperator(sys_, 0.7)  # brake engaged (the command is 0 before 1 s)
    assert motor.brake_engaged(0.7)

    def R(*args):
        return op.evaluate(*args, 1.0, False)[0]

    tan = op.evaluate(qdd, x, v, lam, 1.0, True)[3]
    assert tan.rope is not None and tan.rope.tension_in > 0 and tan.rope.tension_out > 0
    A00, A10, A01 = (op.jacobian_matrix(tan, gp, bp) for gp, bp in ((0, 0), (1, 0), (0, 1)))
    args0 = (qdd, x, v, lam)
    blocks = ((0, A00[:n, :n], 1e-6), (2, (A10 - A00)[:n, :n], 1e-6),
              (1, (A01 - A00)[:n, :n], 1e-6), (3, A00[:n, n:], 1e-3))  # fmt: skip
    for k, A, h0 in blocks:
        fd = np.zeros_like(A)
        for j in range(A.shape[1]):
            a = [np.array(u, float) for u in args0]
            b = [np.array(u, float) for u in args0]
            h = h0 * max(1.0, abs(a[k][j]))
            a[k][j] += h
            b[k][j] -= h
            fd[:, j] = ((R(*a) - R(*b)) / (2.0 * h))[:n]
        assert np.abs(fd - A).max() < 1e-8 * max(1.0, np.abs(A).max()), k
        rows = slice(i, i + 2)  # the trolley's and the drum's rows on their own
        assert np.abs(fd[rows] - A[rows]).max() < 1e-8 * max(1.0, np.abs(A[rows]).max()), k


def test_rope_forces_tension_only_and_energy_gradient():
    """V's gradient is the force (central differences of V, relative 1e-8), a run
    pulled slack carries zero (and the other all the load), both carry T0 at the
    reference."""
    ro = rope_rig.rope()
    f = ro.forces(10.0, 0.0, 0.0, 0.0, 10.0, 0.2)
    assert f.tension_in == pytest.approx(rope_rig.T0, rel=1e-14)
    assert f.tension_out == pytest.approx(rope_rig.T0, rel=1e-14)
    for s, th in ((10.3, 0.1), (10.0, 0.05), (10.0, -0.2)):
        f = ro.forces(s, th, 0.0, 0.0, 10.0, 0.2)
        for j, d in enumerate(((1e-6, 0.0), (0.0, 1e-6))):
            Vp = ro.forces(s + d[0], th + d[1], 0.0, 0.0, 10.0, 0.2).energy
            Vm = ro.forces(s - d[0], th - d[1], 0.0, 0.0, 10.0, 0.2).energy
            assert (Vp - Vm) / 2e-6 == pytest.approx(f.grad[j], rel=1e-6, abs=1e-6)
    slack = ro.forces(10.0, 0.2, 0.0, 0.0, 10.0, 0.2)  # drum pays out 4 cm of the in run
    assert slack.stretch_in < 0 and slack.tension_in == 0.0 and slack.tension_out > 0


def test_drum_trolley_oscillation_is_the_closed_form():
    """Motor torque held (k_p = k_i = 0), no brake, no rolling, no rope damping; the
    trolley and the drum pushed apart (zero momentum between them). The two runs act in
    parallel between the drum's rim (mass m_d = J / r^2 = 100 kg) and the trolley
    (m_T = 500 kg): k = EA / L_in + EA / L_out = 4.571e5 N/m (L_in = 10 m, L_out = 70 m),
    and the hook (1000 kg on the L = 10.006 m pendulum: k_p = m g / L) hangs from the
    trolley: the chain drum - k - trolley - k_p - hook has the closed form

        w^4 - w^2 (k/m_d + k/m_T + k_p/m_T + k_p/m_h) + k k_p (m_d + m_T + m_h)
              / (m_d m_T m_h) = 0,   the high root 74.068 rad/s (two-mass 74.066),

    seen by the trapezoidal rule at h = 1e-3 s as (2/h) atan(w h / 2) = 74.034 rad/s.
    Measured: the frequency of a least-squares fit of s_T - r theta over 1 s (12
    periods; a cubic for the pendulum's slow mode). What the closed form leaves out: the
    runs' geometric terms of k_i(s_T) (-2 T_i / L_i, T0 = 500 N: 2e-5 in w), the hoist
    rope's 0.25 kg. Measured -5.7e-5; bound 1.5e-4."""
    T0 = 500.0
    dr = rope_rig.drive((0.0, 1.0), (0.0, 0.0), 0.0, 0.0, T0_=T0)
    m = rig.model(dr)
    st, sys_ = m.static_state()
    i = m.i_s
    md = dr.motor.inertia / rig.R**2
    v0 = 0.01
    v = st.v.copy()
    v[0:i:6] = v0  # the trolley, the hoist rope (its x) and the hook at v0 ...
    v[i] = v0
    v[i + 1] = -v0 * rig.M_T / md / rig.R  # ... the drum's rim against the trolley
    h = 1e-3
    rec = run(m, 1.0, h, generalized_alpha(1.0), start=(replace(st, v=v), sys_))
    t, u = rec.t, rec.s - rig.R * rec.drum_angle
    assert min(rec.tension_in.min(), rec.tension_out.min()) > 100.0  # taut throughout

    def res(p):
        w = p[0]
        A = np.column_stack([np.cos(w * t), np.sin(w * t), t**0, t, t * t, t**3])
        c, *_ = np.linalg.lstsq(A, u, rcond=None)
        return A @ c - u

    L_in, L_out = rope_rig.rope().lengths(rig.S0)
    k = rope_rig.EA / L_in + rope_rig.EA / L_out
    mT, mh = rig.M_T, rig.M_HOOK
    kp = mh * rig.GRAV / rig.pendulum_length(rec)
    a = k / md + k / mT + kp / mT + kp / mh
    b = k * kp * (md + mT + mh) / (md * mT * mh)
    w = np.sqrt(0.5 * (a + np.sqrt(a * a - 4.0 * b)))
    w_h = 2.0 / h * np.arctan(w * h / 2.0)
    w0 = 2.0 / h * np.arctan(np.sqrt(k * (1 / md + 1 / mT)) * h / 2.0)
    fit = least_squares(res, [w0], xtol=1e-14, ftol=1e-15).x[0]
    assert abs(fit / w_h - 1.0) < 1.5e-4, (fit, w_h)


def test_energy_balance_with_the_motor_work_and_the_rope_damping():
    """dE = W_motor - W_brake - W_rolling - W_rope_damping + W_hoist over a run out and
    back with the brake holding at the end, c_rr = 0.02, the runs' damping beta = 2e-3
    s (~7 % of critical on the 74 rad/s drum-trolley mode), trapezoidal rule, h = 0.01
    s. E: rope, hook, trolley, drum kinetic, gravity and the runs' strain energy. Work:
    motor 3432 J (4516 J positive), rolling 1697 J, brake 2.9 J, the runs' damping
    0.28 J; runs 3.26-6.98 kN (in), 4.59-5.30 kN (out). Measured |dE - W| = 7.7e-6 of
    the positive motor work (1.2e-6 at h = 0.005 s: second order, the integrator's
    energy error and the trapezoidal metering of kinked powers, as the wheel's); bound
    3e-5."""
    times, speeds = (0.3, 1.8, 4.0, 5.5, 6.0, 7.5, 8.5, 10.0), (0, 1.0, 1.0, 0, 0, -0.8, -0.8, 0)
    dr = rope_rig.drive(times, speeds, 3000.0, 5000.0, rolling=0.02, damping=2e-3)
    dr = replace(dr, motor=replace(dr.motor, brake_torque=800.0, brake_slip_speed=0.05))
    rec = run(rig.model(dr), 12.0, 0.01, generalized_alpha(1.0))
    t = rec.t
    W_m = _trap(rec.motor_power, t)
    W_b = _trap(rec.brake_torque * rec.drum_speed, t)
    W_r = _trap(rec.rolling_power, t)
    W_d = _trap(rec.rope_damping_power, t)
    W_h = _trap(rec.hoist_power, t)
    W_pos = _trap(np.maximum(rec.motor_power, 0.0), t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_r > 100.0 and W_d > 0.0 and rec.brake.any() and W_pos > 1e3
    err = dE - (W_m - W_b - W_r - W_d + W_h)
    assert abs(err) < 3e-5 * W_pos, (err, W_pos, W_m, W_b, W_r, W_d)
    assert min(rec.tension_in.min(), rec.tension_out.min()) > 0.0
