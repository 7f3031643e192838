"""Speed-controlled drives with acceleration limits, an optional first-order lag and
position limits, as exact piecewise laws (trolley: x_T [m]; hoist: free rope length L [m];
slew: the slew angle theta [rad] about the mast's vertical axis, counter-clockwise seen
from above -- for the slew drive read every [m] below as [rad]).

A :class:`SpeedDrive` holds (position, speed) at the start of a control period. Given a
command held over the period ``[t_k, t_k + T]`` it appends *segments* to its history:

* speed command, no lag (``tau = 0``): constant acceleration ``+-a_max`` until the
  commanded speed is reached, then constant speed;
* speed command with lag ``tau > 0``: ``dv/dt = clip((v_c - v)/tau, -a_max, a_max)``,
  i.e. a saturated ramp while ``|v_c - v| > a_max tau`` and then the exact exponential
  ``v = v_c + (v_1 - v_c) exp(-(t - t_1)/tau)``;
* acceleration command: constant acceleration ``clip(a_c, +-a_max)`` until the speed
  reaches ``+-v_max``, then constant speed;
* speed command with a jerk limit ``j_max`` (finite; no lag): the time-optimal
  jerk-limited approach from the present (speed v, acceleration a): jerk s j_max until
  the acceleration peaks at s P, P = min(a_max, sqrt(j_max D + a'^2/2)), a hold at s P
  while P = a_max, then jerk -s j_max to zero acceleration exactly at the commanded
  speed; s = sign(v_c - v - a|a|/(2 j_max)) (the speed reached by bringing a to 0
  now), a' = s a, D = s (v_c - v). The acceleration is continuous. (Acceleration
  commands are the controller's own profile and the limit switches' braking is at
  a_max: neither is jerk-limited.)

Commanded speeds are clipped to ``+-v_max``. Position limits ``[x_min, x_max]`` are
enforced like a crane's limit switches with a deceleration zone: when the drive would
no longer stop before the limit at ``a_max`` (``x + v|v|/(2 a_max)`` reaching it) it
brakes at ``a_max`` and stops exactly at the limit; it then holds until commanded away.
Every intervention is recorded in :attr:`SpeedDrive.events` (time, kind, value).

``drive(t) -> (x, xd, xdd)`` evaluates the law at any time since the drive's start
(the history is kept), so the drives plug into ``CraneParts.trolley_law`` /
``CraneParts.rope_length`` / ``CraneParts.slew_law`` directly. ``control.drives`` (the
closed loop's drives, one command per control period) and :class:`CommandedDrive` (a
scenario's drive: a table of speed commands known before the run, a ``PlannedLaw``)
both use this one :class:`SpeedDrive`.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from .law import LawSamples

__all__ = [
    "CommandedDrive",
    "DriveLimits",
    "Segment",
    "SpeedDrive",
    "speed_variation",
]


@dataclass(frozen=True)
class DriveLimits:
    """Limits of one drive (SI units).

    v_max [m/s], a_max [m/s^2], tau [s] first-order speed lag (0: none), j_max [m/s^3]
    jerk limit of speed commands (inf: none; not with a lag),
    x_min / x_max [m] position limits (trolley travel or free rope length); for the
    slew drive the same in [rad/s], [rad/s^2], [rad] (no angle limits: +-inf).
    """

    v_max: float = 1.0
    a_max: float = 0.5
    tau: float = 0.0
    x_min: float = -math.inf
    x_max: float = math.inf
    j_max: float = math.inf

    def __post_init__(self):
        if not self.j_max > 0:
            raise ValueError(f"drive limits: need j_max > 0 (inf: no jerk limit), got {self}")
        if math.isfinite(self.j_max) and self.tau > 0:
            raise ValueError(
                f"drive limits: a jerk limit j_max = {self.j_max} with a lag tau = {self.tau}: "
                "give one of them (the lag already smooths the speed)"
            )
        if not (self.v_max > 0 and self.a_max > 0 and self.tau >= 0):
            raise ValueError(f"drive limits: need v_max > 0, a_max > 0, tau >= 0, got {self}")
        if not (self.x_max > self.x_min):
            raise ValueError(f"drive limits: x_max = {self.x_max} must exceed x_min = {self.x_min}")


@dataclass(frozen=True)
class Segment:
    """One piece of the law from t0: constant acceleration ``a`` (kind 'acc'), an
    acceleration a + j (t - t0) (kind 'jerk') or an exponential approach to ``vc`` with
    time constant ``tau`` (kind 'exp')."""

    t0: float
    x0: float
    v0: float
    kind: str = "acc"
    a: float = 0.0
    vc: float = 0.0
    tau: float = 0.0
    j: float = 0.0

    def eval(self, t: float) -> tuple[float, float, float]:
        d = t - self.t0
        if self.kind == "acc":
            return (self.x0 + self.v0 * d + 0.5 * self.a * d * d, self.v0 + self.a * d, self.a)
        if self.kind == "jerk":
            j = self.j
            return (
                self.x0 + self.v0 * d + 0.5 * self.a * d * d + j * d**3 / 6.0,
                self.v0 + self.a * d + 0.5 * j * d * d,
                self.a + j * d,
            )
        e = math.exp(-d / self.tau)
        dv = self.v0 - self.vc
        return (
            self.x0 + self.vc * d + dv * self.tau * (1.0 - e),
            self.vc + dv * e,
            -dv / self.tau * e,
        )


class SpeedDrive:
    """A speed-controlled drive; see the module docstring. ``x0`` [m] initial position,
    ``v0`` [m/s] initial speed, ``t0`` [s] start time."""

    def __init__(
        self,
        limits: DriveLimits,
        x0: float,
        *,
        v0: float = 0.0,
        t0: float = 0.0,
        name: str = "drive",
    ) -> None:
        self.limits = limits
        self.name = name
        self._segs: list[Segment] = [Segment(float(t0), float(x0), float(v0))]
        self._t0s: list[float] = [float(t0)]
        self.t = float(t0)  # end of the planned law
        self.events: list[tuple[float, str, float]] = []
        self.command_history: list[tuple[float, str, float]] = []  # (t_k, mode, value)
        self._held = 0  # +1 / -1: stopped at x_max / x_min
        self._t_kept = -math.inf  # the law is known from here on (see forget_before)

    # ------------------------------------------------------------------ evaluation
    def __call__(self, t: float) -> tuple[float, float, float]:
        return self.segment_at(t).eval(float(t))

    def segment_at(self, t: float) -> Segment:
        """The segment in force at t (the later one at a breakpoint)."""
        if t < self._t_kept:
            raise ValueError(
                f"{self.name}: the law before t = {self._t_kept!r} s was forgotten "
                f"(forget_before); asked at t = {t!r} s"
            )
        return self._segs[max(0, bisect.bisect_right(self._t0s, float(t)) - 1)]

    def forget_before(self, t: float) -> None:
        """Drop the segments that end at or before t [s] and the command history before
        t, so that a drive stepped without end keeps a bounded history
        (``ClosedLoop(keep_history=False)``). The law from t on is unchanged; asking
        for it before t is then a ValueError. ``events`` (one per limit-switch
        intervention) are kept."""
        t = float(t)
        i = max(0, bisect.bisect_right(self._t0s, t) - 1)
        if i:
            del self._segs[:i]
            del self._t0s[:i]
        self.command_history = [c for c in self.command_history if c[0] >= t]
        self._t_kept = max(self._t_kept, t)

    def sample(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x, v, a) at the times t, as arrays (the ``MotionLaw`` interface)."""
        out = np.array([self(float(ti)) for ti in np.atleast_1d(t)])
        return out[:, 0], out[:, 1], out[:, 2]

    @property
    def state(self) -> tuple[float, float]:
        """(position, speed) at the end of the planned law (time ``self.t``)."""
        x, v, _ = self(self.t)
        return x, v

    @property
    def segments(self) -> list[Segment]:
        return list(self._segs)

    def _push(self, seg: Segment):
        if seg.t0 <= self._t0s[-1] + 1e-15:
            self._segs[-1] = seg
            self._t0s[-1] = seg.t0
        else:
            self._segs.append(seg)
            self._t0s.append(seg.t0)

    # ------------------------------------------------------------------ planning
    def _plan(
        self, t0: float, t1: float, x: float, v: float, mode: str, value: float
    ) -> list[Segment]:
        lim = self.limits
        segs: list[Segment] = []
        t = t0
        if mode == "acc":
            a = float(np.clip(value, -lim.a_max, lim.a_max))
            if abs(a) < 1e-15 or (a > 0 and v >= lim.v_max) or (a < 0 and v <= -lim.v_max):
                segs.append(Segment(t, x, v, "acc", 0.0))
                return segs
            vt = math.copysign(lim.v_max, a)
            tr = (vt - v) / a
            segs.append(Segment(t, x, v, "acc", a))
            if t + tr < t1:
                s = segs[-1]
                xe, _ve, _ = s.eval(t + tr)
                segs.append(Segment(t + tr, xe, vt, "acc", 0.0))
            return segs
        vc = float(np.clip(value, -lim.v_max, lim.v_max))
        if math.isfinite(lim.j_max):
            return self._plan_jerk(t0, t1, x, v, self(t0)[2] if self._segs else 0.0, vc)
        if lim.tau <= 0:
            dv = vc - v
            if abs(dv) < 1e-14:
                return [Segment(t, x, vc, "acc", 0.0)]
            a = math.copysign(lim.a_max, dv)
            tr = dv / a
            segs.append(Segment(t, x, v, "acc", a))
            if t + tr < t1:
                xe, _, _ = segs[-1].eval(t + tr)
                segs.append(Segment(t + tr, xe, vc, "acc", 0.0))
            return segs
        dv = vc - v
        band = lim.a_max * lim.tau
        if abs(dv) > band:
            a = math.copysign(lim.a_max, dv)
            tr = (abs(dv) - band) / lim.a_max
            segs.append(Segment(t, x, v, "acc", a))
            if t + tr >= t1:
                return segs
            t = t + tr
            x, v, _ = segs[-1].eval(t)
        segs.append(Segment(t, x, v, "exp", vc=vc, tau=lim.tau))
        return segs

    def _plan_jerk(
        self, t0: float, t1: float, x: float, v: float, a: float, vc: float
    ) -> list[Segment]:
        """The jerk-limited approach to vc (module docstring), cut at t1."""
        lim = self.limits
        A, J = lim.a_max, lim.j_max
        dv = vc - (v + a * abs(a) / (2 * J))
        if abs(dv) < 1e-14 and abs(a) < 1e-14:
            return [Segment(t0, x, vc, "acc", 0.0)]
        sg = 1.0 if dv >= 0 else -1.0
        a1 = sg * a
        D = sg * (vc - v)
        P = math.sqrt(max(J * D + 0.5 * a1 * a1, 0.0))
        T2 = 0.0
        if P > A:
            P = A
            T2 = (D - (A * A - a1 * a1) / (2 * J) - A * A / (2 * J)) / A
        phases = [
            ((P - a1) / J, "jerk", sg * J),
            (max(T2, 0.0), "acc", 0.0),
            (P / J, "jerk", -sg * J),
        ]
        segs: list[Segment] = []
        t, xs, vs, as_ = t0, x, v, a
        for dur, kind, j in phases:
            if dur <= 1e-15:
                continue
            seg = Segment(t, xs, vs, kind, as_, j=j)
            segs.append(seg)
            t += dur
            if t >= t1:
                return segs
            xs, vs, as_ = seg.eval(t)
        segs.append(Segment(t, xs, vc, "acc", 0.0))  # the commanded speed, exactly
        return segs

    def _brake_check(self, segs: list[Segment], t1: float) -> list[Segment]:
        """Insert braking at a_max so that the position limits are not passed."""
        lim = self.limits
        A = lim.a_max
        sides = [(+1, lim.x_max), (-1, lim.x_min)]
        sides = [(sg, X) for sg, X in sides if math.isfinite(X)]
        if not sides:
            return segs

        def g(s: Segment, t: float, sg: int, X: float) -> float:
            # how far past the limit the drive would stop, braking now (outward motion only)
            x, v, _ = s.eval(t)
            vo = max(sg * v, 0.0)
            return sg * (x - X) + vo * vo / (2 * A)

        out: list[Segment] = []
        for i, s in enumerate(segs):
            te = segs[i + 1].t0 if i + 1 < len(segs) else t1
            hit = None
            for sg, X in sides:
                d = min(1e-7, 0.5 * (te - s.t0))
                if g(s, s.t0, sg, X) >= -1e-12:
                    if sg * s.eval(s.t0 + d)[1] > 0 or g(s, s.t0 + d, sg, X) > 1e-12:
                        tb = s.t0
                    elif g(s, te, sg, X) > 0:
                        tb = brentq(lambda tt: g(s, tt, sg, X), s.t0 + d, te, xtol=1e-13)
                    else:
                        continue
                elif g(s, te, sg, X) > 0:
                    tb = brentq(lambda tt: g(s, tt, sg, X), s.t0, te, xtol=1e-13)
                else:
                    continue
                if hit is None or tb < hit[0]:
                    hit = (tb, sg, X)
            if hit is None:
                out.append(s)
                continue
            tb, sg, X = hit
            name = "x_max" if sg > 0 else "x_min"
            xb, vb, _ = s.eval(tb)
            if s.t0 < tb:
                out.append(s)
            if sg * vb <= 1e-12:
                out.append(Segment(tb, xb, 0.0, "acc", 0.0))
                self._held = sg
                self.events.append((tb, f"hold_at_{name}", xb))
                return out
            out.append(Segment(tb, xb, vb, "acc", -sg * A))
            if not (self.events and self.events[-1][1] == f"brake_to_{name}"):
                self.events.append((tb, f"brake_to_{name}", xb))
            ts = tb + abs(vb) / A
            if ts < t1:
                xs, _, _ = out[-1].eval(ts)
                out.append(Segment(ts, xs, 0.0, "acc", 0.0))
                self._held = sg
                self.events.append((ts, f"stop_at_{name}", xs))
            return out
        return out

    def command(
        self, t0: float, t1: float, speed: float | None = None, accel: float | None = None
    ) -> None:
        """Plan the law over [t0, t1] for a speed (or acceleration) command held there."""
        if not t1 > t0:
            raise ValueError(f"{self.name}: period end {t1} must exceed its start {t0}")
        if abs(t0 - self.t) > 1e-9:
            raise ValueError(f"{self.name}: command starts at {t0}, the law ends at {self.t}")
        if accel is not None:
            mode, value = "acc", float(accel)
        else:
            mode, value = "speed", float(0.0 if speed is None else speed)
        if not math.isfinite(value):
            raise ValueError(f"{self.name}: command {value!r} is not finite")
        self.command_history.append((t0, mode, value))
        x, v = self.state
        # at a limit: do not move further out
        if self._held:
            outward = (value > 0) if self._held > 0 else (value < 0)
            if (mode == "speed" and outward and abs(v) < 1e-12) or (
                mode == "acc" and outward and abs(v) < 1e-12
            ):
                value = 0.0
            if not outward and abs(value) > 0:
                self._held = 0
        segs = self._plan(t0, t1, x, v, mode, value)
        if not self._held:
            segs = self._brake_check(segs, t1)
        for s in segs:
            self._push(s)
        self.t = float(t1)

    @property
    def at_limit(self) -> bool:
        """True while the drive holds at a position limit."""
        return bool(self._held)


def speed_variation(drive: SpeedDrive, t0: float, t1: float) -> float:
    """Integral of |acceleration| [m/s] of a drive's law over [t0, t1] (exact: the speed
    is monotonic within each segment)."""
    segs = drive.segments
    total = 0.0
    for i, s in enumerate(segs):
        a = max(s.t0, t0)
        b = min(segs[i + 1].t0 if i + 1 < len(segs) else math.inf, t1)
        if b > a:
            total += abs(s.eval(b)[1] - s.eval(a)[1])
    return total


# --- a drive under a table of speed commands, known before the run -----------------
_KIND = {"acc": 0, "jerk": 1, "exp": 2}
# a lagged drive approaches its last command exponentially and never arrives: its move
# counts as ended when the travel still to come, |v - v_c| tau, is below this [m or rad]
SETTLE_TRAVEL = 1e-6


class CommandedDrive:
    """A :class:`SpeedDrive` under a table of speed commands, as a ``PlannedLaw``.

    The speed command steps to ``speeds[k]`` [m/s or rad/s] at ``times[k]`` [s] and holds
    until ``times[k + 1]`` (the last one for ever); ``limits`` (a :class:`DriveLimits`)
    turn it into the law x(t) [m or rad] exactly as the closed loop's drives do
    (module docstring: acceleration limit, jerk limit or first-order lag). The drive
    rests at ``x0`` until ``times[0]``.

    PlannedLaw members: ``t_start = times[0]``; ``t_end`` the time the drive stops after
    a last command of 0 (with a lag: when ``|v| tau <= SETTLE_TRAVEL``), inf otherwise;
    ``breakpoints`` the segments' start times; ``accel_phases`` the maximal intervals
    with an acceleration of one sign and, with a lag, ``tau`` itself (so that the time
    step rule dt <= phase/20 resolves the exponential); ``min_knot_spacing`` inf.
    """

    def __init__(
        self,
        limits: DriveLimits,
        x0: float,
        times: Sequence[float],
        speeds: Sequence[float],
        *,
        name: str = "drive",
    ) -> None:
        t = np.asarray(times, float).ravel()
        v = np.asarray(speeds, float).ravel()
        if t.size < 1 or t.shape != v.shape:
            raise ValueError(f"{name}: give as many speeds as times (at least one)")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v)) and math.isfinite(x0)):
            raise ValueError(f"{name}: times, speeds and the start value must be finite")
        if np.any(np.diff(t) <= 0):
            raise ValueError(f"{name}: the command times must increase strictly")
        self.limits, self.name = limits, name
        self.times, self.speeds = t, v
        self.x0 = float(x0)
        self.t_start = float(t[0])
        drive = SpeedDrive(limits, self.x0, t0=self.t_start, name=name)
        lim = limits
        # past the last command, plan far enough that every ramp has ended: a speed
        # change of at most 2 v_max at a_max, the jerk phases, the lag's saturated ramp
        horizon = 4.0 * lim.v_max / lim.a_max + 10.0 * lim.tau + 1.0
        if math.isfinite(lim.j_max):
            horizon += 4.0 * lim.a_max / lim.j_max
        for k in range(t.size):
            t1 = float(t[k + 1]) if k + 1 < t.size else float(t[-1]) + horizon
            drive.command(float(t[k]), t1, speed=float(v[k]))
        self.drive = drive
        segs = drive.segments
        self.segments = segs
        self._t0 = np.array([s.t0 for s in segs])
        self._x0 = np.array([s.x0 for s in segs])
        self._v0 = np.array([s.v0 for s in segs])
        self._kind = np.array([_KIND[s.kind] for s in segs])
        self._a = np.array([s.a for s in segs])
        self._j = np.array([s.j for s in segs])
        self._vc = np.array([s.vc for s in segs])
        self._tau = np.array([s.tau if s.kind == "exp" else 1.0 for s in segs])
        self.t_end = self._end()

    def _end(self) -> float:
        last = self.segments[-1]
        if last.kind == "acc" and last.a == 0.0 and last.v0 == 0.0:
            return float(last.t0)
        if last.kind == "exp" and last.vc == 0.0:
            rest = abs(last.v0) * last.tau
            return float(last.t0 + last.tau * math.log(max(rest / SETTLE_TRAVEL, 1.0)))
        return math.inf

    def __call__(self, t: float, /) -> tuple[float, float, float]:
        t = float(t)
        if t < self.t_start:
            return self.x0, 0.0, 0.0
        return self.drive(t)

    def sample(self, t: ArrayLike, /) -> LawSamples:
        t = np.asarray(t, float)
        tt = t.ravel()
        k = np.clip(np.searchsorted(self._t0, tt, side="right") - 1, 0, self._t0.size - 1)
        d = tt - self._t0[k]
        x0, v0, a, j = self._x0[k], self._v0[k], self._a[k], self._j[k]
        kind = self._kind[k]
        jj = np.where(kind == 1, j, 0.0)  # 'acc' is 'jerk' with j = 0
        x = x0 + v0 * d + 0.5 * a * d * d + jj * d**3 / 6.0
        v = v0 + a * d + 0.5 * jj * d * d
        acc = a + jj * d
        ex = kind == 2
        if ex.any():
            tau, vc = self._tau[k][ex], self._vc[k][ex]
            e = np.exp(-d[ex] / tau)
            dv = v0[ex] - vc
            x[ex] = x0[ex] + vc * d[ex] + dv * tau * (1.0 - e)
            v[ex] = vc + dv * e
            acc[ex] = -dv / tau * e
        before = tt < self.t_start
        x[before], v[before], acc[before] = self.x0, 0.0, 0.0
        return x.reshape(t.shape), v.reshape(t.shape), acc.reshape(t.shape)

    @property
    def breakpoints(self) -> list[float]:
        bp = [self.t_start, *(float(s) for s in self._t0)]
        if math.isfinite(self.t_end):
            bp.append(self.t_end)
        return sorted(set(bp))

    @property
    def accel_phases(self) -> list[float]:
        segs = self.segments
        t_last = self.t_end if math.isfinite(self.t_end) else segs[-1].t0
        out: list[float] = []
        cur, sign = 0.0, 0
        for i, s in enumerate(segs):
            te = segs[i + 1].t0 if i + 1 < len(segs) else max(t_last, s.t0)
            dur = te - s.t0
            if dur <= 1e-12:
                continue
            a_mid = s.eval(s.t0 + 0.5 * dur)[2]
            sg = 0 if abs(a_mid) < 1e-12 else (1 if a_mid > 0 else -1)
            if sg != 0 and sg == sign:
                cur += dur
            else:
                if sign != 0:
                    out.append(cur)
                cur, sign = (dur, sg) if sg != 0 else (0.0, 0)
        if sign != 0:
            out.append(cur)
        if self.limits.tau > 0:
            out.append(self.limits.tau)
        return out

    @property
    def min_knot_spacing(self) -> float:
        return math.inf

    def __repr__(self) -> str:
        return (
            f"CommandedDrive({self.name!r}, {self.times.size} commands from t = "
            f"{self.t_start} s, t_end = {self.t_end} s)"
        )
