"""Implicit time stepping of a MechanicalSystem with an AlphaScheme and Newton.

Unknown of a step: the true accelerations qdd_{n+1} of the free coordinates. With
r = (1 - alpha_f)/(1 - alpha_m), beta' = h^2 beta r and gamma' = h gamma r (see
``scheme.py``) the residual and its exact Jacobian are

    R(qdd) = M qdd + F(t_{n+1}, q(qdd), v(qdd)),     dR/dqdd = M + gamma' C + beta' K.

Prescribed coordinates take their exact q, v, qdd at t_{n+1}; their algorithmic
acceleration follows the scheme's recursion so that it stays consistent.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from .newton import NewtonOptions, newton, residual_scale, sparse_lu_solve
from .scheme import AlphaScheme, generalized_alpha
from .system import ConvergenceError, MechanicalSystem


@dataclass(frozen=True)
class State:
    """Integrator state at time t [s]: q [m, -], v, qdd (true), a (algorithmic) accelerations."""

    t: float
    q: np.ndarray
    v: np.ndarray
    qdd: np.ndarray
    a: np.ndarray


@dataclass
class StepStats:
    steps: int = 0
    newton_iterations: int = 0
    step_halvings: int = 0
    iterations_per_step: list = field(default_factory=list)


def _free_mask(n: int, index: np.ndarray) -> np.ndarray:
    free = np.ones(n, dtype=bool)
    free[index] = False
    return free


def consistent_state(system: MechanicalSystem, t: float, q: np.ndarray, v: np.ndarray,
                     solve=sparse_lu_solve) -> State:
    """State at t with accelerations solved from the equations of motion (a = qdd)."""
    q = np.array(q, dtype=float)
    v = np.array(v, dtype=float)
    pres = system.prescribed(t)
    q[pres.index], v[pres.index] = pres.q, pres.v
    qdd = np.zeros_like(q)
    qdd[pres.index] = pres.a
    free = _free_mask(system.ndof, pres.index)
    M = sp.csr_matrix(system.mass(t))
    f = system.forces(t, q, v)
    rhs = -(f.F + M @ qdd)
    qdd[free] = solve(M[free][:, free], rhs[free])
    return State(t, q, v, qdd, qdd.copy())


def step(system: MechanicalSystem, state: State, h: float, scheme: AlphaScheme,
         options: NewtonOptions = NewtonOptions(), solve=sparse_lu_solve) -> tuple[State, int]:
    """One step of size h [s]; returns the new state and the Newton iterations used."""
    am, af, beta, gamma = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    t1 = state.t + h
    pres = system.prescribed(t1)
    free = _free_mask(system.ndof, pres.index)
    bp, gp = scheme.iteration_factors(h)
    M = sp.csr_matrix(system.mass(t1))
    M_ff = M[free][:, free]

    q_base = state.q + h * state.v + h * h * (0.5 - beta) * state.a
    v_base = state.v + h * (1.0 - gamma) * state.a
    a_base = (af * state.qdd - am * state.a) / (1.0 - am)
    r = (1.0 - af) / (1.0 - am)

    def unpack(qdd_f):
        qdd = np.empty(system.ndof)
        qdd[free] = qdd_f
        qdd[pres.index] = pres.a
        a = a_base + r * qdd
        q = q_base + h * h * beta * a
        v = v_base + h * gamma * a
        q[pres.index], v[pres.index] = pres.q, pres.v
        return qdd, a, q, v

    def evaluate(qdd_f):
        qdd, _, q, v = unpack(qdd_f)
        f = system.forces(t1, q, v)
        R = (M @ qdd + f.F)[free]
        J = M_ff + gp * sp.csr_matrix(f.C)[free][:, free] + bp * sp.csr_matrix(f.K)[free][:, free]
        K = sp.csr_matrix(f.K)
        scale = residual_scale(np.concatenate([f.F, M @ qdd]), K, q, options.tol_r)
        return R, J, scale

    qdd_f, rep = newton(evaluate, state.qdd[free], bp, options, solve=solve, t=t1)
    qdd, a, q, v = unpack(qdd_f)
    return State(t1, q, v, qdd, a), rep.iterations


def simulate(system: MechanicalSystem, state: State, t_end: float, h: float,
             scheme: AlphaScheme | None = None, options: NewtonOptions = NewtonOptions(),
             output_every: int = 1, max_halvings: int = 6, on_output=None,
             solve=sparse_lu_solve):
    """Integrate from state.t to t_end [s] with fixed step h [s] (the last step is
    shortened if t_end is not a whole number of steps away).

    On a Newton failure the step is retried as two half steps, recursively, up to
    ``max_halvings`` times; then ConvergenceError is raised carrying ``last_state``.
    on_output(state) is called at the start and every ``output_every`` steps.
    Returns (list of output states, final state, StepStats).
    """
    if not (h > 0 and np.isfinite(h)):
        raise ValueError(f"time step = {h!r}: must be > 0 [s]")
    if not (t_end >= state.t):
        raise ValueError(f"t_end = {t_end!r}: must be >= the start time {state.t} [s]")
    if not (isinstance(output_every, int) and output_every >= 1):
        raise ValueError(f"output_every = {output_every!r}: must be an integer >= 1")
    scheme = scheme or generalized_alpha()
    stats = StepStats()
    outputs = [state]
    if on_output:
        on_output(state)
    # whole steps of h, then one shorter step if t_end is not a multiple of h
    span = t_end - state.t
    n_whole = int(np.floor(span / h + 1e-9))
    times = [state.t + k * h for k in range(1, n_whole + 1)]
    if span - n_whole * h > 1e-9 * h:
        times.append(t_end)
    n_steps = len(times)

    def advance(s, dt, depth):
        try:
            s1, its = step(system, s, dt, scheme, options, solve)
            stats.newton_iterations += its
            stats.iterations_per_step.append(its)
            return s1
        except ConvergenceError as err:
            if depth >= max_halvings:
                err.last_state = s
                raise
            stats.step_halvings += 1
            mid = advance(s, dt / 2, depth + 1)
            return advance(mid, dt / 2, depth + 1)

    for k, t_next in enumerate(times, start=1):
        state = advance(state, t_next - state.t, 0)
        state = replace(state, t=t_next)  # no drift of t from summed half steps
        stats.steps += 1
        if k % output_every == 0 or k == n_steps:
            outputs.append(state)
            if on_output:
                on_output(state)
    return outputs, state, stats
