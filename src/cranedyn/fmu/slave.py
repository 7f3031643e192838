"""The crane behind the FMI co-simulation interface: a :class:`ClosedLoop` stepped by
the master's communication steps.

``CraneCore`` does the work of the pythonfmu slave class that ``entry.py`` defines (the
class pythonfmu's binary loads must be written ``class X(Fmi2Slave):`` in the script
itself, so the script stays a thin shell and everything testable lives here).

Life cycle (FMI 2.0 co-simulation, as pythonfmu forwards it):

* instantiate (and fmi2Reset, which pythonfmu implements as a new Python instance):
  read ``resources/cranedyn_fmu.json`` (the model kind and every parameter's default)
  and register the variables of ``variables.py``; nothing is built yet.
* parameters may be set until fmi2ExitInitializationMode; there the scenario of
  ``resources/scenario.toml`` is loaded with the parameters as overrides (the motion
  replaced by the crane at rest at ``trolley_initial_position`` /
  ``rope_initial_length``) and :meth:`ClosedLoop.reset` makes the static start.
* fmi2DoStep(t, h): the inputs (zero-order hold over the step, as ClosedLoop holds a
  command over its period) go through the same SpeedDrive models as ClosedLoop, then
  ``ClosedLoop.step(command, until=t + h)``: the flexible model integrates with its
  own ``internal_step`` and ends with one shorter step when h is not a multiple of it
  (``integrate.dynamics.simulate``); the rigid model integrates to t + h exactly.

Errors never leave a Python exception in the host's lap mid-simulation. pythonfmu 0.7
turns ``do_step`` returning False into **fmi2Discard** and any Python exception into
fmi2Fatal; it has no path to fmi2Error. So ``do_step`` logs the reason with status
``Fmi2Status.error`` (category ``logStatusError``: the host's logger receives it) and
returns False, which the host sees as fmi2Discard with fmi2LastSuccessfulTime = t
(nothing of the step was done):

* an input out of range (not finite, a speed beyond ±v_max, an acceleration beyond
  ±a_max) or a step that does not start where the FMU is: nothing happens, the
  master may correct it and call fmi2DoStep again from the same t;
* a solver failure, a plausibility limit or a non-finite state
  (:class:`PlantFailure`): the crane stays at the last good instant and every later
  fmi2DoStep is refused with the same message, until fmi2Reset.

Bad parameters (out of range, a payload over the load chart, a trolley off the jib)
fail fmi2ExitInitializationMode with a message naming the parameter: an exception
there is fmi2Fatal in pythonfmu; the instance must be freed or reset.
"""

from __future__ import annotations

import json
import math
import pathlib
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from ..control.crane_limits import scenario_slew_limits
from ..control.drives import HOIST_LIMITS, SLEW_LIMITS, TROLLEY_LIMITS, DriveLimits
from ..control.loop import ClosedLoop, FlexiblePlant, PlantFailure
from ..control.payload_plant import closed_loop
from .variables import INPUTS, OUTPUTS, PARAMETERS, Parameter, select

__all__ = [
    "CONFIG_FILE",
    "SCENARIO_FILE",
    "CraneCore",
    "FMUInputError",
    "fmu_features",
    "rigid_drive_power",
]

_LIMITS = {"trolley": TROLLEY_LIMITS, "hoist": HOIST_LIMITS, "slew": SLEW_LIMITS}

CONFIG_FILE = "cranedyn_fmu.json"
SCENARIO_FILE = "scenario.toml"


class FMUInputError(ValueError):
    """An input or a call the master got wrong; the crane's state is untouched."""


def rigid_drive_power(truth: dict[str, float]) -> tuple[float, float]:
    """(P_trolley, P_hoist) [W] of the rigid pendulum from its true values.

    The massless rope pulls the trolley towards the payload with T (sin th, -cos th),
    th the sway angle; the drive holds the trolley on its law against it, so it puts
    P_trolley = -T sin(th) x_T' into the pendulum. Paying rope out at L' under the
    tension T, the load does work on the hoist: P_hoist = -T L'. (The flexible model's
    powers come from ``CraneWorkspace.drive_power``, the same energy balance with the
    rope's elasticity and mass.)

    Slewing, the pull along the jib is T n_r, n_r = d_r / L the radial part of the unit
    chord (d_r = cos(theta) x_P + sin(theta) y_P - x_T, the chord's length is L): the
    same formula with n_r for sin(th), which equals it only without tangential sway.
    (The slew drive's power is the plant's ``slew_power``.)"""
    T = truth["tension"]
    if "slew_angle" in truth:
        c, s = math.cos(truth["slew_angle"]), math.sin(truth["slew_angle"])
        d_r = c * truth["payload_x"] + s * truth["payload_y"] - truth["trolley_position"]
        n_r = d_r / truth["rope_length"]
    else:
        n_r = math.sin(truth["sway_angle"])
    return -T * n_r * truth["trolley_speed"], -T * truth["rope_speed"]


def fmu_features(scenario: Any) -> tuple[str, ...]:
    """The optional parts of the interface (``variables.SCOPES``) of a validated
    Scenario's FMU: "slew" when it has a slewing law, "wind" when it has [wind],
    "payload" when it has [payload] (the flexible model's bodies; the rigid
    pendulum's FMU is refused at export)."""
    from ..scenario.build import slew_law

    out: list[str] = []
    if slew_law(scenario) is not None:
        out.append("slew")
    if getattr(scenario, "wind", None) is not None:
        out.append("wind")
    if getattr(scenario, "payload", None) is not None:
        out.append("payload")
    return tuple(out)


def export_defaults(scenario: Any) -> dict[str, float | bool | int]:
    """Every parameter's default for a validated Scenario: its payload, damping, step,
    the position and rope length (and slew angle) at t = 0 of its motion, its wind,
    and the loop's drive limits (the slew drive's from the scenario's crane data,
    ``structure.slew_max_*``)."""
    from ..scenario.build import motion_laws, slew_law

    limits = {**_LIMITS, "slew": scenario_slew_limits(scenario)}  # the crane's slew data
    trolley, hoist = motion_laws(scenario)
    slew = slew_law(scenario)
    starts = {"trolley": trolley, "hoist": hoist, "slew": slew}
    out: dict[str, float | bool | int] = {}
    for p in select(PARAMETERS, fmu_features(scenario)):
        kind, _, where = p.target.partition(":")
        if kind == "scenario":
            node: Any = scenario
            for part in where.split("."):
                node = getattr(node, part)
            out[p.name] = int(node) if p.kind == "Integer" else float(node)
        elif kind == "limit":
            drive, field = where.split(".")
            out[p.name] = float(getattr(limits[drive], field))
        elif kind == "start":
            law = starts[where]
            out[p.name] = float(law(0.0)[0]) if law is not None else 0.0
        elif kind == "loop":
            out[p.name] = float(scenario.solver.dt)
        elif kind == "mode":
            out[p.name] = False
    return out


def _check_parameter(p: Parameter, value: float) -> str | None:
    """The problem with a parameter's value, or None."""
    if p.kind == "Boolean":
        return None
    if not math.isfinite(value):
        return f"{p.name} = {value!r}: must be finite [{p.unit}]"
    lo = p.low is not None and (value <= p.low if p.low_open else value < p.low)
    hi = p.high is not None and value > p.high
    if lo or hi:
        rng = []
        if p.low is not None:
            rng.append(f"{'>' if p.low_open else '>='} {p.low:g}")
        if p.high is not None:
            rng.append(f"<= {p.high:g}")
        return f"{p.name} = {value!r}: allowed {' and '.join(rng)} [{p.unit}]"
    return None


class CraneCore:
    """The FMU's state and behaviour; ``slave`` is the pythonfmu ``Fmi2Slave`` it
    registers its variables on and logs through. ``resources``: the FMU's resources
    folder (``cranedyn_fmu.json`` and ``scenario.toml``)."""

    def __init__(self, slave: Any, resources: str | pathlib.Path) -> None:
        self.slave = slave
        self.resources = pathlib.Path(resources)
        cfg = json.loads((self.resources / CONFIG_FILE).read_text())
        self.model: str = cfg["model"]
        # the interface of this FMU (an FMU exported before slewing/wind: no features)
        self.features: tuple[str, ...] = tuple(cfg.get("features", ()))
        self.input_rows = select(INPUTS, self.features)
        self.output_rows = select(OUTPUTS, self.features)
        self.param_rows = select(PARAMETERS, self.features)
        self.drives = ("trolley", "hoist") + (("slew",) if "slew" in self.features else ())
        self.params: dict[str, Any] = dict(cfg["defaults"])
        self.inputs: dict[str, float] = {i.name: 0.0 for i in self.input_rows}
        self.start_time = 0.0
        self.loop: ClosedLoop | None = None
        self.initialized = False
        self.failure: str | None = None  # the message of a failure that ended the run
        self._out_cache: tuple[int, dict[str, float]] | None = None
        self._register()

    # ------------------------------------------------------------------ variables
    def _register(self) -> None:
        from pythonfmu.enums import Fmi2Causality, Fmi2Initial, Fmi2Variability
        from pythonfmu.variables import Boolean, Integer

        from .xml import UnitReal

        s = self.slave
        for p in self.param_rows:
            cls = {"Boolean": Boolean, "Integer": Integer}.get(p.kind, UnitReal)
            extra = {"unit": p.unit} if p.kind == "Real" else {}
            s.register_variable(
                cls(
                    p.name,
                    causality=Fmi2Causality.parameter,
                    variability=Fmi2Variability.fixed,
                    initial=Fmi2Initial.exact,
                    description=p.description,
                    getter=self._param_getter(p.name),
                    setter=self._param_setter(p.name),
                    **extra,
                )
            )
        for i in self.input_rows:
            s.register_variable(
                UnitReal(
                    i.name,
                    causality=Fmi2Causality.input,
                    variability=Fmi2Variability.continuous,
                    description=i.description,
                    unit=i.unit,
                    getter=self._input_getter(i.name),
                    setter=self._input_setter(i.name),
                )
            )
        for o in self.output_rows:
            cls = Integer if o.kind == "Integer" else UnitReal
            extra = {} if o.kind == "Integer" else {"unit": o.unit}
            s.register_variable(
                cls(
                    o.name,
                    causality=Fmi2Causality.output,
                    variability=(
                        Fmi2Variability.discrete
                        if o.kind == "Integer"
                        else Fmi2Variability.continuous
                    ),
                    initial=Fmi2Initial.calculated,
                    description=o.description,
                    getter=self._output_getter(o.key),
                    **extra,
                )
            )

    def _param_getter(self, name: str) -> Callable[[], Any]:
        return lambda: self.params[name]

    def _param_setter(self, name: str) -> Callable[[Any], None]:
        def setter(value: Any) -> None:
            if self.initialized:
                raise RuntimeError(
                    f"parameter {name}: fixed, it can only be set before "
                    "fmi2ExitInitializationMode (fmi2Reset to start over)"
                )
            self.params[name] = value
            self.loop = None  # built again with the new value

        return setter

    def _input_getter(self, name: str) -> Callable[[], float]:
        return lambda: self.inputs[name]

    def _input_setter(self, name: str) -> Callable[[float], None]:
        def setter(value: float) -> None:
            self.inputs[name] = float(value)  # checked at fmi2DoStep

        return setter

    def _output_getter(self, key: str) -> Callable[[], float]:
        if key == "von_mises_peak":  # ~0.1 s on the T8063: only when the host asks
            return self.von_mises_peak
        return lambda: self.outputs()[key]

    # ------------------------------------------------------------------ set-up
    def overrides(self) -> dict[str, object]:
        """The scenario overrides of the parameters in force (ValueError naming the
        parameter for a value out of its range)."""
        problems = [m for p in self.param_rows if (m := _check_parameter(p, self.params[p.name]))]
        if problems:
            raise ValueError("; ".join(problems))
        ov: dict[str, object] = {}
        start = {}
        for p in self.param_rows:
            kind, _, where = p.target.partition(":")
            if kind == "scenario":
                value = self.params[p.name]
                ov[where] = int(value) if p.kind == "Integer" else float(value)
            elif kind == "start":
                start[where] = float(self.params[p.name])
        # the crane at rest at the chosen start: constant laws replace the scenario's
        # motion (the drives start from the laws' t = 0 values)
        # (a slewing scenario, its 3D path too: turned to slew_initial_angle, at rest)
        ov["motion"] = {
            drive: {"type": "constant", "value": value} for drive, value in start.items()
        }
        ov["trolley.initial_position"] = start["trolley"]
        return ov

    def limits(self, drive: str) -> DriveLimits:
        """The DriveLimits of 'trolley', 'hoist' or 'slew' from the parameters in force
        (the fields without a parameter: the loop's default limits of that drive)."""
        kw = {
            p.target.split(".")[1]: float(self.params[p.name])
            for p in self.param_rows
            if p.target.startswith(f"limit:{drive}.")
        }
        try:
            return replace(_LIMITS[drive], **kw)
        except ValueError as err:
            names = ", ".join(
                f"{p.name} = {self.params[p.name]:g}"
                for p in self.param_rows
                if p.target.startswith(f"limit:{drive}.")
            )
            raise ValueError(f"{drive} drive limits ({names}): {err}") from None

    def build(self) -> ClosedLoop:
        """The ClosedLoop of the parameters in force, reset to its static start."""
        from ..scenario import ScenarioError, load_scenario

        scenario = load_scenario(self.resources / SCENARIO_FILE)
        ov = self.overrides()
        try:
            # with [payload] the flexible plant carries the bodies (PayloadPlant)
            loop = closed_loop(
                scenario,
                period=float(self.params["internal_step"]),
                model=self.model,
                overrides=ov,
                trolley_limits=self.limits("trolley"),
                hoist_limits=self.limits("hoist"),
                dt=float(self.params["internal_step"]),
                keep_history=False,  # bounded memory over any number of steps
                slew_limits=self.limits("slew"),  # SLEW_LIMITS when not slewing
            )
        except ScenarioError as err:
            raise ValueError(
                "the parameters make an invalid scenario (payload_mass is hook.payload_mass, "
                "trolley_initial_position motion.trolley.value, rope_initial_length "
                "motion.hoist.value, structure_damping_ratio structure.damping_ratio, "
                "slew_initial_angle motion.slew.value, wind_* wind.*): "
                + " ".join(str(err).split())
            ) from None
        loop.reset()
        return loop

    def _ensure_loop(self) -> ClosedLoop:
        if self.loop is None:
            self.loop = self.build()
            self._out_cache = None
        return self.loop

    def setup_experiment(self, start_time: float) -> None:
        self.start_time = float(start_time)

    def exit_initialization_mode(self) -> None:
        try:
            self._ensure_loop()
        except Exception as err:
            msg = f"cranedyn FMU: initialization failed: {' '.join(str(err).split())}"
            self.log_error(msg)
            raise RuntimeError(msg) from None
        self.initialized = True

    # ------------------------------------------------------------------ stepping
    def log_error(self, msg: str) -> None:
        from pythonfmu.enums import Fmi2Status

        self.slave.log(msg, Fmi2Status.error, "logStatusError")

    def command(self) -> dict[str, float]:
        """The ClosedLoop command of the inputs in force (FMUInputError if out of range)."""
        lim = {d: self.limits(d) for d in self.drives}
        cmd: dict[str, float] = {}
        problems = []
        for i in self.input_rows:
            accel_mode = bool(self.params[f"{i.drive}_accel_mode"])
            if (i.mode == "accel") != accel_mode:
                continue
            v = self.inputs[i.name]
            bound = lim[i.drive].a_max if i.mode == "accel" else lim[i.drive].v_max
            bname = f"{i.drive}_{'a' if i.mode == 'accel' else 'v'}_max"
            if not (math.isfinite(v) and abs(v) <= bound * (1 + 1e-12)):
                problems.append(
                    f"input {i.name} = {v!r}: allowed |value| <= {bname} = {bound:g} [{i.unit}]"
                )
            cmd[i.command] = v
        if problems:
            raise FMUInputError("; ".join(problems))
        return cmd

    def do_step(self, current_time: float, step_size: float) -> bool:
        """Advance over [current_time, current_time + step_size]; False (with an error
        logged) when it could not: see the module docstring."""
        try:
            if self.failure is not None:
                raise FMUInputError(f"{self.failure}; fmi2Reset to start again")
            loop = self._ensure_loop()
            t = loop.t + self.start_time
            if not (math.isfinite(step_size) and step_size > 0):
                raise FMUInputError(f"communication step {step_size!r}: must be > 0 [s]")
            if abs(current_time - t) > 1e-9 * max(1.0, abs(t)):
                raise FMUInputError(
                    f"fmi2DoStep from t = {current_time!r} s but the crane is at t = {t!r} s "
                    "(steps must follow each other; this FMU cannot roll back)"
                )
            cmd = self.command()
            loop.step(cmd, until=current_time + step_size - self.start_time)
        except FMUInputError as err:
            self.log_error(f"cranedyn FMU: {err}")
            return False
        except PlantFailure as err:
            f = err.failure
            self.failure = (
                f"the crane failed over the step from t = {f['t'] + self.start_time:.6g} s: "
                f"{f['status']}: {f['message']}"
            )
            self.log_error(f"cranedyn FMU: {self.failure}")
            return False
        except Exception as err:  # anything else: reported, never raised into the host
            self.failure = f"internal error {type(err).__name__}: {' '.join(str(err).split())}"
            self.log_error(f"cranedyn FMU: {self.failure}")
            return False
        return True

    # ------------------------------------------------------------------ outputs
    def outputs(self) -> dict[str, float]:
        """The outputs at the current instant (the ClosedLoop's true values and the drive
        powers; computed once per instant), without ``von_mises_peak``."""
        loop = self._ensure_loop()
        k = loop.k or 0
        if self._out_cache is not None and self._out_cache[0] == k:
            return self._out_cache[1]
        truth = dict(loop.truth)
        plant = loop.plant
        if not isinstance(plant, FlexiblePlant):
            pt, ph = rigid_drive_power(truth)
        else:
            m, s = plant.model, plant.state
            p = m.drive_power(s.t, s.q, s.v, s.lam, s.qdd)
            pt, ph = p["trolley"], p["hoist"]
        truth.update(trolley_power=pt, hoist_power=ph)
        self._out_cache = (k, truth)
        return truth

    def von_mises_peak(self) -> float:
        """The largest von Mises stress [Pa] over the structure's members now (as
        ``FlexiblePlant.peak_stress`` computes it); 0 without a flexible structure."""
        from ..structure.modal import ReducedStructure
        from ..system.as_built import AsBuilt

        loop = self._ensure_loop()
        out = self.outputs()
        if "von_mises_peak" not in out:
            plant = loop.plant
            st = getattr(plant, "structure", None)
            if not (
                isinstance(plant, FlexiblePlant)
                and isinstance(st, (ReducedStructure, AsBuilt))
                and st.n
            ):
                out["von_mises_peak"] = 0.0
            else:
                eta = plant.model.split(plant.state.q)[0]
                out["von_mises_peak"] = float(st.stresses(eta).peak()[0])
        return out["von_mises_peak"]
