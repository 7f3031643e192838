"""The trolley drive: a motor through a gear and a wheel (or rope drum) of radius r, a
speed loop on a trolley speed command, a brake, and rolling resistance (docs/trolley.md).

The motor, its torque-speed curve, the PI speed loop and the brake are the winch's
(``system.winch.WinchDrive``: one implementation). The drive's "drum" is here the
trolley's wheel or rope drum: its angle phi = (s_T - s_T,0) / r turns with the trolley's
position s_T along the jib [m], omega = s_T' / r, so the drive acts on the trolley with
the generalized force and inertia (drum side torques tau, tau_brake of (W2)-(W4))

    Q_drive = (tau - tau_brake) / r          [N]      m_drive = J / r^2     [kg]

(J = J_drum + G^2 J_motor; the gearbox lossless; no slip of wheel or rope). A trolley
speed command v_cmd(t) [m/s] is the drum speed command v_cmd / r [rad/s].

Rolling resistance (wheels on the jib's chords), regularised as the brake is, with the
wheel load N the trolley's weight plus the rope's downward pull on it:

    F_rr = c_rr N tanh(s_T' / v_eps),   N = m_T g0 - lambda_z                    (T3)

(lambda the force of the rope on the trolley, so -lambda_z > 0 hangs the hook's weight
on the wheels; g0 = |g|). Its tangent: dF_rr/ds_T' = c_rr N (1 - th^2) / v_eps,
dF_rr/dlambda_z = -c_rr th.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .winch import DrumTorques, SpeedCommand, WinchDrive


@dataclass(frozen=True)
class DriveForce:
    """The drive's forces on the trolley coordinate s_T at one (t, s_T, s_T', lambda),
    with their derivatives (SI): q [N] = (tau - tau_brake) / r, dq_ds [N/m],
    dq_dsd [N s/m]; rolling [N] = F_rr of (T3), drr_dsd [N s/m], drr_dlz [-] (d/d
    lambda_z); the load N [N]; torques: the motor's drum-side ``DrumTorques``."""

    q: float
    dq_ds: float
    dq_dsd: float
    rolling: float
    drr_dsd: float
    drr_dlz: float
    load: float
    torques: DrumTorques


@dataclass(frozen=True)
class TrolleyDrive:
    """The trolley's drive (module docstring): motor = the winch's ``WinchDrive`` with
    drum_radius = the wheel / rope-drum radius r [m] and its command in drum speed
    [rad/s] (``trolley_speed_command`` converts a trolley speed table); rolling: the
    rolling-resistance coefficient c_rr [-]; rolling_speed: v_eps [m/s] of (T3); rope:
    None (transmission "wheel": the drum turns with the trolley, phi = (s_T - s0) / r)
    or the ``TrolleyRope`` (transmission "rope": the drum angle is a coordinate of its
    own, coupled to s_T by the rope's two runs; docs/trolley.md §9)."""

    motor: WinchDrive
    rolling: float = 0.0
    rolling_speed: float = 1e-3
    rope: TrolleyRope | None = None

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rolling) and 0.0 <= self.rolling <= 1.0):
            raise ValueError(f"trolley_drive.rolling = {self.rolling!r}: must be in [0, 1]")
        if not (np.isfinite(self.rolling_speed) and self.rolling_speed > 0.0):
            raise ValueError(
                f"trolley_drive.rolling_speed = {self.rolling_speed!r}: must be > 0 [m/s]"
            )

    @property
    def radius(self) -> float:
        """r [m]: trolley travel per drum radian."""
        return float(self.motor.drum_radius)

    @property
    def mass(self) -> float:
        """m_drive = J / r^2 [kg]: the drive's inertia seen by the trolley (wheel)."""
        return self.motor.inertia / self.radius**2

    @property
    def transmission(self) -> str:
        """ "wheel" (rope None) or "rope"."""
        return "wheel" if self.rope is None else "rope"

    def rolling_force(
        self, sd: float, lam_z: float, m_trolley: float, g0: float
    ) -> tuple[float, float, float, float]:
        """(F_rr [N], dF_rr/ds_T' [N s/m], dF_rr/dlambda_z [-], N [N]) of (T3)."""
        N = m_trolley * g0 - lam_z
        c = self.rolling
        if c > 0.0:
            th = float(np.tanh(sd / self.rolling_speed))
            return c * N * th, c * N * (1.0 - th * th) / self.rolling_speed, -c * th, N
        return 0.0, 0.0, 0.0, N

    def angle(self, s: float, s0: float) -> float:
        """The drum angle phi = (s - s0) / r [rad] of the trolley at s [m] (s0: at phi = 0)."""
        return (s - s0) / self.radius

    def forces(
        self,
        t: float,
        s: float,
        sd: float,
        lam_z: float,
        m_trolley: float,
        g0: float,
        s0: float,
        loop: tuple[float, float, float],
    ) -> DriveForce:
        """The forces on s_T at t [s], s [m], s' [m/s], the rope's force lambda_z [N] on
        the trolley, its mass m_trolley [kg] and g0 [m/s^2]; s0 [m] the position at phi = 0;
        loop = (phi_0 [rad], tau_0 [N m], Theta_0 [rad]): the speed loop's reference (W2)."""
        r = self.radius
        phi0, tau0, theta0 = loop
        tq = self.motor.torques(t, self.angle(s, s0), sd / r, phi0, tau0, theta0)
        q = (tq.tau - tq.tau_brake) / r
        dq_ds = tq.dtau_dphi / (r * r)
        dq_dsd = (tq.dtau_domega - tq.dbrake_domega) / (r * r)
        N = m_trolley * g0 - lam_z
        c = self.rolling
        if c > 0.0:
            th = float(np.tanh(sd / self.rolling_speed))
            rr = c * N * th
            drr_dsd = c * N * (1.0 - th * th) / self.rolling_speed
            drr_dlz = -c * th
        else:
            rr = drr_dsd = drr_dlz = 0.0
        return DriveForce(q, dq_ds, dq_dsd, rr, drr_dsd, drr_dlz, N, tq)


def trolley_speed_command(times: ArrayLike, speeds: ArrayLike, radius: float) -> SpeedCommand:
    """The drum speed command [rad/s] of a trolley speed table: times [s], trolley
    speeds [m/s] (positive: out along the jib), wheel / drum radius [m]."""
    r = float(radius)
    return SpeedCommand(
        tuple(float(x) for x in np.ravel(times)),
        tuple(float(v) / r for v in np.ravel(speeds)),
    )


@dataclass(frozen=True)
class RopeForces:
    """The trolley rope's forces at one (s_T, theta, s_T', theta') (``TrolleyRope.forces``;
    SI): tension_in, tension_out [N] (elastic + damping, zero while slack); stretch_in,
    stretch_out [m] (e_i, negative: slack); energy [J] = V; grad [N, N m] = dV/d(s_T,
    theta) + the damping forces; hess [N/m ...] = d grad / d(s_T, theta); dgrad_dv
    [N s/m ...] = d grad / d(s_T', theta'); damping_power [W] (dissipated, >= 0)."""

    tension_in: float
    tension_out: float
    stretch_in: float
    stretch_out: float
    energy: float
    grad: np.ndarray
    hess: np.ndarray
    dgrad_dv: np.ndarray
    damping_power: float


@dataclass(frozen=True)
class TrolleyRope:
    """The trolley rope, a pretensioned closed loop (docs/trolley.md §9): the drum at
    drum_position s_D [m] along the track (the jib root's side), the "in" run from the
    drum straight to the trolley (length L_in = s_T - s_D), the "out" run from the drum
    to the jib-head sheave at head_position s_H [m] and back to the trolley (L_out =
    (s_H - s_D) + (s_H - s_T)). The drum (radius r, angle theta, +theta: the trolley
    out) pays out the in run and winds in the out run by r theta. Each run is an axial
    spring of stiffness k_i = EA / L_i(s_T) [N/m] with the stretch

        e_in = (s_T - s0) - r theta + T0 L_in(s0) / EA,
        e_out = -(s_T - s0) + r theta + T0 L_out(s0) / EA              (T9)

    (T0 = pretension [N]: both runs carry T0 at s_T = s0, theta = 0), tension-only: the
    strain energy V = sum 1/2 k_i(s_T) <e_i>^2 (<e> = max(e, 0): a slack run carries
    zero; V is C^1, its Hessian jumps where a run goes slack). damping: beta [s], the
    axial damping force beta k_i e_i' of a taut run."""

    EA: float
    drum_position: float
    head_position: float
    pretension: float
    damping: float = 0.0

    def __post_init__(self) -> None:
        for name in ("EA", "pretension"):
            val = getattr(self, name)
            if not (np.isfinite(val) and val > 0.0):
                raise ValueError(f"trolley rope: {name} = {val!r}: must be > 0 [N]")
        if not (np.isfinite(self.damping) and self.damping >= 0.0):
            raise ValueError(f"trolley rope: damping = {self.damping!r}: must be >= 0 [s]")
        if not (self.head_position > self.drum_position):
            raise ValueError("trolley rope: head_position must exceed drum_position [m]")

    def lengths(self, s: float) -> tuple[float, float]:
        """(L_in, L_out) [m] of the runs with the trolley at s [m] along the track."""
        return s - self.drum_position, 2.0 * self.head_position - self.drum_position - s

    def forces(self, s: float, th: float, sd: float, thd: float, s0: float, r: float) -> RopeForces:
        """The runs' forces on (s_T, theta) (class docstring; s0 [m] the position at
        theta = 0, r [m] the drum radius), with their exact derivatives."""
        L = self.lengths(s)
        L0 = self.lengths(s0)
        if min(L) <= 0.0:
            raise ValueError(
                f"trolley rope: the trolley at {s:.6g} m is outside the rope's drum "
                f"{self.drum_position:g} m .. head sheave {self.head_position:g} m"
            )
        EA, T0, beta = self.EA, self.pretension, self.damping
        u = (s - s0) - r * th
        ud = sd - r * thd
        grad = np.zeros(2)
        hess = np.zeros((2, 2))
        dgrad_dv = np.zeros((2, 2))
        tens, stretch = [0.0, 0.0], [0.0, 0.0]
        energy = power = 0.0
        for i, sign in enumerate((1.0, -1.0)):  # dL_in/ds_T = +1, dL_out/ds_T = -1
            Li = L[i]
            k = EA / Li
            dk = -k * sign / Li  # dk_i/ds_T
            ddk = 2.0 * k / (Li * Li)  # d^2k_i/ds_T^2
            e = sign * u + T0 * L0[i] / EA
            g = np.array([sign, -sign * r])  # de_i/d(s_T, theta)
            stretch[i] = e
            if e <= 0.0:  # slack: no force, no stiffness
                continue
            energy += 0.5 * k * e * e
            grad += k * e * g
            grad[0] += 0.5 * e * e * dk
            hess += k * np.outer(g, g)
            hess[0, :] += e * dk * g
            hess[:, 0] += e * dk * g
            hess[0, 0] += 0.5 * e * e * ddk
            T = k * e
            if beta > 0.0:
                ed = sign * ud  # e_i'
                D = beta * k * ed
                grad += D * g
                hess[:, 0] += beta * dk * ed * g
                dgrad_dv += beta * k * np.outer(g, g)
                power += D * ed
                T += D
            tens[i] = T
        return RopeForces(
            tens[0], tens[1], stretch[0], stretch[1], energy, grad, hess, dgrad_dv, power
        )
