"""The cart-pendulum rig of the driven-trolley tests and its own ODE (docs/trolley.md §5).

cranedyn: the rigid track at H, the trolley (m_T) driven through a wheel of radius R by
the motor's PI speed loop, a light, stiff ALE rope of free length L0 with the hook m at
its end. Reference: a cart of mass M = m_T + J / R^2 (position s) and the hook as a
point mass (x_h, z_h) on a massless elastic string of unstretched length L0 and axial
stiffness EA (the rope's axial bounce, sqrt(EA/(L0 m)) = 40 rad/s, is then in both):

    l = |p_h - p_T|,  u = (p_h - p_T) / l,  T = EA (l - L0) / L0  (taut)
    M s''    = F - F_rr + T u_x
    m p_h''  = -T u + m g
    F_rr = c_rr tanh(s'/v_eps) (m_T g0 - T u_z)      (the wheel load: weight + rope pull)

with the drive force F = tau / R of the speed loop written out again here (not cranedyn's
code): tau = clip(k_p (w_c - w) + k_i (Theta_c - phi), +-tau_lim(w)), phi = (s - s0)/R,
w = s'/R, tau_lim = G tau_rated up to the base speed, constant power above. Solved by
DOP853 at rtol 1e-11, atol 1e-12, piecewise between the command's knots. What cranedyn
has beyond it: the rope's 0.25 kg (2.5e-4 of the hook) and its bending stiffness.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.motion.profiles import Constant
from cranedyn.system import CraneParts, RemeshRule, RopeMesh
from cranedyn.system.track import RigidTrack
from cranedyn.system.trolley_crane import TrolleyCrane, TrolleyRecord, run
from cranedyn.system.trolley_drive import TrolleyDrive, trolley_speed_command
from cranedyn.system.winch import WinchDrive

H, S0, L0 = 20.0, 10.0, 10.0
M_HOOK, M_T = 1000.0, 500.0
R, J_DRUM, J_MOTOR, GEAR = 0.2, 2.0, 0.02, 10.0  # J = 4 kg m^2: J / R^2 = 100 kg
TAU_R, W_BASE = 60.0, 100.0  # motor side: 600 N m at the drum (3 kN on the trolley) to 10 rad/s
GRAV = 9.81
# a light, stiff rope: 0.025 kg/m (rope mass 2.5e-4 of the hook's), EA = 15.7 MN
# (static stretch 6e-4), the T8063's EI
ROPE = CableSection.circular(radius=0.01, E=50e9, rho=78.5)
# 100x lighter still (rope mass 2.5e-6 of the hook's): for the speed step, where the
# trolley's acceleration of ~2 m/s^2 makes the 0.25 kg of ROPE a 1e-4 m error
LIGHT = CableSection.circular(radius=0.01, E=50e9, rho=0.785)


def drive(times, speeds, kp, ki, rolling=0.0, fault_time=None, rolling_speed=0.05) -> TrolleyDrive:
    motor = WinchDrive(
        drum_radius=R,
        drum_inertia=J_DRUM,
        motor_inertia=J_MOTOR,
        gear_ratio=GEAR,
        rated_torque=TAU_R,
        base_speed=W_BASE,
        kp=kp,
        ki=ki,
        fault_time=fault_time,
        command=trolley_speed_command(times, speeds, R),
    )
    return TrolleyDrive(motor, rolling=rolling, rolling_speed=rolling_speed)


def model(dr: TrolleyDrive, section: CableSection = ROPE, n_elements: int = 5) -> TrolleyCrane:
    rule = RemeshRule(L0 / n_elements)
    parts = CraneParts(
        RigidTrack(H), section, Constant(S0), Constant(L0), M_HOOK, trolley_mass=M_T, rule=rule
    )
    return TrolleyCrane(parts, RopeMesh.initial(L0, rule, n_elements), dr)


def simulate(dr: TrolleyDrive, t_end: float, dt: float, **kw) -> TrolleyRecord:
    """cranedyn's run, trapezoidal rule (rho_inf = 1: no numerical damping of the sway)."""
    return run(model(dr, **kw), t_end, dt, generalized_alpha(1.0))


def cart_mass(dr: TrolleyDrive) -> float:
    return M_T + (J_DRUM + GEAR**2 * J_MOTOR) / R**2


def _command(times, speeds):
    """(v_c, X_c) of a piecewise-linear trolley speed table [m/s] and its integral [m],
    written out again (0 before the first time, the end value held)."""
    t_, v_ = np.asarray(times, float), np.asarray(speeds, float)

    def at(t):
        if t <= t_[0]:
            return v_[0], 0.0
        X = 0.0
        for k in range(t_.size - 1):
            a, b = t_[k], t_[k + 1]
            if t >= b:
                X += (b - a) * 0.5 * (v_[k] + v_[k + 1])
                continue
            v = v_[k] + (t - a) / (b - a) * (v_[k + 1] - v_[k])
            return v, X + (t - a) * 0.5 * (v_[k] + v)
        return v_[-1], X + (t - t_[-1]) * v_[-1]

    return at


def reference(times, speeds, kp, ki, t_out, rolling=0.0, fault_time=None, rolling_speed=0.05):
    """Rows s, s', x_h, z_h, x_h', z_h' of the module docstring's ODE at t_out [s],
    from the static rest (hook at l = L0 (1 + m g / EA) below the trolley)."""
    M = cart_mass(drive(times, speeds, kp, ki))
    m, EA = M_HOOK, ROPE.EA
    cmd = _command(times, speeds)

    def force(t, s, sd):
        if fault_time is not None and t >= fault_time:
            return 0.0
        vc, Xc = cmd(t)
        w = sd / R
        tau = kp * (vc / R - w) + ki * (Xc / R - (s - S0) / R)
        wm = abs(GEAR * w)
        lim = GEAR * TAU_R if wm <= W_BASE else GEAR * TAU_R * W_BASE / wm
        return float(np.clip(tau, -lim, lim)) / R

    def rhs(t, y):
        s, sd, xh, zh, xhd, zhd = y
        d = np.array([xh - s, zh - H])
        l = float(np.hypot(*d))
        u = d / l
        T = max(EA * (l - L0) / L0, 0.0)
        N = M_T * GRAV - T * u[1]
        Frr = rolling * np.tanh(sd / rolling_speed) * N
        sdd = (force(t, s, sd) - Frr + T * u[0]) / M
        return [sd, sdd, xhd, zhd, -T * u[0] / m, -T * u[1] / m - GRAV]

    # the drive's kinks (the command table's knots, the fault) end the pieces
    t_end = float(t_out[-1])
    knots = sorted({float(x) for x in times} | ({float(fault_time)} if fault_time else set()))
    ends = [k for k in knots if 0.0 < k < t_end] + [t_end]
    y, t0, pieces = [S0, 0.0, S0, H - L0 * (1.0 + m * GRAV / EA), 0.0, 0.0], 0.0, []
    for k in ends:
        sol = solve_ivp(rhs, (t0, k), y, "DOP853", dense_output=True, rtol=1e-11, atol=1e-12)
        pieces.append((t0, k, sol.sol))
        y, t0 = sol.y[:, -1], k
    Y = np.empty((6, t_out.size))
    for i, t in enumerate(t_out):
        f = next(p for a, b, p in pieces if a <= t <= b)
        Y[:, i] = f(t)
    return Y


def pendulum_length(rec: TrolleyRecord) -> float:
    """The static trolley-to-hook distance [m] (at t = 0: hook straight below)."""
    return float(H - rec.hook_z[0])


def sway(x_h: np.ndarray, z_h: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The rope's angle from the vertical [rad] (hook relative to the trolley point)."""
    return np.arctan2(x_h - s, H - z_h)
