"""Obstacles on the site and the payload path's clearance from them (SI: m, s).

Two shapes, fixed in the ground frame (the mast axis at x = y = 0, z up from the ground):

* :class:`Box`: axis-aligned, corners ``lo`` and ``hi`` (3,);
* :class:`Cylinder`: vertical, axis at ``center`` (x, y), ``radius``, from ``z_min`` to
  ``z_max``.

``distance(p, z_top=None)`` is the signed distance [m] of the obstacle from the points
p (n, 3) -- negative inside -- or, with ``z_top`` (n,), from the vertical segments from
each point up to its z_top (the ideal rope above the payload). For a box, with
q = max(lo - p, p - hi) per axis (the z axis against the segment's interval
[z, z_top]: q_z = max(lo_z - z_top, z - hi_z)), it is |max(q, 0)| + min(max_i q_i, 0),
exact outside (the Euclidean distance) and minus the depth of the deepest axis inside;
for a cylinder the same in (rho - radius, q_z), rho the horizontal distance from the axis.

:func:`clearances` gives, for a sampled path, each obstacle's clearance [m] = distance
minus the required distance, and :func:`first_violation` the first sample with a
negative one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .paths import Path

__all__ = [
    "Box",
    "Cylinder",
    "Obstacle",
    "clearances",
    "first_violation",
    "min_clearance",
    "path_positions",
]


def _combine(parts: Sequence[np.ndarray]) -> np.ndarray:
    """|max(q, 0)| + min(max_i q_i, 0) of the per-axis parts q_i (module docstring),
    elementwise: the sum of squares in the order ``np.linalg.norm`` takes over a stacked
    last axis ((q0^2 + q1^2) + q2^2: the same numbers), without its reduction over an axis
    of 2-3 entries, which cost most of the rope clearance of a run's summary."""
    pos = [np.maximum(q, 0.0) for q in parts]
    sq = pos[0] * pos[0]
    for x in pos[1:]:
        sq = sq + x * x
    top = parts[0]
    for q in parts[1:]:
        top = np.maximum(top, q)
    return np.sqrt(sq) + np.minimum(top, 0.0)


def _dz(z: np.ndarray, z_top: np.ndarray | None, z_min: float, z_max: float) -> np.ndarray:
    hi = z if z_top is None else np.maximum(z, z_top)
    return np.maximum(z_min - hi, z - z_max)


@dataclass(frozen=True)
class Box:
    """An axis-aligned box from ``lo`` to ``hi`` (3,) [m] (module docstring)."""

    name: str
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]

    def __post_init__(self) -> None:
        if not all(
            math.isfinite(a) and math.isfinite(b) and b > a for a, b in zip(self.lo, self.hi)
        ):
            raise ValueError(f"box {self.name!r}: need finite lo < hi on every axis")

    def distance(self, p: np.ndarray, z_top: np.ndarray | None = None) -> np.ndarray:
        """Signed distance [m] from the points (or vertical segments) p (n, 3)."""
        p = np.atleast_2d(np.asarray(p, float))
        lo, hi = np.asarray(self.lo), np.asarray(self.hi)
        qx = np.maximum(lo[0] - p[:, 0], p[:, 0] - hi[0])
        qy = np.maximum(lo[1] - p[:, 1], p[:, 1] - hi[1])
        return _combine([qx, qy, _dz(p[:, 2], z_top, lo[2], hi[2])])


@dataclass(frozen=True)
class Cylinder:
    """A vertical cylinder: axis at ``center`` (x, y) [m], ``radius`` [m], from ``z_min``
    to ``z_max`` [m] (module docstring)."""

    name: str
    center: tuple[float, float]
    radius: float
    z_min: float
    z_max: float

    def __post_init__(self) -> None:
        if not (self.radius > 0 and self.z_max > self.z_min):
            raise ValueError(f"cylinder {self.name!r}: need radius > 0 and z_max > z_min")

    def distance(self, p: np.ndarray, z_top: np.ndarray | None = None) -> np.ndarray:
        """Signed distance [m] from the points (or vertical segments) p (n, 3)."""
        p = np.atleast_2d(np.asarray(p, float))
        rho = np.hypot(p[:, 0] - self.center[0], p[:, 1] - self.center[1])
        return _combine([rho - self.radius, _dz(p[:, 2], z_top, self.z_min, self.z_max)])


Obstacle = Box | Cylinder


def clearances(
    obstacles: Sequence[Obstacle],
    p: np.ndarray,
    required: float,
    z_top: np.ndarray | None = None,
) -> np.ndarray:
    """(n_obstacles, n) clearances [m]: each obstacle's distance from the points (or
    segments up to z_top) p (n, 3) minus ``required`` [m]; negative: too close."""
    if not obstacles:
        return np.zeros((0, len(p)))
    return np.stack([ob.distance(p, z_top) for ob in obstacles]) - float(required)


def first_violation(c: np.ndarray) -> tuple[int, int] | None:
    """(obstacle index, sample index) of the first sample in time with a negative
    clearance in ``c`` (``clearances``), the worst obstacle there; None if none."""
    bad = (c < 0).any(axis=0)
    if not bad.any():
        return None
    j = int(np.argmax(bad))
    return int(np.argmin(c[:, j])), j


def path_positions(path: Path, t: ArrayLike) -> np.ndarray:
    """(n, 3) positions [m] of an ideal payload path at the times t [s]: a 3D path's
    ``sample3d``, a planar path's (x, 0, z) (the jib along +x)."""
    t = np.atleast_1d(np.asarray(t, float))
    sample3d = getattr(path, "sample3d", None)
    if sample3d is not None:
        return np.asarray(sample3d(t)[0], float)
    xz = path.sample(t)[0]
    return np.column_stack([xz[:, 0], np.zeros(len(t)), xz[:, 1]])


def min_clearance(
    obstacles: Sequence[Obstacle], p: np.ndarray, envelope: float
) -> tuple[float, int, int]:
    """(clearance [m], obstacle index, sample index) of the closest approach of the
    sphere of radius ``envelope`` [m] about the points p (n, 3) to any obstacle:
    min (distance - envelope); negative: the sphere reaches into it."""
    c = clearances(obstacles, p, envelope)
    i, j = np.unravel_index(int(np.argmin(c)), c.shape)
    return float(c[i, j]), int(i), int(j)
