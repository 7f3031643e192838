"""Controllers: any callable ``controller(t, measurements) -> command``; or subclass
:class:`Controller` to be told about the crane (``reset(info)``) before a run.

Commands: a dict with any of ``trolley_speed`` [m/s] / ``trolley_accel`` [m/s^2] and
``hoist_speed`` [m/s] / ``hoist_accel`` [m/s^2] (hoist: rate of the free rope length,
positive lowers the hook), or a tuple ``(trolley_speed, hoist_speed)``.

Baselines here: :class:`OpenLoop` (the scenario's own motion laws as a controller),
:class:`LQRSwayDamping` (gain-scheduled LQR on the linearised pendulum, rope angle
feedback) and :class:`PDSwayDamping`. Input shapers and command smoothers, which wrap
another controller, are in :mod:`cranedyn.control.shapers`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from scipy.linalg import solve_continuous_are
from scipy.signal import place_poles

from ..constants import G

if TYPE_CHECKING:  # loop.py imports the controllers (ClosedLoop runs them)
    from .loop import LoopInfo
    from .sensors import Measurements

Command: TypeAlias = "Mapping[str, float | None] | Sequence[float] | None"
"""A controller's command: a dict of ``loop.COMMAND_KEYS`` ([m/s] or [m/s^2]; None: not
given), or (trolley_speed, hoist_speed) [m/s], or None (no change)."""
ControlFunction: TypeAlias = "Callable[[float, Measurements], Command]"

__all__ = [
    "Controller",
    "FunctionController",
    "LQRSwayDamping",
    "OpenLoop",
    "PDSwayDamping",
    "as_controller",
    "lqr_gain",
]


class Controller:
    """Base class. ``reset(info)`` is called before a run with a :class:`LoopInfo`
    (period, limits, the scenario's reference laws, masses, g); ``__call__(t, m)``
    returns the command for the period starting at t."""

    name = "controller"
    info: LoopInfo

    def reset(self, info: LoopInfo) -> None:
        """Called before a run with what the controller may know of the crane and task."""
        self.info = info

    def __call__(self, t: float, m: Measurements) -> Command:  # pragma: no cover
        raise NotImplementedError


class FunctionController(Controller):
    """Wrap a plain function ``fn(t, measurements) -> command``."""

    def __init__(self, fn: ControlFunction, name: str | None = None) -> None:
        self.fn = fn
        # any callable is accepted (a functools.partial has no __name__)
        self.name = name or str(getattr(fn, "__name__", "function"))

    def __call__(self, t: float, m: Measurements) -> Command:
        return self.fn(t, m)


def as_controller(c: Controller | ControlFunction) -> Controller:
    """``c`` itself if it is a Controller, else a plain function wrapped in one."""
    return c if isinstance(c, Controller) else FunctionController(c)


class _Reference:
    """Feed-forward from the scenario's laws: the constant acceleration over the period
    [t, t+T] that brings the speed from v_ref(t) to v_ref(t+T) (exact speeds at the
    control instants; positions to O(jerk T^3) per period)."""

    info: LoopInfo

    def ref(
        self, law: Callable[[float], tuple[float, float, float]], t: float
    ) -> tuple[float, float, float]:
        T = self.info.period
        x, v, _ = law(t)
        v1 = law(t + T)[1]
        return x, v, (v1 - v) / T


class OpenLoop(Controller, _Reference):
    """The scenario's open-loop motion (trolley law and rope-length law, and the slewing
    law where the scenario has one) as accelerations."""

    name = "open-loop"

    def __call__(self, t: float, m: Measurements) -> dict[str, float]:
        cmd = {
            "trolley_accel": self.ref(self.info.trolley_ref, t)[2],
            "hoist_accel": self.ref(self.info.hoist_ref, t)[2],
        }
        if self.info.slew_ref is not None:  # a scenario with a slewing law
            cmd["slew_accel"] = self.ref(self.info.slew_ref, t)[2]
        return cmd


def lqr_gain(
    L: float,
    g: float = G,
    q: Sequence[float] = (1.0, 1.0, 100.0, 10.0),
    r: float = 1.0,
    *,
    corr: float = 1.0,
) -> np.ndarray:
    """LQR gain K (4,) of the linearised pendulum crane, states [x, x', theta, theta'],
    input the trolley acceleration u:  x'' = u,  L theta'' = -g theta - u  (u = -K s).
    ``corr`` multiplies g/L (rope-mass correction)."""
    w2 = g / L * corr
    A = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, -w2, 0]], float)
    B = np.array([[0.0], [1.0], [0.0], [-1.0 / L]])
    Q = np.diag(np.asarray(q, float))
    R = np.array([[float(r)]])
    P = solve_continuous_are(A, B, Q, R)
    return (np.linalg.solve(R, B.T @ P)).ravel()


class _SwayFeedback(Controller, _Reference):
    angle_key = "sway_angle"
    _last: float | None = None

    _last_t: float | None = None

    def reset(self, info: LoopInfo) -> None:
        super().reset(info)
        self._last = None
        self._last_t = None

    def _slew_reference_and_sway(
        self, t: float, m: Measurements
    ) -> tuple[float, float, float, float, float]:
        """(theta_ref [rad], theta_ref' [rad/s], theta_ref'' [rad/s^2]) of the slew law at
        t (at rest at the start angle without one) and the tangential sway b [rad] with its
        rate b' [rad/s]: measured, or the backward difference of the measured angle."""
        info = self.info
        if info.slew_ref is not None:
            thr, wr, ar = self.ref(info.slew_ref, t)
        else:
            thr, wr, ar = info.theta0, 0.0, 0.0
        b = float(m["sway_tangential"])
        if "sway_tangential_rate" in m:
            bd = float(m["sway_tangential_rate"])
        else:
            bd = 0.0 if self._last_t is None else (b - self._last_t) / info.period
        self._last_t = b
        return thr, wr, ar, b, bd

    def _slew_accel(self, t: float, m: Measurements) -> float:
        """The slew drive's acceleration [rad/s^2] from the same gains (``gain(L)``) on
        the tangential sway: the tangential pendulum L b'' = -g b - x_T theta'' is the
        trolley's pendulum with the arc x_T theta in place of x (Coriolis and centrifugal
        coupling neglected: second order in theta' / sqrt(g/L)); so theta'' = (x_T
        a_ref - K [x_T e_theta, x_T e_theta', b, b']) / x_T."""
        thr, wr, ar, b, bd = self._slew_reference_and_sway(t, m)
        xT = max(abs(float(m["trolley_position"])), 1.0)  # [m] the arm of the tangential motion
        e = np.array([xT * (m["slew_angle"] - thr), xT * (m["slew_rate"] - wr), b, bd], dtype=float)
        return ar - float(self.gain(float(m["rope_length"])) @ e) / xT

    def gain(self, L: float) -> np.ndarray:  # pragma: no cover (the subclasses')
        raise NotImplementedError

    def _angle(self, t: float, m: Measurements) -> tuple[float, float]:
        th = float(m[self.angle_key])
        if "sway_rate" in m and self.angle_key == "sway_angle":
            thd = float(m["sway_rate"])
        else:  # backward difference of the measured angle
            thd = 0.0 if self._last is None else (th - self._last) / self.info.period
        self._last = th
        return th, thd


class LQRSwayDamping(_SwayFeedback):
    """Tracking of the scenario's trolley law with LQR sway damping.

    u = a_ref - K(L) [x - x_ref, x' - x_ref', theta, theta'], K from :func:`lqr_gain`,
    re-computed as the measured rope length L changes (gain scheduling); the hoist
    follows its law open loop. Uses measurements trolley_position, trolley_speed,
    rope_length and ``angle_key`` (sway_angle, or rope_angle) with sway_rate if present.
    On a slewing plant the slew drive tracks the slewing law (or holds the initial
    angle) with the same gains on the tangential sway (``_slew_accel``; measurements
    slew_angle, slew_rate, sway_tangential, sway_tangential_rate if present).
    """

    name = "lqr"

    def __init__(
        self,
        q: Sequence[float] = (1.0, 1.0, 1000.0, 1000.0),
        r: float = 4.0,
        angle_key: str = "sway_angle",
    ) -> None:
        self.q, self.r, self.angle_key = tuple(q), float(r), angle_key
        self._cache: dict[float, np.ndarray] = {}  # gain by rope length rounded to 0.1 m

    def gain(self, L: float) -> np.ndarray:
        """The LQR gain K (4,) at rope length L [m] (computed once per 0.1 m)."""
        key = round(L, 1)
        if key not in self._cache:
            self._cache[key] = lqr_gain(L, self.info.g, self.q, self.r)
        return self._cache[key]

    def __call__(self, t: float, m: Measurements) -> dict[str, float]:
        xr, vr, ar = self.ref(self.info.trolley_ref, t)
        th, thd = self._angle(t, m)
        e = np.array([m["trolley_position"] - xr, m["trolley_speed"] - vr, th, thd])
        u = ar - float(self.gain(float(m["rope_length"])) @ e)
        cmd = {"trolley_accel": u, "hoist_accel": self.ref(self.info.hoist_ref, t)[2]}
        if self.info.slewing:  # the slew drive damps the tangential sway likewise
            cmd["slew_accel"] = self._slew_accel(t, m)
        return cmd


class PDSwayDamping(LQRSwayDamping):
    """Fixed-structure PD feedback on the rope angle plus PD tracking of the trolley:

        u = a_ref - kx (x - x_ref) - kv (x' - x_ref') - kp theta - kd theta'

    with the four gains placed (``scipy.signal.place_poles``) so that the linearised
    pendulum crane has its sway pair at damping ratio ``zeta`` (at the undamped
    frequency sqrt(g/L)) and the trolley poles at ``-trolley_pole`` and
    ``-1.5 trolley_pole`` [1/s]; re-placed as the measured rope length changes."""

    name = "pd"

    def __init__(
        self, zeta: float = 0.5, trolley_pole: float = 0.4, angle_key: str = "sway_angle"
    ) -> None:
        self.zeta, self.p, self.angle_key = float(zeta), float(trolley_pole), angle_key
        self._cache: dict[float, np.ndarray] = {}

    def gain(self, L: float) -> np.ndarray:
        """The PD gains [kx, kv, kp, kd] (4,) at rope length L [m] (placed once per 0.1 m)."""
        key = round(L, 1)
        if key not in self._cache:
            g = self.info.g
            w = math.sqrt(g / L)
            A = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, -w * w, 0]], float)
            B = np.array([[0.0], [1.0], [0.0], [-1.0 / L]])
            z = self.zeta
            wd = w * math.sqrt(max(1.0 - z * z, 1e-6))
            poles = [complex(-z * w, wd), complex(-z * w, -wd), -self.p, -1.5 * self.p]
            self._cache[key] = place_poles(A, B, poles).gain_matrix.ravel()
        return self._cache[key]
