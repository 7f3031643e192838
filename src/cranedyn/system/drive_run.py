"""The standard run loop for a crane whose drive is a coordinate of the DAE (the
winch's drum, ``winch_run``; the driven trolley, ``trolley_run``).

``run_driven`` is ``simulation.run``'s contract around ``simulation.monitored_simulate``
for such a system: the outputs recorded (all of them, or the last only when they are
streamed to ``on_output``), the drive's work metered on every step's state before
remeshing, the remesh events reported with the energy on both meshes, the drive's
resets (the speed loop's new reference at the brake's release, the winch's
anti-windup) applied after the remesh in the order of the standalone ``run`` of the
drive's module, and what the recorder and the limit checker see made by ``view``.

What differs between the drives (the observed quantities, the meter's powers, the view
of the state, the resets) is handed in; what is the same is here once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..integrate.dynamics import State, StepStats, simulate
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme, generalized_alpha
from .limits import LimitChecker
from .observables import Column, Frame
from .simulation import LoopHooks, RemeshEvent, monitored_simulate

__all__ = [
    "ColumnTable",
    "DriveMeter",
    "DriveOutputs",
    "DriveRun",
    "DriveView",
    "TrapezoidMeter",
    "observed_outputs",
    "run_driven",
]

Obs = dict[str, float]


class DriveMeter(Protocol):
    """A drive's work meter: ``start`` at the start state, ``restart`` where the next
    step's powers start afresh (a remesh, a reset), called after every step."""

    def start(self, obs: Obs) -> None: ...

    def restart(self, obs: Obs) -> None: ...

    def __call__(self, obs: Obs) -> None: ...

    def as_work(self) -> dict[str, float]: ...


@dataclass
class TrapezoidMeter:
    """The trapezoidal work meter of a drive [J]: each attribute named in ``powers``
    integrates its power [W] of the observed quantities over every step,
    W += (t1 - t0)/2 (P(t0) + P(t1)); ``energy0`` is the start's energy [J]."""

    energy0: float = 0.0
    _last: tuple[float, Obs] | None = None

    def powers(self, obs: Obs) -> dict[str, float]:
        """The metered powers [W] of the observed quantities, by attribute name."""
        raise NotImplementedError

    def start(self, obs: Obs) -> None:
        self.energy0 = obs["energy"]
        self._last = (obs["t"], obs)

    def restart(self, obs: Obs) -> None:
        """The next step's start values (after a remesh or the speed loop's reset)."""
        self._last = (obs["t"], obs)

    def __call__(self, obs: Obs) -> None:
        assert self._last is not None
        t0, o0 = self._last
        h = 0.5 * (obs["t"] - t0)
        p0, p1 = self.powers(o0), self.powers(obs)
        for k, p in p1.items():
            setattr(self, k, getattr(self, k) + h * (p0[k] + p))
        self._last = (obs["t"], obs)


class DriveView:
    """The crane workspace ``ws`` of a driven state's mesh as the recorder and the limit
    checker see it: attributes other than the drive's own are the workspace's; ``obs``
    is the drive module's ``observe`` of the state, ``meter`` the run's work meter."""

    def __init__(self, ws: Any, system: Any, state: State, obs: Obs, meter: Any):
        self._ws = ws
        self.system = system
        self.state = state
        self.obs = obs
        self.meter = meter

    def __getattr__(self, name: str) -> object:
        return getattr(self._ws, name)

    def energies(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """The driven path's energy [J] (``obs["energy"]``); its kinetic part as
        "rope_kinetic", which here also holds the structure's and the drive's."""
        return {
            "total": self.obs["energy"],
            "rope_kinetic": self.obs["kinetic"],
            "structure_kinetic": 0.0,
            "trolley_kinetic": 0.0,
        }


# (observe key or "work_<meter attribute>" or "residual", column name, unit, long name)
ColumnTable = tuple[tuple[str, str, str, str], ...]


@dataclass(frozen=True)
class DriveOutputs:
    """A drive's columns of the results (an ``Observable`` for the recorder) from its
    ``table``: each value is the view's ``obs[key]``, the meter's attribute for a
    "work_<attribute>" key, or the meter's energy balance residual for "residual".
    Only for a ``DriveView`` model (``run_driven``)."""

    name: str
    table: ColumnTable

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(Column(n, u, ln, k) for k, (_, n, u, ln) in enumerate(self.table))

    def __call__(self, frame: Frame) -> np.ndarray:
        view = frame.model
        assert isinstance(view, DriveView), f"{self.name} outputs are of a driven run"
        return np.array([_value(view, key) for key, *_ in self.table])


def _value(view: DriveView, key: str) -> float:
    if key == "residual":
        return view.meter.residual(view.obs["energy"])
    if key.startswith("work_"):
        return getattr(view.meter, key[len("work_") :])
    return float(view.obs[key])


@dataclass
class DriveRun:
    """What ``run_driven`` produced (``simulation.CraneRun``'s fields and the meter)."""

    states: list
    events: list
    stats: StepStats
    work: list
    final_model: Any
    final_state: State
    meter: Any = None


def run_driven(
    system: Any,
    state: State,
    *,
    observe: Callable[[Any, State], Obs],
    view: Callable[[Any, State, Obs, Any], Any],
    meter: DriveMeter,
    remesh: Callable[[Any, State], tuple[Any, State, int]],
    resets: Sequence[Callable[[Any, State], bool]],
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    options: NewtonOptions,
    output_every: int,
    max_halvings: int,
    on_output: Callable[[Any, State, dict], object] | None,
    stats: StepStats,
    keep: bool,
    events: list | None,
    checker: LimitChecker | None,
    should_stop: Callable[[], str | None] | None,
) -> DriveRun:
    """From ``state`` of ``system`` to t_end [s] (module docstring): ``observe(m, s)`` the
    drive's quantities of a state (taken once per state), ``view(m, s, obs, meter)`` what
    the recorder and the checker see, ``remesh(m, s) -> (m, s, operations)``, ``resets``
    each ``reset(m, s) -> changed`` after the remesh (a change observes the state anew
    and restarts the meter there). Returns the ``DriveRun``; exceptions as
    ``monitored_simulate``'s."""
    obs0 = observe(system, state)
    meter.start(obs0)
    last: dict[str, Any] = {"obs": obs0, "state": state}
    recorded: list[tuple[Any, State]] = []
    work: list[dict] = []
    remesh_events: list = [] if events is None else events

    def obs_of(m: Any, s: State) -> Obs:
        if last["state"] is s:
            return last["obs"]
        o = observe(m, s)
        last["obs"], last["state"] = o, s
        return o

    def record(m: Any, s: State) -> None:
        if not keep:
            recorded.clear()
            work.clear()
        v = view(m, s, obs_of(m, s), meter)
        recorded.append((v, s))
        work.append(meter.as_work())
        if on_output:
            on_output(v, s, work[-1])

    def advance(m: Any, s: State) -> tuple[Any, State]:
        # metered on the state before remeshing (as simulation.run): a remesh leaves the
        # physical state unchanged up to its reported energy jump
        meter(obs_of(m, s))
        e0 = last["obs"]["energy"]
        n0 = m.model.mesh.n_elements
        m, s, k = remesh(m, s)
        if k:
            # the next step runs on the new mesh: its work starts from the powers there
            meter.restart(obs_of(m, s))
            e1 = obs_of(m, s)["energy"]
            n1 = m.model.mesh.n_elements
            kind = "split" if n1 > n0 else "merge"
            remesh_events.append(RemeshEvent(s.t, kind, n1, float(e0), float(e1)))
        for reset in resets:
            if reset(m, s):
                # the outputs and the next step's work start from the state after it
                last["state"] = None
                meter.restart(obs_of(m, s))
        return m, s

    def result(final: State | None = None) -> DriveRun | None:
        if not recorded:
            return None
        v, s = recorded[-1]
        return DriveRun(
            recorded, remesh_events, stats, work, v, s if final is None else final, meter
        )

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
            last_t=lambda: recorded[-1][1].t if recorded else None,
            advance=advance,
            result=result,
            check_view=lambda m, s: (view(m, s, obs_of(m, s), meter), s),
        ),
        checker=checker,
        should_stop=should_stop,
        stats=stats,
        keep_outputs=keep,
    )
    run_ = result(final)
    assert run_ is not None  # the start state is always recorded
    return run_


def observed_outputs(
    system: Any,
    state: State,
    *,
    observe: Callable[[Any, State], Obs],
    remesh: Callable[[Any, State], tuple[Any, State, int]],
    resets: Sequence[Callable[[Any, State], bool]],
    t_end: float,
    dt: float,
    scheme: AlphaScheme | None,
    options: NewtonOptions,
    output_every: int,
    on_state: Callable[[State], object] | None,
) -> tuple[StepStats, int, dict[str, np.ndarray]]:
    """A drive module's standalone ``run`` (no recorder, limits or meter): from ``state``
    of ``system`` to t_end [s] with step dt [s] (scheme None: generalized-alpha with
    rho_inf = 0.9), remeshed and reset after every step as ``run_driven``. Returns the
    step stats, the number of remesh operations and ``observe``'s quantities at every
    ``output_every``-th step as arrays by key ("brake" as booleans)."""
    rows: list[Obs] = []
    remeshes = [0]

    def out(m: Any, s: State) -> None:
        rows.append(observe(m, s))
        if on_state is not None:
            on_state(s)

    def after(m: Any, s: State) -> tuple[Any, State]:
        m, s, k = remesh(m, s)
        remeshes[0] += k
        for reset in resets:
            reset(m, s)
        return m, s

    _, _, stats = simulate(
        system,
        state,
        t_end,
        dt,
        scheme or generalized_alpha(0.9),
        options,
        output_every,
        on_output=out,
        after_step=after,
        keep_outputs=False,
    )
    cols = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    cols["brake"] = cols["brake"].astype(bool)
    return stats, remeshes[0], cols
