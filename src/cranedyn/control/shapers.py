"""Input shapers and command smoothers: wrappers that filter another controller's
trolley command (by default the open-loop scenario motion).

The base controller's command (speed or acceleration, one value per control period) is
a piecewise-constant signal u(t); the wrappers filter it in continuous time, exactly:

* :class:`InputShaper` ZV / ZVD: u_s(t) = sum_i A_i u(t - tau_i) with the impulses
  tuned to the pendulum's frequency omega = sqrt(g/L) (Rayleigh's rope-mass
  correction), re-tuned every period from the *measured* rope length (optional
  damping ratio zeta: omega_d and K = exp(-zeta pi / sqrt(1 - zeta^2))):
  ZV: A = [1, K]/(1 + K) at [0, pi/omega_d]; ZVD: [1, 2K, K^2]/(1 + K)^2 at
  [0, pi/omega_d, 2 pi/omega_d];
* :class:`Smoother` 'moving_average' (an S-curve smoother: the average over a window
  W, by default one pendulum period 2 pi/omega, which nulls the sway at omega) or
  'lowpass' (first-order, time constant tau).

For an acceleration command the filtered *speed* at each control instant is computed
(the integral of the filtered acceleration) and the period's acceleration is the one
reaching it, so a rest-to-rest base command ends at rest even while omega changes; a
slow correction (time constant 2 s) removes the drift of the displacement that a
re-tuned filter would otherwise leave (none when omega is constant).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .controllers import ControlFunction, Controller, OpenLoop, as_controller
from .loop import normalize_command
from .rigid import pendulum_frequency

if TYPE_CHECKING:
    from .loop import LoopInfo
    from .sensors import Measurements

__all__ = ["InputShaper", "PiecewiseConstant", "Smoother", "shaper_impulses"]


def shaper_impulses(kind: str, omega: float, zeta: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(amplitudes, times [s]) of a ZV or ZVD shaper for frequency omega [rad/s]."""
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    K = math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta * zeta))
    half = math.pi / wd
    if kind.upper() == "ZV":
        return np.array([1.0, K]) / (1.0 + K), np.array([0.0, half])
    if kind.upper() == "ZVD":
        return np.array([1.0, 2 * K, K * K]) / (1.0 + K) ** 2, np.array([0.0, half, 2 * half])
    raise ValueError(f"shaper kind {kind!r}: 'ZV' or 'ZVD'")


class PiecewiseConstant:
    """u(t) = u_k on [k T, (k+1) T) (0 before 0); exact integrals I1 = int u, I2 = int I1."""

    def __init__(self, period: float) -> None:
        self.T = period
        self.u: list[float] = []
        self.c1 = [0.0]
        self.c2 = [0.0]
        self.c3 = [0.0]

    def append(self, value: float) -> None:
        """Add the next period's value u_k."""
        T = self.T
        self.u.append(float(value))
        self.c3.append(self.c3[-1] + self.c2[-1] * T + self.c1[-1] * T * T / 2 + value * T**3 / 6)
        self.c2.append(self.c2[-1] + self.c1[-1] * T + 0.5 * value * T * T)
        self.c1.append(self.c1[-1] + value * T)

    def _loc(self, t: float) -> tuple[int, float] | None:
        if t <= 0 or not self.u:
            return None
        j = min(math.floor(t / self.T + 1e-9), len(self.u) - 1)
        return j, t - j * self.T

    def I1(self, t: float) -> float:
        loc = self._loc(t)
        if loc is None:
            return 0.0
        j, d = loc
        return self.c1[j] + self.u[j] * d

    def I2(self, t: float) -> float:
        loc = self._loc(t)
        if loc is None:
            return 0.0
        j, d = loc
        return self.c2[j] + self.c1[j] * d + 0.5 * self.u[j] * d * d

    def I3(self, t: float) -> float:
        loc = self._loc(t)
        if loc is None:
            return 0.0
        j, d = loc
        return self.c3[j] + self.c2[j] * d + self.c1[j] * d * d / 2 + self.u[j] * d**3 / 6


class _Filter(Controller):
    """A filter of the base controller's command, per drive (see the module docstring);
    subclasses give the filtered speed, position and period mean of the signal."""

    POSITION_TC = 2.0  # [s]

    def __init__(
        self, base: Controller | ControlFunction | None = None, drives: Sequence[str] | None = None
    ) -> None:
        self.base = as_controller(base) if base is not None else OpenLoop()
        self._drives_arg = None if drives is None else tuple(drives)
        self.drives = self._drives_arg or ("trolley",)

    def reset(self, info: LoopInfo) -> None:
        super().reset(info)
        self.base.reset(info)
        # default: the trolley, and the slew drive on a slewing plant (the tangential
        # sway has the same frequency sqrt(g/L): the same impulses, re-tuned alike)
        self.drives = self._drives_arg or (("trolley", "slew") if info.slewing else ("trolley",))
        self._sig = {d: PiecewiseConstant(info.period) for d in self.drives}
        self._mode: dict[str, str] = {}
        self._emitted = {d: 0.0 for d in self.drives}
        self._pos = {d: 0.0 for d in self.drives}
        self._k = 0

    def filtered_speed(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float:
        """The filtered signal's integral (the speed of an acceleration command) at t1 [s]."""
        raise NotImplementedError

    def filtered_position(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float | None:
        """Its double integral at t1 (None: no drift correction)."""
        return None

    def filtered_mean(self, sig: PiecewiseConstant, t0: float, t1: float, m: Measurements) -> float:
        """The filtered signal's mean over [t0, t1] [s] (a speed command's period value)."""
        raise NotImplementedError

    def omega(self, m: Measurements) -> float:
        """Pendulum frequency [rad/s] at the measured rope length (the law's, unmeasured)."""
        info = self.info
        L = float(m["rope_length"]) if "rope_length" in m else float(info.hoist_ref(self._t)[0])
        return pendulum_frequency(L, info.g, info.hook_mass, info.rope_mass_per_length * L)

    def __call__(self, t: float, m: Measurements) -> dict[str, float]:
        self._t = t
        cmd = dict(normalize_command(self.base(t, m)))
        T = self.info.period
        t1 = t + T
        for d in self.drives:
            if f"{d}_accel" in cmd:
                mode, u = "accel", cmd.pop(f"{d}_accel")
            else:
                mode, u = (
                    "speed",
                    cmd.pop(f"{d}_speed", self._sig[d].u[-1] if self._sig[d].u else 0.0),
                )
            if self._mode.setdefault(d, mode) != mode:
                raise ValueError(
                    f"{type(self).__name__}: the base controller switched the "
                    f"{d} command between speed and acceleration"
                )
            sig = self._sig[d]
            sig.append(u)
            if mode == "accel":
                v_target = self.filtered_speed(sig, t1, m)
                v_em = self._emitted[d]
                a = (v_target - v_em) / T
                p_target = self.filtered_position(sig, t1, m)
                if p_target is not None:
                    # drift of the displacement while the filter is re-tuned: corrected
                    # with the time constant POSITION_TC (exact when omega is constant)
                    p_pred = self._pos[d] + 0.5 * (v_em + v_target) * T
                    a += (p_target - p_pred) / (T * self.POSITION_TC)
                self._pos[d] += v_em * T + 0.5 * a * T * T
                self._emitted[d] = v_em + a * T
                cmd[f"{d}_accel"] = a
            else:
                cmd[f"{d}_speed"] = self.filtered_mean(sig, t, t1, m)
        self._k += 1
        return cmd


class InputShaper(_Filter):
    """ZV / ZVD input shaper on the base controller's trolley command (default: the
    open-loop scenario motion) and, on a slewing plant, its slew command (``drives``:
    the drives to shape; default ("trolley",), ("trolley", "slew") when slewing),
    re-tuned each period from the measured rope length.
    ``frequency`` [rad/s] fixes omega instead.

    ``tuning``: 'phase' (default) places the i-th impulse where the pendulum's phase,
    accumulated with the frequency history omega(t) of the measured rope length, is
    i pi / sqrt(1 - zeta^2) behind the present (for constant omega: the textbook
    i pi / omega_d); 'instant' uses the present omega for all delays."""

    def __init__(
        self,
        kind: str = "ZV",
        base: Controller | ControlFunction | None = None,
        *,
        zeta: float = 0.0,
        frequency: float | None = None,
        drives: Sequence[str] | None = None,
        tuning: str = "phase",
    ) -> None:
        super().__init__(base, drives)
        if tuning not in ("phase", "instant"):
            raise ValueError(f"shaper tuning {tuning!r}: 'phase' or 'instant'")
        self.kind, self.zeta, self.frequency, self.tuning = (
            kind.upper(),
            float(zeta),
            frequency,
            tuning,
        )
        shaper_impulses(self.kind, 1.0, self.zeta)  # validate
        self.name = self.kind.lower()

    def reset(self, info: LoopInfo) -> None:
        super().reset(info)
        self._hist_t: list[float] = []  # control instants t_k
        self._hist_w: list[float] = []  # omega over [t_k, t_k + T]
        self._hist_phi: list[float] = []  # accumulated phase at t_k
        self._memo: tuple[float, tuple[np.ndarray, np.ndarray]] | None = None

    def _omega_now(self, m: Measurements) -> float:
        return self.frequency if self.frequency else self.omega(m)

    def impulses(self, m: Measurements) -> tuple[np.ndarray, np.ndarray]:
        """(amplitudes, delays [s]) of the shaper for the period starting now."""
        t = self._t
        if self._memo is not None and self._memo[0] == t:
            return self._memo[1]
        w = self._omega_now(m)
        A, tau = shaper_impulses(self.kind, w, self.zeta)
        if self.tuning == "phase" and not self.frequency:
            if not self._hist_t or t > self._hist_t[-1]:
                phi0 = (
                    self._hist_phi[-1] + self._hist_w[-1] * (t - self._hist_t[-1])
                    if self._hist_t
                    else 0.0
                )
                self._hist_t.append(t)
                self._hist_w.append(w)
                self._hist_phi.append(phi0)
            T = self.info.period
            t1 = t + T
            phi1 = self._hist_phi[-1] + w * T
            wd_ratio = math.sqrt(1.0 - self.zeta**2)
            tau = np.array(
                [t1 - self._phase_time(phi1 - i * math.pi / wd_ratio) for i in range(len(A))]
            )
        self._memo = (t, (A, tau))
        return A, tau

    def _phase_time(self, phi: float) -> float:
        """The time at which the accumulated phase was phi (before the first control
        instant: extrapolated with the first omega)."""
        ts, ws, ph = self._hist_t, self._hist_w, self._hist_phi
        j = int(np.searchsorted(ph, phi, side="right")) - 1
        if j < 0:
            return ts[0] + (phi - ph[0]) / ws[0]
        return ts[j] + (phi - ph[j]) / ws[j]

    def filtered_speed(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float:
        A, tau = self.impulses(m)
        return float(sum(a * sig.I1(t1 - ti) for a, ti in zip(A, tau)))

    def filtered_position(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float:
        A, tau = self.impulses(m)
        return float(sum(a * sig.I2(t1 - ti) for a, ti in zip(A, tau)))

    def filtered_mean(self, sig: PiecewiseConstant, t0: float, t1: float, m: Measurements) -> float:
        A, tau = self.impulses(m)
        return float(sum(a * (sig.I1(t1 - ti) - sig.I1(t0 - ti)) for a, ti in zip(A, tau))) / (
            t1 - t0
        )


class Smoother(_Filter):
    """Command smoother on the base controller's trolley command.

    kind 'moving_average': average over ``window`` [s] (default: one pendulum period
    2 pi/omega from the measured rope length) -- an S-curve smoother that nulls the sway
    at omega; kind 'lowpass': first-order low-pass with time constant ``tau`` [s]
    (default: one pendulum period / (2 pi))."""

    def __init__(
        self,
        kind: str = "moving_average",
        base: Controller | ControlFunction | None = None,
        *,
        window: float | None = None,
        tau: float | None = None,
        drives: Sequence[str] | None = None,
    ) -> None:
        super().__init__(base, drives)
        if kind not in ("moving_average", "lowpass"):
            raise ValueError(f"smoother kind {kind!r}: 'moving_average' or 'lowpass'")
        self.kind, self.window, self.tau = kind, window, tau
        self.name = "smoother" if kind == "moving_average" else "lowpass"

    def reset(self, info: LoopInfo) -> None:
        super().reset(info)
        self._y = {d: 0.0 for d in self.drives}

    def _W(self, m: Measurements) -> float:
        return self.window if self.window else 2 * math.pi / self.omega(m)

    def _lp(self, sig: PiecewiseConstant, value: float, m: Measurements) -> float:
        d = next(k for k, s in self._sig.items() if s is sig)
        tau = self.tau if self.tau else 1.0 / self.omega(m)
        e = math.exp(-self.info.period / tau)
        self._y[d] = e * self._y[d] + (1 - e) * value
        return self._y[d]

    def filtered_speed(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float:
        if self.kind == "lowpass":
            return self._lp(sig, sig.I1(t1), m)
        W = self._W(m)
        return (sig.I2(t1) - sig.I2(t1 - W)) / W

    def filtered_position(self, sig: PiecewiseConstant, t1: float, m: Measurements) -> float | None:
        if self.kind == "lowpass":
            return None
        W = self._W(m)
        return (sig.I3(t1) - sig.I3(t1 - W)) / W

    def filtered_mean(self, sig: PiecewiseConstant, t0: float, t1: float, m: Measurements) -> float:
        if self.kind == "lowpass":
            return self._lp(sig, sig.u[-1], m)
        W = self._W(m)
        return (sig.I2(t1) - sig.I2(t1 - W) - sig.I2(t0) + sig.I2(t0 - W)) / (W * (t1 - t0))
