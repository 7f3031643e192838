"""References for the slewing tests: the rotating spherical pendulum (docs/crane.md §7.3)
and a tightly solved ODE of a rigid pendulum under a moving point (SI units)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def lean_angle(r: float, L: float, omega: float, g: float = 9.81) -> float:
    """Radial lean phi0 [rad] of a pendulum of length L [m] hanging at radius r [m] from
    a jib turning at omega [rad/s]: g sin(phi0) = omega^2 (r + L sin(phi0)) cos(phi0)."""
    return brentq(lambda p: g * np.sin(p) - omega**2 * (r + L * np.sin(p)) * np.cos(p), 0.0, 1.5)


def rotating_pendulum_frequencies(
    r: float, L: float, omega: float, g: float = 9.81
) -> tuple[float, float]:
    """The two small-oscillation frequencies [rad/s], seen in the turning frame, of the
    linearised rotating spherical pendulum about its leaned equilibrium:
    a'' - 2 W c0 b' + k_a a = 0, b'' + 2 W c0 a' + k_b b = 0 with
    k_a = g/(L c0) - W^2 c0^2, k_b = g/(L c0) - W^2 (c0 = cos phi0): the roots of
    (k_a - w^2)(k_b - w^2) = 4 W^2 c0^2 w^2 (ascending). For phi0 -> 0: w0 -+ W."""
    c0 = np.cos(lean_angle(r, L, omega, g))
    ka = g / (L * c0) - omega**2 * c0**2
    kb = g / (L * c0) - omega**2
    # w^4 - (ka + kb + 4 W^2 c0^2) w^2 + ka kb = 0
    bq = ka + kb + 4 * omega**2 * c0**2
    disc = np.sqrt(bq * bq - 4 * ka * kb)
    return float(np.sqrt((bq - disc) / 2)), float(np.sqrt((bq + disc) / 2))


def moving_point_pendulum(
    point: Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]],
    L: float,
    p0: np.ndarray,
    v0: np.ndarray,
    t_eval: np.ndarray,
    g: float = 9.81,
) -> np.ndarray:
    """Positions (nt, 3) [m] of a point mass on a massless rigid rod of length L [m]
    hanging from a point moving as point(t) -> (r, r', r''): p'' = g - mu d, d = p - r,
    mu = (d . (g - r'') + |d'|^2) / L^2 (from (|d|^2)'' = 0); solved by DOP853 at
    rtol = atol = 1e-10 (the rod's length drift stays below 1e-8 m over a minute)."""
    gv = np.array([0.0, 0.0, -g])

    def rhs(t, y):
        p, v = y[:3], y[3:]
        r, rd, rdd = point(t)
        d, dd = p - r, v - rd
        mu = (d @ (gv - rdd) + dd @ dd) / (d @ d)
        return np.concatenate([v, gv - mu * d])

    sol = solve_ivp(
        rhs,
        (t_eval[0], t_eval[-1]),
        np.concatenate([p0, v0]),
        method="DOP853",
        t_eval=t_eval,
        rtol=1e-10,
        atol=1e-10,
    )
    assert sol.success
    return sol.y[:3].T
