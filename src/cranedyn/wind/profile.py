"""Mean wind speed over height: power law or logarithmic profile (docs/wind.md).

    power:  U(z) = U_ref (z / z_ref)^alpha
    log:    U(z) = U_ref ln(z / z0) / ln(z_ref / z0)

Both are clipped below ``z_min`` (the profiles are singular or zero at the ground; a
crane's lowest wetted point, the hook near the ground, still sees U(z_min)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

PROFILES = ("power", "log")


@dataclass(frozen=True)
class MeanProfile:
    """Mean wind speed U(z) [m/s] over height z [m] above the ground.

    speed: U_ref [m/s] at z_ref [m]; kind: "power" (exponent alpha [-], IEC 61400-1
    default 0.2) or "log" (roughness length z0 [m]); below z_min [m] the speed is U(z_min).
    """

    speed: float
    z_ref: float = 10.0
    kind: str = "power"
    alpha: float = 0.2
    z0: float = 0.05
    z_min: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in PROFILES:
            raise ValueError(f"profile kind must be one of {PROFILES}, got {self.kind!r}")
        if not self.speed >= 0:
            raise ValueError(f"mean speed must be >= 0 m/s, got {self.speed}")
        if not self.z_ref > 0:
            raise ValueError(f"z_ref must be > 0 m, got {self.z_ref}")
        if self.kind == "log" and not (0 < self.z0 < min(self.z_ref, self.z_min)):
            raise ValueError(f"z0 must be in (0, min(z_ref, z_min)) m, got {self.z0}")
        if not self.z_min > 0:
            raise ValueError(f"z_min must be > 0 m, got {self.z_min}")

    def shape(self, z: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The profile's shape p(z) = U(z)/U_ref [-] and dp/dz [1/m] (0 below z_min)."""
        z = np.asarray(z, dtype=float)
        zc = np.maximum(z, self.z_min)
        if self.kind == "power":
            p = (zc / self.z_ref) ** self.alpha
            dp = self.alpha * p / zc
        else:
            den = np.log(self.z_ref / self.z0)
            p = np.log(zc / self.z0) / den
            dp = 1.0 / (zc * den)
        return p, np.where(z > self.z_min, dp, 0.0)

    def speed_at(self, z: ArrayLike) -> np.ndarray:
        """U(z) [m/s]."""
        return self.speed * self.shape(z)[0]
