"""Ideal payload paths in the XOZ plane and the drive laws they imply.

A :class:`Path` gives the payload's ideal position ``p(t) = (x_p(t), z_p(t))`` [m] with
its derivatives: ``path(t) -> (p, pd, pdd)`` (arrays of shape ``(2,)``) and
``path.sample(t_array) -> (p, pd, pdd)`` (arrays of shape ``(n, 2)``).  x runs along the
jib (the radius from the mast axis), z is the height above the ground (up).

Paths are traversed with a point-to-point speed profile on a *path parameter*
``sigma``: ``along="x"`` (default) drives the horizontal coordinate (so the trolley, which
stays above the payload, runs exactly with that profile, e.g. "1 m/s" is the trolley
speed), ``along="arc"`` drives the arc length.  The profile is a :class:`JerkLimited`
S-curve when ``j_max`` is given, a :class:`Trapezoidal` one otherwise, or any scalar
law passed as ``profile`` that goes from the start to the end value of ``sigma``.

:func:`drives_from_path` turns a path into the two drive laws of the crane: the trolley
position ``x_T(t) = x_p(t)`` and the free rope length ``L(t) = z_track(x_T(t)) - z_p(t)``,
with derivatives by the chain rule.
"""

from __future__ import annotations

import bisect
import math
import os
from collections.abc import Callable, Sequence
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .law import LawSamples, PlannedLaw
from .profiles import FunctionLaw, JerkLimited, Trapezoidal
from .tables import Table, read_csv_columns

__all__ = [
    "CurvePath",
    "DrivesPath",
    "OffsetPath",
    "Path",
    "StraightPath",
    "TablePath",
    "TrackFunction",
    "ZTrack",
    "drives_from_path",
    "track_function",
    "track_one",
]

#: the height of the rope's top point along the track: a number (a level track) or a
#: callable ``x -> z`` or ``x -> (z, dz/dx, d2z/dx2)`` [m, -, 1/m]
ZTrack = float | Callable[[float], "float | tuple[float, float, float]"]
#: the vectorised track height ``x_array -> (z, dz/dx, d2z/dx2)`` (see :func:`track_function`)
TrackFunction = Callable[[np.ndarray], LawSamples]
# a path at one time: ((x, z), (x', z'), (x'', z'')) [m, m/s, m/s^2], Python floats
PointSample = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]


class Path:
    """Base class: subclasses implement :meth:`sample`."""

    t_start: float = 0.0
    t_end: float = 0.0

    def sample(self, t: ArrayLike, /) -> LawSamples:  # pragma: no cover
        raise NotImplementedError

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p, pd, pdd = self.sample(np.asarray([t], dtype=float))
        return p[0], pd[0], pdd[0]

    def at(self, t: float, /) -> PointSample:
        """The path at one time t [s] in Python floats: ((x, z), (x', z'), (x'', z''))
        [m, m/s, m/s^2], the numbers of ``sample`` (subclasses evaluate it without
        arrays: the drive laws ask at one time per step)."""
        p, pd, pdd = self.sample(np.asarray([t], dtype=float))
        return (
            (float(p[0, 0]), float(p[0, 1])),
            (float(pd[0, 0]), float(pd[0, 1])),
            (float(pdd[0, 0]), float(pdd[0, 1])),
        )

    @property
    def accel_phases(self) -> list[float]:
        return []

    @property
    def breakpoints(self) -> list[float]:
        return [self.t_start, self.t_end]

    @property
    def min_knot_spacing(self) -> float:
        """The shortest knot interval [s] of a tabulated path (``inf`` for the others)."""
        return math.inf

    @property
    def start_point(self) -> np.ndarray:
        return self(self.t_start)[0]

    @property
    def end_point(self) -> np.ndarray:
        return self(self.t_end)[0]


def _profile(
    length_from: float,
    length_to: float,
    *,
    v_max: float | None,
    a_max: float | None,
    j_max: float | None,
    t_start: float,
    profile: PlannedLaw | None,
    who: str,
) -> PlannedLaw:
    if profile is not None:
        return profile
    if v_max is None or a_max is None:
        raise ValueError(f"{who}: give v_max and a_max (and optionally j_max), or a profile")
    if j_max is None:
        return Trapezoidal(length_from, length_to, v_max, a_max, t_start=t_start)
    return JerkLimited(length_from, length_to, v_max, a_max, j_max, t_start=t_start)


class _ProfiledPath(Path):
    """Common part: a scalar profile ``sigma(t)`` and a geometry ``p(sigma)``."""

    law: PlannedLaw

    @property
    def t_start(self) -> float:  # type: ignore[override]
        return self.law.t_start

    @property
    def t_end(self) -> float:  # type: ignore[override]
        return self.law.t_end

    @property
    def accel_phases(self) -> list[float]:
        return self.law.accel_phases

    @property
    def breakpoints(self) -> list[float]:
        return self.law.breakpoints


class StraightPath(_ProfiledPath):
    """Straight segment ``p0 -> p1`` (points ``(x, z)`` in m) with a speed profile.

    ``along="x"``: the profile drives x from ``x0`` to ``x1`` (needs ``x0 != x1``) and z
    follows linearly; ``along="arc"``: it drives the arc length from 0 to ``|p1 - p0|``.
    """

    def __init__(
        self,
        p0: Sequence[float],
        p1: Sequence[float],
        *,
        v_max: float | None = None,
        a_max: float | None = None,
        j_max: float | None = None,
        t_start: float = 0.0,
        along: str = "x",
        profile: PlannedLaw | None = None,
    ):
        self.p0 = np.asarray(p0, dtype=float).reshape(2)
        self.p1 = np.asarray(p1, dtype=float).reshape(2)
        if not (np.isfinite(self.p0).all() and np.isfinite(self.p1).all()):
            raise ValueError("StraightPath: points must be finite")
        d = self.p1 - self.p0
        self.length = float(np.hypot(*d))
        self.along = along
        if along == "x":
            if d[0] == 0.0:
                raise ValueError(
                    "StraightPath: along='x' needs x0 != x1 (a vertical path); use along='arc'"
                )
            self._dir = d / d[0]  # dp/dx
            self._s0 = self.p0[0]
            s_from, s_to = float(self.p0[0]), float(self.p1[0])
        elif along == "arc":
            if self.length == 0.0:
                raise ValueError("StraightPath: p0 and p1 coincide")
            self._dir = d / self.length
            self._s0 = 0.0
            s_from, s_to = 0.0, self.length
        else:
            raise ValueError(f"StraightPath: along must be 'x' or 'arc', got {along!r}")
        self.law = _profile(
            s_from,
            s_to,
            v_max=v_max,
            a_max=a_max,
            j_max=j_max,
            t_start=t_start,
            profile=profile,
            who="StraightPath",
        )
        # (p0, dp/dsigma, sigma at p0) as Python floats, for ``at``
        self._one_floats = (
            (float(self.p0[0]), float(self.p0[1])),
            (float(self._dir[0]), float(self._dir[1])),
            float(self._s0),
        )

    def sample(self, t: ArrayLike, /) -> LawSamples:
        s, sd, sdd = self.law.sample(t)
        p = self.p0 + (s - self._s0)[:, None] * self._dir
        return p, sd[:, None] * self._dir, sdd[:, None] * self._dir

    def at(self, t: float, /) -> PointSample:
        """``sample``'s expressions at one time in Python floats (elementwise float64
        arithmetic in the same order: the same numbers; ``law(t)`` equals its
        ``sample``)."""
        s, sd, sdd = self.law(t)
        (x0, z0), (dx, dz), s0 = self._one_floats
        u = s - s0
        return (x0 + u * dx, z0 + u * dz), (sd * dx, sd * dz), (sdd * dx, sdd * dz)


def _bernstein_curve(P: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Bezier curve with control points P (m+1, 2) at parameters u (n,)."""
    m = P.shape[0] - 1
    if m < 0:
        return np.zeros((u.size, 2))
    out = np.zeros((u.size, 2))
    for i in range(m + 1):
        b = math.comb(m, i) * u**i * (1 - u) ** (m - i)
        out += b[:, None] * P[i]
    return out


def _gauss_legendre(n: int = 8) -> tuple[np.ndarray, np.ndarray]:
    xg, wg = np.polynomial.legendre.leggauss(n)
    return (xg + 1) / 2, wg / 2


class CurvePath(_ProfiledPath):
    """A Bezier curve (control points ``[(x, z), ...]``, 3 or more; 4 = cubic) traversed
    with a smooth speed profile.

    ``along="x"`` (default) drives x (x(u) must be strictly monotonic along the curve),
    ``along="arc"`` drives the arc length.  The curve parameter ``u(sigma)`` is found by
    Newton iteration (to round-off), and the derivatives follow exactly from
    ``du/dsigma = 1/g'(u)``, ``d2u/dsigma2 = -g''(u)/g'(u)^3`` with ``g = x(u)`` or
    ``g = s(u)``.
    """

    def __init__(
        self,
        points: Sequence[Sequence[float]],
        *,
        v_max: float | None = None,
        a_max: float | None = None,
        j_max: float | None = None,
        t_start: float = 0.0,
        along: str = "x",
        profile: PlannedLaw | None = None,
        n_table: int = 2001,
    ):
        P = np.asarray(points, dtype=float)
        if P.ndim != 2 or P.shape[1] != 2 or P.shape[0] < 3:
            raise ValueError("CurvePath: points must be a list of at least 3 (x, z) pairs")
        if not np.isfinite(P).all():
            raise ValueError("CurvePath: points must be finite")
        self.points = P
        m = P.shape[0] - 1
        self._P1 = m * np.diff(P, axis=0)  # control points of B'
        self._P2 = (m - 1) * np.diff(self._P1, axis=0)  # control points of B''
        if along not in ("x", "arc"):
            raise ValueError(f"CurvePath: along must be 'x' or 'arc', got {along!r}")
        self.along = along
        self._ug = np.linspace(0.0, 1.0, n_table)
        d1 = _bernstein_curve(self._P1, self._ug)
        if along == "x":
            xd = d1[:, 0]
            if not ((xd > 0).all() or (xd < 0).all()):
                raise ValueError(
                    "CurvePath: along='x' needs x strictly monotonic along the "
                    "curve (x'(u) changes sign or vanishes); use along='arc'"
                )
            self._sgn = 1.0 if xd[0] > 0 else -1.0
            self._gg = self._sgn * _bernstein_curve(P, self._ug)[:, 0]
            s_from, s_to = P[0, 0], P[-1, 0]
        else:
            if (np.hypot(d1[:, 0], d1[:, 1]) <= 0).any():
                raise ValueError("CurvePath: the curve has a cusp (zero tangent)")
            self._sgn = 1.0
            xg, wg = _gauss_legendre()
            h = np.diff(self._ug)
            nodes = self._ug[:-1, None] + h[:, None] * xg[None, :]
            sp = np.hypot(*_bernstein_curve(self._P1, nodes.ravel()).T).reshape(nodes.shape)
            self._gg = np.concatenate([[0.0], np.cumsum((sp * wg).sum(axis=1) * h)])
            s_from, s_to = 0.0, float(self._gg[-1])
        self.length = float(self._arc_length())
        self.law = _profile(
            s_from,
            s_to,
            v_max=v_max,
            a_max=a_max,
            j_max=j_max,
            t_start=t_start,
            profile=profile,
            who="CurvePath",
        )
        # for ``at``: the tables and the control polygons of B, B', B'' as Python floats
        self._gg_list = [float(v) for v in self._gg]
        self._ug_list = [float(v) for v in self._ug]
        self._one_rows = tuple(
            tuple((float(a), float(b)) for a, b in Q) for Q in (P, self._P1, self._P2)
        )

    def _arc_length(self) -> float:
        xg, wg = _gauss_legendre(16)
        u = np.linspace(0, 1, 201)
        h = np.diff(u)
        nodes = u[:-1, None] + h[:, None] * xg[None, :]
        sp = np.hypot(*_bernstein_curve(self._P1, nodes.ravel()).T).reshape(nodes.shape)
        return float(((sp * wg).sum(axis=1) * h).sum())

    def _g(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """g(u), g'(u), g''(u) for the driven parameter (sign-adjusted for along='x')."""
        d1 = _bernstein_curve(self._P1, u)
        d2 = _bernstein_curve(self._P2, u)
        if self.along == "x":
            g = self._sgn * _bernstein_curve(self.points, u)[:, 0]
            return g, self._sgn * d1[:, 0], self._sgn * d2[:, 0]
        speed = np.hypot(d1[:, 0], d1[:, 1])
        k = np.clip(np.searchsorted(self._ug, u, side="right") - 1, 0, self._ug.size - 2)
        xg, wg = _gauss_legendre()
        a = self._ug[k]
        h = u - a
        nodes = a[:, None] + h[:, None] * xg[None, :]
        sp = np.hypot(*_bernstein_curve(self._P1, nodes.ravel()).T).reshape(nodes.shape)
        g = self._gg[k] + (sp * wg).sum(axis=1) * h
        return g, speed, (d1 * d2).sum(axis=1) / speed

    def _invert(self, sigma: np.ndarray) -> np.ndarray:
        target = self._sgn * sigma
        gg = self._gg
        target = np.clip(target, gg[0], gg[-1])
        k = np.clip(np.searchsorted(gg, target, side="right") - 1, 0, gg.size - 2)
        lo, hi = self._ug[k], self._ug[k + 1]
        u = lo + (target - gg[k]) / (gg[k + 1] - gg[k]) * (hi - lo)
        for _ in range(8):
            g, g1, _g2 = self._g(u)
            step = (g - target) / g1
            u = np.clip(u - step, lo, hi)
            if np.max(np.abs(step)) < 1e-15:
                break
        return u

    def sample(self, t: ArrayLike, /) -> LawSamples:
        s, sd, sdd = self.law.sample(t)
        u = self._invert(s)
        _g, g1, g2 = self._g(u)
        s_sign = self._sgn
        ud = s_sign * sd / g1
        udd = (s_sign * sdd - g2 * ud**2) / g1
        B = _bernstein_curve(self.points, u)
        B1 = _bernstein_curve(self._P1, u)
        B2 = _bernstein_curve(self._P2, u)
        return B, B1 * ud[:, None], B2 * (ud**2)[:, None] + B1 * udd[:, None]

    def at(self, t: float, /) -> PointSample:
        """``sample`` at one time in Python floats (``along="x"``; the arc-length form
        through ``sample``): the same operations in the same order on floats (the
        powers as numpy's array power forms them, the Bernstein sums term by term), so
        the same numbers without the inversion's arrays of one element."""
        if self.along != "x":
            return super().at(t)
        s, sd, sdd = self.law(t)
        sgn = self._sgn
        gg = self._gg_list
        target = sgn * s
        target = gg[0] if target < gg[0] else (gg[-1] if target > gg[-1] else target)
        k = min(max(bisect.bisect_right(gg, target) - 1, 0), len(gg) - 2)
        lo, hi = self._ug_list[k], self._ug_list[k + 1]
        u = lo + (target - gg[k]) / (gg[k + 1] - gg[k]) * (hi - lo)
        for _ in range(8):
            b = _bernstein_one(self._one_rows, u)
            step = (sgn * b[0][0] - target) / (sgn * b[1][0])
            u = u - step
            u = lo if u < lo else (hi if u > hi else u)
            if abs(step) < 1e-15:
                break
        (Bx, Bz), (B1x, B1z), (B2x, B2z) = _bernstein_one(self._one_rows, u)
        ud = sgn * sd / (sgn * B1x)
        udd = (sgn * sdd - (sgn * B2x) * (ud * ud)) / (sgn * B1x)
        return (
            (Bx, Bz),
            (B1x * ud, B1z * ud),
            (B2x * (ud * ud) + B1x * udd, B2z * (ud * ud) + B1z * udd),
        )


def _power_like_numpy(x: float, e: int) -> float:
    """``x ** e`` as numpy's array power forms it for an integer exponent: 1, x and x*x
    for 0, 1, 2 (its fast paths), ``np.power`` otherwise (whose rounding Python's ``**``
    need not share)."""
    if e == 0:
        return 1.0
    if e == 1:
        return x
    if e == 2:
        return x * x
    return float(np.power(x, e))


def _bernstein_one(
    rows: tuple[tuple[tuple[float, float], ...], ...], u: float
) -> list[tuple[float, float]]:
    """``_bernstein_curve`` at one parameter u for each control polygon in ``rows``
    (Python floats, the same terms summed in the same order from 0)."""
    out = []
    for P in rows:
        m = len(P) - 1
        ax = az = 0.0
        for i in range(m + 1):
            b = math.comb(m, i) * _power_like_numpy(u, i) * _power_like_numpy(1 - u, m - i)
            ax = ax + b * P[i][0]
            az = az + b * P[i][1]
        out.append((ax, az))
    return out


class TablePath(Path):
    """Tabulated payload path ``(t, x, z)``: two :class:`~cranedyn.motion.tables.Table`
    laws (same interpolation kinds and end behaviour)."""

    def __init__(
        self,
        t: ArrayLike,
        x: ArrayLike,
        z: ArrayLike,
        *,
        kind: str = "rest",
        name: str = "table path",
    ):
        self.x_law = Table(t, x, kind=kind, name=name + " (x)")
        self.z_law = Table(t, z, kind=kind, name=name + " (z)")
        self.t_start, self.t_end = self.x_law.t_start, self.x_law.t_end

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], *, kind: str = "rest") -> TablePath:
        cols = read_csv_columns(path, ["t", "x", "z"])
        return cls(cols["t"], cols["x"], cols["z"], kind=kind, name=f"CSV file {str(path)!r}")

    @property
    def min_knot_spacing(self) -> float:
        return self.x_law.min_knot_spacing

    @property
    def breakpoints(self) -> list[float]:
        return self.x_law.breakpoints

    def sample(self, t: ArrayLike, /) -> LawSamples:
        x, xd, xdd = self.x_law.sample(t)
        z, zd, zdd = self.z_law.sample(t)
        return (
            np.stack([x, z], axis=-1),
            np.stack([xd, zd], axis=-1),
            np.stack([xdd, zdd], axis=-1),
        )


class OffsetPath(Path):
    """``path`` shifted by ``(dx, dz)`` (e.g. heights given relative to the track)."""

    def __init__(self, path: Path, dx: float = 0.0, dz: float = 0.0):
        self.base = path
        self.offset = np.array([dx, dz], dtype=float)
        self._offset_floats = (float(self.offset[0]), float(self.offset[1]))  # for ``at``

    @property
    def t_start(self) -> float:  # type: ignore[override]
        return self.base.t_start

    @property
    def t_end(self) -> float:  # type: ignore[override]
        return self.base.t_end

    @property
    def accel_phases(self) -> list[float]:
        return self.base.accel_phases

    @property
    def breakpoints(self) -> list[float]:
        return self.base.breakpoints

    @property
    def min_knot_spacing(self) -> float:
        return self.base.min_knot_spacing

    def sample(self, t: ArrayLike, /) -> LawSamples:
        p, pd, pdd = self.base.sample(t)
        return p + self.offset, pd, pdd

    def at(self, t: float, /) -> PointSample:
        (x, z), pd, pdd = self.base.at(t)
        dx, dz = self._offset_floats
        return (x + dx, z + dz), pd, pdd


def track_function(z_track: ZTrack) -> TrackFunction:
    """Normalise ``z_track`` into a vectorised ``x -> (z, dz/dx, d2z/dx2)``.

    ``z_track`` may be a number (a level track at that height), or a callable of a float
    ``x`` returning either ``(z, dz/dx, d2z/dx2)`` or just ``z`` (then the derivatives are
    taken by central differences with ``h = 1e-3`` m).
    """
    if isinstance(z_track, (int, float, np.floating, np.integer)):
        zc = float(z_track)
        if not math.isfinite(zc):
            raise ValueError(f"z_track must be finite, got {z_track!r}")

        def const(x: ArrayLike) -> LawSamples:
            x = np.asarray(x, dtype=float)
            return np.full(x.shape, zc), np.zeros(x.shape), np.zeros(x.shape)

        const.constant = zc  # type: ignore[attr-defined]
        const.one = lambda xv: (zc, 0.0, 0.0)  # type: ignore[attr-defined]
        return const
    if not callable(z_track):
        raise TypeError(f"z_track must be a number or a callable, got {type(z_track).__name__}")

    h = 1e-3

    def one(xv: float) -> tuple[float, ...]:
        r = z_track(float(xv))
        if type(r) is tuple and len(r) == 3:  # the usual triple, without np.size's array
            z0, z1, z2 = r
            return float(z0), float(z1), float(z2)
        if isinstance(r, (tuple, list, np.ndarray)) and np.size(r) == 3:
            return tuple(float(v) for v in r)
        z0 = float(cast(float, r))  # not a triple: the height alone
        zp = float(np.asarray(z_track(xv + h)).ravel()[0])
        zm = float(np.asarray(z_track(xv - h)).ravel()[0])
        return z0, (zp - zm) / (2 * h), (zp - 2 * z0 + zm) / (h * h)

    def fn(x: ArrayLike) -> LawSamples:
        x = np.asarray(x, dtype=float)
        out = np.array([one(v) for v in x.ravel()], dtype=float).reshape(x.shape + (3,))
        return out[..., 0], out[..., 1], out[..., 2]

    fn.one = one  # type: ignore[attr-defined]  # x -> (z, z', z'') at one x, floats
    return fn


def track_one(zt: TrackFunction) -> Callable[[float], tuple[float, ...]]:
    """The one-point form x -> (z, dz/dx, d2z/dx2) (Python floats) of a ``track_function``
    result: the numbers of ``zt`` at that x, without its arrays."""
    one = getattr(zt, "one", None)
    if one is not None:
        return one

    def from_arrays(xv: float) -> tuple[float, ...]:
        z, z1, z2 = zt(np.asarray([xv], dtype=float))
        return float(np.ravel(z)[0]), float(np.ravel(z1)[0]), float(np.ravel(z2)[0])

    return from_arrays


def drives_from_path(path: Path, z_track: ZTrack) -> tuple[FunctionLaw, FunctionLaw]:
    """The drive laws that realise ``path``: ``(trolley_law, rope_length_law)``.

    ``x_T(t) = x_p(t)`` (trolley above the payload) and ``L(t) = z_track(x_T) - z_p`` with
    ``L' = z' x' - z_p'`` and ``L'' = z'' x'^2 + z' x'' - z_p''`` (``z' = dz_track/dx``).
    ``z_track``: see :func:`track_function`.
    """
    zt = track_function(z_track)
    memo: dict[tuple[tuple[int, ...], float], LawSamples] = {}

    def sample(t: np.ndarray) -> LawSamples:
        """path.sample(t), memoised for the last single time (both laws ask at each t)."""
        t = np.asarray(t, dtype=float)
        if t.size != 1:
            return path.sample(t)
        key = (t.shape, float(t.reshape(-1)[0]))
        if key not in memo:
            memo.clear()
            memo[key] = path.sample(t)
        return memo[key]

    def trolley(t: np.ndarray) -> LawSamples:
        p, pd, pdd = sample(t)
        return p[:, 0], pd[:, 0], pdd[:, 0]

    def rope(t: np.ndarray) -> LawSamples:
        p, pd, pdd = sample(t)
        x, xd, xdd = p[:, 0], pd[:, 0], pdd[:, 0]
        z, z1, z2 = zt(x)
        return (z - p[:, 1], z1 * xd - pd[:, 1], z2 * xd**2 + z1 * xdd - pdd[:, 1])

    # the same two laws at one time (each step asks at one t): ``rope``'s expressions in
    # Python floats, elementwise in the same order (xd**2 as numpy's square, xd * xd),
    # over the path's ``at`` and the track's one-point form: the same numbers
    zt_one = track_one(zt)
    last: list = [None, None]  # the last (t, path.at(t)): both laws ask at each t

    def at(t: float) -> PointSample:
        if last[0] != t:
            last[0], last[1] = t, path.at(t)
        return last[1]

    def trolley_one(t: float) -> tuple[float, float, float]:
        p, pd, pdd = at(t)
        return p[0], pd[0], pdd[0]

    def rope_one(t: float) -> tuple[float, float, float]:
        (x, pz), (xd, pzd), (xdd, pzdd) = at(t)
        z, z1, z2 = zt_one(x)
        return z - pz, z1 * xd - pzd, z2 * (xd * xd) + z1 * xdd - pzdd

    tl, rl = (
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
            (trolley, "PathTrolley", trolley_one),
            (rope, "PathRopeLength", rope_one),
        )
    )
    return tl, rl


class DrivesPath(Path):
    """The ideal payload path implied by drive laws: ``x_p = x_T``,
    ``z_p = z_track(x_T) - L`` (the inverse of :func:`drives_from_path`)."""

    def __init__(self, trolley: PlannedLaw, rope_length: PlannedLaw, z_track: ZTrack):
        self.trolley, self.rope = trolley, rope_length
        self._zt = track_function(z_track)
        self.t_start = min(trolley.t_start, rope_length.t_start)
        self.t_end = max(trolley.t_end, rope_length.t_end)

    @property
    def accel_phases(self) -> list[float]:
        return self.trolley.accel_phases + self.rope.accel_phases

    def sample(self, t: ArrayLike, /) -> LawSamples:
        x, xd, xdd = self.trolley.sample(t)
        L, Ld, Ldd = self.rope.sample(t)
        z, z1, z2 = self._zt(x)
        zp = z - L
        zpd = z1 * xd - Ld
        zpdd = z2 * xd**2 + z1 * xdd - Ldd
        return (np.stack([x, zp], -1), np.stack([xd, zpd], -1), np.stack([xdd, zpdd], -1))
