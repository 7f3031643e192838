"""The hoist winch as a drive: drum, gearbox, motor with a torque-speed curve, a PI
speed loop on a speed command, and a holding brake (docs/winch.md).

Conventions (SI). phi [rad] is the drum angle, positive when the drum *reels in*
(hoists); omega = phi' [rad/s]. The drum reels in r phi of rope, so the free length of
each of the n falls changes by -r phi / n. The motor turns G times faster than the drum
(gear ratio G = omega_motor / omega), the gearbox is lossless, so a motor torque
tau_motor acts on the drum as G tau_motor and the inertia seen by the drum is

    J = J_drum + G^2 J_motor                                           [kg m^2]

The drum's equation of motion, with T the line tension at the drum [N]:

    J phi'' = tau - tau_brake - r T                                    (W1)

Motor (drum-side torque tau, the motor's own torque tau / G): a speed loop

    tau_pi = k_p (omega_cmd(t) - omega) + k_i ((Theta_cmd(t) - Theta_0) - (phi - phi_0)) + tau_0
    tau    = clip(tau_pi, -tau_lim(omega), +tau_lim(omega))            (W2)

where Theta_cmd(t) = int omega_cmd is the commanded angle (exact for the
piecewise-linear table), so the integral of the speed error since the reference
(Theta_0, phi_0) is (Theta_cmd - Theta_0) - (phi - phi_0) exactly: no separate
integrator state. The loop is reset when the brake releases: the reference becomes the
angles there and tau_0 the load's torque r T there (the drive takes the load over from
the brake, as hoist drives pre-torque before the brake opens; a reset while braking a
moving drum would make the torque jump under motion, so there is none); at the start
tau_0 = r T_0 of the static equilibrium. Without anti-windup, while the torque is clipped
the integral keeps accumulating, and it is kept while the brake holds. With
``anti_windup`` the integral is clamped (conditional integration, ``unwound_reference``,
applied after each step): where the loop's tau_pi lies beyond +-tau_lim and the step
grew the integral I = k_i ((Theta - Theta_0) - (phi - phi_0)) towards that side, Theta_0
is moved so that I keeps its value of the step's start. I then winds up by at most one
step's worth, and after the clip the loop recovers with the overshoot bound of
docs/winch.md ("Anti-windup"). The torque-speed curve of the motor,
written at the drum, is the usual constant torque up to the base speed and constant
power above it:

    tau_lim(omega) = G tau_rated                      |G omega| <= omega_base
                   = G tau_rated omega_base / |G omega|      above          (W3)

The brake holds with a regularised Coulomb torque while engaged,

    tau_brake = b(t) tau_hold tanh(omega / omega_slip)                 (W4)

b(t) = 1 while the command is zero (a segment of the table whose both ends are 0, and
the held end values when they are 0) or after the fault time (where the motor's torque
is also 0), else 0: b is a function of t, so the step equations stay smooth. A braked
drum under a load torque r T < tau_hold creeps at omega = omega_slip atanh(r T /
tau_hold) (the regularisation's price, stated; omega_slip = 1e-3 rad/s by default).

Every torque comes with its derivatives in phi and omega, for the coupled Newton
iteration (system/winch_rope.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


def _positive(name: str, value: float, allow_zero: bool = False) -> float:
    v = float(value)
    ok = np.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        raise ValueError(f"winch.{name} = {value!r}: must be {'>=' if allow_zero else '>'} 0")
    return v


@dataclass(frozen=True)
class SpeedCommand:
    """A drum speed command [rad/s] (positive hoists) as a piecewise-linear table of
    times t [s] (strictly increasing) and speeds; the end values are held outside it."""

    times: tuple[float, ...]
    speeds: tuple[float, ...]

    def __post_init__(self) -> None:
        t = np.asarray(self.times, float)
        w = np.asarray(self.speeds, float)
        if t.ndim != 1 or t.size < 1 or t.shape != w.shape:
            raise ValueError(
                "winch.command: times and speeds must be lists of the same length >= 1"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise ValueError("winch.command: times [s] and speeds [rad/s] must be finite")
        if np.any(np.diff(t) <= 0):
            raise ValueError("winch.command.times must increase strictly [s]")

    @classmethod
    def step(cls, t_step: float, speed: float) -> SpeedCommand:
        """0 before t_step [s], ``speed`` [rad/s] from t_step on (a jump)."""
        return cls((float(t_step), float(t_step) + 1e-12), (0.0, float(speed)))

    def __call__(self, t: float) -> tuple[float, float, bool]:
        """(omega_cmd [rad/s], Theta_cmd = int_{t_0}^t omega_cmd [rad], zero) at t [s];
        zero: the command is zero there (the brake's rule, W4), t_0 = the table's first
        time (Theta = 0 before it: the command is held at rest there, or the angle would
        depend on where time starts)."""
        t_ = np.asarray(self.times, float)
        w_ = np.asarray(self.speeds, float)
        if t <= t_[0]:
            return float(w_[0]), 0.0, bool(w_[0] == 0.0)
        k = int(np.searchsorted(t_, t, side="right")) - 1
        seg = np.diff(t_[: k + 1]) * 0.5 * (w_[:k] + w_[1 : k + 1])
        theta = float(seg.sum())
        if k >= t_.size - 1:
            return float(w_[-1]), theta + float(w_[-1]) * (t - t_[-1]), bool(w_[-1] == 0.0)
        f = (t - t_[k]) / (t_[k + 1] - t_[k])
        w = float(w_[k] + f * (w_[k + 1] - w_[k]))
        theta += (t - t_[k]) * 0.5 * (w_[k] + w)
        return w, theta, bool(w_[k] == 0.0 and w_[k + 1] == 0.0)


@dataclass(frozen=True)
class DrumTorques:
    """The drum-side torques of (W2)-(W4) at one (t, phi, omega) with their derivatives:
    tau [N m] of the motor (and d tau/d phi [N m/rad], d tau/d omega [N m s/rad]),
    tau_brake [N m] (and d/d omega), brake engaged, motor clipped by its curve,
    tau_limit [N m] the curve's torque at omega."""

    tau: float
    dtau_dphi: float
    dtau_domega: float
    tau_brake: float
    dbrake_domega: float
    brake: bool
    clipped: bool
    tau_limit: float


@dataclass(frozen=True)
class WinchDrive:
    """The winch's data (SI; docs/winch.md): drum radius [m] and inertia
    [kg m^2], motor inertia [kg m^2] (motor side), gear ratio G [-], the motor's rated
    torque [N m] (motor side) and base speed [rad/s] (motor side; constant power above
    it), the speed loop's gains k_p [N m s/rad] and k_i [N m/rad] (drum side), the
    brake's holding torque [N m] (drum side) and slip speed [rad/s], the fault time [s]
    (None: no fault), the speed command, and anti_windup (hold the integral at the
    torque limit, ``unwound_reference``)."""

    drum_radius: float
    drum_inertia: float
    command: SpeedCommand
    motor_inertia: float = 0.0
    gear_ratio: float = 1.0
    rated_torque: float = 1e5
    base_speed: float = 1e3
    kp: float = 0.0
    ki: float = 0.0
    brake_torque: float = 0.0
    brake_slip_speed: float = 1e-3
    fault_time: float | None = None
    anti_windup: bool = False

    def __post_init__(self) -> None:
        _positive("drum_radius", self.drum_radius)
        _positive("drum_inertia", self.drum_inertia, allow_zero=True)
        _positive("motor_inertia", self.motor_inertia, allow_zero=True)
        if not (np.isfinite(self.gear_ratio) and self.gear_ratio >= 1.0):
            raise ValueError(f"winch.gear_ratio = {self.gear_ratio!r}: must be >= 1")
        _positive("rated_torque", self.rated_torque)
        _positive("base_speed", self.base_speed)
        _positive("kp", self.kp, allow_zero=True)
        _positive("ki", self.ki, allow_zero=True)
        _positive("brake_torque", self.brake_torque, allow_zero=True)
        _positive("brake_slip_speed", self.brake_slip_speed)
        if self.inertia <= 0:
            raise ValueError("winch: drum_inertia + gear_ratio^2 motor_inertia must be > 0")
        if self.fault_time is not None and not np.isfinite(self.fault_time):
            raise ValueError(f"winch.fault_time = {self.fault_time!r}: must be finite [s]")

    @property
    def inertia(self) -> float:
        """J = J_drum + G^2 J_motor [kg m^2], the inertia at the drum."""
        return float(self.drum_inertia + self.gear_ratio**2 * self.motor_inertia)

    def torque_limit(self, omega: float) -> tuple[float, float]:
        """(tau_lim, d tau_lim / d omega) of the curve (W3) at drum speed omega [rad/s],
        drum side [N m, N m s/rad]."""
        G = self.gear_ratio
        wm = abs(G * omega)
        if wm <= self.base_speed:
            return G * self.rated_torque, 0.0
        lim = G * self.rated_torque * self.base_speed / wm
        return lim, -lim / omega  # d/d omega of c/|omega| = -c sign(omega)/omega^2

    def brake_engaged(self, t: float) -> bool:
        """b(t) of (W4): the command is zero at t, or t is past the fault time."""
        return self.command(t)[2] or (self.fault_time is not None and t >= self.fault_time)

    def torques(
        self, t: float, phi: float, omega: float, phi0: float, tau0: float, theta0: float = 0.0
    ) -> DrumTorques:
        """The drum-side torques (W2)-(W4) at t [s], phi [rad], omega [rad/s], with the
        loop's reference angles phi0, theta0 [rad] and torque tau0 [N m] (W2)."""
        w_cmd, theta, _ = self.command(t)
        fault = self.fault_time is not None and t >= self.fault_time
        brake = self.brake_engaged(t)
        if self.brake_torque > 0 and brake:
            th = np.tanh(omega / self.brake_slip_speed)
            tb = self.brake_torque * th
            dtb = self.brake_torque * (1.0 - th * th) / self.brake_slip_speed
        else:
            tb = dtb = 0.0
        lim, dlim = self.torque_limit(omega)
        if fault:
            return DrumTorques(0.0, 0.0, 0.0, float(tb), float(dtb), brake, False, lim)
        tau = self.kp * (w_cmd - omega) + self.ki * ((theta - theta0) - (phi - phi0)) + tau0
        if tau > lim:
            return DrumTorques(lim, 0.0, dlim, float(tb), float(dtb), brake, True, lim)
        if tau < -lim:
            return DrumTorques(-lim, 0.0, -dlim, float(tb), float(dtb), brake, True, lim)
        return DrumTorques(float(tau), -self.ki, -self.kp, float(tb), float(dtb), brake, False, lim)

    def integral(self, t: float, phi: float, phi0: float, theta0: float) -> float:
        """I = k_i ((Theta_cmd(t) - Theta_0) - (phi - phi_0)) [N m], the loop's integral
        term of (W2) at t [s], phi [rad]."""
        return self.ki * ((self.command(t)[1] - theta0) - (phi - phi0))

    def unwound_reference(
        self,
        t: float,
        phi: float,
        omega: float,
        phi0: float,
        tau0: float,
        theta0: float,
        held: float,
    ) -> float | None:
        """The anti-windup's new Theta_0 [rad] at (t, phi [rad], omega [rad/s]): where
        the loop's tau_pi of (W2) lies beyond the curve's +-tau_lim and its integral I has
        grown past ``held`` [N m] (its value at the step's start) towards that side, the
        Theta_0 with which I = held (clamping); None where nothing is to be done
        (anti_windup off, k_i = 0, brake engaged or fault, not clipped, or I moving back)."""
        if not self.anti_windup or self.ki == 0.0 or self.brake_engaged(t):
            return None
        w_cmd, theta, _ = self.command(t)
        I = self.ki * ((theta - theta0) - (phi - phi0))
        tau = self.kp * (w_cmd - omega) + I + tau0
        lim = self.torque_limit(omega)[0]
        grew = I - held  # [N m] over the step
        if not ((tau > lim and grew > 0.0) or (tau < -lim and grew < 0.0)):
            return None
        return theta0 + grew / self.ki


def speed_command(times: ArrayLike, speeds: ArrayLike) -> SpeedCommand:
    """A ``SpeedCommand`` from arrays of times [s] and drum speeds [rad/s]."""
    return SpeedCommand(
        tuple(float(x) for x in np.ravel(times)), tuple(float(x) for x in np.ravel(speeds))
    )
