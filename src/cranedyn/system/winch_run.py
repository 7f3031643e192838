"""The winch-driven crane in the standard run loop (``cranedyn run`` with a [winch] table).

``run_winch`` is ``system.simulation.run`` for ``WinchRope.on_crane``: the same
arguments, the same callbacks (``on_output(model, state, work)`` at the start and every
``output_every`` steps, ``limits`` checked and ``should_stop`` asked at the start and
after every step, never inside one), the same exceptions (``LimitReached``,
``RunStopped``, ``ConvergenceError``, each carrying what was recorded in ``err.run``)
and the same remesh events, so that the runner's recorder, progress bar, Ctrl-C ending
and summary take it unchanged. The steps are ``winch_rope``'s (its coupled rope + drum
system, its remeshing and its speed-loop reset at the brake's release, in the order of
``winch_rope.run``), so the numbers are that path's to the bit.

What the recorder and the limit checker are handed is a ``WinchView``: the crane
workspace of the current mesh (structure, trolley, rope layout) with the four things
that the drum decides instead of the prescribed length law: the split of the state
vector (the drum angle is its last entry), the rope's material state (s_top = r phi),
the free length and the energies (docs/winch.md, "Energy"). The winch's own outputs
are the columns of ``WinchOutputs`` (results.nc, timeseries.csv) and its work is
metered per step (trapezoidal rule):

    W_motor = int tau omega dt,  W_brake = int tau_brake omega dt,
    W_flux = int X dt,  W_trolley = int P_trolley dt,  D = int eta'^T diag(2 zeta w) eta' dt,
    W_friction = int P_f dt (the sheaves' loss, 0 without sheave friction),
    residual = E(t) - E(0) - (W_motor - W_brake + W_flux - W_friction + W_trolley - D)  [J]

(``work_hoist`` of the standard series is W_motor - W_brake + W_flux - W_friction: what
the hoist put into the rope and drum).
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
from .rope import RopeMesh
from .simulation import LoopHooks, RemeshEvent, monitored_simulate
from .winch import WinchDrive
from .winch_rope import WinchRope, WinchRopeSystem, observe, remesh, reset_at_brake, unwind

__all__ = ["WinchOutputs", "WinchRun", "WinchView", "WinchWork", "run_winch"]


class WinchView:
    """The crane workspace of a winch state's mesh as the recorder and the limit checker
    see it (module docstring): attributes other than the four below are the
    workspace's (``CraneWorkspace``); ``obs`` is ``winch_rope.observe`` of the state."""

    def __init__(
        self, system: WinchRopeSystem, state: State, obs: dict[str, float], meter: WinchWork
    ):
        assert system.crane is not None, "the winch's run loop is on the crane"
        self._ws = system.crane
        self.system = system
        self.state = state
        self.obs = obs
        self.meter = meter

    def __getattr__(self, name: str) -> object:
        return getattr(self._ws, name)

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(eta, rope coordinates) of a winch state vector (the drum angle dropped)."""
        return self._ws.split(x[:-1])

    def material_state(self, t: float) -> tuple[np.ndarray, ...]:
        """(s, s', s'', l) of the rope at the drum's angle, speed, acceleration (C1)."""
        s = self.state
        return self.system.model.material(float(s.q[-1]), float(s.v[-1]), float(s.qdd[-1]))

    def rope_length_at(self, t: float) -> tuple[float, float, float]:
        """The free length and its rates (s_end - s_top, -s_top', -s_top'') [m, m/s, m/s^2]."""
        m, s = self.system.model, self.state
        k = m.ratio
        return (m.mesh.s_end - k * float(s.q[-1]), -k * float(s.v[-1]), -k * float(s.qdd[-1]))

    def energies(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """The winch path's energy [J] (rope + hook + structure + drum; its kinetic part
        as "rope_kinetic", which here also holds the structure's and the drum's)."""
        return {
            "total": self.obs["energy"],
            "rope_kinetic": self.obs["kinetic"],
            "structure_kinetic": 0.0,
            "trolley_kinetic": 0.0,
        }


@dataclass
class WinchWork:
    """The winch run's work meter (module docstring) [J], trapezoidal per step."""

    motor: float = 0.0
    brake: float = 0.0
    flux: float = 0.0
    trolley: float = 0.0
    damping: float = 0.0
    friction: float = 0.0
    energy0: float = 0.0
    _last: tuple[float, dict[str, float]] | None = None

    def start(self, obs: dict[str, float]) -> None:
        self.energy0 = obs["energy"]
        self._last = (obs["t"], obs)

    def restart(self, obs: dict[str, float]) -> None:
        """The next step's start values (after the speed loop's reset at the brake)."""
        self._last = (obs["t"], obs)

    def __call__(self, obs: dict[str, float]) -> None:
        assert self._last is not None
        t0, o0 = self._last
        h = 0.5 * (obs["t"] - t0)
        self.motor += h * (o0["motor_power"] + obs["motor_power"])
        self.brake += h * (o0["brake_torque"] * o0["omega"] + obs["brake_torque"] * obs["omega"])
        self.flux += h * (o0["hoist_flux"] + obs["hoist_flux"])
        self.trolley += h * (o0["trolley_power"] + obs["trolley_power"])
        self.damping += h * (o0["structure_damping"] + obs["structure_damping"])
        self.friction += h * (o0["friction_power"] + obs["friction_power"])
        self._last = (obs["t"], obs)

    @property
    def hoist(self) -> float:
        """What the hoist put into rope and drum: W_motor - W_brake + W_flux - W_friction
        [J] (the sheaves' loss is 0.0 without friction: the same number as before)."""
        return self.motor - self.brake + self.flux - self.friction

    def residual(self, energy: float) -> float:
        """E - E(0) - (W_hoist + W_trolley - D) [J]."""
        return energy - self.energy0 - (self.hoist + self.trolley - self.damping)

    def as_work(self) -> dict[str, float]:
        """The standard work dict of ``simulation.run`` (recorder's work_* series)."""
        return {"trolley": self.trolley, "hoist": self.hoist, "structure_damping": self.damping}


# (observe key or WinchWork attribute, column name, unit, long name)
_WINCH_COLUMNS = (
    ("omega", "winch_drum_speed", "rad/s", "winch drum speed (+ hoists)"),
    ("phi", "winch_drum_angle", "rad", "winch drum angle (+ hoists)"),
    ("motor_speed", "winch_motor_speed", "rad/s", "winch motor speed"),
    ("motor_torque", "winch_motor_torque", "N m", "winch motor torque (motor side)"),
    ("motor_power", "winch_motor_power", "W", "winch motor power (+ motoring)"),
    ("brake", "winch_brake", "1", "winch brake engaged (1) or released (0)"),
    ("brake_torque", "winch_brake_torque", "N m", "winch brake torque (drum side)"),
    ("tension", "winch_line_tension", "N", "line tension at the drum"),
    ("work_motor", "winch_work_motor", "J", "work of the winch motor"),
    ("work_brake", "winch_work_brake", "J", "energy dissipated by the winch brake"),
    ("work_flux", "winch_work_flux", "J", "energy carried across the sheave minus r T omega"),
    ("friction_power", "winch_friction_power", "W", "power dissipated by sheave friction"),
    ("work_friction", "winch_work_friction", "J", "energy dissipated by sheave friction"),
    ("residual", "winch_energy_residual", "J", "energy balance residual of the winch run"),
)
WINCH_COLUMN_NAMES = tuple(c[1] for c in _WINCH_COLUMNS)


@dataclass(frozen=True)
class WinchOutputs:
    """The winch's columns of the results (an ``Observable`` for the recorder): drum
    speed and angle, motor speed, torque and power, brake state and torque, line
    tension, the metered works and the energy balance residual (module docstring).
    Only for a ``WinchView`` model (``run_winch``)."""

    name: str = "winch"

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(Column(n, u, ln, k) for k, (_, n, u, ln) in enumerate(_WINCH_COLUMNS))

    def __call__(self, frame: Frame) -> np.ndarray:
        view = frame.model
        assert isinstance(view, WinchView), "winch outputs are of a winch run (run_winch)"
        return np.array([_value(view, key) for key, *_ in _WINCH_COLUMNS])


def _value(view: WinchView, key: str) -> float:
    work = view.meter
    if key == "work_motor":
        return work.motor
    if key == "work_brake":
        return work.brake
    if key == "work_flux":
        return work.flux
    if key == "work_friction":
        return work.friction
    if key == "residual":
        return work.residual(view.obs["energy"])
    return float(view.obs[key])


@dataclass
class WinchRun:
    """What ``run_winch`` produced (``simulation.CraneRun``'s fields)."""

    states: list
    events: list
    stats: StepStats
    work: list
    final_model: WinchView
    final_state: State
    meter: WinchWork = field(default_factory=WinchWork)


def run_winch(
    parts: CraneParts,
    mesh: RopeMesh,
    winch: WinchDrive,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    output_every: int = 1,
    options: NewtonOptions = NewtonOptions(),
    max_halvings: int = 6,
    *,
    state: State | None = None,
    on_output: Callable[[WinchView, State, dict], object] | None = None,
    stats: StepStats | None = None,
    keep_states: bool | None = None,
    events: list | None = None,
    limits: PlausibilityLimits | None = None,
    should_stop: Callable[[], str | None] | None = None,
) -> WinchRun:
    """``simulation.run`` with the hoist driven by ``winch`` (module docstring).

    state: the crane's static start (``simulation.static_start``; the drum is appended
    at phi = 0, held by the motor's torque r T_0), None: computed here. on_output gets a
    ``WinchView``, the winch state (the drum angle last) and the work dict."""
    keep = on_output is None if keep_states is None else bool(keep_states)
    stats = StepStats() if stats is None else stats
    model = WinchRope.on_crane(parts, mesh, winch)
    wstate, system = model.static_state(state, options)
    meter = WinchWork()
    obs0 = observe(system, wstate)
    meter.start(obs0)
    last: dict[str, object] = {"obs": obs0, "state": wstate}
    recorded: list[tuple[WinchView, State]] = []
    work: list[dict] = []
    remesh_events: list = [] if events is None else events

    def obs_of(sys_: WinchRopeSystem, s: State) -> dict[str, float]:
        if last["state"] is s:
            return last["obs"]  # type: ignore[return-value]
        o = observe(sys_, s)
        last["obs"], last["state"] = o, s
        return o

    def record(sys_: WinchRopeSystem, s: State) -> None:
        if not keep:
            recorded.clear()
            work.clear()
        view = WinchView(sys_, s, obs_of(sys_, s), meter)
        recorded.append((view, s))
        work.append(meter.as_work())
        if on_output:
            on_output(view, s, work[-1])

    def advance(sys_: WinchRopeSystem, s: State) -> tuple[WinchRopeSystem, State]:
        # metered on the state before remeshing (as simulation.run): a remesh leaves the
        # physical state unchanged up to its reported energy jump
        meter(obs_of(sys_, s))
        e0 = last["obs"]["energy"]  # type: ignore[index]
        n0 = sys_.model.mesh.n_elements
        sys_, s, k = remesh(sys_, s)
        if k:
            # the next step runs on the new mesh: its work starts from the powers there
            # (the same physical state; the top element's discrete flux differs slightly)
            meter.restart(obs_of(sys_, s))
            e1 = obs_of(sys_, s)["energy"]
            n1 = sys_.model.mesh.n_elements
            kind = "split" if n1 > n0 else "merge"
            remesh_events.append(RemeshEvent(s.t, kind, n1, float(e0), float(e1)))
        if reset_at_brake(sys_, s, dt):
            # the speed loop's new reference: the outputs and the next step's work
            # start from the torques after the reset
            last["state"] = None
            meter.restart(obs_of(sys_, s))
        if unwind(sys_, s):  # the integral held at the limit: the same torque at s
            last["state"] = None
            meter.restart(obs_of(sys_, s))
        return sys_, s

    def result(final: State | None = None) -> WinchRun | None:
        if not recorded:
            return None
        view, s = recorded[-1]
        return WinchRun(
            recorded, remesh_events, stats, work, view, s if final is None else final, meter
        )

    final = monitored_simulate(
        system,
        wstate,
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
            check_view=lambda sys_, s: (WinchView(sys_, s, obs_of(sys_, s), meter), s),
        ),
        checker=LimitChecker(limits, parts.structure) if limits is not None else None,
        should_stop=should_stop,
        stats=stats,
        keep_outputs=keep,
    )
    run_ = result(final)
    assert run_ is not None  # the start state is always recorded
    return run_
