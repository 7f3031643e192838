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
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.integrate import solve_ivp

from ..constants import G
from .drives import HOIST_LIMITS, TROLLEY_LIMITS, DriveLimits, Segment, drives_at_rest

if TYPE_CHECKING:
    from ..scenario.build import Setup

__all__ = ["RigidPlant", "pendulum_frequency"]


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
    """The rigid-pendulum crane; a ``plant.Plant`` as ``loop.FlexiblePlant``."""

    kind = "rigid"

    def __init__(
        self,
        setup: Setup,
        trolley_limits: DriveLimits = TROLLEY_LIMITS,
        hoist_limits: DriveLimits = HOIST_LIMITS,
        *,
        rtol: float = 1e-9,
        atol: float = 1e-12,
    ) -> None:
        self.setup = setup
        self.trolley_limits = trolley_limits
        self.hoist_limits = hoist_limits
        self.g = -float(setup.parts.gravity[2])
        self.m = float(setup.parts.hook_mass)
        self.z = float(setup.track_height)
        self.rtol, self.atol = rtol, atol

    def reset(self) -> None:
        """The pendulum at rest at the scenario's start (t = 0)."""
        su = self.setup
        self.trolley, self.hoist = drives_at_rest(su.parts, self.trolley_limits, self.hoist_limits)
        self.t = 0.0
        self.y = np.zeros(2)  # theta [rad], theta' [rad/s]
        self.nfev = 0

    def _rhs(self, t: float, y: np.ndarray, seg_x: Segment, seg_L: Segment) -> list[float]:
        th, om = y
        L, Ld, _ = seg_L.eval(t)
        a = seg_x.eval(t)[2]
        return [om, -(2.0 * Ld * om + self.g * math.sin(th) + a * math.cos(th)) / L]

    def advance(self, t1: float) -> None:
        """Integrate to t1 [s] (DOP853, restarted at every breakpoint of the drives' laws)."""
        t0 = self.t
        bps = sorted(
            {
                s.t0
                for d in (self.trolley, self.hoist)
                for s in d.segments
                if t0 + 1e-12 < s.t0 < t1 - 1e-12
            }
        )
        y = self.y
        for a, b in zip([t0] + bps, bps + [t1]):
            # evaluate the laws strictly inside (a, b): their acceleration is constant-form there
            mid = 0.5 * (a + b)
            segs = (self.trolley.segment_at(mid), self.hoist.segment_at(mid))
            sol = solve_ivp(
                self._rhs, (a, b), y, method="DOP853", rtol=self.rtol, atol=self.atol, args=segs
            )
            if not sol.success:  # pragma: no cover
                raise RuntimeError(f"rigid pendulum: {sol.message}")
            y = sol.y[:, -1]
            self.nfev += sol.nfev
        self.y = np.array(y)
        self.t = float(t1)

    def truth(self) -> dict[str, float]:
        """True values of the measurements at ``t`` (no structure: tip deflection 0)."""
        t = self.t
        th, om = (float(v) for v in self.y)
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
