"""A speed step of the winch against the motor-drum ODE solved on its own.

The plant: a hook mass m on a stiff, nearly massless rope of free length L = L0 - r phi
from a fixed sheave, driven by the drum (system/winch.py, (W1)-(W4)). Its independent
model is the 4-state ODE

    L = L0 - r phi,   T = EA (l - L) / L   (l = -z: the rope's stretched length)
    m z''   = T - m g
    J phi'' = tau(t, phi, phi') - tau_brake - r T

solved by scipy's DOP853 at rtol 1e-11, with the torque law written out again here.
cranedyn solves the ALE rope (4 elements, EA = 1e7 N, rope mass 0.01 kg against the
1000 kg hook: the rope's inertia and weight change T by ~1e-5 relative) with the drum
angle as a coordinate. The step (0 -> 2.5 rad/s in 0.05 s) clips the motor at its
torque limit and runs into the constant-power range (above 1.5 rad/s at the drum), so
the whole curve is on the path.

Tolerance: the difference is the time discretisation of generalized-alpha (rho_inf = 1,
the trapezoidal rule, second order) plus the modelling floor above. Measured, max over
the run of |omega - omega_ref| (peak omega 2.74 rad/s) and |T - T_ref| (peak T 29.6 kN):
h = 2e-3 s: 6.5e-4 rad/s, 31 N; h = 1e-3 s: 1.9e-4 rad/s, 8.5 N; h = 5e-4 s: 5.0e-5
rad/s, 2.1 N (ratios 3.4-4.0: second order, no floor visible). Bounds at h = 1e-3 s:
5e-4 rad/s and 25 N (~3x the measured), and the order check below (slow).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.rope import RemeshRule, RopeMesh
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run

EA, RHOA, L0, M_HOOK, R = 1e7, 1e-3, 10.0, 1000.0, 0.5
J_DRUM, J_MOTOR, G, TAU_R, W_BASE = 400.0, 1.0, 10.0, 2000.0, 15.0
KP, KI, BRAKE = 2e4, 2e4, 2e4
T_STEP, RISE, W_CMD, T_END = 0.2, 0.05, 2.5, 0.8
GRAV = 9.81


def _model(w_cmd=W_CMD, rule=None):
    sec = CableSection(EA=EA, EI=1.0, rhoA=RHOA)
    mesh = RopeMesh.initial(L0, RemeshRule(Ls=2.5), n_elements=4)
    w = WinchDrive(
        drum_radius=R,
        drum_inertia=J_DRUM,
        motor_inertia=J_MOTOR,
        gear_ratio=G,
        rated_torque=TAU_R,
        base_speed=W_BASE,
        kp=KP,
        ki=KI,
        brake_torque=BRAKE,
        command=SpeedCommand((T_STEP, T_STEP + RISE), (0.0, w_cmd)),
    )
    return WinchRope(mesh, sec, w, hook_mass=M_HOOK, rule=rule)


def _reference(tau0, t_out, w_cmd=W_CMD):
    """The ODE of the module docstring, in two pieces (braked, then driven)."""
    J = J_DRUM + G * G * J_MOTOR

    def lim(om):
        wm = abs(G * om)
        return G * TAU_R if wm <= W_BASE else G * TAU_R * W_BASE / wm

    def command(t):
        u = t - T_STEP
        if u <= 0:
            return 0.0, 0.0
        if u < RISE:
            return w_cmd * u / RISE, w_cmd * u * u / (2 * RISE)
        return w_cmd, w_cmd * RISE / 2 + w_cmd * (u - RISE)

    def rhs(t, y, driven, tau0, phi0):
        phi, om, z, zd = y
        L = L0 - R * phi
        T = EA * (-z - L) / L
        wc, th = command(t)
        tau = KP * (wc - om) + KI * (th - (phi - phi0)) + tau0
        tau = min(max(tau, -lim(om)), lim(om))
        tb = 0.0 if driven else BRAKE * np.tanh(om / 1e-3)
        return [om, (tau - tb - R * T) / J, zd, T / M_HOOK - GRAV]

    y0 = [0.0, 0.0, -(L0 + M_HOOK * GRAV * L0 / EA), 0.0]  # massless rope at rest
    kw = dict(rtol=1e-11, atol=1e-12, method="DOP853")
    a = solve_ivp(rhs, (0, T_STEP), y0, args=(False, tau0, 0.0), **kw)
    # the brake opens at T_STEP: the loop is reset to the angle there and takes the
    # load's torque r T over (system/winch.py, (W2))
    phi1, _, z1, _ = a.y[:, -1]
    L1 = L0 - R * phi1
    reset = (True, R * EA * (-z1 - L1) / L1, phi1)
    pieces = [T_STEP + RISE]  # the ramp's end: a kink of the command
    b = solve_ivp(rhs, (T_STEP, pieces[0]), a.y[:, -1], args=reset, dense_output=True, **kw)
    c = solve_ivp(rhs, (pieces[0], T_END), b.y[:, -1], args=reset, dense_output=True, **kw)
    y = np.where(
        t_out <= pieces[0],
        b.sol(np.clip(t_out, T_STEP, pieces[0])),
        c.sol(np.clip(t_out, pieces[0], T_END)),
    )
    L = L0 - R * y[0]
    return y[1], EA * (-y[2] - L) / L


def _errors(dt, w_cmd=W_CMD, rule=None):
    model = _model(w_cmd, rule)
    rec = run(model, T_END, dt, generalized_alpha(1.0), output_every=round(0.01 / dt))
    on = rec.t >= T_STEP
    w_ref, T_ref = _reference(rec.drum_torque[0], rec.t[on], w_cmd)
    return rec, np.abs(rec.omega[on] - w_ref).max(), np.abs(rec.tension[on] - T_ref).max()


def test_speed_step_against_the_motor_drum_ode():
    rec, ew, eT = _errors(1e-3)
    # the path covers the curve: clipped at 20 kN m, then in the constant-power range
    clipped = np.abs(rec.drum_torque) >= 0.999 * np.minimum(
        G * TAU_R, G * TAU_R * W_BASE / np.maximum(G * np.abs(rec.omega), 1e-9)
    )
    assert clipped.any() and (clipped & (G * rec.omega > W_BASE)).any()
    assert rec.brake[rec.t < T_STEP].all() and not rec.brake[rec.t > T_STEP].any()
    assert rec.omega.max() > W_CMD  # overshoot of the PI loop, as the ODE has it
    assert ew < 5e-4, ew
    assert eT < 25.0, eT
    # outputs in their stated units and relations
    np.testing.assert_allclose(rec.motor_torque * G, rec.drum_torque, rtol=1e-14)
    np.testing.assert_allclose(rec.motor_power, rec.drum_torque * rec.omega, rtol=1e-14)
    np.testing.assert_allclose(rec.motor_speed, G * rec.omega, rtol=1e-14)


@pytest.mark.slow  # a second run at 2h (~4 s more): the order of convergence to the ODE
def test_speed_step_converges_at_second_order():
    _, ew1, eT1 = _errors(1e-3)
    _, ew2, eT2 = _errors(2e-3)
    assert 2.8 < ew2 / ew1 < 4.5 and 2.8 < eT2 / eT1 < 4.5, (ew2 / ew1, eT2 / eT1)


def test_paying_out_through_remeshing_against_the_ode():
    """The step downwards (paying out at 2.5 rad/s = 1.25 m/s) with the crane's remesh
    rule at Ls = 0.5 m: the 2.5 m top element is split at once and again as rope is
    paid out (``rope.split_top``: exact, a cubic is the same cubic on two parts), and the
    response still follows the ODE to the bounds of the hoisting case (measured: the
    same 1.9e-4 rad/s and 9.0 N as without remeshing, to 1e-10 rad/s)."""
    rec, ew, eT = _errors(1e-3, -W_CMD, RemeshRule(Ls=0.5))
    assert rec.remeshes >= 5 and rec.n_elements[-1] > 4  # measured: 5 splits, 4 -> 9 elements
    assert rec.omega.min() < -W_CMD  # overshoot of the PI loop
    assert ew < 5e-4, ew
    assert eT < 25.0, eT


def test_two_falls_against_the_ode():
    """Two falls as the bundle (2 EA, 2 rhoA, the whole hook): the drum reels in r phi,
    each fall shortens by r phi / 2 (C1), the line tension is the bundle's force / 2. The
    ODE of two parallel falls of EA: L = L0 - r phi / 2, T = EA (l - L) / L per fall,
    m z'' = 2 T - m g, J phi'' = tau - tau_b - r T."""
    sec = CableSection(EA=2 * EA, EI=2.0, rhoA=2 * RHOA)
    mesh = RopeMesh.initial(L0, RemeshRule(Ls=2.5), n_elements=4)
    base = _model()
    model = WinchRope(mesh, sec, base.winch, hook_mass=M_HOOK, falls=2)
    rec = run(model, 0.6, 1e-3, generalized_alpha(1.0), output_every=10)
    J = J_DRUM + G * G * J_MOTOR

    def lim(om):
        wm = abs(G * om)
        return G * TAU_R if wm <= W_BASE else G * TAU_R * W_BASE / wm

    def rhs(t, y, tau0, phi0):
        phi, om, z, zd = y
        L = L0 - R * phi / 2
        T = EA * (-z - L) / L
        u = t - T_STEP
        wc = 0.0 if u <= 0 else W_CMD * min(u / RISE, 1.0)
        th = 0.0 if u <= 0 else (W_CMD * u * u / (2 * RISE) if u < RISE else W_CMD * (u - RISE / 2))
        tau = KP * (wc - om) + KI * (th - (phi - phi0)) + tau0
        tau = min(max(tau, -lim(om)), lim(om))
        tb = BRAKE * np.tanh(om / 1e-3) if u <= 0 else 0.0
        return [om, (tau - tb - R * T) / J, zd, 2 * T / M_HOOK - GRAV]

    y0 = [0.0, 0.0, -(L0 + M_HOOK * GRAV * L0 / (2 * EA)), 0.0]
    kw = dict(rtol=1e-11, atol=1e-12, method="DOP853")
    tau0 = R * M_HOOK * GRAV / 2
    a = solve_ivp(rhs, (0, T_STEP), y0, args=(tau0, 0.0), **kw)
    phi1, _, z1, _ = a.y[:, -1]
    L1 = L0 - R * phi1 / 2
    reset = (R * EA * (-z1 - L1) / L1, phi1)
    b = solve_ivp(rhs, (T_STEP, T_STEP + RISE), a.y[:, -1], args=reset, **kw)
    c = solve_ivp(rhs, (T_STEP + RISE, 0.6), b.y[:, -1], args=reset, dense_output=True, **kw)
    on = rec.t >= T_STEP + RISE
    y = c.sol(rec.t[on])
    L = L0 - R * y[0] / 2
    # the static tension per fall, m g / 2, and the response (bounds of the one-fall case)
    assert rec.tension[0] == pytest.approx(M_HOOK * GRAV / 2, rel=1e-4)
    assert np.abs(rec.omega[on] - y[1]).max() < 5e-4
    assert np.abs(rec.tension[on] - EA * (-y[2] - L) / L).max() < 25.0
