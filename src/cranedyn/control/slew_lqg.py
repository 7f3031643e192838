"""Slew-axis sway damping designed on the pendulum *and* the mast's twist mode (LQG).

Why: the rigid-design PD/LQR gains on the slew axis destabilise the flexible T8063's
0.109 Hz twist mode (docs/control.md, "compare slew-90 on the flexible T8063"). Here
the regulator and a Kalman filter are designed on the linear model that contains it.

Linear model (slewing ring angle theta driven by its acceleration a = theta'' [rad/s^2],
held over each control period T; twist phi [rad] of the upper structure against the
ring, the mode carrying the upper structure's inertia I_z about the mast; tangential
sway b [rad] of the rope chord, arm x_T [m], rope length L [m], hook mass m [kg]):

    I_z (theta'' + phi'') = -I_z w1^2 phi - 2 zeta w1 I_z phi' + m g x_T b
    L b'' = -g b - x_T (theta'' + phi'')

(the jib turns by theta + phi; the rope's tangential pull m g b on the trolley point is
the payload's torque on the jib). State s = [theta, theta', phi, phi', b, b'], input a,
measured y = [theta, theta', b, b'] (slewing encoder, hook tracker / gyro; the twist is
not measured and comes from the filter). Discretised exactly for a zero-order hold (the
plant's drive holds an acceleration command over the period), a discrete LQR on the
deviation from the reference [theta_ref, theta_ref', 0, 0, 0, 0] and a steady-state
discrete Kalman filter (current-estimator form); re-designed per 0.1 m of measured rope
length and 0.5 m of trolley position (gain scheduling, like the other baselines).

When: the feedback acts from the end of the scenario's slewing law (``gated``; the
filter runs from the start, the law's feed-forward drives the ring until then). The
law cruises at the drive's v_max, so during the motion the drive can only take speed
away; with that one-sided limit the loop (on this linear model with the drive's
limits, as on the flexible T8063) grows to 13-18 deg, where the same design acting
after the motion damps the twist-laden sway (docs/control.md). The filter predicts
with the acceleration the drive actually gives (a_max, and v_max over the period).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import expm, solve_discrete_are

from ..constants import G
from .controllers import LQRSwayDamping

if TYPE_CHECKING:  # loop.py imports the controllers
    from .loop import LoopInfo
    from .sensors import Measurements

__all__ = [
    "T8063_SLEW_INERTIA",
    "T8063_TWIST_DAMPING",
    "T8063_TWIST_OMEGA",
    "SlewLQG",
    "SlewLQGDesign",
    "closed_loop_matrix",
    "slew_lqg_design",
    "twist_pendulum_model",
]

T8063_TWIST_OMEGA = 2 * math.pi * 0.109  # [rad/s] the mast twist mode (docs/crane.md §7.4)
T8063_TWIST_DAMPING = 0.01  # [-] its modal damping ratio (the structure's)
T8063_SLEW_INERTIA = 5.18e7  # [kg m^2] I_z of the turning upper structure (§7.4)


def twist_pendulum_model(
    L: float,
    x_T: float,
    g: float = G,
    hook_mass: float = 0.0,
    w1: float = T8063_TWIST_OMEGA,
    zeta: float = T8063_TWIST_DAMPING,
    inertia: float = T8063_SLEW_INERTIA,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A (6,6), B (6,1), C (4,6)) of the continuous model in the module docstring,
    state [theta, theta', phi, phi', b, b'], input theta'' [rad/s^2], outputs
    [theta, theta', b, b']."""
    mu = hook_mass * g * x_T / inertia  # [rad/s^2 per rad of sway] payload torque / I_z
    A = np.zeros((6, 6))
    B = np.zeros((6, 1))
    A[0, 1] = A[2, 3] = A[4, 5] = 1.0
    # jib: psi'' = theta'' + phi'' = -w1^2 phi - 2 zeta w1 phi' + mu b
    jib = np.array([0.0, 0.0, -w1 * w1, -2 * zeta * w1, mu, 0.0])
    A[3] = jib
    B[3, 0] = -1.0  # phi'' = psi'' - theta''
    A[5] = -x_T / L * jib
    A[5, 4] -= g / L
    B[1, 0] = 1.0
    C = np.zeros((4, 6))
    C[0, 0] = C[1, 1] = C[2, 4] = C[3, 5] = 1.0
    return A, B, C


@dataclass(frozen=True)
class SlewLQGDesign:
    """A discrete design: Ad (6,6), Bd (6,1), C (4,6), regulator K (6,) with a = a_ref -
    K (s - s_ref), filter gain M (6,4) (s+ = s- + M (y - C s-)), period T [s]."""

    Ad: np.ndarray
    Bd: np.ndarray
    C: np.ndarray
    K: np.ndarray
    M: np.ndarray
    T: float


def slew_lqg_design(
    L: float,
    x_T: float,
    T: float,
    g: float = G,
    hook_mass: float = 0.0,
    q: Sequence[float] = (0.1, 1.0, 1.0, 1.0, 1e3, 1e3),
    r: float = 4.0,
    w: float = 1e-6,
    w_d: float = 1e-4,
    v: Sequence[float] = (1e-8, 1e-8, 1e-6, 1e-6),
    w1: float = T8063_TWIST_OMEGA,
    zeta: float = T8063_TWIST_DAMPING,
    inertia: float = T8063_SLEW_INERTIA,
) -> SlewLQGDesign:
    """The discrete LQR + Kalman design at (L, x_T) [m] for the control period T [s].

    q weights [x_T theta, x_T theta', x_T phi, x_T phi', b, b'] (arcs in m, sway in rad,
    the same scale as :class:`LQRSwayDamping`'s (1, 1, 1000, 1000)), r the input x_T a
    [m/s^2]; w: process noise variance of the acceleration [(rad/s^2)^2] (the model's
    error enters where the input does), w_d: of the twist's and the sway's accelerations
    [(rad/s^2)^2 s], v: measurement noise variances [rad^2, (rad/s)^2, rad^2,
    (rad/s)^2]; w1 [rad/s], zeta, inertia [kg m^2]: the twist mode
    (:func:`twist_pendulum_model`)."""
    A, B, C = twist_pendulum_model(L, x_T, g, hook_mass, w1, zeta, inertia)
    n = A.shape[0]
    E = expm(np.block([[A, B], [np.zeros((1, n + 1))]]) * T)
    Ad, Bd = E[:n, :n], E[:n, n:]
    S = np.diag([x_T, x_T, x_T, x_T, 1.0, 1.0])  # state -> weighted quantities
    Q = S @ np.diag(np.asarray(q, float)) @ S
    R = np.array([[float(r) * x_T * x_T]])
    P = solve_discrete_are(Ad, Bd, Q, R)
    K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad).ravel()
    # process noise: the acceleration's error through Bd, and disturbances of the twist
    # and the sway (accelerations of phi and b, variance w_d [(rad/s^2)^2] per second)
    W = float(w) * (Bd @ Bd.T) + float(w_d) * T * np.diag([0, 0, 0, 1.0, 0, 1.0])
    W += 1e-12 * np.eye(n)
    V = np.diag(np.asarray(v, float))
    Pf = solve_discrete_are(Ad.T, C.T, W, V)  # prior covariance
    M = Pf @ C.T @ np.linalg.inv(C @ Pf @ C.T + V)
    return SlewLQGDesign(Ad, Bd, C, K, M, T)


def closed_loop_matrix(
    d: SlewLQGDesign, Ad: np.ndarray | None = None, Bd: np.ndarray | None = None
) -> np.ndarray:
    """The (12, 12) discrete closed loop of plant (Ad, Bd; default the design's) and
    the design's filter + regulator, state [s, s_hat+] (estimate after the update):

        s_{k+1} = Ad s_k - Bd K s^_k,
        s^-_{k+1} = Ad s^_k - Bd K s^_k,   s^_{k+1} = s^-_{k+1} + M C (s_{k+1} - s^-_{k+1}).

    Stable iff all eigenvalues lie inside the unit circle (the continuous-time left
    half-plane: log(z)/T)."""
    Ap = d.Ad if Ad is None else Ad
    Bp = d.Bd if Bd is None else Bd
    K = d.K[None, :]
    MC = d.M @ d.C
    n = Ap.shape[0]
    I = np.eye(n)
    Fe = d.Ad - d.Bd @ K  # the filter's own prediction
    top = np.hstack([Ap, -Bp @ K])
    # s^_{k+1} = (I - MC) Fe s^_k + MC (Ap s_k - Bp K s^_k)
    bot = np.hstack([MC @ Ap, (I - MC) @ Fe - MC @ Bp @ K])
    return np.vstack([top, bot])


class SlewLQG(LQRSwayDamping):
    """:class:`LQRSwayDamping` on the trolley (radial sway), and on the slew axis the
    LQG of the module docstring (pendulum + twist mode; ``q``/``r`` of the trolley's
    LQR, ``slew_q``/``slew_r`` and the twist mode's w1 [rad/s], zeta, inertia [kg m^2]
    for the slew design). Measurements: slew_angle, slew_rate, sway_tangential,
    sway_tangential_rate (or its backward difference), trolley_position, rope_length."""

    name = "lqg"

    def __init__(
        self,
        q: Sequence[float] = (1.0, 1.0, 1000.0, 1000.0),
        r: float = 4.0,
        slew_q: Sequence[float] = (0.1, 1.0, 1.0, 1.0, 1e3, 1e3),
        slew_r: float = 4.0,
        w1: float = T8063_TWIST_OMEGA,
        zeta: float = T8063_TWIST_DAMPING,
        inertia: float = T8063_SLEW_INERTIA,
        angle_key: str = "sway_angle",
        gated: bool = True,
    ) -> None:
        super().__init__(q, r, angle_key)
        self.gated = bool(gated)
        self.slew_q, self.slew_r = tuple(slew_q), float(slew_r)
        self.model = {"w1": float(w1), "zeta": float(zeta), "inertia": float(inertia)}
        self._designs: dict[tuple[float, float], SlewLQGDesign] = {}

    def reset(self, info: LoopInfo) -> None:
        super().reset(info)
        self._s: np.ndarray | None = None  # the estimate s^ after the last update
        self._a = 0.0  # [rad/s^2] the acceleration commanded for the last period
        # the feedback acts once the slewing law has ended (module docstring: during the
        # law's cruise at v_max the drive cannot add speed, and the one-sided limit
        # destabilises the loop); before, the law's feed-forward alone, the filter runs
        end = getattr(info, "motion_end", math.inf)
        self.feedback_after = end if self.gated and math.isfinite(end) else -math.inf

    def design(self, L: float, x_T: float) -> SlewLQGDesign:
        """The slew LQG at rope length L and trolley position x_T [m] (per 0.1 / 0.5 m)."""
        key = (round(L, 1), round(max(abs(x_T), 1.0) * 2) / 2)
        if key not in self._designs:
            info = self.info
            mo = self.model
            self._designs[key] = slew_lqg_design(
                key[0], key[1], info.period, info.g, info.hook_mass, self.slew_q, self.slew_r,
                w1=mo["w1"], zeta=mo["zeta"], inertia=mo["inertia"],
            )  # fmt: skip
        return self._designs[key]

    def _slew_accel(self, t: float, m: Measurements) -> float:
        info = self.info
        thr, wr, ar, b, bd = self._slew_reference_and_sway(t, m)
        y = np.array([float(m["slew_angle"]), float(m["slew_rate"]), b, bd])
        d = self.design(float(m["rope_length"]), float(m["trolley_position"]))
        if self._s is None:  # start: the structure at rest untwisted, the measured rest
            s_pred = np.array([y[0], y[1], 0.0, 0.0, y[2], y[3]])
        else:  # predict with the acceleration the drive held over the last period
            s_pred = d.Ad @ self._s + d.Bd[:, 0] * self._a
        s = s_pred + d.M @ (y - d.C @ s_pred)
        self._s = s
        e = s - np.array([thr, wr, 0.0, 0.0, 0.0, 0.0])
        a = ar if t < self.feedback_after else ar - float(d.K @ e)
        lim = info.slew_limits
        self._a = a
        if lim is not None:  # the drive clips it: predict with what it will do
            a = float(np.clip(a, -lim.a_max, lim.a_max))
            # and holds the speed at +-v_max (the scenario's cruise is at v_max): the
            # period's mean acceleration, else the filter's twist estimate drifts
            v = y[1]
            v1 = float(np.clip(v + a * info.period, -lim.v_max, lim.v_max))
            self._a = (v1 - v) / info.period if abs(v) <= lim.v_max else a
        return a
