"""Path-error measures: how far a payload trajectory is from its ideal path.

The comparison points are the outputs j = 1..n at times t_j, with the payload at r_j
and the ideal path at r*(t_j) (both [m], global frame, x along the jib, z up). The
ideal path's curve is Gamma = {r*(t) : t_s <= t <= t_e} (t_s, t_e [s]: when the motion
starts and stops; the path holds its end points outside). docs/outputs.md lists the
summary keys; docs/scenarios.md ("The paper's numbers") shows how they differ.

* time-synchronous error (the paper's Eq. 27 as we read it; ``rmse_m``):
  e_j = |r_j - r*(t_j)|,  RMSE = sqrt( (1/n) sum_j e_j^2 );
* its horizontal and height parts, e_h,j = |(x, y)_j - (x*, y*)(t_j)| and
  e_z,j = z_j - z*(t_j), with RMSE^2 = RMSE_h^2 + RMSE_z^2 exactly (Pythagoras per
  point); the mean of e_z is the height bias (rope stretch, jib deflection);
* closest distance to the path (geometric, independent of timing):
  d_j = min over r in Gamma of |r_j - r|,  RMSE_closest = sqrt( (1/n) sum_j d_j^2 );
  d_j <= e_j always (r*(t_j) is on Gamma), and d_j = 0 for a payload that runs along
  the path early or late;
* while moving: the same over the comparison points with t_s <= t_j <= t_e only.

Gamma is replaced by a polyline through points of the path (:func:`path_polyline`,
at most 2 cm apart); the distance to a polyline is computed exactly
(:class:`Polyline`), so the only approximation is the polyline's chord error, at most
kappa h^2 / 8 for a path of curvature kappa [1/m] and vertex spacing h [m]
(5e-5 m for kappa = 1 /m, h = 2 cm; 1e-6 m for paper-curve, kappa <= 0.023 /m).

Everything here works on arrays (no files, no model): the recorder feeds it chunks of
its outputs (``PathErrorStats``), the study in ``bench/rmse_study.py`` whole runs.
"""

from __future__ import annotations

import itertools
import math
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import cKDTree

__all__ = [
    "PathErrorStats",
    "Polyline",
    "path_polyline",
    "rms",
    "synchronous_errors",
]

#: [m] vertex spacing of the ideal path's polyline (chord error kappa h^2 / 8, above)
POLYLINE_SPACING = 0.02
#: the most vertices a polyline gets (a longer path gets a wider spacing)
MAX_VERTICES = 200_000


class SampledPath(Protocol):
    """What a path must offer (``motion.paths.Path``): ``sample(t) -> (p, pd, pdd)`` with
    ``p`` of shape (n, 2) = (x, z) [m], and when it starts and stops [s]."""

    @property
    def t_start(self) -> float: ...

    @property
    def t_end(self) -> float: ...

    def sample(self, t: ArrayLike, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


def rms(values: ArrayLike) -> float:
    """sqrt(mean(v^2)) of an array (NaN for an empty one), in the values' unit."""
    v = np.asarray(values, float)
    return math.sqrt(float(np.mean(v * v))) if v.size else math.nan


def synchronous_errors(actual: ArrayLike, ideal: ArrayLike) -> np.ndarray:
    """e_j = |r_j - r*(t_j)| [m] of rows of positions (n, 2) or (n, 3) [m]."""
    a, b = np.asarray(actual, float), np.asarray(ideal, float)
    return np.asarray(np.linalg.norm(a - b, axis=-1))


def _as_xyz(p: ArrayLike) -> np.ndarray:
    """Rows (x, z) in the XOZ plane -> (x, 0, z); rows (x, y, z) unchanged."""
    a = np.atleast_2d(np.asarray(p, float))
    if a.shape[-1] == 2:
        return np.column_stack([a[:, 0], np.zeros(len(a)), a[:, 1]])
    if a.shape[-1] != 3:
        raise ValueError(f"positions must be rows of (x, z) or (x, y, z) [m], got shape {a.shape}")
    return a


class Polyline:
    """A polyline through ``vertices`` ((m, 2) = (x, z) or (m, 3) = (x, y, z) [m]) and the
    exact distance of points to it.

    For a point p, the nearest vertex (k-d tree) is at d_v, so the true distance d is
    at most d_v. Let the segment [a, b] (length <= h, the longest segment) attain d at
    q: if q is an end point, that vertex is at d <= d_v from p; else p - q is normal to
    the segment and the end point nearer to q is within h/2 of q, so at most
    sqrt(d^2 + h^2/4) <= sqrt(d_v^2 + h^2/4) from p (Pythagoras). So the segments that
    touch a vertex within sqrt(d_v^2 + h^2/4) of p contain the answer (a thin shell
    beyond d_v for a point far from the path, not d_v + h), and the point-to-segment
    distance over those few is exact (not an approximation by the vertices)."""

    def __init__(self, vertices: ArrayLike) -> None:
        v = _as_xyz(vertices)
        if not np.isfinite(v).all() or len(v) == 0:
            raise ValueError("a polyline needs at least one vertex, all finite [m]")
        # drop repeated vertices (a path at rest): zero-length segments add nothing
        keep = np.ones(len(v), bool)
        keep[1:] = np.any(np.diff(v, axis=0) != 0.0, axis=1)
        self.vertices = v[keep]
        seg = np.diff(self.vertices, axis=0)
        self._d = seg
        self._dd = np.einsum("ij,ij->i", seg, seg)
        self.h_max = float(np.sqrt(self._dd.max())) if len(seg) else 0.0
        self._tree = cKDTree(self.vertices)

    @property
    def length(self) -> float:
        """Total length [m]."""
        return float(np.sqrt(self._dd).sum())

    def distance(self, points: ArrayLike) -> np.ndarray:
        """Distance [m] of each point (rows (x, z) or (x, y, z) [m]) to the polyline
        (NaN for a point that is not finite)."""
        p = _as_xyz(points)
        ok = np.isfinite(p).all(axis=1)
        if not ok.all():
            out = np.full(len(p), np.nan)
            out[ok] = self.distance(p[ok])
            return out
        d_v, _ = self._tree.query(p)
        if len(self._dd) == 0 or len(p) == 0:
            return np.asarray(d_v, float)
        reach = np.sqrt(d_v * d_v + 0.25 * self.h_max * self.h_max)
        near = self._tree.query_ball_point(p, reach * (1 + 1e-9) + 1e-12, return_sorted=False)
        counts = np.fromiter((len(n) for n in near), int, len(p))
        vert = np.fromiter(itertools.chain.from_iterable(near), int, int(counts.sum()))
        # each vertex i touches the segments i - 1 and i (clipped at the ends: a
        # segment twice does no harm); the candidates stay grouped by point
        seg = np.clip(np.column_stack([vert - 1, vert]).ravel(), 0, len(self._dd) - 1)
        owner = np.repeat(np.arange(len(p)), 2 * counts)
        a = self.vertices[seg]
        w = p[owner] - a
        ab = self._d[seg]
        u = np.clip(np.einsum("ij,ij->i", w, ab) / self._dd[seg], 0.0, 1.0)
        r = w - u[:, None] * ab
        dist = np.einsum("ij,ij->i", r, r)
        starts = np.concatenate([[0], np.cumsum(2 * counts)[:-1]])
        return np.asarray(np.sqrt(np.minimum.reduceat(dist, starts)))


def path_polyline(
    path: SampledPath,
    t_last: float | None = None,
    *,
    spacing: float = POLYLINE_SPACING,
    max_vertices: int = MAX_VERTICES,
) -> Polyline:
    """The ideal path's curve Gamma = {r*(t) : t_start <= t <= t_end} as a polyline
    through points uniform in time, no two more than ``spacing`` [m] apart (wider if
    that would need more than ``max_vertices``). A path that never stops (t_end = inf) is taken up to ``t_last``
    [s] (the last comparison point)."""
    t0 = float(path.t_start)
    t1 = float(path.t_end)
    if not math.isfinite(t1):
        if t_last is None or not math.isfinite(t_last):
            raise ValueError("a path that never stops needs t_last [s]")
        t1 = max(t0, float(t_last))
    if not t1 > t0:
        return Polyline(path.sample(np.array([t0]))[0])
    # uniform in time, the chords longest where the path is fastest: a first sampling,
    # refined until no chord is longer than the spacing (a path at rest between two
    # moves leaves repeated vertices, which the polyline drops)
    n = 2001
    pts = _as_xyz(path.sample(np.linspace(t0, t1, n))[0])
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    h = max(spacing, float(chords.sum()) / max_vertices)
    while chords.max() > h and n < max_vertices:
        n = int(min(math.ceil((n - 1) * 1.02 * chords.max() / h) + 1, max_vertices))
        pts = _as_xyz(path.sample(np.linspace(t0, t1, n))[0])
        chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    return Polyline(pts)


class PathErrorStats:
    """The measures of the module docstring, accumulated over chunks of comparison points
    (so a long run's outputs are never all in memory).

    ``moving = (t_s, t_e)`` [s] is the motion's window (the "while moving" measures);
    ``polyline`` the ideal path's curve (None: no closest-distance measures)."""

    def __init__(
        self, polyline: Polyline | None, moving: tuple[float, float] = (-math.inf, math.inf)
    ) -> None:
        self.polyline = polyline
        self.moving = (float(moving[0]), float(moving[1]))
        # sums over all points and over the moving window: squares of e, e_h, e_z, d; e_z
        self._sum = np.zeros((2, 5))
        self._n = [0, 0]
        self._dmax = math.nan

    def add(self, t: ArrayLike, actual: ArrayLike, ideal: ArrayLike) -> None:
        """A chunk: times [s] (n,), payload and ideal positions [m] (n, 2) or (n, 3)."""
        tt = np.asarray(t, float)
        a, b = _as_xyz(actual), _as_xyz(ideal)
        diff = a - b
        ez = diff[:, 2]
        eh2 = diff[:, 0] ** 2 + diff[:, 1] ** 2
        e2 = eh2 + ez**2
        if self.polyline is not None:
            d = self.polyline.distance(a)
            if d.size and np.isfinite(d).any():
                m = float(np.nanmax(d))
                self._dmax = m if not (self._dmax >= m) else self._dmax
        else:
            d = np.full(len(tt), math.nan)
        cols = np.column_stack([e2, eh2, ez**2, d**2, ez])
        win = (tt >= self.moving[0] - 1e-9) & (tt <= self.moving[1] + 1e-9)
        self._sum[0] += cols.sum(axis=0)
        self._sum[1] += cols[win].sum(axis=0)
        self._n[0] += len(tt)
        self._n[1] += int(win.sum())

    def result(self) -> dict[str, float | int]:
        """The measures [m] under their summary.json keys (docs/outputs.md)."""

        def root(k: int, i: int) -> float:
            return math.sqrt(self._sum[k, i] / self._n[k]) if self._n[k] else math.nan

        n, nw = self._n
        return {
            "rmse_horizontal_m": root(0, 1),
            "rmse_height_m": root(0, 2),
            "mean_height_error_m": float(self._sum[0, 4] / n) if n else math.nan,
            "rmse_closest_m": root(0, 3),
            "max_closest_distance_m": self._dmax,
            "rmse_while_moving_m": root(1, 0),
            "rmse_height_while_moving_m": root(1, 2),
            "rmse_closest_while_moving_m": root(1, 3),
            "comparison_points_while_moving": nw,
        }
