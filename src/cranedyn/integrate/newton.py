"""Newton-Raphson on the free coordinates, with a swappable sparse linear solver."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from math import isfinite
from typing import Any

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

    reuse_jacobian (default true): modified Newton in time steps whose system has a step
    operator (``dynamics.simulate``). The factorised Jacobian is kept across iterations
    and time steps (``JacobianCache``) and formed anew when an update shrinks by less
    than ``REUSE_CONTRACTION`` times the one before, when the step size or the system
    (a remeshed rope) changes, when the full residual test needs it, and at the start
    of steps while carrying it over keeps failing. The residual test is the same, and
    the distance to the solution is bounded through the measured contraction
    (``_modified_newton``), so the converged states are as accurate. Each iteration
    costs a residual and one banded substitution instead of a tangent and a
    factorisation, at the price of a few more iterations. False: full Newton.

    Why tol_q = 1e-6 m is enough (docs/performance.md, "Newton tolerance"): the Newton
    error it leaves must be far below the time-discretisation error of the step, which is
    what decides a run's accuracy. Measured: rope pendulum (60 elements, dt 5e-3 s) Newton
    error / time error 5e-5 at (1e-6, 1e-8) against 7e-5 at the old 1e-10 m (the residual
    test, tol_r, binds first); paper-straight (dt 0.05 s) payload path 1.2e-8 m from a
    (1e-12, 1e-11) run, against ~5e-4 m moved by halving dt. The first modified-Newton
    update is usually below 1e-6 m already, so 1e-10 m forced a second iteration in
    nearly every step for nothing. Tests that check the Newton error itself set their own
    tolerance.
    """

    tol_q: float = 1e-6
    tol_r: float = 1e-8
    max_iter: int = 25
    reuse_jacobian: bool = True

    def __post_init__(self):
        if not (self.tol_q > 0 and self.tol_r > 0):
            raise ValueError("newton tolerances must be > 0")
        if not isinstance(self.reuse_jacobian, bool):
            raise ValueError(
                f"newton.reuse_jacobian = {self.reuse_jacobian!r}: must be true or false"
            )
        if not (isinstance(self.max_iter, int) and self.max_iter >= 1):
            raise ValueError(f"newton.max_iter = {self.max_iter!r}: must be an integer >= 1")


def sparse_lu_solve(A: Any, b: np.ndarray) -> np.ndarray:
    """Direct sparse solve (SuperLU); a structured Jacobian (any non-sparse object with
    a ``solve`` method, e.g. ``linear.BorderedBandedSolver``) solves itself."""
    if not sp.issparse(A) and hasattr(A, "solve"):
        return A.solve(b)
    return spla.splu(sp.csc_matrix(A)).solve(b)


_EPS = float(np.finfo(float).eps)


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
    return max(fmax, 1.0) + 100.0 * _EPS * kmax * max(qmax, 1.0) / tol_r


def residual_scale(
    forces: np.ndarray | tuple[np.ndarray, ...], K: Any, q: np.ndarray, tol_r: float
) -> float:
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


# modified Newton forms a new Jacobian when an update is not at least this many times
# smaller than the one before (a stale tangent converges linearly, at the rate
# |I - J_old^-1 J|; full Newton shrinks the updates far faster)
REUSE_CONTRACTION = 0.05


# a step that starts on the previous steps' Jacobian and has to renew it anyway makes the
# next steps start on a fresh one: 1, 2, 4, ... steps after consecutive failures, at most
# this many (the Jacobian then changes too fast from step to step to be carried over)
MAX_FRESH_STARTS = 32


class JacobianCache:
    """The last factorised Jacobian of a Newton solve and what it belongs to (the system
    and the step size), for modified Newton (``NewtonOptions.reuse_jacobian``).
    ``evaluations`` counts the Jacobians formed; ``fresh_starts`` is the number of steps
    still to start on a fresh Jacobian, ``backoff`` the length of the last such run."""

    def __init__(self):
        self.J = None
        self.key = None
        self.evaluations = 0
        self.fresh_starts = 0
        self.backoff = 0

    def carried_over(self, renewed: bool) -> None:
        """Record how a step that started on a carried-over Jacobian went: renewed (the
        Jacobian had to be formed anew within the step) or not."""
        if renewed:
            self.backoff = min(max(2 * self.backoff, 1), MAX_FRESH_STARTS)
            self.fresh_starts = self.backoff
        else:
            self.backoff = 0

    def get(self, system: object, h: float) -> Any:
        key = self.key  # steps t_(n+1) - t_n differ from h in the last bits: same step size
        if key is not None and key[0] is system and abs(key[1] - h) <= 1e-9 * h:
            return self.J
        return None

    def put(self, system: object, h: float, J: Any) -> None:
        self.J, self.key = J, (system, h)
        self.evaluations += 1


@dataclass
class NewtonReport:
    iterations: int
    residual: float
    jacobians: int = 0  # Jacobians formed (evaluate calls)


def newton(
    evaluate: Callable[[np.ndarray], tuple[np.ndarray, sp.spmatrix, float]],
    x0: np.ndarray,
    position_change: Callable[[np.ndarray], float],
    options: NewtonOptions,
    solve: Callable[[Any, np.ndarray], np.ndarray] = sparse_lu_solve,
    t: float | None = None,
    residual: Callable[[np.ndarray], tuple[np.ndarray, float]] | None = None,
    reuse: tuple[JacobianCache, object, float] | None = None,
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

    reuse = (cache, system, h): modified Newton with the Jacobian kept in the
    ``JacobianCache`` (``residual`` required); see ``NewtonOptions``.
    """
    if reuse is not None:
        return _modified_newton(evaluate, x0, position_change, options, solve, t, residual, *reuse)
    x = np.array(x0, dtype=float)
    rnorm = np.inf
    dq = np.inf
    for it in range(options.max_iter + 1):
        if residual is not None and dq <= options.tol_q:
            R, lower = residual(x)
            rnorm = absmax(R)
            if rnorm <= options.tol_r * lower:
                return x, NewtonReport(it, rnorm, it)
        R, J, scale = evaluate(x)
        rnorm = absmax(R)
        if not isfinite(rnorm):
            break
        if dq <= options.tol_q and rnorm <= options.tol_r * (scale() if callable(scale) else scale):
            return x, NewtonReport(it, rnorm, it + 1)
        if it == options.max_iter:
            break
        dx = -solve(J, R)
        if not isfinite(absmax(dx)):
            break
        x += dx
        dq = float(position_change(dx))
    raise _not_converged(options, t, rnorm)


def _not_converged(options, t, rnorm):
    return ConvergenceError(
        f"Newton did not converge in {options.max_iter} iterations"
        + (f" at t = {t:.6g} s" if t is not None else "")
        + f" (last residual {rnorm:.3e} N)",
        t=t,
        residual=rnorm,
    )


def _modified_newton(evaluate, x0, position_change, options, solve, t, residual, cache, system, h):
    """``newton`` with a reused Jacobian (see ``NewtonOptions.reuse_jacobian``).

    A new Jacobian when the cached one does not belong to (system, h), when an update
    contracts by less than ``REUSE_CONTRACTION``, when an update is not finite, or when
    the residual passes only the full test (its round-off floor needs the tangent); and
    at the start of a step while carrying the Jacobian over from step to step has been
    failing (``JacobianCache.carried_over``, ``MAX_FRESH_STARTS``).

    Convergence: the same residual test as ``newton``, and the distance to the solution
    below tol_q [m]. Reused Jacobians converge linearly: with a contraction rate
    theta < 1 the iterate after the update dx_k is within theta / (1 - theta) |dx_k| of
    the solution (the a-posteriori bound of a contraction, used in the simplified
    Newton of implicit Runge-Kutta codes, Hairer & Wanner IV.8). The rate of the
    iterations still to come is not known; the measured |dx_k| / |dx_(k-1)| can be far
    smaller (the first update of a step takes out the smooth part of the error), so
    theta is taken as the larger of it and ``REUSE_CONTRACTION``, the rate beyond which
    the Jacobian is renewed. Before a rate is measured, |dx_k| itself is the bound, as
    in ``newton``.
    """
    x = np.array(x0, dtype=float)
    J = cache.get(system, h)
    if J is not None and cache.fresh_starts > 0:  # carrying it over has been failing
        cache.fresh_starts -= 1
        J = None
    carried = J is not None
    formed = cache.evaluations
    rnorm = np.inf
    dq = np.inf  # the last update, mapped to positions [m]
    err = np.inf  # the bound of the distance to the solution [m]
    for it in range(options.max_iter + 1):
        if J is None:
            R, J, scale = evaluate(x)
            cache.put(system, h, J)
            fresh = True
            rnorm = absmax(R)
            if not isfinite(rnorm):
                break
            if err <= options.tol_q and rnorm <= options.tol_r * (
                scale() if callable(scale) else scale
            ):
                if carried:
                    cache.carried_over(renewed=True)
                return x, NewtonReport(it, rnorm, cache.evaluations - formed)
        else:
            fresh = False
            R, lower = residual(x)
            rnorm = absmax(R)
            if not isfinite(rnorm):
                break
            if err <= options.tol_q:
                if rnorm <= options.tol_r * lower:
                    if carried:
                        cache.carried_over(renewed=cache.evaluations > formed)
                    return x, NewtonReport(it, rnorm, cache.evaluations - formed)
                J = None  # the full test decides, with a fresh tangent
                continue
        if it == options.max_iter:
            break
        dx = -solve(J, R)
        dq_new = float(position_change(dx)) if isfinite(absmax(dx)) else np.inf
        if not fresh and not dq_new <= dq:  # the stale tangent diverges: start again from x
            J = None
            continue
        if not isfinite(dq_new):
            break
        x += dx
        if isfinite(dq):  # a contraction rate is measured (see the docstring)
            theta = max(dq_new / dq if dq > 0.0 else 0.0, REUSE_CONTRACTION)
            err = dq_new * theta / (1.0 - theta) if theta < 1.0 else dq_new
        else:
            err = dq_new
        if dq_new > REUSE_CONTRACTION * dq:
            J = None
        dq = dq_new
    raise _not_converged(options, t, rnorm)
