"""Newton-Raphson on the free coordinates, with a swappable sparse linear solver."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit

from .system import ConvergenceError


@dataclass(frozen=True)
class NewtonOptions:
    """Convergence control.

    Converged when the update of the unknown, mapped to positions, is below
    ``tol_q`` [m] in the max norm *and* the residual is below ``tol_r`` times the
    force scale of the problem (max of the force terms and 1 N) plus the round-off
    floor of evaluating stiff forces, 100 eps_mach |K|_max |q|_max.
    """

    tol_q: float = 1e-10
    tol_r: float = 1e-8
    max_iter: int = 25

    def __post_init__(self):
        if not (self.tol_q > 0 and self.tol_r > 0):
            raise ValueError("newton tolerances must be > 0")
        if not (isinstance(self.max_iter, int) and self.max_iter >= 1):
            raise ValueError(f"newton.max_iter = {self.max_iter!r}: must be an integer >= 1")


def sparse_lu_solve(A, b: np.ndarray) -> np.ndarray:
    """Direct sparse solve (SuperLU); a structured Jacobian (any non-sparse object with
    a ``solve`` method, e.g. ``linear.BorderedBandedSolver``) solves itself."""
    if not sp.issparse(A) and hasattr(A, "solve"):
        return A.solve(b)
    return spla.splu(sp.csc_matrix(A)).solve(b)


@njit(cache=True)
def absmax(x):
    """max_i |x_i| (0 for an empty x), NaN if some x_i is NaN (as np.max(np.abs(x)))."""
    m = 0.0
    for i in range(x.shape[0]):
        v = abs(x[i])
        if v != v:
            return v
        if v > m:
            m = v
    return m


def force_scale(fmax: float, kmax: float, qmax: float, tol_r: float) -> float:
    """``residual_scale`` from the maxima: max(fmax, 1) + 100 eps kmax max(qmax, 1) / tol_r,
    with fmax = max |force term| [N], kmax = max |K| [N/m], qmax = max |q| [m]."""
    return max(fmax, 1.0) + 100.0 * np.finfo(float).eps * kmax * max(qmax, 1.0) / tol_r


def residual_scale(forces, K: sp.spmatrix, q: np.ndarray, tol_r: float) -> float:
    """Force scale [N] for the residual test: max |force term| plus the round-off floor.

    forces: an array of the force terms, or a tuple of such arrays (the same scale as
    their concatenation). Stiff terms (EA/l ~ 1e8 N/m) are evaluated with relative
    round-off eps_mach, so a residual cannot drop below ~eps |K| |q|; the floor is
    divided by tol_r because the test multiplies the scale by tol_r.
    """
    parts = forces if isinstance(forces, tuple) else (forces,)
    fmax = max((float(np.max(np.abs(f))) for f in parts if f.size), default=0.0)
    if isinstance(K, float):  # max |K| given directly (structured tangents)
        kmax = K
    else:
        kmax = float(np.max(np.abs(K.data))) if getattr(K, "nnz", 0) else 0.0
    return force_scale(fmax, kmax, float(np.max(np.abs(q))) if q.size else 0.0, tol_r)


@dataclass
class NewtonReport:
    iterations: int
    residual: float


def newton(
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, sp.spmatrix, float]],
    x0: np.ndarray,
    position_change,
    options: NewtonOptions,
    solve=sparse_lu_solve,
    t: float | None = None,
    residual=None,
) -> tuple[np.ndarray, NewtonReport]:
    """Solve R(x) = 0 from x0.

    evaluate(x) -> (R, dR/dx, force_scale) where force_scale [N] already includes the
    round-off floor (see ``residual_scale``), a float or a function of no arguments
    that returns it (called only when the update is small enough for the test to need
    it); position_change(dx) is the max-norm change of the positions [m] that the
    update dx makes.

    residual(x) -> (R, lower_scale), optional: the same R without the Jacobian and a
    lower bound of force_scale (the force terms without the round-off floor, which
    needs the tangent). Once the update is below tol_q, R is first checked with it: if
    it passes against the lower bound, it passes the full test too, and the Jacobian
    that the converged iterate would never use is not formed. Otherwise ``evaluate``
    decides, as without ``residual``.
    """
    x = np.array(x0, dtype=float)
    rnorm = np.inf
    dq = np.inf
    for it in range(options.max_iter + 1):
        if residual is not None and dq <= options.tol_q:
            R, lower = residual(x)
            rnorm = absmax(R)
            if rnorm <= options.tol_r * lower:
                return x, NewtonReport(it, rnorm)
        R, J, scale = evaluate(x)
        rnorm = absmax(R)
        if not np.isfinite(rnorm):
            break
        if dq <= options.tol_q and rnorm <= options.tol_r * (scale() if callable(scale) else scale):
            return x, NewtonReport(it, rnorm)
        if it == options.max_iter:
            break
        dx = -solve(J, R)
        if not np.isfinite(absmax(dx)):
            break
        x += dx
        dq = float(position_change(dx))
    raise ConvergenceError(
        f"Newton did not converge in {options.max_iter} iterations"
        + (f" at t = {t:.6g} s" if t is not None else "")
        + f" (last residual {rnorm:.3e} N)",
        t=t,
        residual=rnorm,
    )
