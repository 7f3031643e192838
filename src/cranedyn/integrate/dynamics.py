"""Implicit time stepping of a MechanicalSystem with an AlphaScheme and Newton.

Unknowns of a step: the true accelerations qdd_{n+1} of the free coordinates and, for
a constrained system, the multipliers lambda_{n+1}. With r = (1 - alpha_f)/(1 - alpha_m),
beta' = h^2 beta r and gamma' = h gamma r (see ``scheme.py``):

    R_1 = M qdd + F(t, q(qdd), v(qdd)) + Phi_q^T lambda = 0
    R_2 = Phi(t, q(qdd)) / beta' = 0                     (index 3, scaled)

    d(R_1, R_2)/d(qdd, lambda) = [[M + gamma' C + beta' K, Phi_q^T], [Phi_q, 0]].

Dividing the position-level constraint by beta' makes its Jacobian Phi_q, of the same
order as the other blocks (Bottasso, Bauchau & Cardona's scaling); its residual is then
a position error over beta'. Prescribed coordinates take their exact q, v, qdd at
t_{n+1}; their algorithmic acceleration follows the scheme's recursion.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.sparse as sp

from .newton import (
    JacobianCache,
    NewtonOptions,
    absmax,
    force_scale,
    newton,
    residual_scale,
    sparse_lu_solve,
)
from .residual import NO_ROWS, alpha_corrector, alpha_predictor, saddle_residual
from .scheme import AlphaScheme, generalized_alpha
from .system import ConvergenceError, MechanicalSystem, StructuredSystem, constraints_of

# solve(A, b) -> x: a linear solver of the sparse path (``newton.sparse_lu_solve``)
LinearSolve = Callable[[Any, np.ndarray], np.ndarray]

# the one step residual (``residual.saddle_residual``), under the name the tests know
_saddle_residual = saddle_residual


@dataclass(frozen=True)
class State:
    """Integrator state at time t [s].

    q (n,) coordinates; v (n,) rates; qdd (n,) true and a (n,) algorithmic
    accelerations; lam (m,) Lagrange multipliers (constraint forces) [N].
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    qdd: np.ndarray
    a: np.ndarray
    lam: np.ndarray = field(default_factory=lambda: np.zeros(0))


@dataclass
class StepStats:
    steps: int = 0
    newton_iterations: int = 0
    step_halvings: int = 0
    # the most Newton iterations one step took (a counter, not a per-step list: memory
    # must not grow with the number of steps)
    max_iterations_per_step: int = 0
    jacobians: int = 0  # step Jacobians formed (and factorised)


def _free_mask(n: int, index: np.ndarray) -> np.ndarray:
    free = np.ones(n, dtype=bool)
    free[index] = False
    return free


def saddle_matrix(A_ff: sp.spmatrix, G_f: sp.spmatrix | None) -> sp.csr_matrix:
    """[[A, G^T], [G, 0]] (or A alone when there are no constraints)."""
    if G_f is None or G_f.shape[0] == 0:
        return sp.csr_matrix(A_ff)
    return sp.csr_matrix(sp.bmat([[A_ff, G_f.T], [G_f, None]]))


def consistent_state(
    system: MechanicalSystem,
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    solve: LinearSolve = sparse_lu_solve,
) -> State:
    """State at t with accelerations (and multipliers) from the equations of motion.

    Solves [[M, Phi_q^T], [Phi_q, 0]] [qdd; lambda] = [-F; gamma]; sets a = qdd.
    """
    q = np.array(q, dtype=float)
    v = np.array(v, dtype=float)
    pres = system.prescribed(t)
    q[pres.index], v[pres.index] = pres.q, pres.v
    qdd = np.zeros_like(q)
    qdd[pres.index] = pres.a
    free = _free_mask(system.ndof, pres.index)
    M = sp.csr_matrix(system.mass(t))
    f = system.forces(t, q, v)
    con = constraints_of(system, t, q, v)
    rhs = -(f.F + M @ qdd)[free]
    if con is None:
        qdd[free] = solve(M[free][:, free], rhs)
        return State(t, q, v, qdd, qdd.copy())
    G = sp.csr_matrix(con.jac)
    rhs_c = con.gamma - G[:, ~free] @ qdd[~free]
    x = solve(saddle_matrix(M[free][:, free], G[:, free]), np.concatenate([rhs, rhs_c]))
    nf = int(free.sum())
    qdd[free] = x[:nf]
    return State(t, q, v, qdd, qdd.copy(), x[nf:].copy())


def step(
    system: MechanicalSystem,
    state: State,
    h: float,
    scheme: AlphaScheme,
    *,
    options: NewtonOptions = NewtonOptions(),
    solve: LinearSolve | None = None,
    cache: JacobianCache | None = None,
) -> tuple[State, int]:
    """One step of size h [s]; returns the new state and the Newton iterations used.

    solve(A, b): the linear solver of the sparse path; None (default): the system's own
    structured step where it declares one (``StructuredSystem``) and has no prescribed
    coordinates, else ``sparse_lu_solve``. cache: the ``JacobianCache`` that carries
    the Jacobian from step to step in modified Newton (``options.reuse_jacobian``,
    structured steps); without one the step takes full Newton iterations."""
    new, iterations, _ = _step(system, state, h, scheme, options, solve, cache)
    return new, iterations


def _step(
    system: MechanicalSystem,
    state: State,
    h: float,
    scheme: AlphaScheme,
    options: NewtonOptions,
    solve: LinearSolve | None,
    cache: JacobianCache | None,
) -> tuple[State, int, int]:
    """``step``, also returning the number of Jacobians formed."""
    t1 = state.t + h
    pres = system.prescribed(t1)
    if solve is None and pres.index.size == 0 and _declares_structured_step(system):
        return _structured_step(system, state, h, scheme, options, t1, cache)  # type: ignore[arg-type]
    solve = sparse_lu_solve if solve is None else solve
    free = _free_mask(system.ndof, pres.index)
    nf = int(free.sum())
    n = system.ndof
    bp, gp = scheme.iteration_factors(h)
    M = sp.csr_matrix(system.mass(t1))
    M_ff = M[free][:, free]
    base, r, cq, cv = _predict(scheme, state, h)

    def unpack(x):
        qdd = np.empty(n)
        qdd[free] = x[:nf]
        qdd[pres.index] = pres.a
        qva = np.empty((3, n))
        alpha_corrector(qdd, r, cq, cv, base, qva)
        q, v, a = qva
        q[pres.index], v[pres.index] = pres.q, pres.v
        return qdd, a, q, v, x[nf:]

    def evaluate(x):
        qdd, _, q, v, lam = unpack(x)
        f = system.forces(t1, q, v)
        K = sp.csr_matrix(f.K)
        con = constraints_of(system, t1, q, v)
        A = M_ff + gp * sp.csr_matrix(f.C)[free][:, free] + bp * K[free][:, free]
        Mq = M @ qdd
        scale = residual_scale(np.concatenate([f.F, Mq]), K, q, options.tol_r)
        G = NO_ROWS if con is None else sp.csr_matrix(con.jac).toarray()
        R = np.empty(n + G.shape[0])
        saddle_residual(Mq, f.F, G, lam, _EMPTY if con is None else con.phi, bp, q, R)
        if con is None:
            return R[free], A, scale
        Rc = np.concatenate([R[:n][free], R[n:]])
        return Rc, saddle_matrix(A, sp.csr_matrix(con.jac)[:, free]), scale

    x0 = np.concatenate([state.qdd[free], state.lam])
    x, rep = newton(
        evaluate,
        x0,
        lambda dx: bp * (np.max(np.abs(dx[:nf])) if nf else 0.0),
        options,
        solve=solve,
        t=t1,
    )
    qdd, a, q, v, lam = unpack(x)
    return State(t1, q, v, qdd, a, lam.copy()), rep.iterations, rep.jacobians


_EMPTY = np.zeros(0)
_EMPTY.flags.writeable = False


_STRUCTURED: dict[type, bool] = {}  # class -> declares StructuredSystem


def _declares_structured_step(system: object) -> bool:
    """isinstance(system, StructuredSystem), answered once per class (a runtime protocol
    check costs tens of microseconds, a sizeable part of a fast step): the capability is
    declared by the class."""
    cls = type(system)
    ok = _STRUCTURED.get(cls)
    if ok is None:
        ok = _STRUCTURED[cls] = isinstance(system, StructuredSystem)
    return ok


def _predict(scheme: AlphaScheme, state: State, h: float) -> tuple[np.ndarray, float, float, float]:
    """The predictor of a step of h from ``state`` (``residual.alpha_predictor``) and the
    corrector's factors (r, h^2 beta, h gamma)."""
    am, af, beta, gamma = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    base = np.empty((3, state.q.shape[0]))
    alpha_predictor(h, am, af, beta, gamma, state.q, state.v, state.qdd, state.a, base)
    return base, (1.0 - af) / (1.0 - am), h * h * beta, h * gamma


def _self_solve(J, b):
    """A StepOperator's Jacobian is a structured solver: it solves itself."""
    return J.solve(b)


def _structured_step(
    system: StructuredSystem,
    state: State,
    h: float,
    scheme: AlphaScheme,
    options: NewtonOptions,
    t1: float,
    cache: JacobianCache | None = None,
) -> tuple[State, int, int]:
    """``step`` through the system's ``StepOperator`` (no prescribed coordinates):
    the same residual (``residual.saddle_residual``), Jacobian and convergence test,
    with the system's structured solver."""
    bp, gp = scheme.iteration_factors(h)
    op = system.step_operator(t1)
    n = state.q.shape[0]
    base, r, cq, cv = _predict(scheme, state, h)
    qva = np.empty((3, n))  # q, v, a of the current iterate
    q, v = qva[0], qva[1]
    tol_r = options.tol_r

    def equations(x, tangent):
        qdd = x[:n]
        alpha_corrector(qdd, r, cq, cv, base, qva)
        out = op.saddle_residual(qdd, q, v, x[n:], bp, tangent)
        if out is None:  # no one-call path: the same residual from the operator's parts
            Mq = op.mass_times(qdd)
            if tangent:
                F, tan = op.forces(q, v)
            else:  # residual only: no tangents, and no round-off floor (it needs max |K|)
                F, tan = op.residual_forces(q, v), None
            con = op.constraints(q, v)
            phi, G = (x[n:], NO_ROWS) if con is None else con
            R = np.empty(n + phi.shape[0])
            fmax, qmax = saddle_residual(Mq, F, G, x[n:], phi, bp, q, R)
        else:
            R, fmax, qmax, tan = out
        if tan is None:
            return R, force_scale(fmax, 0.0, qmax, tol_r), None
        # the round-off floor needs max |K|: only the convergence test asks for it
        return R, lambda: force_scale(fmax, tan.absmax(), qmax, tol_r), tan

    def evaluate(x):
        R, scale, tan = equations(x, True)
        return R, op.jacobian(tan, gp, bp), scale

    def residual(x):
        R, scale, _ = equations(x, False)
        return R, scale

    x0 = np.concatenate([state.qdd, state.lam])
    reuse = (cache, system, h) if cache is not None else None
    x, rep = newton(
        evaluate,
        x0,
        lambda dx: bp * absmax(dx[:n]),
        options,
        solve=_self_solve,
        t=t1,
        residual=residual,
        reuse=reuse,
    )
    qdd = x[:n].copy()
    alpha_corrector(qdd, r, cq, cv, base, qva)
    return (
        State(t1, qva[0].copy(), qva[1].copy(), qdd, qva[2].copy(), x[n:].copy()),
        rep.iterations,
        rep.jacobians,
    )


def simulate(
    system: MechanicalSystem,
    state: State,
    t_end: float,
    h: float,
    scheme: AlphaScheme | None = None,
    options: NewtonOptions = NewtonOptions(),
    output_every: int = 1,
    max_halvings: int = 6,
    *,
    on_output: Callable[[Any, State], object] | None = None,
    solve: LinearSolve | None = None,
    after_step: Callable[[Any, State], tuple[Any, State]] | None = None,
    stats: StepStats | None = None,
    keep_outputs: bool = True,
    step_check: Callable[[Any, State, State], tuple[float, float]] | None = None,
) -> tuple[list[State], State, StepStats]:
    """Integrate from state.t to t_end [s] with fixed step h [s] (the last step is
    shortened if t_end is not a whole number of steps away).

    step_check(system, state0, state1) -> (excess, bound) [J], if given, is asked after
    every converged step: a step whose energy grows beyond the external work by more
    than ``bound`` is treated as a Newton failure (``system.simulation.EnergyAccounts``
    for the crane).
    On a Newton failure the step is retried as two half steps, recursively, up to
    ``max_halvings`` times; then ConvergenceError is raised carrying ``last_state``.
    on_output(system, state) is called at the start and every ``output_every`` steps.
    solve: the sparse path's linear solver (``step``; None: the system's own where it
    declares a structured step).
    after_step(system, state) -> (system, state), if given, runs after every step and
    may replace both (remeshing: a new model with the state mapped onto it).
    ``stats``, if given, is updated in place as the steps go (progress reports, and the
    counts survive an exception).
    Returns (list of output states, final state, StepStats); with keep_outputs=False
    the list holds the last output state only (bounded memory for long runs that
    consume their outputs through on_output).
    """
    if not (h > 0 and np.isfinite(h)):
        raise ValueError(f"time step = {h!r}: must be > 0 [s]")
    if not (t_end >= state.t):
        raise ValueError(f"t_end = {t_end!r}: must be >= the start time {state.t} [s]")
    if not (isinstance(output_every, int) and output_every >= 1):
        raise ValueError(f"output_every = {output_every!r}: must be an integer >= 1")
    scheme = scheme or generalized_alpha()
    stats = StepStats() if stats is None else stats
    cache = JacobianCache() if options.reuse_jacobian else None
    outputs = [state]
    if on_output:
        on_output(system, state)
    # whole steps of h, then one shorter step if t_end is not a multiple of h
    # (generated one at a time: a list of every step time would take memory in
    # proportion to t_end/h before the first step)
    span, t0 = t_end - state.t, state.t
    n_whole = int(np.floor(span / h + 1e-9))
    short = span - n_whole * h > 1e-9 * h
    n_steps = n_whole + short
    times = itertools.chain((t0 + k * h for k in range(1, n_whole + 1)), (t_end,) if short else ())

    def advance(s, dt, depth, t_end=None):
        try:
            s1, its, jacobians = _step(system, s, dt, scheme, options, solve, cache)
            if t_end is not None and s1.t != t_end:
                # no drift of t from summed (half) steps; labelled before the check, so
                # that the check's energy account is the one of the state handed on
                s1 = replace(s1, t=t_end)
            # a converged step can still be a spurious root of the step equations (a
            # slack rope: docs/crane.md, "Random actions: root cause"); a system that
            # can check its energy balance rejects it, and the step is halved
            if step_check is not None:
                excess, bound = step_check(system, s, s1)
                if not excess <= bound:
                    raise ConvergenceError(
                        f"step to t = {s1.t:.6g} s rejected: energy grows {excess:.3e} J beyond "
                        f"the drives' work (bound {bound:.3e} J)",
                        t=s1.t,
                        residual=float("nan"),
                    )
            stats.newton_iterations += its
            stats.jacobians += jacobians
            stats.max_iterations_per_step = max(stats.max_iterations_per_step, its)
            return s1
        except ConvergenceError as err:
            if depth >= max_halvings:
                err.last_state = s
                raise
            stats.step_halvings += 1
            mid = advance(s, dt / 2, depth + 1)
            return advance(mid, dt / 2, depth + 1, t_end)

    for k, t_next in enumerate(times, start=1):
        state = advance(state, t_next - state.t, 0, t_next)
        stats.steps += 1
        if after_step is not None:
            system, state = after_step(system, state)
        if k % output_every == 0 or k == n_steps:
            if keep_outputs:
                outputs.append(state)
            else:
                outputs[-1] = state
            if on_output:
                on_output(system, state)
    return outputs, state, stats
