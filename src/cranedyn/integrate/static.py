"""Static equilibrium F(t, q, 0; lambda_load) + Phi_q^T mu = 0, Phi = 0 by Newton with
adaptive load stepping (mu: constraint multipliers, present for constrained systems)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal, overload

import numpy as np
import scipy.sparse as sp

from .dynamics import saddle_matrix
from .newton import NewtonOptions, newton, residual_scale, sparse_lu_solve
from .system import ConvergenceError, MechanicalSystem, constraints_of


@overload
def solve_static(
    system: MechanicalSystem,
    q0: np.ndarray,
    t: float = ...,
    load_steps: int = ...,
    options: NewtonOptions = ...,
    min_increment: float = ...,
    solve: Callable[[Any, np.ndarray], np.ndarray] = ...,
    return_multipliers: Literal[False] = ...,
) -> np.ndarray: ...


@overload
def solve_static(
    system: MechanicalSystem,
    q0: np.ndarray,
    t: float = ...,
    load_steps: int = ...,
    options: NewtonOptions = ...,
    min_increment: float = ...,
    solve: Callable[[Any, np.ndarray], np.ndarray] = ...,
    *,
    return_multipliers: Literal[True],
) -> tuple[np.ndarray, np.ndarray]: ...


def solve_static(
    system: MechanicalSystem,
    q0: np.ndarray,
    t: float = 0.0,
    load_steps: int = 1,
    options: NewtonOptions = NewtonOptions(),
    min_increment: float = 1e-4,
    solve: Callable[[Any, np.ndarray], np.ndarray] = sparse_lu_solve,
    return_multipliers: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Equilibrium positions under the loads at time t [s], starting from q0.

    The load factor goes from 0 to 1 in ``load_steps`` equal increments; an increment
    whose Newton iteration fails is halved (down to ``min_increment``) and the next
    one grows back towards the original size. Raises ConvergenceError naming the load
    factor reached if equilibrium cannot be found. With return_multipliers, returns
    (q, multipliers [N]).
    """
    if not (isinstance(load_steps, int) and load_steps >= 1):
        raise ValueError(f"load_steps = {load_steps!r}: must be an integer >= 1")
    q = np.array(q0, dtype=float)
    pres = system.prescribed(t)
    q[pres.index] = pres.q
    free = np.ones(system.ndof, dtype=bool)
    free[pres.index] = False
    nf = int(free.sum())
    v = np.zeros(system.ndof)
    con0 = constraints_of(system, t, q, v)
    mu = np.zeros(0 if con0 is None else con0.phi.size)

    def solve_at(lam, qstart, mustart):
        def evaluate(x):
            qq = qstart.copy()
            qq[free] = x[:nf]
            f = system.forces(t, qq, v, load_factor=lam)
            K = sp.csr_matrix(f.K)
            scale = residual_scale(f.F, K, qq, options.tol_r)
            con = constraints_of(system, t, qq, v)
            if con is None:
                return f.F[free], K[free][:, free], scale
            G = sp.csr_matrix(con.jac)
            R = f.F + G.T @ x[nf:]
            return (
                np.concatenate([R[free], con.phi]),
                saddle_matrix(K[free][:, free], G[:, free]),
                scale,
            )

        x, _ = newton(
            evaluate,
            np.concatenate([qstart[free], mustart]),
            lambda dx: np.max(np.abs(dx[:nf])) if nf else 0.0,
            options,
            solve=solve,
            t=t,
        )
        qq = qstart.copy()
        qq[free] = x[:nf]
        return qq, x[nf:].copy()

    lam, dlam = 0.0, 1.0 / load_steps
    while lam < 1.0 - 1e-14:
        target = min(1.0, lam + dlam)
        try:
            q, mu = solve_at(target, q, mu)
            lam = target
            dlam = min(2.0 * dlam, 1.0 / load_steps)
        except ConvergenceError as err:
            dlam *= 0.5
            if dlam < min_increment:
                raise ConvergenceError(
                    f"static equilibrium not found: load factor stuck at {lam:.4g} "
                    f"(increment fell below {min_increment:g}); {err}",
                    t=t,
                    residual=err.residual,
                ) from err
    return (q, mu) if return_multipliers else q
