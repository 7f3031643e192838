"""Running the coupled crane: static start, time loop with remeshing, recorded outputs.

The loop is ``integrate.simulate`` with an ``after_step`` hook that remeshes the rope
(``rope.split_top`` / ``rope.merge_top``) and hands the integrator a new model with
the state mapped onto it, so Newmark / generalized-alpha keep their history across a
remesh. Energies are measured just before and just after each remesh.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..integrate.dynamics import State, StepStats, consistent_state, simulate
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from ..integrate.static import solve_static
from .crane import CraneModel, CraneParts, CraneWorkspace
from .limits import LimitChecker, LimitReached, PlausibilityLimits
from .rope import RopeMesh, remesh_top_block


class RunStopped(Exception):
    """The run was asked to stop (``should_stop`` returned a reason) between two steps;
    ``reason`` is that string, ``run`` what was recorded up to and including the state
    at which it stopped."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = str(reason)
        self.run = None


def straight_rope_guess(
    model: CraneModel | CraneWorkspace, t: float, eta: np.ndarray
) -> np.ndarray:
    """System vector with the rope hanging straight down from the trolley point."""
    rP = model.trolley_point(t, eta)[0]
    s = model.rope.material(t)[0]
    nodes = np.zeros((s.size, 6))
    nodes[:, :3] = rP[None, :] - (s - s[0])[:, None] * np.array([0.0, 0.0, 1.0])
    nodes[:, 3:] = (0.0, 0.0, -1.0)
    return np.concatenate([eta, nodes.ravel()])


def static_start(
    model: CraneModel | CraneWorkspace,
    t: float = 0.0,
    load_steps: int = 2,
    options: NewtonOptions = NewtonOptions(),
) -> State:
    """Static equilibrium of the whole crane under gravity at t, as an integrator state.

    The drives' rates at t enter only through the consistent accelerations; start the
    laws at rest for a true equilibrium start.
    """
    ws = model.workspace() if isinstance(model, CraneModel) else model
    x0 = straight_rope_guess(ws, t, np.array(model.parts.structure.eta_gravity))
    if ws.constraint_compliance(t) > 0.0:
        x = _compliant_static(ws, x0, t, load_steps, options)
    else:
        x = solve_static(ws, x0, t, load_steps, options)
    assert isinstance(x, np.ndarray)  # the positions only (no return_multipliers)
    return consistent_state(ws, t, x, np.zeros(model.ndof))


# the fixed point of _compliant_static stops when the runs' stretch c lambda changes by
# less than this [m] (its contraction factor is ~ c times the rope's lateral/axial
# geometric stiffness at the top, ~1e-6: measured 2-3 iterations on the reeved T8063)
_COMPLIANT_STATIC_TOL = 1e-12
_COMPLIANT_STATIC_MAX_ITER = 20


def _compliant_static(
    ws: CraneWorkspace, x0: np.ndarray, t: float, load_steps: int, options: NewtonOptions
) -> np.ndarray:
    """Statics of the reeved crane (constraint r_Q - r_P - c lambda = 0, docs/hoisting.md):
    the generic static solver knows rigid constraints only, so the runs' stretch c lambda
    is iterated as a sheave offset d until d = c lambda (d in the structure's frame: the
    offset is added before the slew rotation, ``CraneWorkspace.track_at``)."""
    c = ws.constraint_compliance(t)
    sl = ws.slew_at(t)
    R = np.eye(3) if sl is None else sl[3]
    base = np.asarray(ws.parts.sheave_offset, float)
    d = np.zeros(3)
    x = x0
    for it in range(_COMPLIANT_STATIC_MAX_ITER):
        # the generic path's constraint has no compliance term (it has no multipliers):
        # with the offset d it is r_Q - r_C - d = 0 (the runs' jib term stays in r_C)
        parts = replace(ws.parts, sheave_offset=tuple(base + d))
        w = CraneModel(parts, ws.mesh).workspace()
        steps = load_steps if it == 0 else 1
        x, mu = solve_static(w, x, t, steps, options, return_multipliers=True)
        d_new = R.T @ (c * mu)
        change = float(np.max(np.abs(d_new - d)))
        d = d_new
        if change <= _COMPLIANT_STATIC_TOL:
            return x
    raise RuntimeError(
        f"reeved statics: the runs' stretch c lambda did not settle in "
        f"{_COMPLIANT_STATIC_MAX_ITER} iterations (last change {change:.3g} m)"
    )


@dataclass
class RemeshEvent:
    t: float  # [s]
    kind: str  # "split" or "merge"
    n_elements: int  # after the event
    energy_before: float  # [J]
    energy_after: float  # [J]

    @property
    def energy_jump(self) -> float:
        return self.energy_after - self.energy_before


@dataclass
class Remesher:
    """The after_step hook: split/merge the rope's top element when it leaves its range."""

    events: list = field(default_factory=list)
    # (workspace, material state) of the last call that left the mesh as it was: whether
    # to remesh is a function of the mesh (one per workspace), the rule and the top
    # node's material state alone (``remesh_top_block``), so while the workspace hands
    # out the same material tuple (a rope of constant length: ``material_state``) the
    # answer is the same "nothing to do" (≈ 5 µs a step of the pendulum)
    _kept: tuple = field(default=(None, None), repr=False, compare=False)

    def __call__(self, model: CraneWorkspace, state: State):
        rule = model.parts.rule
        while True:
            material = model.rope_ws.material_state(state.t)
            if self._kept[0] is model and self._kept[1] is material:
                return model, state
            s, sd, sdd, _ = material
            arrays = (state.q, state.v, state.qdd, state.a)
            top = (s[0], sd[0], sdd[0], s[1] - s[0])
            done = remesh_top_block(model.mesh, rule, arrays, model.n_struct, len(state.q), top)
            if done is None:
                self._kept = (model, material)
                return model, state
            mesh, (q, v, qdd, a) = done
            kind = "split" if mesh.n_elements > model.mesh.n_elements else "merge"
            e0 = model.energies(state.t, state.q, state.v)["total"]  # on the old mesh
            model = model.with_mesh(mesh)
            state = replace(state, q=q, v=v, qdd=qdd, a=a)
            e1 = model.energies(state.t, state.q, state.v)["total"]
            self.events.append(RemeshEvent(state.t, kind, mesh.n_elements, e0, e1))


class EnergyAccounts:
    """The step check of ``dynamics.simulate`` for the crane (``CraneModel.energy_account``,
    ``step_energy_excess``), keeping the account of the last state it saw so that each
    step costs one energy and one power evaluation: the next step's check starts from
    it, and the work meter reads the step's end power from it."""

    def __init__(self):
        self._last = None  # (model, q, v, t, account): the objects held, so ids stay theirs

    def account(self, model: CraneWorkspace, state: State) -> tuple:
        m = self._last
        if (
            m is not None
            and m[0] is model
            and m[1] is state.q
            and m[2] is state.v
            and m[3] == state.t
        ):
            return m[4]
        a = model.energy_account(state)
        self._last = (model, state.q, state.v, state.t, a)
        return a

    def __call__(self, model: CraneWorkspace, s0: State, s1: State) -> tuple[float, float]:
        a0 = self.account(model, s0)
        return model.step_energy_excess(a0, self.account(model, s1), s1.t - s0.t)


@dataclass
class WorkMeter:
    """Integrates the drives' power over every step (trapezoidal rule) [J]; with
    ``accounts`` (EnergyAccounts), the power of a state the step check has seen is
    read from there. Every key of ``drive_power`` is metered: with wind also "wind"
    (rope + hook + structure) and "wind_structure" (its structural share), inputs
    that ``net`` leaves out (the drives' work only)."""

    work: dict = field(
        default_factory=lambda: {"trolley": 0.0, "hoist": 0.0, "structure_damping": 0.0}
    )
    _last: tuple | None = None
    accounts: EnergyAccounts | None = None

    def power(self, model: CraneWorkspace, state: State) -> dict:
        if self.accounts is not None:
            return self.accounts.account(model, state)[2]
        return model.drive_power(state.t, state.q, state.v, state.lam, state.qdd)

    def start(self, model: CraneWorkspace, state: State) -> None:
        p = self.power(model, state)
        for k in p:  # "slew" with a slewing law: metered from 0 J as the others
            self.work.setdefault(k, 0.0)
        self._last = (state.t, p)

    def __call__(self, model: CraneWorkspace, state: State):
        p = self.power(model, state)
        if self._last is not None:
            t0, p0 = self._last
            for k in p:  # "slew" appears with a slewing law (CraneWorkspace.drive_power)
                self.work[k] = self.work.get(k, 0.0) + 0.5 * (state.t - t0) * (p0[k] + p[k])
        self._last = (state.t, p)
        return model, state

    @property
    def net(self) -> float:
        """Work of the drives minus the structure's damping loss [J]."""
        w = self.work
        return w["trolley"] + w["hoist"] + w.get("slew", 0.0) - w["structure_damping"]


@dataclass
class CraneRun:
    """What a run produced: the output states with their models, remesh events, stats."""

    states: list  # [(CraneWorkspace, State)] at the output times
    events: list
    stats: StepStats
    work: list  # cumulative work dicts [J] at the output times
    final_model: CraneWorkspace  # the workspace of the final mesh (its ``model``: the CraneModel)
    final_state: State


def _as_is(m: Any, s: State) -> tuple[Any, State]:
    """The limit checker's view of a loop whose system is the crane's workspace."""
    return m, s


@dataclass(frozen=True)
class LoopHooks:
    """What a run loop (``run`` and its twins for the payload bodies and the winch) does
    around ``integrate.simulate``'s steps; ``m`` is the loop's system, ``s`` its state.

    record(m, s): record an output (the start state, every output step, the state a run
    ends at); last_t(): the time [s] of the last recorded output, None before the first;
    advance(m, s) -> (m, s): after a converged step, meter the work and remesh;
    check_view(m, s) -> (model, state): what the limit checker is handed (default: the
    same); result() -> what ``err.run`` carries when the run ends by an exception (None:
    nothing recorded)."""

    record: Callable[[Any, State], None]
    last_t: Callable[[], float | None]
    advance: Callable[[Any, State], tuple[Any, State]]
    result: Callable[[], object]
    check_view: Callable[[Any, State], tuple[Any, Any]] = field(default=_as_is)


def monitored_simulate(
    system: Any,
    state: State,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    options: NewtonOptions,
    output_every: int,
    max_halvings: int,
    *,
    hooks: LoopHooks,
    checker: LimitChecker | None,
    should_stop: Callable[[], str | None] | None,
    stats: StepStats,
    keep_outputs: bool,
    step_check: Any = None,
) -> State:
    """``integrate.simulate`` from ``state`` to t_end [s] with the run loop's rules: the
    start state recorded and checked before the first step; after every step the work
    metered and the rope remeshed (``hooks.advance``), then the plausibility limits
    (``checker``) and ``should_stop`` asked, never inside a step. A limit reached or a
    stop request records the state reached (unless it is already the last output) and
    raises ``LimitReached`` / ``RunStopped``; any exception leaves ``hooks.result()`` in
    ``err.run``. Returns the final state."""

    def end_here(m: Any, s: State, err: Exception) -> None:
        if hooks.last_t() != s.t:
            hooks.record(m, s)
        raise err

    def checks(m: Any, s: State) -> None:
        if checker is not None:
            reached = checker.check(*hooks.check_view(m, s))
            if reached:
                end_here(m, s, LimitReached(reached))
        if should_stop is not None:
            reason = should_stop()
            if reason:
                end_here(m, s, RunStopped(reason))

    def after_step(m: Any, s: State) -> tuple[Any, State]:
        m, s = hooks.advance(m, s)
        checks(m, s)
        return m, s

    started = False

    def on_start_or_output(m: Any, s: State) -> None:
        nonlocal started
        hooks.record(m, s)
        if not started:  # the start state: checked before the first step
            started = True
            checks(m, s)

    try:
        _, final, _ = simulate(
            system,
            state,
            t_end,
            dt,
            scheme,
            options,
            output_every,
            max_halvings,
            on_output=on_start_or_output,
            after_step=after_step,
            stats=stats,
            keep_outputs=keep_outputs,
            step_check=step_check,
        )
    except Exception as err:
        run_ = hooks.result()
        if run_ is not None:
            # an exception type that takes no attributes keeps its message only
            with contextlib.suppress(AttributeError):
                err.run = run_  # type: ignore[attr-defined]
        raise
    return final


def run(
    parts: CraneParts,
    mesh: RopeMesh,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    output_every: int = 1,
    options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 6,
    *,
    state: State | None = None,
    on_output: Callable[[CraneWorkspace, State, dict], object] | None = None,
    stats: StepStats | None = None,
    keep_states: bool | None = None,
    events: list | None = None,
    limits: PlausibilityLimits | None = None,
    should_stop: Callable[[], str | None] | None = None,
) -> CraneRun:
    """Simulate the coupled crane from static equilibrium at t = 0 (or ``state``) to t_end [s].

    on_output(model, state, work) is called at every output with the workspace of the
    current mesh (``CraneWorkspace``: the model's layout and its per-t quantities), the
    state and the cumulative work
    of the drives [J]. A ConvergenceError keeps what was recorded in ``err.run``.
    ``stats`` (a StepStats), if given, is updated live: steps and Newton iterations so far;
    ``events`` (a list), if given, receives the RemeshEvents as they happen.
    keep_states: keep every output (model, state) and work dict in the CraneRun;
    default: only when there is no on_output (a run that streams its outputs keeps
    the last one only, so its memory does not grow with the simulated time).

    limits: the PlausibilityLimits checked at the start state and after every step; the
    first state that reaches one is recorded (an extra output if it is not an output
    step) and ``LimitReached`` is raised. should_stop: a zero-argument callable asked
    at the start and after every step (never inside a step, so never inside compiled
    code); when it returns a truthy reason the state reached is recorded and
    ``RunStopped(reason)`` is raised. Either exception, and any other exception from
    the physics, carries what was recorded in ``err.run`` (as ConvergenceError does).
    """
    keep = on_output is None if keep_states is None else bool(keep_states)
    stats = StepStats() if stats is None else stats
    # the run loop owns the workspace (the per-step data); a remesh makes a new one
    model = CraneModel(parts, mesh).workspace()
    if state is None:
        state = static_start(model, 0.0, options=options)
    recorded: list[tuple[CraneWorkspace, State]] = []
    work: list[dict] = []
    accounts = EnergyAccounts()
    remesher, meter = Remesher([] if events is None else events), WorkMeter(accounts=accounts)
    meter.start(model, state)

    def record(m, s):
        if not keep:
            recorded.clear()
            work.clear()
        recorded.append((m, s))
        work.append(dict(meter.work))
        if on_output:
            on_output(m, s, work[-1])

    def advance(m, s):
        # the work is metered on the state before remeshing; a remesh leaves the
        # physical state (and so the power) unchanged up to its reported energy jump
        meter(m, s)
        return remesher(m, s)

    def result(final=None):
        if not recorded:
            return None
        m, s = recorded[-1]
        return CraneRun(recorded, remesher.events, stats, work, m, s if final is None else final)

    final = monitored_simulate(
        model,
        state,
        t_end,
        dt,
        scheme,
        options,
        output_every,
        max_halvings,
        hooks=LoopHooks(
            record=record,
            last_t=lambda: recorded[-1][1].t if recorded else None,
            advance=advance,
            result=result,
        ),
        checker=LimitChecker(limits, parts.structure) if limits is not None else None,
        should_stop=should_stop,
        stats=stats,
        keep_outputs=keep,
        step_check=accounts,
    )
    run_ = result(final)
    assert run_ is not None  # the start state is always recorded
    return run_
