"""Sheave friction in the winch's dynamics: n falls over sheaves of efficiency eta.

The drum feels the line pull T_w = rho_w(u) N (N: the bundle's top force, u = (r/n)
omega the falls' shortening rate), rho_w the last segment of the regularised sheave chain
(system/reeving.SheaveFriction, docs/winch.md "Sheave friction"):

* closed forms: steady hoisting T_w = W / sum_{i=1}^n eta^i, lowering W / sum eta^-i,
  at rest W / n; the falls T_k = eta^(n-k) T_n (hoisting);
* the tangent of the drum row in omega by central differences (the friction term is
  the only new block);
* a speed step, hoisting then reversing to lowering through zero rope speed, against the
  motor-drum-hook ODE with n falls and the friction law written out again here;
* the energy balance with the motor's work and the sheaves' loss;
* eta = 1: the frictionless numbers to the bit.
"""

import itertools

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.reeving import SheaveFriction
from cranedyn.system.rope import RemeshRule, RopeMesh
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run

EA, RHOA, L0, M_HOOK, R, N_FALLS = 1e7, 1e-3, 10.0, 1000.0, 0.5, 4
J_DRUM, J_MOTOR, G, TAU_R, W_BASE = 400.0, 1.0, 10.0, 2000.0, 15.0
KP, KI, BRAKE = 2e4, 2e4, 2e4
ETA, W_SLIP = 0.9, 0.02  # a lossy reeving (29 % more line pull), a slip speed the step resolves
T_STEP, RISE, W_CMD = 0.2, 0.05, 1.0  # drum speed [rad/s]: u = r w / n = 0.125 m/s
T_REV, T_REV_END, T_END = 0.5, 0.6, 0.9  # reversal to -W_CMD between T_REV and T_REV_END
GRAV = 9.81
KNOTS = (T_STEP, T_STEP + RISE, T_REV, T_REV_END)


def _command():
    return SpeedCommand(KNOTS, (0.0, W_CMD, W_CMD, -W_CMD))


def _model(eta=ETA, n=N_FALLS, rhoA=RHOA, command=None, fault=None, brake_slip=1e-3):
    sec = CableSection(EA=n * EA, EI=float(n), rhoA=n * rhoA)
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
        brake_slip_speed=brake_slip,
        fault_time=fault,
        command=command or _command(),
    )
    fr = None if eta is None else SheaveFriction(eta, W_SLIP)
    return WinchRope(mesh, sec, w, hook_mass=M_HOOK, falls=n, friction=fr)


def _line_ratio_reference(u, n=N_FALLS, eta=ETA):
    """rho_w written out again: the rope from the dead end over n sheaves (after fall k
    at the speed k u), each multiplying the tension by eta^(-tanh(w / w_s))."""
    P = [1.0]
    for k in range(1, n + 1):
        P.append(P[-1] * eta ** (-np.tanh(k * u / W_SLIP)))
    return P[n] / sum(P[:n])


def test_line_pull_closed_forms_hoisting_lowering_at_rest():
    m = _model()
    fast = 1.0 / R * N_FALLS  # u = 1 m/s = 50 w_s: tanh = 1 to 1e-43
    s = sum(ETA**i for i in range(1, N_FALLS + 1))
    s_low = sum(ETA ** (-i) for i in range(1, N_FALLS + 1))
    # closed forms of the textbook's reeving (FEM 1.001): the winch's pull while hoisting
    # W / sum eta^i, while lowering W / sum eta^-i; round-off 1e-15
    assert m.line_ratio(fast)[0] == pytest.approx(1.0 / s, rel=1e-14)
    assert m.line_ratio(-fast)[0] == pytest.approx(1.0 / s_low, rel=1e-14)
    assert m.line_ratio(0.0)[0] == 1.0 / N_FALLS
    assert m.line_ratio(fast)[0] > 1.0 / N_FALLS > m.line_ratio(-fast)[0]
    # the sheaves' loss from the tension steps equals r omega (T_w - N/n) and is >= 0
    for om in (fast, -fast, 0.3, -0.05, 0.0):
        N = 1e4
        P = m.friction_power(N, om)
        assert P >= 0.0
        expected = R * om * (m.line_ratio(om)[0] * N - N / N_FALLS)
        assert abs(P - expected) <= 1e-9 * N


def test_line_ratio_tangent_by_central_differences():
    m = _model()
    for om in (0.01, 0.16, -0.3, 1.0):  # u = 1.25e-3 .. 0.125 m/s: inside and past w_s
        u = R * om / N_FALLS
        assert m.line_ratio(om)[0] == pytest.approx(_line_ratio_reference(u), rel=1e-14)
        h = 1e-6
        fd = (m.line_ratio(om + h)[0] - m.line_ratio(om - h)[0]) / (2 * h)
        # central difference: O(h^2 rho''') ~ 1e-10 relative; round-off eps rho / h
        # ~ 3e-11 s/rad (rho ~ 0.3), so 1e-9 absolute where the derivative saturates
        assert m.line_ratio(om)[1] == pytest.approx(fd, rel=1e-7, abs=1e-9)


def test_step_jacobian_with_friction_matches_central_differences():
    """The whole step Jacobian (as tests/winch/test_tangent.py) at a moving state where
    the rope runs at about the slip speed, so that d rho_w / d omega is large."""
    m = _model()
    st, sys_ = m.static_state()
    op = sys_.step_operator(0.3)
    rng = np.random.default_rng(4)
    n = m.ndof
    x0 = st.q + 1e-3 * rng.standard_normal(n)
    x0[-1] = 0.1
    v0 = 0.1 * rng.standard_normal(n)
    v0[-1] = 0.15  # u = 0.019 m/s ~ w_s
    qdd0 = rng.standard_normal(n)
    lam0 = st.lam + 10 * rng.standard_normal(3)
    bp, gp = 0.7, 1.3

    def R_(d):
        x, v = x0 + bp * d[:n], v0 + gp * d[:n]
        return op.evaluate(qdd0 + d[:n], x, v, lam0 + d[n:], bp, False)[0]

    tan = op.evaluate(qdd0, x0, v0, lam0, bp, True)[3]
    # the friction block is there [N s/rad]: N d rho_w/d omega, ~ 470 here
    assert abs(tan.dT_domega) > 100.0
    A = op.jacobian_matrix(tan, gp, bp)
    Afd = np.zeros_like(A)
    for j in range(n + 3):
        e = np.zeros(n + 3)
        e[j] = 1e-6 if j < n else 1e-2
        Afd[:, j] = (R_(e) - R_(-e)) / (2 * e[j])
    # bounds of tests/winch/test_tangent.py (central differences, 1e-6 steps)
    np.testing.assert_allclose(A, Afd, rtol=0, atol=1e-7 * np.abs(Afd).max())
    r = Afd[n - 1]
    np.testing.assert_allclose(A[n - 1], r, rtol=0, atol=1e-6 * np.abs(r).max())


def _reference(tau0, t_out):
    """The motor-drum-hook ODE with n falls over the lossy sheaves: L = L0 - r phi / n,
    N = n EA (l - L) / L (n falls of EA, l = -z), m z'' = N - m g,
    J phi'' = tau - tau_b - r rho_w(r phi' / n) N; massless rope. Returns (omega, T_w)."""
    J = J_DRUM + G * G * J_MOTOR
    n = N_FALLS
    t_k = np.array(KNOTS)
    w_k = np.array([0.0, W_CMD, W_CMD, -W_CMD])

    def lim(om):
        wm = abs(G * om)
        return G * TAU_R if wm <= W_BASE else G * TAU_R * W_BASE / wm

    def command(t):
        if t <= t_k[0]:
            return 0.0, 0.0
        ts = np.concatenate([t_k[t_k < t], [t]])
        ws = np.interp(ts, t_k, w_k)
        return float(ws[-1]), float(np.sum(np.diff(ts) * 0.5 * (ws[1:] + ws[:-1])))

    def rhs(t, y, driven, tau0, phi0):
        phi, om, z, zd = y
        L = L0 - R * phi / n
        N = n * EA * (-z - L) / L
        wc, th = command(t)
        tau = KP * (wc - om) + KI * (th - (phi - phi0)) + tau0
        tau = min(max(tau, -lim(om)), lim(om))
        tb = 0.0 if driven else BRAKE * np.tanh(om / 1e-3)
        Tw = _line_ratio_reference(R * om / n) * N
        return [om, (tau - tb - R * Tw) / J, zd, N / M_HOOK - GRAV]

    y0 = [0.0, 0.0, -(L0 + M_HOOK * GRAV * L0 / (n * EA)), 0.0]
    kw = dict(rtol=1e-11, atol=1e-12, method="DOP853")
    a = solve_ivp(rhs, (0, T_STEP), y0, args=(False, tau0, 0.0), **kw)
    phi1, om1, z1, _ = a.y[:, -1]
    L1 = L0 - R * phi1 / n
    # the loop's reset at the brake's release: the load's torque r T_w there (W2)
    reset = (True, R * _line_ratio_reference(R * om1 / n) * n * EA * (-z1 - L1) / L1, phi1)
    edges = [T_STEP, *KNOTS[1:], T_END]  # the command's kinks
    sols, y = [], a.y[:, -1]
    for t0, t1 in itertools.pairwise(edges):
        s = solve_ivp(rhs, (t0, t1), y, args=reset, dense_output=True, **kw)
        sols.append((t0, t1, s.sol))
        y = s.y[:, -1]
    Y = np.empty((4, t_out.size))
    for t0, t1, sol in sols:
        on = (t_out >= t0) & (t_out <= t1)
        Y[:, on] = sol(t_out[on])
    L = L0 - R * Y[0] / n
    N = n * EA * (-Y[2] - L) / L
    Tw = np.array([_line_ratio_reference(R * om / n) for om in Y[1]]) * N
    return Y[1], Tw


# slow: 900 steps (~12 s); the quick sibling with friction in the drum's dynamics is
# tests/winch/test_reeved_winch.py::test_reeved_speed_step_against_the_motor_drum_hook_ode
@pytest.mark.slow
def test_speed_step_and_reversal_with_friction_against_the_ode():
    """Hoist at 1 rad/s, then reverse to lowering (the rope's speed crosses zero, through
    the regularised friction law). Tolerance: the bounds of the frictionless step test
    (tests/winch/test_step_response.py: 5e-4 rad/s and 25 N at h = 1e-3 s, 3x its
    measured second-order discretisation error); here the line tension is ~3 kN, not 30.
    Measured: 8.0e-5 rad/s, 4.8 N at h = 1e-3 s; 3.2e-4 rad/s, 18.7 N at 2e-3 s (ratio
    3.9: second order, no floor); bounds 2.5e-4 rad/s and 15 N (3x)."""
    model = _model()
    rec = run(model, T_END, 1e-3, generalized_alpha(1.0), output_every=10)
    on = rec.t >= T_STEP
    w_ref, T_ref = _reference(rec.drum_torque[0], rec.t[on])
    ew = np.abs(rec.omega[on] - w_ref).max()
    eT = np.abs(rec.tension[on] - T_ref).max()
    assert ew < 2.5e-4, ew
    assert eT < 15.0, eT
    # both directions were run well past the slip speed (u = 0.125 m/s = 6 w_s: tanh
    # within 1e-5 of 1): the line pull over the bundle's force is the closed form
    # 1 / sum eta^i while hoisting, 1 / sum eta^-i while lowering (the hook's bounce,
    # +-25 % here, cancels in the ratio; the drum's speed varies by a few %)
    hoist = (rec.t > 0.4) & (rec.t < T_REV)
    lower = rec.t > 0.8
    s = sum(ETA**i for i in range(1, N_FALLS + 1))
    s_low = sum(ETA ** (-i) for i in range(1, N_FALLS + 1))
    ratio = rec.tension / rec.bundle_tension
    np.testing.assert_allclose(ratio[hoist], 1 / s, rtol=1e-4)
    np.testing.assert_allclose(ratio[lower], 1 / s_low, rtol=1e-4)
    # the run used the friction law: T_w / N = rho_w(u) at every output, to round-off
    rho = np.array([_line_ratio_reference(R * om / N_FALLS) for om in rec.omega])
    np.testing.assert_allclose(rec.tension, rho * rec.bundle_tension, rtol=1e-13)
    assert (rec.friction_power >= 0).all() and rec.friction_power.max() > 100.0


def _trapezoid(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


# slow: 900 steps (~8 s); the friction's tangent and closed forms stay in the default
# suite (test_step_jacobian_with_friction..., test_line_pull_closed_forms...)
@pytest.mark.slow
def test_energy_balance_with_motor_work_and_sheave_loss():
    """dE/dt = tau omega - tau_b omega + X - P_f (docs/winch.md): hoisting, then a fault at
    0.5 s (the brake stops the load). Measured |residual| / W_motor: 7.9e-6 at h = 1e-3 s,
    3.1e-5 at 2e-3 s (second order: the trapezoidal metering and the step); bound 2.5e-5
    (3x). Leaving the loss out breaks it by W_friction / W_motor = 0.16."""
    cmd = SpeedCommand((0.1, 0.2), (0.0, 1.0))
    model = _model(command=cmd, fault=0.5, brake_slip=0.05, rhoA=0.5)
    rec = run(model, 0.9, 1e-3, generalized_alpha(1.0))
    W_motor = _trapezoid(rec.motor_power, rec.t)
    W_brake = _trapezoid(rec.brake_torque * rec.omega, rec.t)
    X = _trapezoid(rec.hoist_flux, rec.t)
    W_f = _trapezoid(rec.friction_power, rec.t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_f > 0.1 * W_motor and W_brake > 1e2
    res = dE - (W_motor - W_brake + X - W_f)
    assert abs(res) < 2.5e-5 * W_motor, res / W_motor


def test_eta_one_is_the_frictionless_path_to_the_bit():
    cmd = SpeedCommand((0.1, 0.2), (0.0, 1.0))
    a = run(_model(eta=None, command=cmd), 0.3, 2e-3, generalized_alpha(0.9))
    b = run(_model(eta=1.0, command=cmd), 0.3, 2e-3, generalized_alpha(0.9))
    for name in ("omega", "tension", "hook_z", "energy", "hoist_flux"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not b.friction_power.any()
