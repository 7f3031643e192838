"""The closed loop: a plant (flexible crane or rigid pendulum) advanced by control periods.

::

    loop = ClosedLoop.from_scenario("paper-straight", period=0.1)
    meas = loop.reset(seed=0)
    while not loop.done:
        meas = loop.step(controller(loop.t, meas))
    result = loop.result()          # time series + summary metrics

Each period ``[t_k, t_k + T]``: the controller's command (speeds or accelerations) is
handed to the two :class:`~cranedyn.control.drives.SpeedDrive` objects, which plan their
exact laws over the period; then the plant is integrated to ``t_k + T`` (the flexible
crane with ``system.simulation.run`` at the scenario's time step ``dt``, independent of
``T``; the rope mesh and the integrator state carry over, remeshing included); then the
sensors measure. Commands are dicts with any of ``trolley_speed`` [m/s],
``trolley_accel`` [m/s^2], ``hoist_speed`` [m/s] (rate of the free rope length: positive
pays rope out, lowering the hook), ``hoist_accel`` [m/s^2], and on a slewing plant (``plant.slewing``: a scenario with a
slewing law, or ``slewing=True``) ``slew_speed`` [rad/s] / ``slew_accel`` [rad/s^2] (the
slew drive, counter-clockwise seen from above); a 2-tuple is
``(trolley_speed, hoist_speed)``, a 3-tuple ``(trolley_speed, hoist_speed,
slew_speed)``; a missing drive keeps its previous command.

A physics failure ends the run without losing it: when ``plant.advance`` raises (a
:class:`~cranedyn.integrate.system.ConvergenceError`, a plausibility limit
``cranedyn.system.limits.LimitReached`` or any other exception from the physics) or
the plant's state at the end of the period is not finite, ``step`` records the failure
in :attr:`ClosedLoop.failure`, keeps the series up to the last good instant (the start
of the failed period) and raises :class:`PlantFailure` (the original exception chained
as ``__cause__``); ``done`` is then true and a further ``step`` is a RuntimeError until
``reset``. :meth:`ClosedLoop.run` catches it and returns the :class:`LoopResult` up to
the failure with ``status`` / ``message`` set (also in ``summary``).
"""

from __future__ import annotations

import json
import math
import os
import pathlib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from ..integrate.system import ConvergenceError
from ..io.results import strict_json
from ..motion import MotionLaw
from ..motion.paths import Path as PayloadPath
from ..scenario import Scenario, ScenarioError, load_any_scenario
from ..scenario.build import Setup, build
from ..structure.modal import ReducedStructure
from ..system.as_built import AsBuilt
from ..system.crane import CraneModel, CraneWorkspace
from ..system.limits import LimitReached
from ..system.simulation import RemeshEvent, run, static_start
from .crane_limits import scenario_slew_limits
from .drives import (
    HOIST_LIMITS,
    TROLLEY_LIMITS,
    DriveLimits,
    SpeedDrive,
    drives_at_rest,
    slew_drive_at_rest,
)
from .metrics import summarize
from .rigid import RigidPlant, slewing_scenario
from .sensors import Measurements, SensorSuite, angle_and_rate, sway_components
from .slew_summary import slew_summary

__all__ = [
    "ClosedLoop",
    "FlexiblePlant",
    "LoopInfo",
    "LoopResult",
    "PlantFailure",
    "closed_loop_refusals",
    "describe_failure",
    "load_any_scenario",
    "normalize_command",
    "scenario_variant",
]


# ----------------------------------------------------------------------------- scenarios
def scenario_variant(
    scenario: Scenario | str | os.PathLike[str], overrides: Mapping[str, object] | None = None
) -> Scenario:
    """A validated copy of ``scenario`` (a Scenario, built-in name or TOML file) with
    dotted-key overrides, e.g. ``{"structure.model": "rigid", "rope.element_length":
    3.0, "solver.dt": 0.05}`` (:func:`cranedyn.scenario.load_any_scenario`)."""
    return load_any_scenario(scenario, overrides)


# ----------------------------------------------------------------------------- commands
COMMAND_KEYS = (
    "trolley_speed",
    "trolley_accel",
    "hoist_speed",
    "hoist_accel",
    "slew_speed",
    "slew_accel",
)
DRIVES = ("trolley", "hoist", "slew")


def normalize_command(cmd: Mapping[str, float | None] | Sequence[float] | None) -> dict:
    """A command as a dict of :data:`COMMAND_KEYS` (None -> {})."""
    if cmd is None:
        return {}
    if isinstance(cmd, Mapping):
        bad = [k for k in cmd if k not in COMMAND_KEYS]
        if bad:
            raise ValueError(f"unknown command key(s) {bad}; allowed: {', '.join(COMMAND_KEYS)}")
        for drive in DRIVES:
            if (
                f"{drive}_speed" in cmd
                and f"{drive}_accel" in cmd
                and cmd[f"{drive}_speed"] is not None
                and cmd[f"{drive}_accel"] is not None
            ):
                raise ValueError(f"command: give {drive}_speed or {drive}_accel, not both")
        return {k: float(v) for k, v in cmd.items() if v is not None}
    if hasattr(cmd, "__len__") and len(cmd) == 2:
        return {"trolley_speed": float(cmd[0]), "hoist_speed": float(cmd[1])}
    if hasattr(cmd, "__len__") and len(cmd) == 3:
        return {
            "trolley_speed": float(cmd[0]),
            "hoist_speed": float(cmd[1]),
            "slew_speed": float(cmd[2]),
        }
    raise TypeError(
        f"command {cmd!r}: give a dict with keys {COMMAND_KEYS} or (trolley_speed, hoist_speed)"
        " or (trolley_speed, hoist_speed, slew_speed)"
    )


@dataclass(frozen=True)
class LoopInfo:
    """What a controller may know about the crane and the task (handed to ``reset``)."""

    period: float  # [s]
    t_end: float  # [s]
    g: float  # [m/s^2]
    hook_mass: float  # [kg] hook + payload (with [payload]: the hung bodies too)
    rope_mass_per_length: float  # [kg/m]
    track_height: float  # [m]
    trolley_limits: DriveLimits
    hoist_limits: DriveLimits
    trolley_ref: MotionLaw  # x_T(t) of the scenario (the open-loop path)
    hoist_ref: MotionLaw  # L(t)
    path: PayloadPath  # ideal payload path (x, z)(t)
    motion_end: float  # [s] end of the scenario's motion
    x0: float  # [m] initial trolley position
    L0: float  # [m] initial rope length
    # slewing (a plant with ``slewing``; else None / the defaults)
    slew_limits: DriveLimits | None = None  # [rad/s, rad/s^2, rad]
    slew_ref: MotionLaw | None = None  # theta(t) [rad] of the scenario (None: no slewing law)
    theta0: float = 0.0  # [rad] initial slew angle
    # [payload] (a plant with the bodies): the payload centre's drop below the rope's
    # end at rest [m] (payload.rigging_drop; 0 without); hook_mass is then the whole
    # hung mass (hook block + payload + the rope end's point mass) and ``path`` the
    # payload centre's ideal path (the scenario's lowered by this drop)
    payload_drop: float = 0.0

    @property
    def slewing(self) -> bool:
        """True for a plant with the slew drive."""
        return self.slew_limits is not None

    def target(self) -> tuple[float, float]:
        """Payload target (x, z) [m]: the end of the ideal path."""
        t = self.motion_end if math.isfinite(self.motion_end) else self.t_end
        p = self.path(t)
        return float(p[0][0]), float(p[0][1])


# ----------------------------------------------------------------------------- plants
class FlexiblePlant:
    """The ALE-ANCF rope on the reduced crane structure (or a rigid track) with drives."""

    kind = "flexible"
    carries_payload = False  # the [payload] bodies: control.payload_plant.PayloadPlant

    def __init__(
        self,
        setup: Setup,
        trolley_limits: DriveLimits = TROLLEY_LIMITS,
        hoist_limits: DriveLimits = HOIST_LIMITS,
        dt: float | None = None,
        stress: bool = True,
        *,
        slew_limits: DriveLimits | None = None,
        slewing: bool | None = None,
    ):
        self.setup = setup
        self.trolley_limits = trolley_limits
        self.hoist_limits = hoist_limits
        # None: the scenario's crane data ([structure] slew_max_*; control/crane_limits.py)
        self.slew_limits = (
            scenario_slew_limits(setup.scenario) if slew_limits is None else slew_limits
        )
        self.slewing = slewing_scenario(setup) if slewing is None else bool(slewing)
        if self.slewing and "slew_law" not in {f.name for f in fields(setup.parts)}:
            raise NotImplementedError(
                "slewing on the flexible crane needs CraneParts.slew_law (issue 13's "
                "slewing physics), which this build does not have; use model='rigid' "
                "for a slewing closed loop"
            )
        self.dt = float(dt or setup.scenario.solver.dt)
        self.stress_enabled = stress
        self.g = -float(setup.parts.gravity[2])
        # the scenario rule of docs/scenarios.md (rope flow per step <= half the merge
        # length), here for the hoist drive's top speed, which a controller may command
        rule = setup.parts.rule
        l_merge = rule.merge * rule.Ls
        if hoist_limits.v_max * self.dt > 0.5 * l_merge * (1 + 1e-9):
            raise ValueError(
                f"hoist_limits.v_max = {hoist_limits.v_max:g} m/s with dt = {self.dt:g} s moves "
                f"{hoist_limits.v_max * self.dt:g} m of rope per step, more than half the merge "
                f"length rope.merge_factor*rope.element_length = {l_merge:g} m; allowed: "
                f"dt <= {0.5 * l_merge / hoist_limits.v_max:g} s or a longer rope.element_length"
            )

    @property
    def structure(self) -> object:
        return self.setup.parts.structure

    def reset(self) -> None:
        su = self.setup
        self.trolley, self.hoist = drives_at_rest(su.parts, self.trolley_limits, self.hoist_limits)
        self.slew: SpeedDrive | None = None
        self.parts = replace(su.parts, trolley_law=self.trolley, rope_length=self.hoist)
        if self.slewing:
            self.slew = slew_drive_at_rest(su.parts, self.slew_limits)
            self.parts = replace(self.parts, slew_law=self.slew)
        elif getattr(su.parts, "slew_law", None) is not None:
            # slewing=False on a slewing scenario: the crane does not turn (as the rigid plant)
            self.parts = replace(self.parts, slew_law=None)
        self.model: CraneModel | CraneWorkspace = CraneModel(self.parts, su.mesh)
        self.state = static_start(self.model, 0.0, options=su.options)
        self.t = 0.0
        self.remesh_events: list[RemeshEvent] = []
        self.work = {"trolley": 0.0, "hoist": 0.0, "structure_damping": 0.0}
        if self.slewing:
            self.work["slew"] = 0.0
        self.steps = 0
        self._peak_tip: tuple[float, np.ndarray | None] = (0.0, None)  # (|deflection|, eta)

    def advance(self, t1: float) -> None:
        su = self.setup
        r = run(
            self.parts,
            self.model.mesh,
            t1,
            self.dt,
            su.scheme,
            output_every=10**9,
            options=su.options,
            max_halvings=su.scenario.solver.max_step_halvings,
            state=self.state,
        )
        self.model = r.final_model
        self.state = replace(r.final_state, t=float(t1))
        self.t = float(t1)
        self.remesh_events.extend(r.events)
        self.steps += r.stats.steps
        for k in self.work:
            self.work[k] += r.work[-1][k]

    def trolley_point_motion(self) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(r_P [m], v_P [m/s], x_T [m], x_T' [m/s]) at ``t``: the trolley point (the
        rope's top node) and its velocity in the inertial frame (the structure's
        deflection and, on a slewing plant, the turning w e_z x r_P included), the
        trolley's position and speed along the jib."""
        m, s, t = self.model, self.state, self.t
        eta = m.split(s.q)[0]
        etad = m.split(s.v)[0]
        rP, J, dJ, dX, (xT, xd, _xdd) = m.trolley_point(t, eta)
        vP = J @ etad + (dX + dJ @ eta) * xd
        if self.slew is not None:
            # the contract: rP, vP and the rope in the inertial frame
            theta_d = self.slew(t)[1]
            vP = vP + theta_d * np.array([-rP[1], rP[0], 0.0])  # the turning: w e_z x r_P
        return rP, vP, xT, xd

    def truth(self) -> dict:
        m, s, t = self.model, self.state, self.t
        eta, q = m.split(s.q)
        qd = m.split(s.v)[1]
        rP, vP, xT, xd = self.trolley_point_motion()
        nodes, vel = q.reshape(-1, 6), qd.reshape(-1, 6)
        p, pv = nodes[-1, :3], vel[-1, :3]
        th, thd = angle_and_rate(p[0] - rP[0], rP[2] - p[2], pv[0] - vP[0], vP[2] - pv[2])
        grad = nodes[0, 3:6]
        slew: dict[str, float] = {}
        if self.slew is not None:
            theta, theta_d, _ = self.slew(t)
            d = (float(p[0] - rP[0]), float(p[1] - rP[1]), float(p[2] - rP[2]))
            dv = (float(pv[0] - vP[0]), float(pv[1] - vP[1]), float(pv[2] - vP[2]))
            th, thd, tan, tan_d = sway_components(d, dv, theta, theta_d)
            # the rope angle below the sheave in the jib's vertical plane (radial)
            gr = math.cos(theta) * grad[0] + math.sin(theta) * grad[1]
            slew = {
                "rope_angle": math.atan2(gr, -grad[2]),
                "slew_angle": theta,
                "slew_rate": theta_d,
                "sway_tangential": tan,
                "sway_tangential_rate": tan_d,
                "payload_y": float(p[1]),
            }
            # the drive's torque and power from the physics (CraneWorkspace.slew_torque)
            tau = float(m.slew_torque(t, s.q, s.v, s.lam, s.qdd))
            slew.update(slew_torque=tau, slew_power=tau * theta_d)
        L, Ld, _ = self.hoist(t)
        tip = 0.0
        st = self.structure
        if isinstance(st, (ReducedStructure, AsBuilt)) and st.n:
            tip = float(st.node_displacement("jib_tip", eta)[2])
            if abs(tip) >= self._peak_tip[0]:
                self._peak_tip = (abs(tip), eta.copy())
        return {
            "t": t,
            "trolley_position": xT,
            "trolley_speed": xd,
            "rope_length": L,
            "rope_speed": Ld,
            "rope_angle": math.atan2(grad[0], -grad[2]),
            "sway_angle": th,
            "sway_rate": thd,
            "payload_x": float(p[0]),
            "payload_z": float(p[2]),
            "tension": float(np.linalg.norm(s.lam)),
            "tip_deflection": tip,
            "n_elements": m.mesh.n_elements,
            **slew,
        }

    def peak_stress(self) -> dict:
        """Peak von Mises stress [Pa] at the state of peak jib-tip deflection and at the end
        (NaN on a rigid track)."""
        st = self.structure
        if not (self.stress_enabled and isinstance(st, (ReducedStructure, AsBuilt)) and st.n):
            return {"peak_stress": math.nan, "final_stress": math.nan}
        eta_end = self.model.split(self.state.q)[0]
        eta_pk = self._peak_tip[1] if self._peak_tip[1] is not None else eta_end
        s_pk = st.stresses(eta_pk).peak()[0]
        s_end = st.stresses(eta_end).peak()[0]
        return {"peak_stress": max(s_pk, s_end), "final_stress": s_end}

    def extras(self) -> dict:
        ev = self.remesh_events
        slew = {"work_slew": self.work["slew"]} if "slew" in self.work else {}
        return {
            **slew,
            "work_trolley": self.work["trolley"],
            "work_hoist": self.work["hoist"],
            "structure_damping_loss": self.work["structure_damping"],
            "integrator_steps": self.steps,
            "remesh_events": len(ev),
            "max_remesh_energy_jump": max((abs(e.energy_jump) for e in ev), default=0.0),
        }


# ----------------------------------------------------------------------------- failures
def _one_line(text: str, limit: int = 500) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def describe_failure(err: BaseException, t: float) -> dict:
    """What ended a run, from the exception raised while advancing the plant from the
    last good instant t [s]:

    * ``reason``: ``"plausibility-limit"`` (a ``LimitReached``, or any exception that
      carries a string ``status``, e.g. a fake one in a test before that class exists)
      or ``"physics-failure"`` (anything else);
    * ``status``: the limit's status (``"rope-overloaded"``, ``"hook-on-ground"``, ...),
      ``"solver-failure"`` for a ConvergenceError (Newton did not converge even with the
      step halvings), ``"non-finite-state"`` (see :class:`NonFiniteState`) or
      ``"physics-error"`` for any other exception;
    * ``message``: one line for a human (exception type and text); ``error``: the
      exception's type name; ``t`` [s]: the last good instant; ``t_failed`` [s]: the
      time the physics reports (the limit's or Newton's time), else NaN.
    """
    status = getattr(err, "status", None)
    if isinstance(err, LimitReached) or isinstance(status, str):
        reason, status = "plausibility-limit", str(status)
    elif isinstance(err, ConvergenceError):
        reason, status = "physics-failure", "solver-failure"
    elif isinstance(err, NonFiniteState):
        reason, status = "physics-failure", "non-finite-state"
    else:
        reason, status = "physics-failure", "physics-error"
    msg = getattr(err, "message", None) if isinstance(getattr(err, "message", None), str) else None
    t_raw: Any = getattr(err, "t", None)
    try:
        t_failed = float(t_raw)
    except (TypeError, ValueError):
        t_failed = math.nan
    return {
        "reason": reason,
        "status": status,
        "error": type(err).__name__,
        "message": _one_line(f"{type(err).__name__}: {msg or err}"),
        "t": float(t),
        "t_failed": t_failed,
    }


class NonFiniteState(ArithmeticError):
    """The plant's state at the end of a control period has non-finite values."""


class PlantFailure(RuntimeError):
    """The plant could not be advanced over a control period (see
    :func:`describe_failure` for the fields, all also attributes: ``reason``,
    ``status``, ``message``, ``error``, ``t`` [s], ``t_failed`` [s]). The exception
    from the physics is chained as ``__cause__``."""

    def __init__(self, failure: dict):
        super().__init__(
            f"{failure['status']} after t = {failure['t']:.6g} s: {failure['message']}"
        )
        self.failure = dict(failure)
        for k, v in failure.items():
            setattr(self, k, v)


# ----------------------------------------------------------------------------- loop
@dataclass
class LoopResult:
    """Time series at the control instants (arrays by key) plus the summary metrics."""

    series: dict
    commands: list
    events: list
    info: LoopInfo
    plant: str
    summary: dict = field(default_factory=dict)
    name: str = ""
    status: str = "completed"  # or the failure's status (see describe_failure)
    failure: dict | None = None  # describe_failure(...) when the run ended early

    def __getitem__(self, key):
        return self.series[key]

    def write(self, out_dir: str | os.PathLike[str]) -> pathlib.Path:
        """Write ``summary.json`` and ``timeseries.csv`` into out_dir."""
        out = pathlib.Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(
            json.dumps(strict_json(self.summary), indent=2, allow_nan=False) + "\n"
        )
        keys = [k for k in self.series if np.ndim(self.series[k]) == 1]
        data = np.column_stack([self.series[k] for k in keys])
        np.savetxt(
            out / "timeseries.csv",
            data,
            delimiter=",",
            header=",".join(keys),
            comments="",
            fmt="%.10g",
        )
        return out


def closed_loop_refusals(sc: Scenario, payload: bool = False) -> list[str]:
    """The scenario tables the closed loop's plants do not carry (their drives command
    one fall's prescribed length on a point-mass hook), each naming its key: without
    this a [winch], a reeved [hoist], a [trolley_drive] or a [payload] would be ignored
    silently. Empty
    when the loop can run ``sc``. payload: the plant carries the bodies
    (``control.payload_plant.PayloadPlant``, which ``payload_plant.closed_loop`` picks
    for the flexible model), so [payload] is not refused."""
    out = []
    if sc.winch is not None:
        out.append(
            "winch: the closed loop drives the hoist by its own drive model; a [winch] "
            "table is for `cranedyn run` only (docs/winch.md); allowed: no [winch]"
        )
    if sc.hoist is not None and sc.hoist.reeving != "single":
        out.append(
            f"hoist.reeving: {sc.hoist.reeving!r}: the closed loop's plants hang a single "
            "fall (docs/hoisting.md); allowed: 'single'"
        )
    if sc.trolley_drive is not None:
        out.append(
            "trolley_drive: the closed loop drives the trolley by its own drive model; a "
            "[trolley_drive] table is for `cranedyn run` only (docs/trolley.md); allowed: "
            "no [trolley_drive]"
        )
    if sc.payload is not None and not payload:
        out.append(
            "payload: this plant hangs a point-mass hook (the rigid reference pendulum, or "
            "ClosedLoop.from_scenario without plant_type=PayloadPlant); the hook block and "
            "payload bodies run on the flexible plant: model 'flexible' in the Gymnasium "
            "environment, `cranedyn compare --models flexible`, campaigns' run.plants = "
            "['flexible'], `cranedyn fmu export --model flexible`, "
            "control.payload_plant.closed_loop / payload_closed_loop (docs/control.md, "
            "'Hook block and payload'); allowed: no [payload], or model 'flexible'"
        )
    return out


class ClosedLoop:
    """Advance a plant by control periods while a controller sets the drives' commands."""

    def __init__(
        self,
        plant: FlexiblePlant | RigidPlant,
        period: float = 0.1,
        sensors: SensorSuite | Iterable[Any] | None = None,
        t_end: float | None = None,
        seed: int | None = None,
        keep_history: bool = True,
    ):
        if not (period > 0 and math.isfinite(period)):
            raise ValueError(f"control period = {period!r}: must be > 0 [s]")
        self.plant = plant
        self.period = float(period)
        self.sensors = sensors if isinstance(sensors, SensorSuite) else SensorSuite(sensors)
        sc = plant.setup.scenario
        self.t_end = float(t_end if t_end is not None else sc.scenario.t_end)
        self.seed = seed
        # False: keep only the current instant (truth, measurements, command) and the
        # drives' laws from the last period on, so a loop stepped without end (an FMU,
        # an RL environment) has bounded memory; ``result``/``run`` then need the series
        # and refuse. The numbers of each step are the same either way.
        self.keep_history = bool(keep_history)
        su = plant.setup
        tl, rl = su.parts.trolley_law, su.parts.rope_length
        motion_end = max(getattr(tl, "t_end", math.inf), getattr(rl, "t_end", math.inf))
        # a plant with the [payload] bodies (PayloadPlant) hangs more than the rope end's
        # point mass and tracks the payload's centre on the path lowered by the rigging
        self.info = LoopInfo(
            self.period,
            self.t_end,
            plant.g,
            float(getattr(plant, "hung_mass", su.parts.hook_mass)),
            su.parts.section.rhoA,
            su.track_height,
            plant.trolley_limits,
            plant.hoist_limits,
            tl,
            rl,
            getattr(plant, "ideal_path", su.path),
            motion_end,
            float(tl(0.0)[0]),
            float(rl(0.0)[0]),
            payload_drop=float(getattr(plant, "payload_drop", 0.0)),
        )
        if getattr(plant, "slewing", False):
            sl = getattr(su.parts, "slew_law", None)
            self.info = replace(
                self.info,
                slew_limits=plant.slew_limits,
                slew_ref=sl,
                theta0=float(sl(0.0)[0]) if sl is not None else 0.0,
                motion_end=max(motion_end, getattr(sl, "t_end", math.inf))
                if sl is not None
                else motion_end,
            )
        self.drives = ("trolley", "hoist") + (("slew",) if self.info.slewing else ())
        self._k: int | None = None
        self.failure: dict | None = None  # describe_failure(...) once the plant failed

    @classmethod
    def from_scenario(
        cls,
        scenario: Scenario | str | os.PathLike[str] = "paper-straight",
        period: float = 0.1,
        model: str = "flexible",
        overrides: Mapping[str, object] | None = None,
        sensors: SensorSuite | Iterable[Any] | None = None,
        trolley_limits: DriveLimits = TROLLEY_LIMITS,
        hoist_limits: DriveLimits = HOIST_LIMITS,
        t_end: float | None = None,
        seed: int | None = None,
        dt: float | None = None,
        use_cache: bool = True,
        stress: bool = True,
        slew_limits: DriveLimits | None = None,
        slewing: bool | None = None,
        wind: Mapping[str, object] | None = None,
        wind_seed: int | None = None,
        keep_history: bool = True,
        plant_type: type[FlexiblePlant] | None = None,
    ) -> ClosedLoop:
        """Build the loop on a scenario (object, built-in name or TOML path).

        model: 'flexible' (the ALE-ANCF crane of the scenario) or 'rigid' (the rigid
        reference pendulum, same geometry); overrides: dotted keys for
        :func:`scenario_variant`; dt: integrator step (default: the scenario's);
        slewing: give the plant the slew drive (None: when the scenario has a slewing
        law), with ``slew_limits`` (None: the scenario's crane data, [structure]
        slew_max_speed / slew_max_accel / slew_max_jerk: ``crane_limits``).
        wind: keys of the scenario's [wind] table (docs/wind.md), e.g. {"speed": 12.0,
        "turbulence": 0.1}; wind_seed: its turbulence seed (an RL user's randomisation).
        Drag acts on the flexible plant only (the rigid pendulum has no air).
        keep_history: False keeps only the current instant (bounded memory; see
        ``ClosedLoop.__init__``): ``step``, ``truth`` and ``t`` work, ``result`` does not.
        plant_type: the flexible plant's class (None: ``FlexiblePlant``); one that
        ``carries_payload`` (``control.payload_plant.PayloadPlant``, through
        ``payload_closed_loop``) runs a [payload] scenario's bodies, else [payload] is
        refused, as the rigid plant always does.
        """
        # [wind] settings and seed as dotted overrides (issue 16, logged in CONTRACT.md)
        extra = {f"wind.{k}": v for k, v in (wind or {}).items()}
        if wind_seed is not None:
            extra["wind.seed"] = int(wind_seed)
        if extra:
            overrides = {**(overrides or {}), **extra}
        sc = scenario_variant(scenario, overrides)
        flexible = FlexiblePlant if plant_type is None else plant_type
        carries = model == "flexible" and bool(getattr(flexible, "carries_payload", False))
        refused = closed_loop_refusals(sc, payload=carries)
        if refused:
            raise ScenarioError(refused, f"{sc.scenario.name!r} (closed loop)")
        setup = build(sc, use_cache=use_cache)
        plant: FlexiblePlant | RigidPlant
        if model == "flexible":
            plant = flexible(
                setup,
                trolley_limits,
                hoist_limits,
                dt,
                stress,
                slew_limits=slew_limits,
                slewing=slewing,
            )
        elif model == "rigid":
            plant = RigidPlant(
                setup, trolley_limits, hoist_limits, slew_limits=slew_limits, slewing=slewing
            )
        else:
            raise ValueError(f"model = {model!r}: 'flexible' or 'rigid'")
        return cls(plant, period, sensors, t_end, seed, keep_history=keep_history)

    # ------------------------------------------------------------------ stepping
    @property
    def t(self) -> float:
        """[s] the current instant (after a failure: the last good instant)."""
        if self.failure is not None:
            return self.failure["t"]
        return self.plant.t

    @property
    def done(self) -> bool:
        """True once t_end is reached or the plant failed (see :attr:`failure`)."""
        if self._k is None:
            return False
        return self.failure is not None or self.t >= self.t_end - 1e-9 * self.period

    @property
    def k(self) -> int | None:
        """The number of control periods done (None before ``reset``)."""
        return self._k

    def set_t_end(self, t_end: float) -> None:
        """Change the simulated time [s] (before ``reset``/``run``)."""
        if not (t_end > 0 and math.isfinite(t_end)):
            raise ValueError(f"t_end = {t_end!r}: must be > 0 [s]")
        self.t_end = float(t_end)
        self.info = replace(self.info, t_end=self.t_end)

    def settle_t_end(self, periods: float = 3.0) -> float:
        """A t_end that leaves every baseline time to finish: the later of the
        scenario's t_end and the motion end plus ``periods`` sway periods at the
        longest rope length of the reference (a ZVD shaper alone adds one period)."""
        info = self.info
        me = info.motion_end if math.isfinite(info.motion_end) else self.t_end
        ts = np.linspace(0.0, me, 201)
        L_max = max(float(info.hoist_ref(float(x))[0]) for x in ts)
        return max(self.t_end, me + periods * 2 * math.pi * math.sqrt(L_max / info.g))

    def reset(self, seed: int | None = None) -> Measurements:
        """Static start at t = 0; returns the first measurements."""
        self.plant.reset()
        self.sensors.reset(self.period, self.seed if seed is None else seed)
        self._k = 0
        self.failure = None
        self._cmd = {d: ("speed", 0.0) for d in self.drives}
        self._truth = []
        self._meas = []
        self._commands: list[dict] = []
        truth = self.plant.truth()
        self.sensors.check(truth)
        meas = self.sensors.measure(truth)
        self._truth.append(truth)
        self._meas.append(meas)
        return meas

    def step(
        self,
        command: Mapping[str, float | None] | Sequence[float] | None,
        until: float | None = None,
    ) -> Measurements:
        """Hold ``command`` over one control period; returns the measurements at its end.

        until: the end of this period [s] (default: the next multiple of ``period``);
        a co-simulation master (``cranedyn.fmu``) steps by its own communication steps.
        Sensor delays still count in whole steps then.

        Raises :class:`PlantFailure` when the physics fails over the period (the run
        up to the last good instant is kept; see the module docstring)."""
        if self._k is None:
            raise RuntimeError("call reset() before step()")
        if self.failure is not None:
            raise RuntimeError(
                f"the run ended at t = {self.failure['t']:.6g} s "
                f"({self.failure['status']}): call reset() before step()"
            )
        cmd = normalize_command(command)
        bad = [k for k, v in cmd.items() if not math.isfinite(v)]
        if bad:  # the caller's error, not the physics': a clear error, the run goes on
            raise ValueError(
                f"command {', '.join(f'{k} = {cmd[k]!r}' for k in bad)}: "
                "must be finite [m/s or m/s^2; slew: rad/s or rad/s^2]"
            )
        if "slew" not in self.drives and ("slew_speed" in cmd or "slew_accel" in cmd):
            raise ValueError(
                "command slew_speed / slew_accel: this plant does not slew (a scenario "
                "with a slewing law, or ClosedLoop.from_scenario(..., slewing=True))"
            )
        for drive in self.drives:
            if f"{drive}_accel" in cmd:
                self._cmd[drive] = ("accel", cmd[f"{drive}_accel"])
            elif f"{drive}_speed" in cmd:
                self._cmd[drive] = ("speed", cmd[f"{drive}_speed"])
        t0 = self.plant.t
        t1 = (self._k + 1) * self.period if until is None else float(until)
        if not (t1 > t0 and math.isfinite(t1)):  # the caller's error: the run goes on
            raise ValueError(f"until = {until!r}: must be finite and > t = {t0!r} [s]")
        command_rec = {"t": t0, **{f"{k}_{m}": v for k, (m, v) in self._cmd.items()}}
        try:
            # the drives' planning is part of the plant's law over the period: a failure
            # there (a root search at a position limit) ends the run like the physics'
            for drive in self.drives:
                mode, value = self._cmd[drive]
                d = getattr(self.plant, drive)
                d.command(t0, t1, **({"accel": value} if mode == "accel" else {"speed": value}))
            self.plant.advance(t1)
            truth = self.plant.truth()
            bad = [
                k
                for k, v in truth.items()
                if isinstance(v, (float, np.floating)) and not math.isfinite(v)
            ]
            if bad:
                raise NonFiniteState(f"non-finite {', '.join(bad)} at t = {t1:.6g} s")
        except Exception as err:  # the physics, whatever it raised: end the run, keep it
            # the last good instant is t0 (the plant keeps its state there on a raise;
            # a non-finite state is not recorded)
            self.failure = dict(describe_failure(err, t0), command=command_rec)
            raise PlantFailure(self.failure) from err
        self._commands.append(command_rec)
        self._k += 1
        meas = self.sensors.measure(truth)
        self._truth.append(truth)
        self._meas.append(meas)
        if not self.keep_history:
            self._forget(t0)
        return meas

    def _forget(self, t0: float) -> None:
        """Keep the current instant only; the drives keep their laws from t0 (the start
        of the period just done) on, the flexible plant its last remesh event."""
        del self._truth[:-1], self._meas[:-1], self._commands[:-1]
        for drive in self.drives:
            getattr(self.plant, drive).forget_before(t0)
        events = getattr(self.plant, "remesh_events", None)
        if events:
            del events[:-1]

    @property
    def truth(self) -> dict:
        """The true values at the current instant."""
        return self._truth[-1]

    @property
    def limit_events(self) -> list:
        return [
            (t, f"{d.name}:{kind}", x)
            for d in (getattr(self.plant, name) for name in self.drives)
            for (t, kind, x) in d.events
        ]

    def run(
        self,
        controller: Callable[..., Any],
        seed: int | None = None,
        on_period: Callable[..., object] | None = None,
    ) -> LoopResult:
        """Reset, then run ``controller(t, measurements) -> command`` to t_end, or until
        the physics fails: then the result holds the series up to the last good instant
        and ``status`` / ``failure`` say what happened (never raises for the physics)."""
        self._need_history("run")
        if hasattr(controller, "reset"):
            controller.reset(self.info)
        meas = self.reset(seed)
        while not self.done:
            cmd = controller(self.t, meas)
            try:
                meas = self.step(cmd)
            except PlantFailure:
                break  # recorded in self.failure; the result is marked with it
            if on_period is not None:
                on_period(self, meas)
        name = (
            getattr(controller, "name", None)
            or getattr(controller, "__name__", None)
            or type(controller).__name__
        )
        return self.result(name=str(name))

    def _need_history(self, what: str) -> None:
        if not self.keep_history:
            raise RuntimeError(
                f"ClosedLoop.{what}: this loop keeps no series (keep_history=False); "
                "build it with keep_history=True for a result"
            )

    def result(self, name: str = "") -> LoopResult:
        self._need_history("result")
        keys = list(self._truth[0])
        series = {k: np.array([tr[k] for tr in self._truth]) for k in keys}
        for k in self._meas[0]:
            series[f"meas_{k}"] = np.array([m[k] for m in self._meas])
        res = LoopResult(
            series,
            list(self._commands),
            self.limit_events,
            self.info,
            self.plant.kind,
            name=name,
            status="completed" if self.failure is None else self.failure["status"],
            failure=None if self.failure is None else dict(self.failure),
        )
        res.summary = summarize(res, self.plant)
        if self.info.slewing:
            res.summary.update(slew_summary(res, self.plant))
        return res
