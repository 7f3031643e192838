"""The crane with a driven trolley in the standard run loop (``cranedyn run`` with a
[trolley_drive] table; docs/trolley.md).

``run_trolley`` is ``system.simulation.run`` for ``trolley_crane.TrolleyCrane``: the same
arguments, callbacks (``on_output(model, state, work)`` at the start and every
``output_every`` steps; limits and the stop flag between steps), exceptions
(``LimitReached``, ``RunStopped``, ``ConvergenceError`` carrying what was recorded) and
remesh events, so that the runner's recorder, progress bar, Ctrl-C ending and summary
take it unchanged. The steps are ``trolley_crane``'s, with its remeshing and speed-loop
reset in the order of ``trolley_crane.run`` (the same numbers).

The recorder and the limit checker are handed a ``TrolleyView``: the crane workspace of
the current mesh with what the drive decides instead of the trolley law: the split of
the state (s_T is its last entry), the trolley point ``track_at`` (the recorded
``trolley_x`` is s_T) and the energies (trolley mass and drive included). The drive's
work is metered per step (trapezoidal rule):

    W_motor = int tau omega dt,  W_brake = int tau_brake omega dt,  W_roll = int F_rr s_T' dt,
    W_hoist = int P_hoist dt,    D = int eta'^T diag(2 zeta w) eta' dt,
    residual = E(t) - E(0) - (W_motor - W_brake - W_roll + W_hoist - D)          [J]

(with the trolley rope, "rope" transmission, - W_rope_damping too).

(``work_trolley`` of the standard series is W_motor - W_brake - W_roll: what the drive
put in, net of its losses).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..integrate.dynamics import State, StepStats
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from .crane import CraneParts
from .limits import LimitChecker, PlausibilityLimits
from .observables import Column, Frame
from .protocols import track_frame
from .rope import RopeMesh
from .simulation import LoopHooks, RemeshEvent, monitored_simulate
from .trolley_crane import TrolleyCrane, TrolleyCraneSystem, observe, remesh, reset_at_brake
from .trolley_drive import TrolleyDrive

__all__ = [
    "TROLLEY_COLUMN_NAMES",
    "TROLLEY_ROPE_COLUMN_NAMES",
    "TrolleyOutputs",
    "TrolleyRopeOutputs",
    "TrolleyRun",
    "TrolleyView",
    "run_trolley",
]


class TrolleyView:
    """The crane workspace of a driven-trolley state's mesh as the recorder and the
    limit checker see it (module docstring); other attributes are the workspace's."""

    def __init__(
        self, system: TrolleyCraneSystem, state: State, obs: dict[str, float], meter: TrolleyWork
    ):
        self._ws = system.ws
        self.system = system
        self.state = state
        self.obs = obs
        self.meter = meter

    def __getattr__(self, name: str) -> object:
        return getattr(self._ws, name)

    @property
    def ndof(self) -> int:
        return self.system.ndof

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(eta, rope coordinates) of a driven-trolley state vector (s_T dropped)."""
        return self._ws.split(x[: self.system.model.i_s])

    def track_at(self, t: float) -> tuple:
        """(X_P + d, J, J', X_P', (s_T, s_T', s_T'')) at the state's s_T (``CraneWorkspace.
        track_at``'s layout)."""
        s = self.state
        i = self.system.model.i_s
        sT = float(s.q[i])
        X, J, dJ, dX = track_frame(self.system.model.parts.structure, sT)
        X = X + np.asarray(self.system.model.parts.sheave_offset, float)
        return X, J, dJ, dX, (sT, float(s.v[i]), float(s.qdd[i]))

    def energies(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """The driven trolley path's energy [J] (``trolley_crane.observe``): its kinetic
        part as "rope_kinetic" (it holds the structure's, trolley's and drive's too)."""
        return {
            "total": self.obs["energy"],
            "rope_kinetic": self.obs["kinetic"],
            "structure_kinetic": 0.0,
            "trolley_kinetic": 0.0,
        }


@dataclass
class TrolleyWork:
    """The driven trolley run's work meter (module docstring) [J], trapezoidal per step."""

    motor: float = 0.0
    brake: float = 0.0
    rolling: float = 0.0
    hoist: float = 0.0
    damping: float = 0.0
    rope_damping: float = 0.0
    energy0: float = 0.0
    _last: tuple[float, dict[str, float]] | None = None

    def start(self, obs: dict[str, float]) -> None:
        self.energy0 = obs["energy"]
        self._last = (obs["t"], obs)

    def restart(self, obs: dict[str, float]) -> None:
        """The next step's start values (after a remesh or the speed loop's reset)."""
        self._last = (obs["t"], obs)

    def __call__(self, obs: dict[str, float]) -> None:
        assert self._last is not None
        t0, o0 = self._last
        h = 0.5 * (obs["t"] - t0)

        def brake(o: dict[str, float]) -> float:
            return o["brake_torque"] * o["motor_speed"] / o["gear_ratio"]

        self.motor += h * (o0["motor_power"] + obs["motor_power"])
        self.brake += h * (brake(o0) + brake(obs))
        self.rolling += h * (o0["rolling_power"] + obs["rolling_power"])
        self.hoist += h * (o0["hoist_power"] + obs["hoist_power"])
        self.damping += h * (o0["structure_damping"] + obs["structure_damping"])
        self.rope_damping += h * (o0["rope_damping_power"] + obs["rope_damping_power"])
        self._last = (obs["t"], obs)

    @property
    def trolley(self) -> float:
        """What the drive put in, net of its losses: W_motor - W_brake - W_roll [J]
        (- W_rope_damping, the trolley rope's axial damping, with the rope)."""
        return self.motor - self.brake - self.rolling - self.rope_damping

    def residual(self, energy: float) -> float:
        """E - E(0) - (W_trolley + W_hoist - D) [J]."""
        return energy - self.energy0 - (self.trolley + self.hoist - self.damping)

    def as_work(self) -> dict[str, float]:
        """The standard work dict of ``simulation.run`` (recorder's work_* series)."""
        return {"trolley": self.trolley, "hoist": self.hoist, "structure_damping": self.damping}


# (observe key or TrolleyWork attribute, column name, unit, long name)
_COLUMNS = (
    ("s", "trolley_drive_position", "m", "trolley position along the track (driven)"),
    ("v", "trolley_drive_speed", "m/s", "trolley speed along the track (+ outwards)"),
    ("motor_speed", "trolley_motor_speed", "rad/s", "trolley motor speed"),
    ("motor_torque", "trolley_motor_torque", "N m", "trolley motor torque (motor side)"),
    ("motor_power", "trolley_motor_power", "W", "trolley motor power (+ motoring)"),
    ("drive_force", "trolley_drive_force", "N", "drive force on the trolley (tau - tau_b)/r"),
    ("rope_force", "trolley_rope_force", "N", "rope's pull on the trolley along the track"),
    ("rolling_force", "trolley_rolling_force", "N", "rolling resistance of the trolley"),
    ("brake", "trolley_brake", "1", "trolley brake engaged (1) or released (0)"),
    ("brake_torque", "trolley_brake_torque", "N m", "trolley brake torque (drum side)"),
    ("work_motor", "trolley_work_motor", "J", "work of the trolley motor"),
    ("work_brake", "trolley_work_brake", "J", "energy dissipated by the trolley brake"),
    ("work_rolling", "trolley_work_rolling", "J", "energy dissipated by rolling resistance"),
    ("residual", "trolley_energy_residual", "J", "energy balance residual of the run"),
)
TROLLEY_COLUMN_NAMES = tuple(c[1] for c in _COLUMNS)
# the trolley rope's (transmission "rope" only: ``TrolleyRopeOutputs``)
_ROPE_COLUMNS = (
    ("drum_angle", "trolley_drum_angle", "rad", "trolley rope drum angle"),
    ("drum_speed", "trolley_drum_speed", "rad/s", "trolley rope drum speed"),
    ("tension_in", "trolley_rope_tension_in", "N", "trolley rope tension, run drum-trolley"),
    ("tension_out", "trolley_rope_tension_out", "N", "trolley rope tension, run over the head"),
    ("work_rope_damping", "trolley_work_rope_damping", "J", "trolley rope damping loss"),
)
TROLLEY_ROPE_COLUMN_NAMES = tuple(c[1] for c in _ROPE_COLUMNS)


@dataclass(frozen=True)
class TrolleyOutputs:
    """The driven trolley's columns of the results (an ``Observable`` for the recorder;
    module docstring). Only for a ``TrolleyView`` model (``run_trolley``)."""

    name: str = "trolley_drive"

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(Column(n, u, ln, k) for k, (_, n, u, ln) in enumerate(_COLUMNS))

    def __call__(self, frame: Frame) -> np.ndarray:
        view = frame.model
        assert isinstance(view, TrolleyView), "trolley outputs are of a driven run (run_trolley)"
        return np.array([_value(view, key) for key, *_ in _COLUMNS])


@dataclass(frozen=True)
class TrolleyRopeOutputs:
    """The trolley rope's columns (transmission "rope"): drum angle and speed, the two
    runs' tensions, the metered damping loss (an ``Observable``, as ``TrolleyOutputs``)."""

    name: str = "trolley_rope"

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(Column(n, u, ln, k) for k, (_, n, u, ln) in enumerate(_ROPE_COLUMNS))

    def __call__(self, frame: Frame) -> np.ndarray:
        view = frame.model
        assert isinstance(view, TrolleyView), "trolley outputs are of a driven run (run_trolley)"
        return np.array([_value(view, key) for key, *_ in _ROPE_COLUMNS])


def _value(view: TrolleyView, key: str) -> float:
    work = view.meter
    if key == "work_rope_damping":
        return work.rope_damping
    if key == "work_motor":
        return work.motor
    if key == "work_brake":
        return work.brake
    if key == "work_rolling":
        return work.rolling
    if key == "residual":
        return work.residual(view.obs["energy"])
    return float(view.obs[key])


@dataclass
class TrolleyRun:
    """What ``run_trolley`` produced (``simulation.CraneRun``'s fields)."""

    states: list
    events: list
    stats: StepStats
    work: list
    final_model: TrolleyView
    final_state: State
    meter: TrolleyWork = field(default_factory=TrolleyWork)


def run_trolley(
    parts: CraneParts,
    mesh: RopeMesh,
    drive: TrolleyDrive,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    output_every: int = 1,
    options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 6,
    *,
    state: State | None = None,
    on_output: Callable[[TrolleyView, State, dict], object] | None = None,
    stats: StepStats | None = None,
    keep_states: bool | None = None,
    events: list | None = None,
    limits: PlausibilityLimits | None = None,
    should_stop: Callable[[], str | None] | None = None,
) -> TrolleyRun:
    """``simulation.run`` with the trolley driven by ``drive`` (module docstring).

    state: the crane's static start with the trolley at the law's t = 0 position
    (``simulation.static_start``; s_T is appended, held by the drive's tau_0), None:
    computed here. on_output gets a ``TrolleyView``, the state (s_T last) and the work."""
    keep = on_output is None if keep_states is None else bool(keep_states)
    stats = StepStats() if stats is None else stats
    model = TrolleyCrane(parts, mesh, drive)
    tstate, system = model.static_state(options, crane_state=state)
    meter = TrolleyWork()

    def observed(sys_: TrolleyCraneSystem, s: State) -> dict[str, float]:
        o = observe(sys_, s)
        o["gear_ratio"] = drive.motor.gear_ratio
        return o

    obs0 = observed(system, tstate)
    meter.start(obs0)
    last: dict[str, object] = {"obs": obs0, "state": tstate}
    recorded: list[tuple[TrolleyView, State]] = []
    work: list[dict] = []
    remesh_events: list = [] if events is None else events

    def obs_of(sys_: TrolleyCraneSystem, s: State) -> dict[str, float]:
        if last["state"] is s:
            return last["obs"]  # type: ignore[return-value]
        o = observed(sys_, s)
        last["obs"], last["state"] = o, s
        return o

    def record(sys_: TrolleyCraneSystem, s: State) -> None:
        if not keep:
            recorded.clear()
            work.clear()
        view = TrolleyView(sys_, s, obs_of(sys_, s), meter)
        recorded.append((view, s))
        work.append(meter.as_work())
        if on_output:
            on_output(view, s, work[-1])

    def advance(sys_: TrolleyCraneSystem, s: State) -> tuple[TrolleyCraneSystem, State]:
        meter(obs_of(sys_, s))  # on the state before remeshing, as simulation.run
        e0 = last["obs"]["energy"]  # type: ignore[index]
        n0 = sys_.model.mesh.n_elements
        sys_, s, k = remesh(sys_, s)
        if k:
            meter.restart(obs_of(sys_, s))
            e1 = obs_of(sys_, s)["energy"]
            n1 = sys_.model.mesh.n_elements
            kind = "split" if n1 > n0 else "merge"
            remesh_events.append(RemeshEvent(s.t, kind, n1, float(e0), float(e1)))
        if reset_at_brake(sys_, s, dt):
            last["state"] = None
            meter.restart(obs_of(sys_, s))
        return sys_, s

    def result(final: State | None = None) -> TrolleyRun | None:
        if not recorded:
            return None
        view, s = recorded[-1]
        return TrolleyRun(
            recorded, remesh_events, stats, work, view, s if final is None else final, meter
        )

    final = monitored_simulate(
        system,
        tstate,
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
            check_view=lambda sys_, s: (TrolleyView(sys_, s, obs_of(sys_, s), meter), s),
        ),
        checker=LimitChecker(limits, parts.structure) if limits is not None else None,
        should_stop=should_stop,
        stats=stats,
        keep_outputs=keep,
    )
    run_ = result(final)
    assert run_ is not None  # the start state is always recorded
    return run_
