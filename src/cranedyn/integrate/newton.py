"""Newton-Raphson on the free coordinates, with a swappable sparse linear solver."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .system import ConvergenceError


@dataclass(frozen=True)
class NewtonOptions:
    """Convergence control.

    Converged when the update of the unknown, mapped to positions, is below
    ``tol_q`` [m] in the max norm *and* the residual is below ``tol_r`` times the
    force scale of the problem (max of |internal|, |external| and 1 N).
    """

    tol_q: float = 1e-10
    tol_r: float = 1e-8
    max_iter: int = 25

    def __post_init__(self):
        if not (self.tol_q > 0 and self.tol_r > 0):
            raise ValueError("newton tolerances must be > 0")
        if not (isinstance(self.max_iter, int) and self.max_iter >= 1):
            raise ValueError(f"newton.max_iter = {self.max_iter!r}: must be an integer >= 1")


def sparse_lu_solve(A: sp.spmatrix, b: np.ndarray) -> np.ndarray:
    """Direct sparse solve (SuperLU)."""
    return spla.splu(sp.csc_matrix(A)).solve(b)


@dataclass
class NewtonReport:
    iterations: int
    residual: float


def newton(
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, sp.spmatrix, float]],
    x0: np.ndarray,
    position_factor: float,
    options: NewtonOptions,
    solve=sparse_lu_solve,
    t: float | None = None,
) -> tuple[np.ndarray, NewtonReport]:
    """Solve R(x) = 0 from x0.

    evaluate(x) -> (R, dR/dx, force_scale); position_factor maps an update of x to
    positions (h^2 beta' for accelerations, 1 for statics).
    """
    x = np.array(x0, dtype=float)
    rnorm = np.inf
    dq = np.inf
    for it in range(options.max_iter + 1):
        R, J, scale = evaluate(x)
        rnorm = float(np.max(np.abs(R))) if R.size else 0.0
        if not np.isfinite(rnorm):
            break
        if dq <= options.tol_q and rnorm <= options.tol_r * max(scale, 1.0):
            return x, NewtonReport(it, rnorm)
        if it == options.max_iter:
            break
        dx = -solve(J, R)
        if not np.all(np.isfinite(dx)):
            break
        x += dx
        dq = position_factor * (float(np.max(np.abs(dx))) if dx.size else 0.0)
    raise ConvergenceError(
        f"Newton did not converge in {options.max_iter} iterations"
        + (f" at t = {t:.6g} s" if t is not None else "")
        + f" (last residual {rnorm:.3e} N)",
        t=t,
        residual=rnorm,
    )
