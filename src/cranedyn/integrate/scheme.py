"""Newmark and generalized-alpha as one parameterised scheme (Arnold & Bruls 2007 form).

With h the step, q the positions, v the velocities, qdd the true accelerations (the
equations of motion hold exactly at t_{n+1}) and a the algorithmic acceleration:

    (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) qdd_{n+1} + alpha_f qdd_n
    q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
    v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}

Newmark is alpha_m = alpha_f = 0 (then a = qdd). The generalized-alpha parameters from
the spectral radius at infinite frequency rho_inf in [0, 1] are

    alpha_m = (2 rho_inf - 1)/(rho_inf + 1),  alpha_f = rho_inf/(rho_inf + 1),
    gamma = 1/2 + alpha_f - alpha_m,          beta = (gamma + 1/2)^2 / 4,

second-order accurate and unconditionally stable for linear problems, with numerical
dissipation growing with frequency from zero (rho_inf = 1: trapezoidal rule).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class AlphaScheme:
    """Coefficients of the scheme above (dimensionless)."""

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float
    name: str = "alpha"

    def __post_init__(self):
        for k in ("alpha_m", "alpha_f", "beta", "gamma"):
            if not math.isfinite(getattr(self, k)):
                raise ValueError(f"integrator.{k} must be finite")
        if not (self.alpha_m < 1.0):
            raise ValueError(f"integrator.alpha_m = {self.alpha_m}: must be < 1")
        if not (0.0 <= self.alpha_f < 1.0):
            raise ValueError(f"integrator.alpha_f = {self.alpha_f}: must be in [0, 1)")
        if not (self.beta > 0.0):
            raise ValueError(f"integrator.beta = {self.beta}: must be > 0 (implicit scheme)")
        if not (self.gamma >= 0.5):
            raise ValueError(f"integrator.gamma = {self.gamma}: must be >= 1/2 (stability)")

    def iteration_factors(self, h: float) -> tuple[float, float]:
        """(dq/dqdd_{n+1}, dv/dqdd_{n+1}) within a step [s^2, s]."""
        r = (1.0 - self.alpha_f) / (1.0 - self.alpha_m)
        return h * h * self.beta * r, h * self.gamma * r


def newmark(beta: float = 0.25, gamma: float = 0.5) -> AlphaScheme:
    """Newmark's method; beta = 1/4, gamma = 1/2 is the energy-conserving trapezoidal rule.

    Unconditional stability for linear systems needs gamma >= 1/2 and
    beta >= (gamma + 1/2)^2 / 4.
    """
    if not (gamma >= 0.5):
        raise ValueError(f"newmark gamma = {gamma}: must be >= 0.5")
    if not (beta >= (gamma + 0.5) ** 2 / 4.0 - 1e-15):
        raise ValueError(
            f"newmark beta = {beta}: must be >= (gamma + 1/2)^2 / 4 = {(gamma + 0.5) ** 2 / 4:.6g}"
            " for unconditional stability"
        )
    return AlphaScheme(0.0, 0.0, beta, gamma, name=f"newmark(beta={beta:g}, gamma={gamma:g})")


def generalized_alpha(rho_inf: float = 0.8) -> AlphaScheme:
    """Arnold-Bruls generalized-alpha with spectral radius rho_inf at infinite frequency."""
    if not (0.0 <= rho_inf <= 1.0):
        raise ValueError(f"rho_inf = {rho_inf}: must be in [0, 1]")
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    return AlphaScheme(am, af, beta, gamma, name=f"generalized-alpha(rho_inf={rho_inf:g})")
