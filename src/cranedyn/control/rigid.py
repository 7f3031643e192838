"""The rigid reference: the simple-pendulum crane on which most controllers are designed.

Point mass m = hook + payload on a massless inextensible rope of length L(t) (the hoist
drive) from a pivot at the trolley, moving horizontally at x_T(t) (the trolley drive) at
the track height of the scenario (rigid structure). Planar, theta from the downward
vertical, positive towards +x (``verify.references.variable_length_pendulum``):

    L theta'' + 2 L' theta' + g sin(theta) + x_T'' cos(theta) = 0
    T = m (g cos(theta) + L theta'^2 - L'' - x_T'' sin(theta))           (rope tension)

Integrated per control period with scipy's ``solve_ivp`` (DOP853, rtol 1e-9), restarted
at every breakpoint of the drives' piecewise laws (their acceleration jumps there).
Same drives, sensors, loop and metrics as the flexible crane.

Slewing (``slewing=True``, or a scenario with a slewing law): the jib turns by theta(t)
about the z axis through (0, 0) (the slew drive), the pivot is at
R_z(theta) (x_T, 0, z_track) and the pendulum is spherical. In the slewing frame
(e_r, e_t, e_z) the rope direction is

    n(a, b) = (sin a cos b, sin b, -cos a cos b)

(a: the radial sway, in the vertical plane of the jib; b: out of it); the equations
(docs/control.md, "The rigid slewing pendulum") are the projections of Newton's law
m p'' = -T n + m g on the tangent vectors n_a, n_b of the sphere:

    L cos(b)^2 a'' = -K . n_a,     L b'' = -K . n_b,     T = -m K . n

with K the payload's inertial acceleration without the a'', b'' terms, minus g, written
in the turning frame (relative acceleration + Coriolis 2 w x v + Euler w' x r +
centrifugal w x (w x r), w = theta' e_z). With b = b' = 0 and no slew rate or
acceleration this is the planar equation above term by term, and the planar
right-hand side is then used itself, so a crane that does not slew gives the planar
numbers exactly.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import solve_ivp

from ..constants import G
from .crane_limits import scenario_slew_limits
from .drives import (
    HOIST_LIMITS,
    TROLLEY_LIMITS,
    DriveLimits,
    Segment,
    SpeedDrive,
    drives_at_rest,
    slew_drive_at_rest,
)
from .sensors import sway_components

if TYPE_CHECKING:
    from ..scenario.build import Setup

__all__ = [
    "RigidPlant",
    "pendulum_frequency",
    "slew_torque",
    "slewing_pendulum_rhs",
    "slewing_scenario",
]


def slewing_scenario(setup: Setup) -> bool:
    """True when the scenario's set-up has a slewing law (``CraneParts.slew_law``)."""
    return getattr(setup.parts, "slew_law", None) is not None


def slew_torque(x_T: float, T: float, n_t: float) -> float:
    """Torque about z [N m] the slew drive exerts to carry the rigid pendulum: the
    trolley point at radius x_T [m] holds the rope's top with the force -T n (T [N] the
    rope force, n the rope direction down to the payload, n_t its tangential component),
    so tau = (r_P x (-T n))_z = -x_T T n_t (the jib itself is massless here). It equals
    the rate of the payload's angular momentum about z (gravity has no moment about z)."""
    return -x_T * T * n_t


def slewing_pendulum_rhs(
    y: np.ndarray | list[float],
    g: float,
    x: tuple[float, float, float],
    L: tuple[float, float, float],
    th: tuple[float, float, float],
) -> tuple[list[float], float]:
    """([a', a'', b', b''], T/m) of the rigid slewing pendulum (module docstring) at the
    state y = [a, a', b, b'] [rad, rad/s], with the drives' x = (x_T, x_T', x_T'') [m],
    L = (L, L', L'') [m] and th = (theta, theta', theta'') [rad] (theta itself does not
    enter: the equations are written in the turning frame); T/m [N/kg] the rope force
    per payload mass."""
    a, ad, b, bd = (float(v) for v in y)
    xT, xd, xdd = x
    Lr, Ld, Ldd = L
    w, wd = th[1], th[2]
    sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
    n = (sa * cb, sb, -ca * cb)
    na = (ca * cb, 0.0, sa * cb)  # dn/da, |n_a| = cos b
    nb = (-sa * sb, cb, ca * sb)  # dn/db, unit, normal to n_a
    # second derivatives of n: n_aa, n_ab, n_bb (= -n)
    naa = (-sa * cb, 0.0, ca * cb)
    nab = (-ca * sb, 0.0, -sa * sb)
    nd = tuple(na[i] * ad + nb[i] * bd for i in range(3))
    curv = tuple(naa[i] * ad * ad + 2.0 * nab[i] * ad * bd - n[i] * bd * bd for i in range(3))
    # position and velocity relative to the turning frame (radial, tangential parts)
    rr, rt = xT + Lr * n[0], Lr * n[1]
    vr, vt = xd + Ld * n[0] + Lr * nd[0], Ld * n[1] + Lr * nd[1]
    # K = relative acceleration without a'', b'' + Coriolis + Euler + centrifugal - g
    K = [
        xdd + Ldd * n[0] + 2.0 * Ld * nd[0] + Lr * curv[0] - 2.0 * w * vt - wd * rt - w * w * rr,
        Ldd * n[1] + 2.0 * Ld * nd[1] + Lr * curv[1] + 2.0 * w * vr + wd * rr - w * w * rt,
        Ldd * n[2] + 2.0 * Ld * nd[2] + Lr * curv[2] + g,
    ]
    add = -(K[0] * na[0] + K[2] * na[2]) / (Lr * cb * cb)
    bdd = -(K[0] * nb[0] + K[1] * nb[1] + K[2] * nb[2]) / Lr
    # the rope force: the payload's full acceleration minus g along -n; the a'', b''
    # terms are normal to n, and n'' . n contributions are in curv
    T_m = -(K[0] * n[0] + K[1] * n[1] + K[2] * n[2])
    return [ad, add, bd, bdd], T_m


def pendulum_frequency(
    L: float, g: float = G, hook_mass: float = 1.0, rope_mass: float = 0.0
) -> float:
    """Angular frequency [rad/s] of the first sway mode of a rope of length L [m] with a
    hook mass [kg] at its end: sqrt(g/L) for a massless rope, with Rayleigh's correction
    (M + m/2)/(M + m/3) for a rope of mass m [kg] (uniform, inextensible)."""
    if not L > 0:
        raise ValueError(f"rope length {L!r} must be > 0 [m]")
    corr = 1.0 if rope_mass <= 0 else (hook_mass + rope_mass / 2) / (hook_mass + rope_mass / 3)
    return math.sqrt(g / L * corr)


class RigidPlant:
    """The rigid-pendulum crane; a ``plant.Plant`` as ``loop.FlexiblePlant``.

    ``slewing``: give the plant the slew drive (``slew``, limits ``slew_limits``) and
    the slewing measurements (``sensors.SLEW_MEASUREMENTS``); None: when the scenario
    has a slewing law."""

    kind = "rigid"

    def __init__(
        self,
        setup: Setup,
        trolley_limits: DriveLimits = TROLLEY_LIMITS,
        hoist_limits: DriveLimits = HOIST_LIMITS,
        *,
        slew_limits: DriveLimits | None = None,
        slewing: bool | None = None,
        rtol: float = 1e-9,
        atol: float = 1e-12,
    ) -> None:
        self.setup = setup
        self.trolley_limits = trolley_limits
        self.hoist_limits = hoist_limits
        # None: the scenario's crane data ([structure] slew_max_*; control/crane_limits.py)
        self.slew_limits = (
            scenario_slew_limits(setup.scenario) if slew_limits is None else slew_limits
        )
        self.slewing = slewing_scenario(setup) if slewing is None else bool(slewing)
        self.g = -float(setup.parts.gravity[2])
        self.m = float(setup.parts.hook_mass)
        self.z = float(setup.track_height)
        self.rtol, self.atol = rtol, atol

    def reset(self) -> None:
        """The pendulum at rest at the scenario's start (t = 0)."""
        su = self.setup
        self.trolley, self.hoist = drives_at_rest(su.parts, self.trolley_limits, self.hoist_limits)
        self.slew: SpeedDrive | None = (
            slew_drive_at_rest(su.parts, self.slew_limits) if self.slewing else None
        )
        self.t = 0.0
        # theta [rad], theta' [rad/s] (the radial sway a), then b, b' out of the jib's plane
        self.y = np.zeros(4)
        self.nfev = 0

    def _rhs(self, t: float, y: np.ndarray, seg_x: Segment, seg_L: Segment) -> list[float]:
        th, om = y
        L, Ld, _ = seg_L.eval(t)
        a = seg_x.eval(t)[2]
        return [om, -(2.0 * Ld * om + self.g * math.sin(th) + a * math.cos(th)) / L]

    def _rhs3(
        self, t: float, y: np.ndarray, seg_x: Segment, seg_L: Segment, seg_th: Segment
    ) -> list[float]:
        return slewing_pendulum_rhs(y, self.g, seg_x.eval(t), seg_L.eval(t), seg_th.eval(t))[0]

    def _drives(self) -> tuple[SpeedDrive, ...]:
        return (self.trolley, self.hoist) + ((self.slew,) if self.slew is not None else ())

    def advance(self, t1: float) -> None:
        """Integrate to t1 [s] (DOP853, restarted at every breakpoint of the drives' laws)."""
        t0 = self.t
        bps = sorted(
            {s.t0 for d in self._drives() for s in d.segments if t0 + 1e-12 < s.t0 < t1 - 1e-12}
        )
        y = self.y
        for a, b in zip([t0] + bps, bps + [t1]):
            # evaluate the laws strictly inside (a, b): their acceleration is constant-form there
            mid = 0.5 * (a + b)
            segs = (self.trolley.segment_at(mid), self.hoist.segment_at(mid))
            seg_th = self.slew.segment_at(mid) if self.slew is not None else None
            turning = seg_th is not None and not (
                seg_th.kind == "acc" and seg_th.v0 == 0.0 and seg_th.a == 0.0
            )
            if turning or y[2] != 0.0 or y[3] != 0.0:
                sol = solve_ivp(
                    self._rhs3,
                    (a, b),
                    y,
                    method="DOP853",
                    rtol=self.rtol,
                    atol=self.atol,
                    args=(*segs, seg_th or Segment(a, 0.0, 0.0)),
                )
                y_new = sol.y[:, -1]
            else:
                # in the jib's plane and not turning: the planar equation (exactly the
                # planar plant's numbers; b = b' = 0 stays so)
                sol = solve_ivp(
                    self._rhs,
                    (a, b),
                    y[:2],
                    method="DOP853",
                    rtol=self.rtol,
                    atol=self.atol,
                    args=segs,
                )
                y_new = np.array([sol.y[0, -1], sol.y[1, -1], 0.0, 0.0])
            if not sol.success:  # pragma: no cover
                raise RuntimeError(f"rigid pendulum: {sol.message}")
            y = y_new
            self.nfev += sol.nfev
        self.y = np.array(y)
        self.t = float(t1)

    def truth(self) -> dict[str, float]:
        """True values of the measurements at ``t`` (no structure: tip deflection 0)."""
        t = self.t
        if self.slew is None:
            return self._truth_planar(t)
        a, ad, b, bd = (float(v) for v in self.y)
        x = self.trolley(t)
        L = self.hoist(t)
        th = self.slew(t)
        if th[0] == 0.0 and th[1] == 0.0 and b == 0.0 and bd == 0.0:
            # not turned, in the jib's plane: the planar numbers themselves
            zero = {"slew_angle": 0.0, "slew_rate": 0.0, "sway_tangential": 0.0}
            return (
                self._truth_planar(t)
                | zero
                | {
                    "sway_tangential_rate": 0.0,
                    "payload_y": 0.0,
                    "slew_torque": 0.0,
                    "slew_power": 0.0,
                }
            )
        (_, _, _, _), T_m = slewing_pendulum_rhs(self.y, self.g, x, L, th)
        sa, ca, sb, cb = math.sin(a), math.cos(a), math.sin(b), math.cos(b)
        n = (sa * cb, sb, -ca * cb)
        nd = (ca * cb * ad - sa * sb * bd, cb * bd, sa * cb * ad + ca * sb * bd)
        # chord and its rate in the turning frame, then inertial (rotated by theta)
        dr, dt, dz = (L[0] * n[i] for i in range(3))
        vr, vt, vz = (L[1] * n[i] + L[0] * nd[i] for i in range(3))
        c, s = math.cos(th[0]), math.sin(th[0])
        w = th[1]
        d = (c * dr - s * dt, s * dr + c * dt, dz)
        # inertial rate of the chord: rotated relative rate + w e_z x d
        dv = (c * vr - s * vt - w * d[1], s * vr + c * vt + w * d[0], vz)
        rad, rad_rate, tan, tan_rate = sway_components(d, dv, th[0], w)
        px, py = c * x[0] + d[0], s * x[0] + d[1]
        torque = slew_torque(x[0], self.m * T_m, n[1])
        return {
            "t": t,
            "trolley_position": x[0],
            "trolley_speed": x[1],
            "rope_length": L[0],
            "rope_speed": L[1],
            "rope_angle": rad,
            "sway_angle": rad,
            "sway_rate": rad_rate,
            "payload_x": px,
            "payload_z": self.z + dz,
            "tension": self.m * T_m,
            "tip_deflection": 0.0,
            "n_elements": 0,
            "slew_angle": th[0],
            "slew_rate": w,
            "sway_tangential": tan,
            "sway_tangential_rate": tan_rate,
            "payload_y": py,
            "slew_torque": torque,
            "slew_power": torque * w,
        }

    def _truth_planar(self, t: float) -> dict[str, float]:
        th, om = (float(v) for v in self.y[:2])
        x, xd, xdd = self.trolley(t)
        L, Ld, Ldd = self.hoist(t)
        px, pz = x + L * math.sin(th), self.z - L * math.cos(th)
        T = self.m * (self.g * math.cos(th) + L * om * om - Ldd - xdd * math.sin(th))
        return {
            "t": t,
            "trolley_position": x,
            "trolley_speed": xd,
            "rope_length": L,
            "rope_speed": Ld,
            "rope_angle": th,
            "sway_angle": th,
            "sway_rate": om,
            "payload_x": px,
            "payload_z": pz,
            "tension": T,
            "tip_deflection": 0.0,
            "n_elements": 0,
        }

    def peak_stress(self) -> dict[str, float]:
        """No structure: NaN."""
        return {"peak_stress": math.nan, "final_stress": math.nan}

    def extras(self) -> dict[str, float]:
        """The number of right-hand-side evaluations so far."""
        return {"rhs_evaluations": self.nfev}
