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
from dataclasses import dataclass

import numpy as np

from ..integrate.dynamics import State, StepStats
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from .crane import CraneParts
from .drive_run import ColumnTable, DriveOutputs, DriveRun, DriveView, TrapezoidMeter, run_driven
from .limits import LimitChecker, PlausibilityLimits
from .protocols import track_frame
from .rope import RopeMesh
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


class TrolleyView(DriveView):
    """The crane workspace of a driven-trolley state's mesh as the recorder and the
    limit checker see it (module docstring); other attributes are the workspace's."""

    def __init__(
        self, system: TrolleyCraneSystem, state: State, obs: dict[str, float], meter: TrolleyWork
    ):
        super().__init__(system.ws, system, state, obs, meter)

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


@dataclass
class TrolleyWork(TrapezoidMeter):
    """The driven trolley run's work meter (module docstring) [J], trapezoidal per step."""

    motor: float = 0.0
    brake: float = 0.0
    rolling: float = 0.0
    hoist: float = 0.0
    damping: float = 0.0
    rope_damping: float = 0.0

    def powers(self, obs: dict[str, float]) -> dict[str, float]:
        """The metered powers [W] (module docstring)."""
        return {
            "motor": obs["motor_power"],
            "brake": obs["brake_torque"] * obs["motor_speed"] / obs["gear_ratio"],
            "rolling": obs["rolling_power"],
            "hoist": obs["hoist_power"],
            "damping": obs["structure_damping"],
            "rope_damping": obs["rope_damping_power"],
        }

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


# (observe key or "work_<TrolleyWork attribute>", column name, unit, long name)
_COLUMNS: ColumnTable = (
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
_ROPE_COLUMNS: ColumnTable = (
    ("drum_angle", "trolley_drum_angle", "rad", "trolley rope drum angle"),
    ("drum_speed", "trolley_drum_speed", "rad/s", "trolley rope drum speed"),
    ("tension_in", "trolley_rope_tension_in", "N", "trolley rope tension, run drum-trolley"),
    ("tension_out", "trolley_rope_tension_out", "N", "trolley rope tension, run over the head"),
    ("work_rope_damping", "trolley_work_rope_damping", "J", "trolley rope damping loss"),
)
TROLLEY_ROPE_COLUMN_NAMES = tuple(c[1] for c in _ROPE_COLUMNS)


@dataclass(frozen=True)
class TrolleyOutputs(DriveOutputs):
    """The driven trolley's columns of the results (an ``Observable`` for the recorder;
    module docstring). Only for a ``TrolleyView`` model (``run_trolley``)."""

    name: str = "trolley_drive"
    table: ColumnTable = _COLUMNS


@dataclass(frozen=True)
class TrolleyRopeOutputs(DriveOutputs):
    """The trolley rope's columns (transmission "rope"): drum angle and speed, the two
    runs' tensions, the metered damping loss (an ``Observable``, as ``TrolleyOutputs``)."""

    name: str = "trolley_rope"
    table: ColumnTable = _ROPE_COLUMNS


TrolleyRun = DriveRun  # what ``run_trolley`` produced (its meter a ``TrolleyWork``)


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

    def observed(sys_: TrolleyCraneSystem, s: State) -> dict[str, float]:
        o = observe(sys_, s)
        o["gear_ratio"] = drive.motor.gear_ratio
        return o

    return run_driven(
        system,
        tstate,
        observe=observed,
        view=TrolleyView,
        meter=TrolleyWork(),
        remesh=remesh,
        resets=(lambda m, s: reset_at_brake(m, s, dt),),
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        options=options,
        output_every=output_every,
        max_halvings=max_halvings,
        on_output=on_output,
        stats=stats,
        keep=keep,
        events=events,
        checker=LimitChecker(limits, parts.structure) if limits is not None else None,
        should_stop=should_stop,
    )
