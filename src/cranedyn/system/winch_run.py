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
from dataclasses import dataclass

import numpy as np

from ..integrate.dynamics import State, StepStats
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from .crane import CraneParts
from .drive_run import ColumnTable, DriveOutputs, DriveRun, DriveView, TrapezoidMeter, run_driven
from .limits import LimitChecker, PlausibilityLimits
from .rope import RopeMesh
from .winch import WinchDrive
from .winch_rope import WinchRope, WinchRopeSystem, observe, remesh, reset_at_brake, unwind

__all__ = ["WinchOutputs", "WinchRun", "WinchView", "WinchWork", "run_winch"]


class WinchView(DriveView):
    """The crane workspace of a winch state's mesh as the recorder and the limit checker
    see it (module docstring): attributes other than the four below are the
    workspace's (``CraneWorkspace``); ``obs`` is ``winch_rope.observe`` of the state."""

    def __init__(
        self, system: WinchRopeSystem, state: State, obs: dict[str, float], meter: WinchWork
    ):
        assert system.crane is not None, "the winch's run loop is on the crane"
        super().__init__(system.crane, system, state, obs, meter)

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


@dataclass
class WinchWork(TrapezoidMeter):
    """The winch run's work meter (module docstring) [J], trapezoidal per step."""

    motor: float = 0.0
    brake: float = 0.0
    flux: float = 0.0
    trolley: float = 0.0
    damping: float = 0.0
    friction: float = 0.0

    def powers(self, obs: dict[str, float]) -> dict[str, float]:
        """The metered powers [W] (module docstring)."""
        return {
            "motor": obs["motor_power"],
            "brake": obs["brake_torque"] * obs["omega"],
            "flux": obs["hoist_flux"],
            "trolley": obs["trolley_power"],
            "damping": obs["structure_damping"],
            "friction": obs["friction_power"],
        }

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


# (observe key or "work_<WinchWork attribute>", column name, unit, long name)
_WINCH_COLUMNS: ColumnTable = (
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
class WinchOutputs(DriveOutputs):
    """The winch's columns of the results (an ``Observable`` for the recorder): drum
    speed and angle, motor speed, torque and power, brake state and torque, line
    tension, the metered works and the energy balance residual (module docstring).
    Only for a ``WinchView`` model (``run_winch``)."""

    name: str = "winch"
    table: ColumnTable = _WINCH_COLUMNS


WinchRun = DriveRun  # what ``run_winch`` produced (its meter a ``WinchWork``)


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
    return run_driven(
        system,
        wstate,
        observe=observe,
        view=WinchView,
        meter=WinchWork(),
        remesh=remesh,
        resets=(lambda m, s: reset_at_brake(m, s, dt), unwind),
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
