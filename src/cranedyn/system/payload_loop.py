"""The standard run loop with the hook block and payload bodies (``cranedyn run`` of a
scenario with ``[payload]``; docs/payload.md, "Running").

``run_with_payload`` is ``system.simulation.run`` for a ``StructuredPayloadSystem``: the
same time loop (``integrate.simulate``), the rope's remeshing (``PayloadRemesher``), the
drives' work meter, the plausibility limits and ``should_stop`` between steps, and the
same callback ``on_output(model, state, work)`` with the crane's workspace and the
crane's share of the state (``CraneShare``: the first n_c coordinates and the trolley
constraint's multipliers), so the recorder, the limits and the work meter see a crane
state as in every run. The bodies ride along in ``CraneShare.system`` / ``.full`` for
the payload observables (``system.payload_observables``).

The per-step energy check is the crane's on the whole system
(``PayloadEnergyAccounts``: the crane's energy account plus the bodies' kinetic,
gravity, sling and rigidity strain energy against the drives' work); a step that gains
more than its bound is rejected and halved, as in ``simulation.run``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from ..integrate.dynamics import State, StepStats, consistent_state
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from .crane import CraneModel, CraneParts, CraneWorkspace
from .limits import (
    STATUSES,
    LimitChecker,
    PlausibilityLimits,
    Reached,
    SlingWatch,
    body_on_ground,
    sling_overloaded,
)
from .payload import (
    PayloadEnergyAccounts,
    PayloadRemesher,
    PayloadSpec,
    PayloadSystem,
    StructuredPayloadSystem,
)
from .protocols import TrackStructure
from .rope import RopeMesh
from .simulation import LoopHooks, WorkMeter, monitored_simulate

__all__ = [
    "CraneShare",
    "PayloadLimitChecker",
    "PayloadLoopRun",
    "crane_share",
    "payload_static_start",
    "run_with_payload",
]


@dataclass(frozen=True)
class CraneShare(State):
    """The crane's share of a payload run's state (coordinates, rates, accelerations of
    the crane's n_c coordinates; the trolley constraint's multipliers [N]), with the
    payload system and the full state it was taken from (``system.payload_observables``)."""

    system: PayloadSystem | None = None
    full: State | None = None
    # the drives' cumulative work [J] at this state (the work meter's; None: not metered)
    work: dict | None = None


def crane_share(system: PayloadSystem, state: State, work: dict | None = None) -> CraneShare:
    """The crane's share of ``state`` of ``system`` (views, no copies), with the drives'
    cumulative work [J] when given."""
    nc = system.n_c
    return CraneShare(
        state.t,
        state.q[:nc],
        state.v[:nc],
        state.qdd[:nc],
        state.a[:nc],
        state.lam,
        system,
        state,
        work,
    )


class PayloadLimitChecker(LimitChecker):
    """The crane's plausibility limits plus the bodies' lowest points against the ground
    (``limits.body_on_ground``: the payload ``payload-on-ground``, a hook block
    ``hook-on-ground``), on the ``CraneShare`` that ``run_with_payload`` hands it."""

    def __init__(
        self,
        limits: PlausibilityLimits,
        structure: TrackStructure,
        watch: SlingWatch | None = None,
    ) -> None:
        super().__init__(limits, structure)
        self.watch = watch  # the slings' working load limits, seen at every check

    def check(self, model: CraneModel | CraneWorkspace, state: State) -> list[Reached]:
        """Every limit reached by the crane's share ``state`` and by its bodies (and the
        slings' tensions handed to the working-load watch, if any)."""
        out = super().check(model, state)
        system, full = getattr(state, "system", None), getattr(state, "full", None)
        if system is None or full is None:
            return out
        breaking = [s.breaking_load for s in system.spec.slings]
        watch = self.watch if self.watch is not None and self.watch.watching else None
        if watch is not None or any(b is not None for b in breaking):
            tensions = system.sling_tensions(full.q)
            if watch is not None:
                watch.see(float(state.t), tensions)
            out.extend(sling_overloaded(float(state.t), tensions, breaking))
        if self.limits.ground_z is None:
            return sorted(out, key=lambda r: STATUSES.index(r.status))
        z = system.lowest_heights(full.q)
        names = (["the hook block"] if system.spec.hook is not None else []) + ["the payload"]
        for zb, name in zip(z, names, strict=True):
            status = "payload-on-ground" if name == "the payload" else "hook-on-ground"
            r = body_on_ground(self.limits, float(state.t), float(zb), name, status)
            if r is not None:
                out.append(r)
        return sorted(out, key=lambda r: STATUSES.index(r.status))


@dataclass(frozen=True)
class SlingBreak:
    """A sling that broke in a run with ``sling_break = "drop"``: at time t [s], sling
    index ``sling``, its tension [N] at the break over its ``breaking_load`` [N], and the
    strain energy [J] it held, which the break takes out of the system."""

    t: float
    sling: int
    tension: float
    breaking_load: float
    released_energy: float

    def as_dict(self) -> dict:
        """The summary's record (SI units in the keys)."""
        return {
            "t_s": self.t,
            "sling": self.sling,
            "tension_N": self.tension,
            "breaking_load_N": self.breaking_load,
            "released_energy_J": self.released_energy,
        }


class SlingBreaker:
    """The after-step hook of a run whose slings break (``PayloadSpec.sling_break =
    "drop"``): after a converged step, every intact sling above its breaking load breaks.
    The system is rebuilt with those slings broken (they carry nothing), the state's
    accelerations are made consistent with it (``integrate.consistent_state``: the
    generalized-alpha scheme restarts from the new forces, as at t = 0), the strain energy
    they held is booked in the work meter as ``sling_break`` [J] (a loss, so the energy
    balance stays closed), and a ``SlingBreak`` is appended to ``breaks``. With "stop"
    it does nothing: the limit checker ends the run (``sling-overloaded``)."""

    def __init__(
        self, meter: WorkMeter, breaks: list | None = None, watch: SlingWatch | None = None
    ) -> None:
        self.meter = meter
        self.breaks: list[SlingBreak] = [] if breaks is None else breaks
        self.watch = watch

    def __call__(self, system: PayloadSystem, state: State) -> tuple[PayloadSystem, State]:
        spec = system.spec
        if spec.sling_break != "drop":
            return system, state
        T = system.sling_tensions(state.q)
        over = [
            k
            for k, (tk, sg) in enumerate(zip(T, spec.slings, strict=True))
            if k not in spec.broken and sg.breaking_load is not None and not tk <= sg.breaking_load
        ]
        if not over:
            return system, state
        if system.crane.constraint_compliance(state.t) > 0.0:
            # consistent_state's saddle system has no compliance block (the reeved crane)
            raise ValueError(
                "sling_break = 'drop' on the reeved crane (a compliant trolley constraint) "
                "is not supported; allowed: sling_break = 'stop'"
            )
        t = float(state.t)
        if self.watch is not None:
            self.watch.see(t, T)  # the tensions at the break: the watch's peak
        U = system.sling_energies(state.q)
        new = type(system)(system.crane, replace(spec, broken=spec.broken | frozenset(over)))
        for k in over:
            brk = spec.slings[k].breaking_load
            assert brk is not None
            self.breaks.append(SlingBreak(t, k, float(T[k]), brk, float(U[k])))
            self.meter.work["sling_break"] = self.meter.work.get("sling_break", 0.0) + float(U[k])
        s1 = consistent_state(new, state.t, state.q, state.v)
        return new, State(state.t, s1.q, s1.v, s1.qdd, s1.a, s1.lam)


def payload_static_start(
    crane: CraneModel | CraneWorkspace, spec: PayloadSpec, options: NewtonOptions = NewtonOptions()
) -> State:
    """The static equilibrium at t = 0 of the crane with the bodies (the full state;
    ``PayloadSystem.static_start``)."""
    return StructuredPayloadSystem(crane, spec).static_start(options=options)


@dataclass
class PayloadLoopRun:
    """What ``run_with_payload`` ends with: the last system (its rope's mesh), the final
    full state, the step statistics and the remesh events."""

    final_system: PayloadSystem
    final_state: State
    stats: StepStats
    events: list


def run_with_payload(
    parts: CraneParts,
    mesh: RopeMesh,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    output_every: int = 1,
    options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 6,
    *,
    spec: PayloadSpec,
    state: State | None = None,
    on_output: Callable[[CraneWorkspace, CraneShare, dict], object] | None = None,
    stats: StepStats | None = None,
    events: list | None = None,
    limits: PlausibilityLimits | None = None,
    should_stop: Callable[[], str | None] | None = None,
    watch: SlingWatch | None = None,
    breaks: list | None = None,
) -> PayloadLoopRun:
    """Simulate the crane with the hook block and payload of ``spec`` (keyword: the
    positional arguments are ``simulation.run``'s) from static
    equilibrium at t = 0 (or ``state``, a full state) to t_end [s] at step dt [s].

    The arguments are those of ``system.simulation.run`` (on_output, stats, events,
    limits, should_stop: the same meaning; on_output and the limits get the crane's
    workspace and a ``CraneShare``). LimitReached / RunStopped are raised after the
    state that caused them was recorded, as there. ``watch``: the slings' working load
    limits, seen at every step the limits are checked (with ``limits`` only). With ``spec.sling_break = "drop"`` a
    sling above its breaking load breaks after the step (``SlingBreaker``; its
    ``SlingBreak`` appended to ``breaks``) and the run goes on.
    """
    stats = StepStats() if stats is None else stats
    system: PayloadSystem = StructuredPayloadSystem(CraneModel(parts, mesh), spec)
    if state is None:
        state = system.static_start(options=options)
    remesher = PayloadRemesher(events)
    accounts = PayloadEnergyAccounts()
    meter = WorkMeter(accounts=accounts)
    breaker = SlingBreaker(meter, breaks, watch)
    meter.start(system.crane, crane_share(system, state))
    last: list[tuple[PayloadSystem, State]] = []

    def record(m: PayloadSystem, s: State) -> None:
        last[:] = [(m, s)]
        if on_output:
            work = dict(meter.work)
            on_output(m.crane, crane_share(m, s, work), work)

    def advance(m: PayloadSystem, s: State) -> tuple[PayloadSystem, State]:
        meter(m.crane, crane_share(m, s))  # on the state before remeshing (simulation.run)
        return breaker(*remesher(m, s))

    def result() -> PayloadLoopRun | None:
        return PayloadLoopRun(*last[-1], stats, remesher.events) if last else None

    final = monitored_simulate(
        system,
        state,
        t_end,
        dt,
        scheme,
        options,
        output_every,
        max_halvings,
        hooks=LoopHooks(
            record=record,
            last_t=lambda: last[-1][1].t if last else None,
            advance=advance,
            result=result,
            check_view=lambda m, s: (m.crane, crane_share(m, s)),
        ),
        checker=(
            PayloadLimitChecker(limits, parts.structure, watch) if limits is not None else None
        ),
        should_stop=should_stop,
        stats=stats,
        keep_outputs=False,
        step_check=accounts,
    )
    return PayloadLoopRun(last[-1][0] if last else system, final, stats, remesher.events)
