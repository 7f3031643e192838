"""Extensible elastica: a reference for the cable element's bending-dominated statics.

The cable element's energy with the paper's curvature, EA/2 eps^2 + EI/2 K^2 with
eps = |r'| - 1 and K = |r' x r''| / |r'|^2, is exactly Reissner's planar extensible
(unshearable) rod: for r' = (1 + eps) t(theta), r'' = eps' t + (1 + eps) theta' n gives
|r' x r''| = (1 + eps)^2 |theta'|, so K = |theta'| (curvature per unstretched length),
with N = EA eps and M = EI theta'. A cantilever clamped along +x at p = 0 with a dead
tip load F = (0, -P) in the (x, z) plane carries the constant internal force n = F, so

    theta' = M / EI,   M' = (1 + eps) P cos(theta),   eps = -P sin(theta) / EA,
    x' = (1 + eps) cos(theta),   z' = (1 + eps) sin(theta),

with theta(0) = x(0) = z(0) = 0 and M(L) = 0 (free end). The root moment M(0) is
found by shooting (brentq on M(L)) with an rtol = 1e-12 ODE solution. EA -> inf gives
the classical (inextensible) elastica.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def extensible_elastica_tip(
    P: float, L: float, EI: float, EA: float = np.inf, *, rtol: float = 1e-12
) -> tuple[float, float]:
    """Tip (horizontal shortening, downward deflection) [m] of the extensible elastica.

    P: downward dead tip load [N]; L: unstretched length [m]; EI [N m^2]; EA [N].
    """
    if not (P > 0 and L > 0 and EI > 0 and EA > 0):
        raise ValueError("P, L, EI and EA must be > 0")

    def rhs(p, y):
        theta, M = y[0], y[1]
        eps = -P * np.sin(theta) / EA
        return [
            M / EI,
            (1 + eps) * P * np.cos(theta),
            (1 + eps) * np.cos(theta),
            (1 + eps) * np.sin(theta),
        ]

    def shoot(M0):
        sol = solve_ivp(
            rhs,
            (0.0, L),
            [0.0, M0, 0.0, 0.0],
            method="DOP853",
            rtol=rtol,
            atol=rtol * max(P * L, L),
        )
        return sol.y[:, -1]

    # M(0) lies in [-P L, 0]: |M(0)| = P * (horizontal reach) <= P L
    M0 = brentq(
        lambda m: shoot(m)[1], -P * L * (1 + 1e-9), 0.0, xtol=1e-15 * P * L, rtol=1e-15, maxiter=200
    )
    _, _, x, z = shoot(M0)
    return float(L - x), float(-z)
