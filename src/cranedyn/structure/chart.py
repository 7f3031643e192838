"""A tower crane's load chart (rated payload against radius) as crane data (SI: N, m).

The T8063's published figures (paper, section 5): maximum load 125 kN, rated load moment
4100 kN m, 36 kN at the 80 m radius, trolley + hook block 30.44 kN. The manufacturer's
chart itself is not public; the chart model runs through those points:

    Q(r) = Q_max                        for r_min <= r <= r1 = M_rated / Q_max
    Q(r) = A / (r - r0)                 for r1 <= r <= r_max

with A, r0 such that Q(r1) = Q_max and Q(r_max) = Q_tip (continuous, decreasing; the
load moment Q r never exceeds M_rated). Q is the payload's weight; the hook block's
``hook_weight`` hangs in addition (it is part of every lift).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class LoadChart:
    """max_load Q_max [N], rated_moment M_rated [N m], tip_load Q(r_max) [N],
    min_radius / max_radius [m] the trolley's range, hook_weight [N] trolley + hook."""

    max_load: float = 125e3
    rated_moment: float = 4100e3
    tip_load: float = 36e3
    min_radius: float = 2.5
    max_radius: float = 80.0
    hook_weight: float = 30.44e3

    def __post_init__(self) -> None:
        for f in ("max_load", "rated_moment", "tip_load", "min_radius", "max_radius"):
            if not getattr(self, f) > 0:
                raise ValueError(f"load chart: {f} must be > 0, got {getattr(self, f)}")
        if not self.hook_weight >= 0:
            raise ValueError(f"load chart: hook_weight must be >= 0, got {self.hook_weight}")
        if not self.min_radius < self.full_load_radius <= self.max_radius:
            raise ValueError(
                "load chart: rated_moment / max_load must lie in (min_radius, max_radius]"
            )
        if not self.tip_load <= self.max_load:
            raise ValueError("load chart: tip_load must be <= max_load")

    @property
    def full_load_radius(self) -> float:
        """r1 = M_rated / Q_max [m], the outermost radius of the full load."""
        return self.rated_moment / self.max_load

    @property
    def r0(self) -> float:
        """The hyperbola's pole r0 [m]."""
        r1 = self.full_load_radius
        if self.tip_load == self.max_load:
            return 0.0
        return (self.max_load * r1 - self.tip_load * self.max_radius) / (
            self.max_load - self.tip_load
        )

    @property
    def a(self) -> float:
        """The hyperbola's constant A = Q_tip (r_max - r0) [N m]."""
        return self.tip_load * (self.max_radius - self.r0)

    def capacity(self, r: ArrayLike) -> float | np.ndarray:
        """Rated payload weight [N] at radius r [m] (float or array); 0 off the jib."""
        r = np.asarray(r, dtype=float)
        with np.errstate(divide="ignore"):
            q = np.where(
                r <= self.full_load_radius, self.max_load, self.a / np.maximum(r - self.r0, 1e-9)
            )
        q = np.where((r < self.min_radius - 1e-9) | (r > self.max_radius + 1e-9), 0.0, q)
        return float(q) if q.ndim == 0 else q

    def points(self, step: float = 5.0) -> np.ndarray:
        """Radii [m] of the chart's check points: r_min, r1 and every ``step`` m from
        the first multiple of it above r_min to r_max (r_max included), sorted."""
        r = np.arange(step * np.ceil(self.min_radius / step), self.max_radius, step)
        r = np.concatenate([[self.min_radius, self.full_load_radius, self.max_radius], r])
        return np.unique(np.round(r, 9))


#: The T8063 chart model (paper, section 5).
T8063_CHART = LoadChart()
