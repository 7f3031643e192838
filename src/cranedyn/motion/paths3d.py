"""Ideal payload paths in 3D (slewing) and the three drive laws they imply (SI units).

The crane reaches a point by its radius r (the trolley position along the jib), its slew
angle theta about the mast's z axis (counter-clockwise from above, theta = 0 along +x)
and the payload height z; so a 3D path is given in these cylindrical coordinates:

* :class:`WaypointPath3D`: waypoints (r, theta, z); segment k moves all three together,
  c(t) = c_k + (c_{k+1} - c_k) s_k(t), with one normalised jerk-limited S-curve s_k
  (0 -> 1, ``profiles.JerkLimited``) whose speed, acceleration and jerk are the largest
  that keep every axis within its limits (``AxisLimits``). Segment k+1 starts ``blend``
  seconds before segment k ends: the two overlap and the corner between them is rounded
  (lift - slew - lower around an obstacle without stopping at the corners). Summed S-curves
  are exact closed forms, so the laws' rates and accelerations are exact.
* :class:`TablePath3D`: samples (t, x, y, z) in the ground frame, or (t, r, theta, z),
  interpolated per coordinate as a motion table (``tables.Table``: kinds 'rest',
  'clamped', 'natural'); CSV input (``TablePath3D.from_csv``). From Cartesian samples
  the crane's coordinates follow exactly: r = |(x, y)|, r' = (x x' + y y')/r,
  r'' = (x'^2 + y'^2 + x x'' + y y'' - r'^2)/r, theta = atan2(y, x) continued across
  the rows, theta' = (x y' - y x')/r^2, theta'' = (x y'' - y x'')/r^2 - 2 r' theta'/r.
* :class:`SlewedPath`: a planar path (x, z) in the jib's plane carried round by a slew law:
  p = R_z(theta) (x, 0, z).

Both give ``position3d(t)`` and ``sample3d(t_array)`` (positions, velocities,
accelerations, (n, 3)), and, as planar :class:`~.paths.Path` objects, the inertial
(x, z) components (what the planar recorder's ideal_x / ideal_z columns hold).
:func:`drives_from_path3d` gives the trolley, rope-length and slew laws of a
:class:`WaypointPath3D`: x_T = r, theta, L = z_track(r) - z (chain rule as
``paths.drives_from_path``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .law import LawSamples, PlannedLaw
from .paths import Path, ZTrack, track_function, track_one
from .profiles import FunctionLaw, JerkLimited
from .tables import Table, TableError, read_csv_columns

__all__ = [
    "COORDINATES",
    "AxisLimits",
    "SlewedPath",
    "TablePath3D",
    "WaypointPath3D",
    "drives_from_path3d",
]


@dataclass(frozen=True)
class AxisLimits:
    """Speed, acceleration and jerk limits of one axis (SI: m or rad, per s, s^2, s^3)."""

    v_max: float
    a_max: float
    j_max: float

    def __post_init__(self) -> None:
        for k in ("v_max", "a_max", "j_max"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{k} = {v!r}; allowed: > 0")


class _Path3D(Path):
    """Common part: sample3d -> (p, pd, pdd) (n, 3); the planar view is (x, z)."""

    def sample3d(self, t: ArrayLike, /) -> LawSamples:  # pragma: no cover
        raise NotImplementedError

    # the last position3d (t, p): the recorder and the ideal-point observable ask at each
    # output time
    _pos: tuple[float, np.ndarray] | None = None

    def cylindrical_at(self, t: float) -> CylindricalFloats:
        """``cylindrical`` at one time t [s] in Python floats: ((r, r', r''), (theta,
        theta', theta''), (z, z', z'')) [m, rad, s], the numbers of the array form."""
        c = self.cylindrical(np.asarray([t], dtype=float))  # type: ignore[attr-defined]
        return tuple((float(a[0][0]), float(a[1][0]), float(a[2][0])) for a in c)  # type: ignore[return-value]

    def position3d(self, t: float) -> np.ndarray:
        """The ideal payload position (3,) [m] at t [s] (a new array)."""
        memo = self._pos
        if memo is None or memo[0] != t:
            memo = (float(t), self._point3d(np.asarray([t], float))[0])
            self._pos = memo
        return memo[1].copy()

    def _point3d(self, t: np.ndarray) -> np.ndarray:
        """``sample3d(t)``'s positions (n, 3) [m] (subclasses: without the rates)."""
        return self.sample3d(t)[0]

    def sample(self, t: ArrayLike, /) -> LawSamples:
        p, pd, pdd = self.sample3d(t)
        return p[:, [0, 2]], pd[:, [0, 2]], pdd[:, [0, 2]]


def _polar_to_xyz(r: LawSamples, th: LawSamples, z: LawSamples) -> LawSamples:
    """(p, p', p'') (n, 3) of x = r cos theta, y = r sin theta and z, by the chain rule."""
    (r0, r1, r2), (a0, a1, a2), (z0, z1, z2) = r, th, z
    c, s = np.cos(a0), np.sin(a0)
    p = _polar_point(r0, c, s, z0)
    # e_r' = a' e_t, e_t' = -a' e_r: p' = r' e_r + r a' e_t,
    # p'' = (r'' - r a'^2) e_r + (2 r' a' + r a'') e_t
    vr, vt = r1, r0 * a1
    ar, at = r2 - r0 * a1 * a1, 2 * r1 * a1 + r0 * a2
    pd = np.stack([vr * c - vt * s, vr * s + vt * c, z1], -1)
    pdd = np.stack([ar * c - at * s, ar * s + at * c, z2], -1)
    return p, pd, pdd


def _polar_point(r: np.ndarray, c: np.ndarray, s: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The points (n, 3) [m] x = r cos theta, y = r sin theta, z (c, s: cos and sin)."""
    return np.stack([r * c, r * s, z], -1)


class WaypointPath3D(_Path3D):
    """A 3D payload path through waypoints (r [m], theta [rad], z [m]) (module docstring).

    limits: the (r, theta, z) axes' ``AxisLimits``; t_start [s]; blend [s]: the overlap
    of consecutive segments (0: stop at each waypoint), at most half the shorter one.
    """

    def __init__(
        self,
        points: Sequence[Sequence[float]],
        limits: tuple[AxisLimits, AxisLimits, AxisLimits],
        *,
        t_start: float = 0.0,
        blend: float = 0.0,
    ):
        pts = np.asarray(points, float)
        if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 2:
            raise ValueError("points: give >= 2 waypoints [r, theta, z]")
        if not np.all(np.isfinite(pts)):
            raise ValueError("points: every value must be finite")
        if blend < 0:
            raise ValueError(f"blend = {blend} s; allowed: >= 0")
        self.points = pts
        self.limits = limits
        self.t_start = float(t_start)
        self.profiles: list[JerkLimited] = []
        self.deltas: list[np.ndarray] = []
        t = self.t_start
        for k in range(pts.shape[0] - 1):
            d = pts[k + 1] - pts[k]
            if np.all(np.abs(d) < 1e-12):
                raise ValueError(f"points: waypoints {k} and {k + 1} coincide")
            scale = [
                (lim.v_max / abs(dc), lim.a_max / abs(dc), lim.j_max / abs(dc))
                for lim, dc in zip(limits, d)
                if abs(dc) > 1e-12
            ]
            v, a, j = (min(s[i] for s in scale) for i in range(3))
            prof = JerkLimited(0.0, 1.0, v, a, j, t_start=t)
            if self.profiles:
                prev = self.profiles[-1]
                shortest = min(prev.t_end - prev.t_start, prof.t_end - prof.t_start)
                if blend > 0.5 * shortest * (1 + 1e-9):
                    raise ValueError(
                        f"blend = {blend} s is more than half the segment "
                        f"({shortest:.6g} s) at waypoint {k}; allowed: <= {0.5 * shortest:.6g} s"
                    )
            self.profiles.append(prof)
            self.deltas.append(d)
            t = prof.t_end - blend
        self.t_end = self.profiles[-1].t_end
        self.blend = float(blend)

    @property
    def accel_phases(self) -> list[float]:
        return [p for prof in self.profiles for p in prof.accel_phases]

    @property
    def breakpoints(self) -> list[float]:
        return sorted({b for prof in self.profiles for b in prof.breakpoints})

    def cylindrical(self, t: ArrayLike) -> tuple[LawSamples, LawSamples, LawSamples]:
        """(r, theta, z) samples, each (value, rate, acceleration) at the times t."""
        t = np.asarray(t, float)
        if t.size == 1:  # one time (each drive law, each step): see ``_cylindrical_one``
            return self._cylindrical_one(float(t.reshape(-1)[0]), t.shape)
        out = np.zeros((3, 3) + t.shape)  # [axis, derivative, ...]
        out[:, 0] = self.points[0].reshape(3, *([1] * t.ndim))
        for prof, d in zip(self.profiles, self.deltas):
            s = np.array(prof.sample(t))  # (3, ...)
            out += d.reshape(3, 1, *([1] * t.ndim)) * s[None]
        return (
            (out[0, 0], out[0, 1], out[0, 2]),
            (out[1, 0], out[1, 1], out[1, 2]),
            (out[2, 0], out[2, 1], out[2, 2]),
        )

    # the last single time's samples: the trolley, rope-length and slew laws and the
    # recorder's ideal point all ask at a step's end time (a path is a pure function of t)
    _one: tuple[float, tuple[int, ...], tuple] | None = None

    _floats: tuple[float, CylindricalFloats] | None = None  # the last (t, cylindrical_at(t))

    def cylindrical_at(self, t: float) -> CylindricalFloats:
        """``cylindrical`` at one time t [s] in Python floats (memoised for the last t):
        the array form's sum in the same order (elementwise float64 arithmetic: the same
        numbers), over the profiles' scalar ``_at`` (which equals their ``sample``)."""
        tv = float(t)
        memo = self._floats
        if memo is not None and memo[0] == tv:
            return memo[1]
        acc = [[float(self.points[0][a]), 0.0, 0.0] for a in range(3)]
        for prof, d in zip(self.profiles, self.deltas):
            s = prof._at(tv)
            for a in range(3):
                da = float(d[a])
                row = acc[a]
                for k in range(3):
                    row[k] += da * s[k]
        out: CylindricalFloats = (
            (acc[0][0], acc[0][1], acc[0][2]),
            (acc[1][0], acc[1][1], acc[1][2]),
            (acc[2][0], acc[2][1], acc[2][2]),
        )
        self._floats = (tv, out)
        return out

    def _cylindrical_one(
        self, tv: float, shape: tuple[int, ...]
    ) -> tuple[LawSamples, LawSamples, LawSamples]:
        """``cylindrical`` at one time tv [s], as arrays of ``shape`` (read-only, shared
        by the calls at the same tv): the array form's sum in the same order, in Python
        floats (elementwise float64 arithmetic: the same numbers), over the profiles'
        scalar ``_at`` (which equals their ``sample``)."""
        memo = self._one
        if memo is not None and memo[0] == tv and memo[1] == shape:
            return memo[2]
        # [axis, derivative, ...] as the array form
        arr = np.array(self.cylindrical_at(tv)).reshape((3, 3, *shape))
        arr.flags.writeable = False
        out = (
            (arr[0, 0], arr[0, 1], arr[0, 2]),
            (arr[1, 0], arr[1, 1], arr[1, 2]),
            (arr[2, 0], arr[2, 1], arr[2, 2]),
        )
        self._one = (tv, shape, out)
        return out

    def sample3d(self, t: ArrayLike, /) -> LawSamples:
        r, th, z = self.cylindrical(np.atleast_1d(np.asarray(t, float)))
        return _polar_to_xyz(r, th, z)

    def _point3d(self, t: np.ndarray) -> np.ndarray:
        # the positions of ``sample3d`` (the same samples and expressions), without the
        # rates and accelerations: the recorder's ideal point at each output (~48 -> ~20 us)
        r, th, z = self.cylindrical(t)
        return _polar_point(r[0], np.cos(th[0]), np.sin(th[0]), z[0])


#: a 3D path at one time: ((r, r', r''), (theta, theta', theta''), (z, z', z'')), floats
CylindricalFloats = tuple[
    tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]
]

#: the column sets of a 3D path table (SI: t [s], x, y, z, r [m], theta [rad])
COORDINATES = {"cartesian": ("t", "x", "y", "z"), "cylindrical": ("t", "r", "theta", "z")}
# a row's interpolated angle is continued from the row before: the path must not turn
# by half a turn (or come near the mast axis) between two rows
_MAX_ROW_TURN = 0.5 * math.pi


class TablePath3D(_Path3D):
    """A 3D payload path through samples (module docstring): ``a, b, z`` are x, y, z [m]
    (``coordinates = "cartesian"``, the ground frame) or r [m], theta [rad], z [m]
    (``"cylindrical"``) at the times t [s]; ``kind`` the tables' interpolation."""

    def __init__(
        self,
        t: ArrayLike,
        a: ArrayLike,
        b: ArrayLike,
        z: ArrayLike,
        *,
        coordinates: str = "cartesian",
        kind: str = "rest",
        name: str = "3D path table",
    ):
        if coordinates not in COORDINATES:
            raise TableError(
                f"{name}: unknown coordinates {coordinates!r}; allowed: {', '.join(COORDINATES)}"
            )
        cols = COORDINATES[coordinates]
        self.coordinates = coordinates
        self.laws = tuple(
            Table(t, v, kind=kind, name=f"{name} ({c})") for c, v in zip(cols[1:], (a, b, z))
        )
        self.t_start, self.t_end = self.laws[0].t_start, self.laws[0].t_end
        knots = self.laws[0].t_knots
        if coordinates == "cartesian":
            x, y = self.laws[0].x_knots, self.laws[1].x_knots
            r = np.hypot(x, y)
            if (r < 1e-6).any():
                i = int(np.argmax(r < 1e-6))
                raise TableError(
                    f"{name}: row {i + 1} (t = {knots[i]!r} s) is on the mast axis (x = y = "
                    "0); allowed: points off the axis (the slew angle is undefined there)"
                )
            self._theta_knots = np.unwrap(np.arctan2(y, x))
        else:
            self._theta_knots = self.laws[1].x_knots
        # the interpolated path between rows: no half turn about the mast (the angle of
        # the Cartesian form is continued from the row before)
        tt = np.linspace(knots[:-1], knots[1:], 9, axis=-1).ravel()
        th = self.cylindrical(tt)[1][0].reshape(-1, 9)
        turn = np.abs(th - self._theta_knots[:-1, None]).max(axis=1)
        if coordinates == "cartesian" and (turn > _MAX_ROW_TURN).any():
            i = int(np.argmax(turn > _MAX_ROW_TURN))
            raise TableError(
                f"{name}: the path turns by {math.degrees(turn[i]):.4g} degrees about the "
                f"mast between rows {i + 1} and {i + 2} (t = {knots[i]!r} .. "
                f"{knots[i + 1]!r} s); allowed: at most {math.degrees(_MAX_ROW_TURN):g} "
                "degrees (add rows)"
            )

    @classmethod
    def from_csv(
        cls, path: str | os.PathLike[str], *, coordinates: str = "cartesian", kind: str = "rest"
    ) -> TablePath3D:
        """From a CSV file with the columns of ``COORDINATES[coordinates]`` (SI units)."""
        where = f"CSV file {str(path)!r}"
        if coordinates not in COORDINATES:
            raise TableError(
                f"{where}: unknown coordinates {coordinates!r}; allowed: {', '.join(COORDINATES)}"
            )
        names = COORDINATES[coordinates]
        cols = read_csv_columns(path, names)
        return cls(*(cols[c] for c in names), coordinates=coordinates, kind=kind, name=where)

    @property
    def min_knot_spacing(self) -> float:
        return self.laws[0].min_knot_spacing

    @property
    def breakpoints(self) -> list[float]:
        return self.laws[0].breakpoints

    def cylindrical(self, t: ArrayLike) -> tuple[LawSamples, LawSamples, LawSamples]:
        """(r, theta, z) samples, each (value, rate, acceleration) at the times t."""
        t = np.asarray(t, float)
        a, b, z = (law.sample(t) for law in self.laws)
        if self.coordinates == "cylindrical":
            return a, b, z
        (x, x1, x2), (y, y1, y2) = a, b
        r = np.hypot(x, y)
        r1 = (x * x1 + y * y1) / r
        r2 = (x1 * x1 + y1 * y1 + x * x2 + y * y2 - r1 * r1) / r
        # the angle continued from the row at or before t (rows < 90 degrees apart)
        k = np.clip(np.searchsorted(self.laws[0].t_knots, t, side="right") - 1, 0, None)
        k = np.minimum(k, self._theta_knots.size - 1)
        ref = self._theta_knots[k]
        th = ref + np.angle(np.exp(1j * (np.arctan2(y, x) - ref)))
        th1 = (x * y1 - y * x1) / (r * r)
        th2 = (x * y2 - y * x2) / (r * r) - 2.0 * r1 * th1 / r
        return (r, r1, r2), (th, th1, th2), z

    def sample3d(self, t: ArrayLike, /) -> LawSamples:
        t = np.atleast_1d(np.asarray(t, float))
        if self.coordinates == "cartesian":
            (x, x1, x2), (y, y1, y2), (z, z1, z2) = (law.sample(t) for law in self.laws)
            return (
                np.stack([x, y, z], -1),
                np.stack([x1, y1, z1], -1),
                np.stack([x2, y2, z2], -1),
            )
        return _polar_to_xyz(*self.cylindrical(t))


class SlewedPath(_Path3D):
    """A planar path (x, z) in the jib's plane turned by a slew law: R_z(theta) (x, 0, z)."""

    def __init__(self, path: Path, slew: PlannedLaw):
        self.base, self.slew = path, slew
        self.t_start = min(path.t_start, slew.t_start)
        self.t_end = max(path.t_end, slew.t_end)

    @property
    def accel_phases(self) -> list[float]:
        return self.base.accel_phases + self.slew.accel_phases

    def sample3d(self, t: ArrayLike, /) -> LawSamples:
        t = np.atleast_1d(np.asarray(t, float))
        p, pd, pdd = self.base.sample(t)
        r = (p[:, 0], pd[:, 0], pdd[:, 0])
        z = (p[:, 1], pd[:, 1], pdd[:, 1])
        return _polar_to_xyz(r, self.slew.sample(t), z)


def drives_from_path3d(
    path: WaypointPath3D | TablePath3D, z_track: ZTrack
) -> tuple[FunctionLaw, FunctionLaw, FunctionLaw]:
    """``(trolley_law, rope_length_law, slew_law)`` of a 3D path: x_T = r, L = z_track(r)
    - z with L' = z_t' r' - z', L'' = z_t'' r'^2 + z_t' r'' - z'' (z_t' = dz_track/dr),
    and theta (``z_track``: see ``paths.track_function``)."""
    zt = track_function(z_track)

    def trolley(t: np.ndarray) -> LawSamples:
        return path.cylindrical(t)[0]

    def rope(t: np.ndarray) -> LawSamples:
        (r, r1, r2), _, (z, z1, z2) = path.cylindrical(t)
        h, h1, h2 = zt(r)
        return h - z, h1 * r1 - z1, h2 * r1**2 + h1 * r2 - z2

    def slew(t: np.ndarray) -> LawSamples:
        return path.cylindrical(t)[1]

    # the three laws at one time (each step asks at one t): the path's cylindrical
    # samples as Python floats, and ``rope``'s expressions on them elementwise in the
    # same order (r1**2 as numpy's square, r1 * r1) over the track's one-point form:
    # the same numbers without the arrays
    zt_one = track_one(zt)
    cyl = path.cylindrical_at

    def trolley_one(t: float) -> tuple[float, float, float]:
        return cyl(t)[0]

    def rope_one(t: float) -> tuple[float, float, float]:
        (r, r1, r2), _, (z, z1, z2) = cyl(t)
        h, h1, h2 = zt_one(r)
        return h - z, h1 * r1 - z1, h2 * (r1 * r1) + h1 * r2 - z2

    def slew_one(t: float) -> tuple[float, float, float]:
        return cyl(t)[1]

    laws = tuple(
        FunctionLaw(
            fn,
            t_start=path.t_start,
            t_end=path.t_end,
            accel_phases=path.accel_phases,
            breakpoints=path.breakpoints,
            min_knot_spacing=path.min_knot_spacing,
            name=name,
            one=one,
        )
        for fn, name, one in (
            (trolley, "Path3DTrolley", trolley_one),
            (rope, "Path3DRopeLength", rope_one),
            (slew, "Path3DSlew", slew_one),
        )
    )
    return laws[0], laws[1], laws[2]
