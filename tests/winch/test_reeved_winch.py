"""The winch driving a reeved rope on the crane: n falls (the bundle), the runs' series
compliance in the trolley constraint, and the sheave friction in the line pull.

* a speed step (hoisting, 4 falls, eta = 0.95) against the motor-drum-hook ODE with n
  falls, the runs' compliance and the reeving's friction law, written out again here;
* the energy balance with the motor's work, the brake and the sheaves' loss;
* frictionless 2 falls: the static line tension W / n.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.motion.profiles import Constant
from cranedyn.system import CraneParts, RemeshRule, RopeMesh
from cranedyn.system.reeving import Reeving, RopePath
from cranedyn.system.track import RigidTrack
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run

# a nearly massless rope (the ODE's): EA of the T8063's rope, 1e-3 kg/m
ROPE = CableSection(EA=15.7e6, EI=1.0, rhoA=1e-3)
H, X_T, L0, M_HOOK, GRAV = 68.0, 40.0, 20.0, 15600.0, 9.81
R, J_DRUM, J_MOTOR, G, TAU_R, W_BASE = 0.3, 100.0, 0.5, 50.0, 600.0, 157.0
KP, KI, BRAKE = 2e4, 6e4, 2.5e4
ETA, W_SLIP = 0.95, 0.02
T_STEP, RISE, W_CMD, T_END = 0.1, 0.2, 2.0, 0.8  # drum [rad/s]: u = r w / n = 0.15 m/s


def _winch(command, fault=None):
    return WinchDrive(
        drum_radius=R,
        drum_inertia=J_DRUM,
        motor_inertia=J_MOTOR,
        gear_ratio=G,
        rated_torque=TAU_R,
        base_speed=W_BASE,
        kp=KP,
        ki=KI,
        brake_torque=BRAKE,
        brake_slip_speed=1e-3 if fault is None else 0.05,
        fault_time=fault,
        command=command,
    )


def _model(n=4, eta=ETA, command=None, fault=None, rope=ROPE):
    rv = Reeving(n, rope, RopePath(), eta, W_SLIP)
    rule = RemeshRule(2.0)
    parts = CraneParts(
        RigidTrack(H),
        rv.bundle_section(),
        Constant(X_T),
        Constant(L0),
        M_HOOK,
        rule=rule,
        reeving=rv,
    )
    cmd = command or SpeedCommand((T_STEP, T_STEP + RISE), (0.0, W_CMD))
    return rv, WinchRope.on_crane(parts, RopeMesh.initial(L0, rule, 5), _winch(cmd, fault))


def _rho_w(u, n=4, eta=ETA):
    """The line pull over the bundle's force, written out again: the rope from the dead
    end over the trolley's last sheave (still: the trolley stands), the sheaves between
    the falls (k u), the trolley's first sheave (n u) and the root sheave (n u); the
    falls' tensions sum to the bundle's."""
    speeds = [0.0, *[k * u for k in range(1, n)], n * u, n * u]
    P = [1.0]
    for w in speeds:
        P.append(P[-1] * eta ** (-np.tanh(w / W_SLIP)))
    return P[-1] / sum(P[1 : n + 1])


def test_reeved_speed_step_against_the_motor_drum_hook_ode():
    """ODE: L = L0 - r phi / n; the hook hangs L (1 + N / (n EA)) + c N below the trolley
    (falls + runs in series, c = L_runs / (n^2 EA)), so N = (H - z - L) / (L / (n EA) + c);
    M z'' = N - M g; J phi'' = tau - tau_b - r rho_w(r phi' / n) N. The difference is
    the time discretisation (second order, tests/winch/test_step_response.py) and the
    rope's 1e-3 kg/m. Measured at h = 2e-3 s: 1.6e-5 rad/s and 1.0 N (of a 43 kN line
    pull); bounds 3x: 5e-5 rad/s, 3 N. Friction left out would differ by ~5 kN."""
    n = 4
    rv, model = _model()
    rec = run(model, T_END, 2e-3, generalized_alpha(1.0), output_every=5)
    c = rv.compliance(X_T)
    J = J_DRUM + G * G * J_MOTOR
    EAn = n * ROPE.EA

    def lim(om):
        wm = abs(G * om)
        return G * TAU_R if wm <= W_BASE else G * TAU_R * W_BASE / wm

    def command(t):
        s = t - T_STEP
        if s <= 0:
            return 0.0, 0.0
        if s < RISE:
            return W_CMD * s / RISE, W_CMD * s * s / (2 * RISE)
        return W_CMD, W_CMD * (s - RISE / 2)

    def tension(phi, z):
        L = L0 - R * phi / n
        return (H - z - L) / (L / EAn + c)

    def rhs(t, y, driven, tau0, phi0):
        phi, om, z, zd = y
        N = tension(phi, z)
        wc, th = command(t)
        tau = KP * (wc - om) + KI * (th - (phi - phi0)) + tau0
        tau = min(max(tau, -lim(om)), lim(om))
        tb = 0.0 if driven else BRAKE * np.tanh(om / 1e-3)
        return [om, (tau - tb - R * _rho_w(R * om / n) * N) / J, zd, N / M_HOOK - GRAV]

    W = M_HOOK * GRAV
    y0 = [0.0, 0.0, H - L0 - W * (L0 / EAn + c), 0.0]
    tau0 = R * W / n
    # the static hold r W / n, W with the falls' own weight (0.8 N); the crane's static
    # start to its tolerances (Newton 1e-10, the runs' fixed point 1e-12 m)
    m_f = n * ROPE.rhoA * L0
    assert rec.drum_torque[0] == pytest.approx(R * (W + m_f * GRAV) / n, rel=1e-9)
    kw = dict(rtol=1e-11, atol=1e-12, method="DOP853")
    a = solve_ivp(rhs, (0, T_STEP), y0, args=(False, tau0, 0.0), **kw)
    phi1, om1, z1, _ = a.y[:, -1]
    reset = (True, R * _rho_w(R * om1 / n) * tension(phi1, z1), phi1)
    b = solve_ivp(rhs, (T_STEP, T_STEP + RISE), a.y[:, -1], args=reset, dense_output=True, **kw)
    e = solve_ivp(rhs, (T_STEP + RISE, T_END), b.y[:, -1], args=reset, dense_output=True, **kw)
    t = rec.t[rec.t >= T_STEP]
    Y = np.where(t <= T_STEP + RISE, b.sol(np.clip(t, 0, T_STEP + RISE)), e.sol(t))
    Tw = np.array([_rho_w(R * om / n) for om in Y[1]]) * tension(Y[0], Y[2])
    on = rec.t >= T_STEP
    ew = np.abs(rec.omega[on] - Y[1]).max()
    eT = np.abs(rec.tension[on] - Tw).max()
    assert ew < 5e-5, ew
    assert eT < 3.0, eT
    # friction shows: past the ramp the line pull is 1 / (eta sum eta^i) of the bundle's
    steady = rec.t > T_STEP + RISE + 0.1
    s = sum(ETA**i for i in range(1, n + 1))
    np.testing.assert_allclose(
        rec.tension[steady] / rec.bundle_tension[steady], 1 / (ETA * s), rtol=1e-4
    )


def _trapezoid(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


# slow: 800 steps (~6 s); the quick sibling is the reeved speed step against its ODE
@pytest.mark.slow
def test_reeved_energy_balance_with_motor_work_and_sheave_loss():
    """dE = W_motor - W_brake + X - W_friction on the reeved crane, E with the runs'
    strain c |lambda|^2 / 2 (docs/winch.md): hoisting, then a fault (the brake stops
    the load). Measured |residual| / W_motor = 1.3e-6 at h = 1e-3 s; bound 5e-6 (4x).
    Leaving the loss out (W_friction = 0.14 W_motor) breaks it."""
    cmd = SpeedCommand((0.05, 0.15), (0.0, 2.0))
    rope = CableSection(EA=15.7e6, EI=1.0, rhoA=0.6)
    _rv, model = _model(command=cmd, fault=0.45, rope=rope)
    rec = run(model, 0.8, 1e-3, generalized_alpha(1.0))
    W_motor = _trapezoid(rec.motor_power, rec.t)
    W_brake = _trapezoid(rec.brake_torque * rec.omega, rec.t)
    X = _trapezoid(rec.hoist_flux, rec.t)
    W_f = _trapezoid(rec.friction_power, rec.t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_f > 0.05 * W_motor and W_brake > 1e2
    res = dE - (W_motor - W_brake + X - W_f)
    assert abs(res) < 5e-6 * W_motor, res / W_motor


def test_two_falls_static_line_tension_is_w_over_n():
    _rv, model = _model(n=2, eta=1.0, command=SpeedCommand((0.0,), (0.0,)))
    _st, sys_ = model.static_state()
    # the static crane start (runs' fixed point to 1e-12 m, Newton 1e-10): W / n + the
    # nearly massless falls' weight
    W = (M_HOOK + 2 * ROPE.rhoA * L0) * GRAV
    assert sys_.tau0 == pytest.approx(R * W / 2, rel=1e-9)


def test_falls_other_than_the_reeving_are_refused():
    _rv, model = _model()
    with pytest.raises(ValueError, match="falls are the reeving's"):
        WinchRope.on_crane(model.crane, model.mesh, model.winch, falls=1)


@pytest.mark.slow  # the T8063's modes (cached: ~5 s to build fresh) and 600 steps (~20 s)
def test_reeved_energy_balance_on_the_flexible_t8063():
    """4 falls with friction on the deforming jib (20 modes + static corrections, 1 %
    damping), hoisting while the trolley stands: the runs' pull on root sheave and jib
    head goes through J_C = J + e_z a, their stretch through c. dE = W_motor - W_brake
    + X - W_friction + W_trolley - D with E including the runs' strain; the bound of
    the single fall's flexible case (tests/winch/test_on_crane.py, 2e-6 of W_motor)."""
    from cranedyn.scenario.build import reduced_t8063

    structure = reduced_t8063(20, True, 0.01)
    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    rv = Reeving(4, rope, RopePath(), ETA, W_SLIP)
    rule = RemeshRule(1.0)
    parts = CraneParts(
        structure,
        rv.bundle_section(),
        Constant(30.0),
        Constant(20.0),
        M_HOOK,
        rule=rule,
        reeving=rv,
    )
    model = WinchRope.on_crane(
        parts, RopeMesh.initial(20.0, rule), _winch(SpeedCommand((0.2, 1.2), (0.0, 2.0)))
    )
    rec = run(model, 3.0, 5e-3, generalized_alpha(1.0))
    t = rec.t
    W_m = _trapezoid(rec.motor_power, t)
    W_b = _trapezoid(rec.brake_torque * rec.omega, t)
    X = _trapezoid(rec.hoist_flux, t)
    W_f = _trapezoid(rec.friction_power, t)
    W_t = _trapezoid(rec.trolley_power, t)
    D = _trapezoid(rec.structure_damping, t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_m > 1e4 and W_f > 0.05 * W_m and D > 0
    err = dE - (W_m - W_b + X - W_f + W_t - D)
    assert abs(err) < 2e-6 * W_m, (err, W_m, W_f, D, X)
