"""Scalar motion laws ``law(t) -> (x, xd, xdd)`` (SI units: m, m/s, m/s^2, or any unit).

Every law here is a :class:`~cranedyn.motion.law.PlannedLaw` (the protocol, with what
each member means, is in :mod:`cranedyn.motion.law`): ``law(t)`` with a float ``t``
returns three floats ``(x, xd, xdd)``, ``law.sample(t_array)`` three arrays, and
``t_start``, ``t_end``, ``accel_phases``, ``breakpoints`` describe it.  They derive from
:class:`SampledLaw`, which gives ``law(t)`` from ``sample`` and the defaults of the rest.

The point-to-point laws (:class:`Trapezoidal`, :class:`JerkLimited`,
:class:`ConstantSpeed`) are exact closed forms: piecewise polynomials with constant
acceleration (trapezoidal) or constant jerk (S-curve) in each phase.  Before ``t_start``
they hold the start value; after the last phase they continue with the final velocity
(zero for the rest-to-rest moves, so they hold the end value).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .law import LawSamples

__all__ = [
    "Constant",
    "ConstantSpeed",
    "FunctionLaw",
    "JerkLimited",
    "PiecewiseJerk",
    "SampledLaw",
    "Trapezoidal",
]

_TINY = 1e-12


class SampledLaw:
    """Base class of the planned laws: subclasses implement :meth:`sample`; ``law(t)``
    and the descriptive members follow from it (a :class:`~cranedyn.motion.law.PlannedLaw`)."""

    t_start: float = 0.0
    t_end: float = 0.0

    def sample(self, t: ArrayLike, /) -> LawSamples:  # pragma: no cover
        raise NotImplementedError

    def __call__(self, t: float) -> tuple[float, float, float]:
        x, xd, xdd = self.sample(np.asarray([t], dtype=float))
        return float(x[0]), float(xd[0]), float(xdd[0])

    @property
    def accel_phases(self) -> list[float]:
        return []

    @property
    def breakpoints(self) -> list[float]:
        """Times where the law changes its form (phase boundaries, table knots)."""
        return [self.t_start, self.t_end] if math.isfinite(self.t_end) else [self.t_start]

    @property
    def min_knot_spacing(self) -> float:
        """No table knots: ``inf`` (a :class:`~cranedyn.motion.tables.Table` has some)."""
        return math.inf

    @property
    def start_value(self) -> float:
        return self(self.t_start)[0]

    @property
    def end_value(self) -> float:
        return self(self.t_end)[0] if math.isfinite(self.t_end) else math.nan


class Constant(SampledLaw):
    """``x(t) = value`` for all t."""

    def __init__(self, value: float):
        self.value = float(value)
        if not math.isfinite(self.value):
            raise ValueError(f"Constant: value must be finite, got {value!r}")
        self.t_start = 0.0
        self.t_end = 0.0

    def sample(self, t: ArrayLike, /) -> LawSamples:
        t = np.asarray(t, dtype=float)
        return np.full(t.shape, self.value), np.zeros(t.shape), np.zeros(t.shape)

    def __call__(self, t: float) -> tuple[float, float, float]:
        # ``sample``'s floats at one t without its arrays (a rope-length law is asked
        # once per time step)
        return self.value, 0.0, 0.0

    def __repr__(self) -> str:
        return f"Constant({self.value!r})"


class PiecewiseJerk(SampledLaw):
    """Piecewise-cubic law: a sequence of phases ``(duration, a0, jerk)``.

    The state at the start of each phase follows by exact integration from
    ``(x0, v0)`` at ``t_start``; ``a0`` is the acceleration at the phase start (equal to
    the previous phase's final acceleration for a continuous-acceleration law).
    """

    def __init__(
        self,
        x0: float,
        v0: float,
        t_start: float,
        phases: Sequence[tuple[float, float, float]],
        *,
        x_final: float | None = None,
    ):
        self.t_start = float(t_start)
        phases = [(float(d), float(a), float(j)) for d, a, j in phases if d > _TINY]
        t0s, x0s, v0s, a0s, js = [], [], [], [], []
        t, x, v = self.t_start, float(x0), float(v0)
        for d, a, j in phases:
            t0s.append(t)
            x0s.append(x)
            v0s.append(v)
            a0s.append(a)
            js.append(j)
            x = x + v * d + a * d * d / 2.0 + j * d**3 / 6.0
            v = v + a * d + j * d * d / 2.0
            t = t + d
        if x_final is not None:
            # remove the round-off of the integration: the law ends exactly at x_final
            x = float(x_final)
        self._t0 = np.array(t0s)
        self._x0 = np.array(x0s)
        self._v0 = np.array(v0s)
        self._a0 = np.array(a0s)
        self._j = np.array(js)
        self._t0_list = t0s  # for the scalar form (``_at``)
        self._coef = list(zip(x0s, v0s, a0s, js))
        self._phases = phases
        self._x_end, self._v_end = x, v
        self._x_begin, self._v_begin = float(x0), float(v0)
        self.t_end = t if abs(v) < 1e-9 else math.inf
        self._t_last = t

    @property
    def phase_durations(self) -> list[float]:
        return [d for d, _, _ in self._phases]

    @property
    def breakpoints(self) -> list[float]:
        return [self.t_start] + [float(t) for t in self._t0[1:]] + [self._t_last]

    @property
    def accel_phases(self) -> list[float]:
        """Durations of the maximal intervals with an acceleration of one sign."""
        out: list[float] = []
        cur, sign = 0.0, 0
        for d, a, j in self._phases:
            a_mid = a + j * d / 2.0
            s = 0 if abs(a_mid) < 1e-12 else (1 if a_mid > 0 else -1)
            if s != 0 and s == sign:
                cur += d
            else:
                if sign != 0:
                    out.append(cur)
                cur, sign = (d, s) if s != 0 else (0.0, 0)
        if sign != 0:
            out.append(cur)
        return out

    def _at(self, t: float) -> tuple[float, float, float]:
        """(x, xd, xdd) at one time t: ``sample``'s expressions on Python floats (the
        same numbers; tau^3 as a numpy power, like the array form), without the
        array overhead (a law is evaluated at one t per time step)."""
        if t < self.t_start:
            return self._x_begin, self._v_begin, 0.0
        if t >= self._t_last:
            return self._x_end + self._v_end * (t - self._t_last), self._v_end, 0.0
        k = min(max(bisect.bisect_right(self._t0_list, t) - 1, 0), len(self._t0_list) - 1)
        x0, v, a, j = self._coef[k]
        tau = t - self._t0_list[k]
        tau3 = float(np.power(tau, 3))  # numpy's power (Python's ** rounds differently)
        return (
            x0 + v * tau + a * (tau * tau) / 2.0 + j * tau3 / 6.0,
            v + a * tau + j * (tau * tau) / 2.0,
            a + j * tau,
        )

    def __call__(self, t: float) -> tuple[float, float, float]:
        return self._at(float(t))

    def sample(self, t: ArrayLike, /) -> LawSamples:
        t = np.asarray(t, dtype=float)
        if t.size == 1:  # the common case of one time: scalar form
            x1, xd1, xdd1 = self._at(float(t.reshape(-1)[0]))
            return np.full(t.shape, x1), np.full(t.shape, xd1), np.full(t.shape, xdd1)
        x = np.empty(t.shape)
        xd = np.empty(t.shape)
        xdd = np.zeros(t.shape)
        before = t < self.t_start
        after = t >= self._t_last
        mid = ~(before | after)
        x[before] = self._x_begin
        xd[before] = self._v_begin
        x[after] = self._x_end + self._v_end * (t[after] - self._t_last)
        xd[after] = self._v_end
        if mid.any() and self._t0.size:
            tm = t[mid]
            k = np.clip(np.searchsorted(self._t0, tm, side="right") - 1, 0, self._t0.size - 1)
            tau = tm - self._t0[k]
            j = self._j[k]
            a = self._a0[k]
            v = self._v0[k]
            x[mid] = self._x0[k] + v * tau + a * tau**2 / 2.0 + j * tau**3 / 6.0
            xd[mid] = v + a * tau + j * tau**2 / 2.0
            xdd[mid] = a + j * tau
        return x, xd, xdd


def _check_positive(name: str, cls: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{cls}: {name} must be a finite number > 0, got {value!r}")
    return value


def _check_finite(name: str, cls: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{cls}: {name} must be finite, got {value!r}")
    return value


class Trapezoidal(PiecewiseJerk):
    """Rest-to-rest move ``start -> end`` with a trapezoidal velocity.

    Accelerates at ``a_max`` up to ``v_max``, cruises, decelerates at ``a_max``; if the
    distance is too short to reach ``v_max`` the velocity profile is triangular with
    peak ``sqrt(D a_max)``.  The acceleration jumps between ``0`` and ``+-a_max``.
    """

    def __init__(
        self, start: float, end: float, v_max: float, a_max: float, *, t_start: float = 0.0
    ):
        c = "Trapezoidal"
        self.start = _check_finite("start", c, start)
        self.end = _check_finite("end", c, end)
        self.v_max = _check_positive("v_max", c, v_max)
        self.a_max = _check_positive("a_max", c, a_max)
        t_start = _check_finite("t_start", c, t_start)
        D = abs(self.end - self.start)
        s = 1.0 if self.end >= self.start else -1.0
        V, A = self.v_max, self.a_max
        if D <= 0:
            phases = []
            self.v_peak = 0.0
        elif D >= V * V / A:
            ta = V / A
            tv = (D - V * V / A) / V
            phases = [(ta, s * A, 0.0), (tv, 0.0, 0.0), (ta, -s * A, 0.0)]
            self.v_peak = V
        else:
            vp = math.sqrt(D * A)
            ta = vp / A
            phases = [(ta, s * A, 0.0), (ta, -s * A, 0.0)]
            self.v_peak = vp
        super().__init__(self.start, 0.0, t_start, phases, x_final=self.end)
        self.t_end = self._t_last

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def __repr__(self) -> str:
        return (
            f"Trapezoidal(start={self.start}, end={self.end}, v_max={self.v_max}, "
            f"a_max={self.a_max}, t_start={self.t_start})"
        )


def s_curve_phases(D: float, V: float, A: float, J: float) -> tuple[float, float, float, float]:
    """Phase times of the rest-to-rest 7-phase S-curve over the distance ``D >= 0``.

    Returns ``(Tj, Ta, Tv, v_peak)``: jerk phase, constant-acceleration phase, cruise
    phase durations and the peak velocity.  Degenerate cases: ``a_max`` not reached
    (``Ta = 0``) because ``v_max`` (or the distance) is too small, and ``v_max`` not
    reached (``Tv = 0``) because the distance is too short.
    """
    if D <= 0:
        return 0.0, 0.0, 0.0, 0.0

    def accel_times(v):
        # time to go from 0 to v (and the split into jerk / constant-acceleration parts)
        if v * J >= A * A:
            return A / J, v / A - A / J
        return math.sqrt(v / J), 0.0

    tj, ta = accel_times(V)
    d_acc = V * (2 * tj + ta)  # accelerating + decelerating distance at peak V
    if d_acc <= D:
        return tj, ta, (D - d_acc) / V, V
    # v_max not reached: peak velocity vp with vp * (2 Tj + Ta)(vp) = D
    vp = A / 2.0 * (-A / J + math.sqrt((A / J) ** 2 + 4.0 * D / A))
    if vp * J >= A * A:
        tj, ta = A / J, vp / A - A / J
    else:
        vp = (D * D * J / 4.0) ** (1.0 / 3.0)
        tj, ta = math.sqrt(vp / J), 0.0
    return tj, max(ta, 0.0), 0.0, vp


class JerkLimited(PiecewiseJerk):
    """Rest-to-rest 7-phase S-curve (jerk ``+-j_max``, acceleration ``<= a_max``,
    velocity ``<= v_max``) from ``start`` to ``end``: x, xd and xdd are continuous,
    the jerk is piecewise constant.  Handles the degenerate cases (``a_max`` and/or
    ``v_max`` not reached).  As ``j_max -> inf`` it tends to :class:`Trapezoidal`.
    """

    def __init__(
        self,
        start: float,
        end: float,
        v_max: float,
        a_max: float,
        j_max: float,
        *,
        t_start: float = 0.0,
    ):
        c = "JerkLimited"
        self.start = _check_finite("start", c, start)
        self.end = _check_finite("end", c, end)
        self.v_max = _check_positive("v_max", c, v_max)
        self.a_max = _check_positive("a_max", c, a_max)
        self.j_max = _check_positive("j_max", c, j_max)
        t_start = _check_finite("t_start", c, t_start)
        D = abs(self.end - self.start)
        s = 1.0 if self.end >= self.start else -1.0
        J = self.j_max
        tj, ta, tv, vp = s_curve_phases(D, self.v_max, self.a_max, J)
        ap = J * tj
        self.v_peak, self.a_peak = vp, ap
        self.Tj, self.Ta, self.Tv = tj, ta, tv
        phases = [
            (tj, 0.0, s * J),
            (ta, s * ap, 0.0),
            (tj, s * ap, -s * J),
            (tv, 0.0, 0.0),
            (tj, 0.0, -s * J),
            (ta, -s * ap, 0.0),
            (tj, -s * ap, s * J),
        ]
        super().__init__(self.start, 0.0, t_start, phases, x_final=self.end)
        self.t_end = self._t_last

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start

    def __repr__(self) -> str:
        return (
            f"JerkLimited(start={self.start}, end={self.end}, v_max={self.v_max}, "
            f"a_max={self.a_max}, j_max={self.j_max}, t_start={self.t_start})"
        )


class ConstantSpeed(PiecewiseJerk):
    """Move from ``start`` at the constant ``speed`` (signed) from ``t_start`` on.

    The speed is reached by a jerk-limited ramp of duration ``ramp`` [s]: the
    acceleration rises linearly from 0 to ``2 speed / ramp`` in ``ramp/2`` and falls back
    to 0 in ``ramp/2`` (jerk ``+-4 speed / ramp^2``), so x, xd, xdd are continuous and the
    ramp covers ``speed * ramp / 2``.  With ``distance`` [m] (> 0) the law stops with the
    mirror-image ramp after travelling ``distance`` in total (it must be at least
    ``|speed| * ramp``); without it the law never stops (``t_end = inf``).
    """

    def __init__(
        self,
        start: float,
        speed: float,
        *,
        t_start: float = 0.0,
        ramp: float = 2.0,
        distance: float | None = None,
    ):
        c = "ConstantSpeed"
        self.start = _check_finite("start", c, start)
        self.speed = _check_finite("speed", c, speed)
        if self.speed == 0.0:
            raise ValueError(
                "ConstantSpeed: speed must be non-zero (use Constant for a fixed value)"
            )
        self.ramp = _check_positive("ramp", c, ramp)
        t_start = _check_finite("t_start", c, t_start)
        V, T = self.speed, self.ramp
        j = 4.0 * V / T**2
        ap = 2.0 * V / T
        phases = [(T / 2, 0.0, j), (T / 2, ap, -j)]
        self.distance = None if distance is None else _check_positive("distance", c, distance)
        x_final = None
        if self.distance is not None:
            if self.distance < abs(V) * T * (1 - 1e-12):
                raise ValueError(
                    f"ConstantSpeed: distance {self.distance} m is shorter than the two ramps "
                    f"|speed|*ramp = {abs(V) * T} m; lower ramp or use Trapezoidal/JerkLimited"
                )
            cruise = max(self.distance - abs(V) * T, 0.0) / abs(V)
            phases += [(cruise, 0.0, 0.0), (T / 2, 0.0, -j), (T / 2, -ap, j)]
            x_final = self.start + math.copysign(self.distance, V)
        super().__init__(self.start, 0.0, t_start, phases, x_final=x_final)
        if self.distance is not None:
            self._v_end = 0.0
            self.t_end = self._t_last
        else:
            self.t_end = math.inf

    def __repr__(self) -> str:
        return (
            f"ConstantSpeed(start={self.start}, speed={self.speed}, t_start={self.t_start}, "
            f"ramp={self.ramp}, distance={self.distance})"
        )


class FunctionLaw(SampledLaw):
    """A law from a vectorised function ``fn(t_array) -> (x, xd, xdd)``."""

    def __init__(
        self,
        fn: Callable[[np.ndarray], tuple[ArrayLike, ArrayLike, ArrayLike]],
        *,
        t_start: float,
        t_end: float,
        accel_phases: Sequence[float] = (),
        breakpoints: Sequence[float] | None = None,
        min_knot_spacing: float = math.inf,
        name: str = "FunctionLaw",
        one: Callable[[float], tuple[float, float, float]] | None = None,
    ):
        self._fn = fn
        # one(t) -> (x, xd, xdd): fn at one time in Python floats, the same numbers
        # (elementwise float64 arithmetic in the same order) without fn's arrays
        self._one = one
        self.t_start = float(t_start)
        self.t_end = float(t_end)
        self._accel = list(accel_phases)
        self._bp = None if breakpoints is None else list(breakpoints)
        self._spacing = float(min_knot_spacing)
        self._name = name

    @property
    def accel_phases(self) -> list[float]:
        return list(self._accel)

    @property
    def breakpoints(self) -> list[float]:
        return self._bp if self._bp is not None else super().breakpoints

    @property
    def min_knot_spacing(self) -> float:
        return self._spacing

    def sample(self, t: ArrayLike, /) -> LawSamples:
        t = np.asarray(t, dtype=float)
        x, xd, xdd = self._fn(t)
        return (
            np.broadcast_to(np.asarray(x, float), t.shape).copy(),
            np.broadcast_to(np.asarray(xd, float), t.shape).copy(),
            np.broadcast_to(np.asarray(xdd, float), t.shape).copy(),
        )

    # the last time asked and its values: a law is a pure function of t, and a time step
    # asks at its end time several times (the step operator, the recorder, the limits)
    _last: tuple[float, tuple[float, float, float]] | None = None

    def __call__(self, t: float) -> tuple[float, float, float]:
        last = self._last
        if last is not None and last[0] == t:
            return last[1]
        if self._one is not None:
            x1, xd1, xdd1 = self._one(float(t))
            out = (float(x1), float(xd1), float(xdd1))
        else:  # one time: the function's first values, without ``sample``'s broadcast copies
            x, xd, xdd = self._fn(np.asarray([t], dtype=float))
            out = (float(np.ravel(x)[0]), float(np.ravel(xd)[0]), float(np.ravel(xdd)[0]))
        self._last = (float(t), out)
        return out

    def __repr__(self) -> str:
        return f"{self._name}(t_start={self.t_start}, t_end={self.t_end})"
