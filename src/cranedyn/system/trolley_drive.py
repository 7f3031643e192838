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
    rolling-resistance coefficient c_rr [-]; rolling_speed: v_eps [m/s] of (T3)."""

    motor: WinchDrive
    rolling: float = 0.0
    rolling_speed: float = 1e-3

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
        """m_drive = J / r^2 [kg]: the drive's inertia seen by the trolley."""
        return self.motor.inertia / self.radius**2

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
