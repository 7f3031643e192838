"""The wind field: velocity [m/s] at any time and point, mean + gust + turbulence.

    V(t, r) = (U_ref(t) p(z) + dU_gust(t) + u'(t, z)) e + v'(t, z) e_lat + w'(t, z) e_z

e = (cos beta, sin beta, 0): the horizontal direction the wind blows towards (beta from the
inertial x axis, counter-clockwise seen from above), e_lat = e_z x e; p(z) the profile's
shape (``MeanProfile``); U_ref(t) the reference speed, constant or a ``SpeedTable``; u', v',
w' the turbulence (``TurbulenceBox``). The field depends on (t, z) only (module
``turbulence``), so its gradient is dV/dr = (dV/dz) e_z^T, which the drag tangents use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .gust import OperatingGust, SpeedTable
from .profile import MeanProfile
from .turbulence import TurbulenceBox


@dataclass(frozen=True)
class WindField:
    """Wind velocity V(t, r) [m/s]; direction [rad] as above; table replaces the profile's
    reference speed by U_ref(t); gust adds to all heights; turbulence adds fluctuations."""

    profile: MeanProfile
    direction: float = 0.0
    turbulence: TurbulenceBox | None = None
    gust: OperatingGust | None = None
    table: SpeedTable | None = None

    def frame(self, theta: float = 0.0) -> np.ndarray:
        """Rows e, e_lat, e_z (3, 3): the wind's axes in the frame turned by theta [rad]
        about z (theta = 0: the inertial frame; the slew angle: the jib's frame)."""
        b = self.direction - theta
        c, s = np.cos(b), np.sin(b)
        return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])

    def reference_speed(self, t: float) -> float:
        """U_ref(t) [m/s] at the profile's reference height, without gust and turbulence."""
        return self.table.speed_at(t) if self.table is not None else self.profile.speed

    def components(self, t: float, z: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(u, v, w) (n, 3) [m/s] in the wind's axes at heights z (n,) [m] and d/dz [1/s]."""
        z = np.atleast_1d(np.asarray(z, dtype=float))
        p, dp = self.profile.shape(z)
        ur = self.reference_speed(t)
        du = self.gust.delta(t) if self.gust is not None else 0.0
        val = np.zeros((z.size, 3))
        der = np.zeros((z.size, 3))
        val[:, 0] = ur * p + du
        der[:, 0] = ur * dp
        if self.turbulence is not None:
            tv, td = self.turbulence.sample(t, z)
            val += tv
            der += td
        return val, der

    def velocity(self, t: float, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """V (n, 3) [m/s] at points (n, 3) [m] (inertial, z up from the ground) and
        dV/dz (n, 3) [1/s]."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        val, der = self.components(t, pts[:, 2])
        E = self.frame()
        return val @ E, der @ E

    def speed(self, t: float, z: ArrayLike) -> np.ndarray:
        """Horizontal speed |V_h| [m/s] at heights z [m] (the in-service limit's measure)."""
        val, _ = self.components(t, z)
        return np.hypot(val[:, 0], val[:, 1])
