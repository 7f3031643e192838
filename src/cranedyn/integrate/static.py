"""Static equilibrium F(t, q, 0; lambda) = 0 by Newton with adaptive load stepping."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .newton import NewtonOptions, newton, residual_scale, sparse_lu_solve
from .system import ConvergenceError, MechanicalSystem


def solve_static(system: MechanicalSystem, q0: np.ndarray, t: float = 0.0, load_steps: int = 1,
                 options: NewtonOptions = NewtonOptions(), min_increment: float = 1e-4,
                 solve=sparse_lu_solve) -> np.ndarray:
    """Equilibrium positions under the loads at time t [s], starting from q0.

    The load factor lambda goes from 0 to 1 in ``load_steps`` equal increments; an
    increment whose Newton iteration fails is halved (down to ``min_increment``) and
    the step after a success grows again. Raises ConvergenceError naming the load
    factor reached if equilibrium cannot be found.
    """
    if not (isinstance(load_steps, int) and load_steps >= 1):
        raise ValueError(f"load_steps = {load_steps!r}: must be an integer >= 1")
    q = np.array(q0, dtype=float)
    pres = system.prescribed(t)
    q[pres.index] = pres.q
    free = np.ones(system.ndof, dtype=bool)
    free[pres.index] = False
    v = np.zeros(system.ndof)

    def solve_at(lam, qstart):
        def evaluate(xf):
            x = qstart.copy()
            x[free] = xf
            f = system.forces(t, x, v, load_factor=lam)
            K = sp.csr_matrix(f.K)
            scale = residual_scale(f.F, K, x, options.tol_r)
            return f.F[free], K[free][:, free], scale

        xf, _ = newton(evaluate, qstart[free], 1.0, options, solve=solve, t=t)
        x = qstart.copy()
        x[free] = xf
        return x

    lam, dlam = 0.0, 1.0 / load_steps
    while lam < 1.0 - 1e-14:
        target = min(1.0, lam + dlam)
        try:
            q = solve_at(target, q)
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
    return q
