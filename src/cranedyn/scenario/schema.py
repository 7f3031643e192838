"""The scenario file: TOML validated with pydantic v2 (unknown keys are errors).

See docs/scenarios.md for every key with its unit, default and allowed range (the same
text is in each Field's description).  Loading goes through :func:`load_scenario` /
:func:`load_scenario_text`; every problem, whether of type, range or of the motion
(trolley off the jib, rope too short or long, payload over the load chart, time step too
coarse, ...) is reported in one :class:`ScenarioError` carrying a list of messages, each
naming the key, the value found and what is allowed.
"""

from __future__ import annotations

import json
import math
import pathlib
import re
import tomllib
import typing
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    ValidationInfo,
    model_validator,
)

from ..motion import (
    Constant,
    ConstantSpeed,
    CurvePath,
    DrivesPath,
    JerkLimited,
    MotionLaw,
    OffsetPath,
    Path,
    StraightPath,
    Table,
    TablePath,
    Trapezoidal,
    drives_from_path,
    track_function,
)
from ..motion.tables import TableError, read_text_file
from . import loadchart as lc
from .outputs import OutputPoints, points_field

__all__ = [
    "DT_MIN",
    "DT_PERIOD_FRACTION",
    "DT_PHASE_FRACTION",
    "MAX_NAME_CHARS",
    "MAX_NESTING",
    "MAX_SCENARIO_BYTES",
    "MAX_TEXT_CHARS",
    "Scenario",
    "ScenarioError",
    "load_scenario",
    "load_scenario_text",
    "scenario_to_toml",
]

# time-step rule: dt <= (shortest acceleration phase) / 20 and dt <= (pendulum period of
# the shortest rope) / 40; for tables dt <= the shortest knot spacing
DT_PHASE_FRACTION = 20
DT_PERIOD_FRACTION = 40

# Smallest time step [s].  The state holds absolute positions (up to ~100 m), whose
# round-off is eps*100 m = 2.2e-14 m; a step moves a node by about g*dt^2/2 under
# gravity.  At dt = 1e-5 s that is 4.9e-10 m, 2e4 times the round-off, so accelerations
# are still resolved to ~1e-4; at dt = 1e-7 s to ~50 % only (and t + dt == t for
# dt < eps*t).  No crane motion needs a step below 1e-5 s (the dt rules ask for
# phase/20 and period/40, i.e. milliseconds).
DT_MIN = 1e-5
# Input limits (docs/scenarios.md "Limits"): the file size covers the largest tables
# inlined into a written scenario.toml (motion.tables.MAX_TABLE_ROWS rows), and keeps
# the time to refuse the worst junk (tomllib and pydantic on millions of tiny arrays)
# to tens of seconds.
MAX_SCENARIO_BYTES = 8 * 2**20  # hand-written files are a few kB; 4 inlined columns of
# MAX_TABLE_ROWS values (<= 26 B each) are 5.2 MB
MAX_NESTING = 8  # arrays/tables inside each other (the schema needs 4)
MAX_NAME_CHARS = 200
MAX_TEXT_CHARS = 10_000  # description, csv path, column name
_MAX_SHOWN_ERRORS = 40  # further problems are counted, not listed
_MAX_SHOWN_INPUT = 60  # characters of a bad value quoted in a message


class ScenarioError(ValueError):
    """An invalid scenario; ``errors`` is the list of messages (one per problem)."""

    def __init__(self, errors: list[str] | str, source: str | None = None):
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        self.source = source
        head = f"invalid scenario{f' {source}' if source else ''}"
        shown = self.errors[:_MAX_SHOWN_ERRORS]
        if len(self.errors) > len(shown):
            shown = shown + [f"... and {len(self.errors) - len(shown)} more problems"]
        super().__init__(head + ":\n  - " + "\n  - ".join(shown))


def F(default: Any, desc: str, unit: str = "-", allowed: str = "", **kw):
    """A Field whose description carries unit, allowed range and default."""
    d = desc.rstrip(".") + f". Unit: {unit}."
    if allowed:
        d += f" Allowed: {allowed}."
    if default is not ...:
        d += f" Default: {default!r}."
    return Field(default, description=d, json_schema_extra={"unit": unit, "allowed": allowed}, **kw)


class _Section(BaseModel):
    # allow_inf_nan=False: no key takes inf or nan (TOML has them; a nan would slip
    # through every range check, as nan < x and nan > x are both false)
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# --- strings: written to terminals, files and scenario.toml --------------------------
def _char_name(ch: str) -> str:
    return f"U+{ord(ch):04X}"


def _text_check(allowed_extra: str, max_chars: int, what: str):
    """An AfterValidator: ``str.isprintable()`` characters (plus ``allowed_extra``), at
    most ``max_chars``; the message says which character and where."""

    def check(v: str) -> str:
        if len(v) > max_chars:
            raise ValueError(f"{len(v)} characters; allowed: at most {max_chars} {what}")
        if not v.translate({ord(c): None for c in allowed_extra}).isprintable():
            i, ch = next(
                (i, c) for i, c in enumerate(v) if not (c.isprintable() or c in allowed_extra)
            )
            raise ValueError(
                f"contains the non-printable character {_char_name(ch)} at "
                f"character {i + 1}; allowed: {what}"
            )
        return v

    return AfterValidator(check)


_NAME_CHARS = (
    f"printable characters (letters, digits, punctuation, spaces; no control "
    f"characters, tabs or newlines), 1 .. {MAX_NAME_CHARS} characters"
)
NameStr = Annotated[str, _text_check("", MAX_NAME_CHARS, _NAME_CHARS)]
TextStr = Annotated[
    str, _text_check("\n\t", MAX_TEXT_CHARS, "printable characters, newlines and tabs")
]
PathStr = Annotated[str, _text_check("", MAX_TEXT_CHARS, "printable characters")]


# --------------------------------------------------------------------------------------
class ScenarioSection(_Section):
    name: NameStr = F(
        ...,
        "Scenario name (shown in terminals and written to files)",
        allowed=f"1 .. {MAX_NAME_CHARS} printable characters (no control "
        "characters, tabs or newlines)",
        min_length=1,
    )
    description: TextStr = F(
        "",
        "Free text",
        allowed=f"printable characters, newlines and tabs; at most {MAX_TEXT_CHARS} characters",
    )
    t_end: float = F(
        ...,
        "Simulated time",
        "s",
        "0 < t_end <= 3600, and not shorter than the motion",
        gt=0,
        le=3600,
    )


class StructureSection(_Section):
    model: Literal["T8063", "rigid"] = F(
        "T8063",
        "Crane structure: the reduced T8063 lattice model or a rigid straight track along x",
        allowed="'T8063' or 'rigid'",
    )
    n_modes: int = F(100, "Number of retained structural modes", allowed="1 .. 400", ge=1, le=400)
    static_correction: bool = F(
        True, "Add static-correction (Ritz) vectors to the modes", allowed="true/false"
    )
    damping_ratio: float = F(0.01, "Modal damping ratio", allowed="0 .. 0.2", ge=0, le=0.2)
    as_built: bool = F(
        True,
        "The crane is erected plumb with a cambered jib: its "
        "self-weight deflection is built out, so displacements and the "
        "trolley's track are measured from the self-weight state "
        "(stresses still include self-weight)",
        allowed="true/false",
    )
    track_height: float = F(
        lc.TRACK_HEIGHT,
        "Height of the rope's top point on the "
        "trolley track (rigid model; also used to validate the motion "
        "of any model)",
        "m",
        "0 < h <= 200",
        gt=0,
        le=200,
    )


class RopeSection(_Section):
    radius: float = F(0.01, "Rope radius", "m", "0 < r <= 0.1", gt=0, le=0.1)
    E: float = F(50e9, "Effective Young's modulus", "Pa", "0 < E <= 1e12", gt=0, le=1e12)
    rho: float = F(7850.0, "Density", "kg/m^3", "0 < rho <= 30000", gt=0, le=30000)
    bending_factor: float = F(
        1.0,
        "Factor on the bending stiffness EI (a stranded rope "
        "is much softer in bending than a solid bar)",
        "-",
        "0 < f <= 1",
        gt=0,
        le=1,
    )
    damping_time: float = F(
        0.0, "Kelvin-Voigt damping time on the axial strain rate", "s", "0 <= t <= 1", ge=0, le=1
    )
    element_length: float = F(1.0, "Standard element length Ls", "m", "0.05 .. 10", ge=0.05, le=10)
    split_factor: float = F(
        1.5,
        "Split the variable element when longer than split_factor*Ls",
        "-",
        "1 < f <= 3 and f >= merge_factor + 1",
        gt=1,
        le=3,
    )
    merge_factor: float = F(
        0.5,
        "Merge the variable element when shorter than merge_factor*Ls",
        "-",
        "0 < f < 1 and f <= split_factor - 1",
        gt=0,
        lt=1,
    )
    curvature: Literal["paper", "exact"] = F(
        "paper", "Bending curvature measure", allowed="'paper' or 'exact'"
    )
    tension_only: bool = F(
        True,
        "A rope cannot push: the axial force is a smoothed "
        "max(EA eps, 0) of the axial strain eps, so the rope goes slack "
        "in compression (false: the linear law EA eps in tension and "
        "compression)",
        allowed="true/false",
    )
    slack_strain: float = F(
        1e-4,
        "Half-width delta of the strain interval -delta < eps < "
        "delta over which the tension-only law blends from 0 to EA eps "
        "(C1 in the force, for Newton)",
        "-",
        "0 < delta <= 1e-2",
        gt=0,
        le=1e-2,
    )
    breaking_strain: float = F(
        0.02,
        "Axial strain at which the rope breaks: a run that "
        "reaches it ends with status 'rope-overloaded'",
        "-",
        "0 < eps <= 0.2",
        gt=0,
        le=0.2,
    )

    @model_validator(mode="after")
    def _split_merge(self):
        # after a split the variable element keeps l - Ls > (split-1) Ls >= merge Ls, and
        # after a merge l + Ls < (merge+1) Ls <= split Ls: no immediate re-merge/re-split
        if self.split_factor < self.merge_factor + 1 - 1e-12:
            raise ScenarioError(
                f"rope.split_factor: {self.split_factor} with merge_factor "
                f"{self.merge_factor}: a split would trigger an immediate merge; allowed: "
                f"split_factor >= merge_factor + 1 (e.g. 1.5 and 0.5)"
            )
        return self


class HookSection(_Section):
    hook_mass: float = F(
        lc.HOOK_MASS,
        "Hook (and trolley) mass hanging at the rope end; "
        "default: the T8063 trolley+hook self-weight 30.44 kN / 9.81",
        "kg",
        "0 <= m <= 20000",
        ge=0,
        le=20000,
    )
    payload_mass: float = F(
        0.0,
        "Payload mass (checked against the load chart)",
        "kg",
        ">= 0 and payload_mass*g <= load chart at every radius visited",
        ge=0,
    )


class TrolleySection(_Section):
    mass: float = F(
        0.0,
        "Trolley mass riding on the jib (the paper puts the trolley's weight into the hook)",
        "kg",
        "0 <= m <= 20000",
        ge=0,
        le=20000,
    )
    initial_position: float | None = F(
        None,
        "Initial trolley position along the jib (optional cross-check: must equal "
        "the motion's position at t = 0)",
        "m",
        f"{lc.JIB_MIN_RADIUS} .. {lc.JIB_MAX_RADIUS}",
    )


# --- motion laws ---------------------------------------------------------------------
class ConstantLaw(_Section):
    type: Literal["constant"]
    value: float = F(..., "Constant value (trolley position or free rope length)", "m")


class TrapezoidalLaw(_Section):
    type: Literal["trapezoidal"]
    start: float = F(..., "Start value", "m")
    end: float = F(..., "End value", "m")
    v_max: float = F(..., "Maximum speed", "m/s", "> 0", gt=0)
    a_max: float = F(..., "Maximum acceleration", "m/s^2", "> 0", gt=0)
    t_start: float = F(0.0, "Start time of the move", "s", ">= 0", ge=0)


class JerkLimitedLaw(TrapezoidalLaw):
    type: Literal["jerk_limited"]  # type: ignore[assignment]
    j_max: float = F(..., "Maximum jerk", "m/s^3", "> 0", gt=0)


class ConstantSpeedLaw(_Section):
    type: Literal["constant_speed"]
    start: float = F(..., "Start value", "m")
    speed: float = F(..., "Constant speed (signed)", "m/s", "non-zero")
    t_start: float = F(0.0, "Start time of the ramp", "s", ">= 0", ge=0)
    ramp: float = F(
        2.0,
        "Duration of the jerk-limited ramp to the speed (and of the stop ramp)",
        "s",
        "> 0",
        gt=0,
    )
    distance: float | None = F(
        None,
        "Total distance after which the law stops with a mirror ramp (none: never stops)",
        "m",
        ">= |speed|*ramp",
        gt=0,
    )

    @model_validator(mode="after")
    def _nonzero(self):
        if self.speed == 0:
            raise ScenarioError(
                "speed: 0 m/s; allowed: a non-zero speed (use type = 'constant' for a fixed value)"
            )
        return self


TableKind = Literal["rest", "clamped", "natural"]


class TableLaw(_Section):
    type: Literal["table"]
    csv: PathStr | None = F(
        None,
        "CSV file (header line 't,x', SI units) relative to the scenario file",
        allowed="a readable CSV file (regular file, <= 16 MiB, <= 50000 rows); or give t and x",
    )
    column: PathStr = F(
        "x",
        "Value column of the CSV file",
        allowed="a column name of printable characters",
        min_length=1,
    )
    t: tuple[float, ...] | None = F(
        None, "Inline time values (instead of csv)", "s", "strictly increasing, >= 3 values"
    )
    x: tuple[float, ...] | None = F(None, "Inline values (instead of csv)", "m", "as many as t")
    kind: TableKind = F(
        "rest",
        "Interpolation: 'rest' quintic spline at rest at both "
        "ends, 'clamped' cubic with zero end velocity, 'natural' cubic",
        allowed="'rest', 'clamped', 'natural'",
    )

    @model_validator(mode="after")
    def _one_source(self):
        inline = self.t is not None or self.x is not None
        if (self.csv is None) == (not inline) or (inline and (self.t is None or self.x is None)):
            raise ScenarioError(
                "table: give either csv = 'file.csv' or both inline arrays t = [...] and x = [...]"
            )
        return self


LawSpec = Annotated[
    ConstantLaw | TrapezoidalLaw | JerkLimitedLaw | ConstantSpeedLaw | TableLaw,
    Field(discriminator="type"),
]

Point = tuple[float, float]
Heights = Literal["ground", "track"]
_HEIGHTS = (
    "Meaning of the z values: 'ground' = height above the ground, 'track' = "
    "relative to the track height at the path's start (negative: below it, so "
    "-60 is a 60 m rope)"
)


class _ProfileMixin(_Section):
    along: Literal["x", "arc"] = F(
        "x",
        "Path parameter driven by the speed profile: 'x' "
        "the horizontal position (= trolley), 'arc' the arc "
        "length",
        allowed="'x' or 'arc'",
    )
    v_max: float = F(..., "Maximum speed of the path parameter", "m/s", "> 0", gt=0)
    a_max: float = F(..., "Maximum acceleration", "m/s^2", "> 0", gt=0)
    j_max: float | None = F(None, "Maximum jerk (none: trapezoidal profile)", "m/s^3", "> 0", gt=0)
    t_start: float = F(0.0, "Start time of the move", "s", ">= 0", ge=0)
    heights: Heights = F("ground", _HEIGHTS, allowed="'ground' or 'track'")


class StraightPathSpec(_ProfileMixin):
    type: Literal["straight"]
    start: Point = F(..., "Start point [x, z]", "m")
    end: Point = F(..., "End point [x, z]", "m")


class CurvePathSpec(_ProfileMixin):
    type: Literal["curve"]
    points: tuple[Point, ...] = F(
        ...,
        "Bezier control points [[x, z], ...] (4 = cubic); "
        "the curve starts at the first and ends at the last",
        "m",
        ">= 3 points",
        min_length=3,
    )


class TablePathSpec(_Section):
    type: Literal["table"]
    csv: PathStr | None = F(
        None,
        "CSV file with header 't,x,z' (SI units) relative to the scenario file",
        allowed="a readable CSV file (regular file, <= 16 MiB, <= 50000 rows); or give t, x, z",
    )
    t: tuple[float, ...] | None = F(None, "Inline times", "s", "strictly increasing")
    x: tuple[float, ...] | None = F(None, "Inline x values", "m")
    z: tuple[float, ...] | None = F(None, "Inline z values", "m")
    kind: TableKind = F(
        "rest",
        "Interpolation (see the trolley/hoist table)",
        allowed="'rest', 'clamped', 'natural'",
    )
    heights: Heights = F("ground", _HEIGHTS, allowed="'ground' or 'track'")

    @model_validator(mode="after")
    def _one_source(self):
        inline = [v is not None for v in (self.t, self.x, self.z)]
        if (self.csv is None) != all(inline) or (self.csv is not None and any(inline)):
            raise ScenarioError(
                "table: give either csv = 'file.csv' or all of the inline arrays t, x and z"
            )
        return self


PathSpec = Annotated[StraightPathSpec | CurvePathSpec | TablePathSpec, Field(discriminator="type")]


class MotionSection(_Section):
    path: PathSpec | None = F(
        None,
        "Ideal payload path in the XOZ plane (the trolley follows its x, the hoist its z)",
        allowed="a path table; or trolley + hoist",
    )
    trolley: LawSpec | None = F(
        None, "Trolley position law x_T(t) along the jib", "m", "with hoist; not with path"
    )
    hoist: LawSpec | None = F(
        None, "Free rope length law L(t) (not the height!)", "m", "with trolley; not with path"
    )

    @model_validator(mode="after")
    def _one_style(self):
        laws = (self.trolley is not None, self.hoist is not None)
        if self.path is not None and any(laws):
            raise ScenarioError(
                "motion: give either path = {...} or trolley = {...} and hoist = {...}, not both"
            )
        if self.path is None and not all(laws):
            missing = [n for n, g in zip(("trolley", "hoist"), laws) if not g]
            raise ScenarioError(
                f"motion: missing {' and '.join(missing)}; give either "
                f"path = {{...}} or both trolley = {{...}} and hoist = {{...}}"
            )
        return self


class SolverSection(_Section):
    scheme: Literal["generalized-alpha", "newmark"] = F(
        "generalized-alpha", "Time integration scheme", allowed="'generalized-alpha' or 'newmark'"
    )
    dt: float = F(
        0.05,
        "Time step (the default is the built-ins' step, checked by their "
        "convergence study; a faster motion or a finer table needs a smaller one: "
        "the dt rules say which)",
        "s",
        f"{DT_MIN:g} <= dt <= 0.1 and resolving the motion (see docs)",
        ge=DT_MIN,
        le=0.1,
    )
    rho_inf: float = F(
        0.8, "Spectral radius at infinite frequency (generalized-alpha)", "-", "0 .. 1", ge=0, le=1
    )
    beta: float = F(0.3025, "Newmark beta", "-", ">= (gamma + 0.5)^2 / 4, <= 1", gt=0, le=1)
    gamma: float = F(
        0.6, "Newmark gamma (> 0.5 adds numerical damping)", "-", "0.5 .. 1", ge=0.5, le=1
    )
    newton_tol: float = F(
        1e-8, "Newton tolerance (relative residual)", "-", "0 < tol <= 1e-2", gt=0, le=1e-2
    )
    max_iter: int = F(25, "Newton iterations per step", "-", "1 .. 200", ge=1, le=200)
    newton: Literal["full", "modified"] = F(
        "modified",
        "Newton variant: 'full' forms and factorises the tangent at every iteration; "
        "'modified' keeps the factorised Jacobian across iterations and steps and forms it "
        "anew when the updates stop shrinking fast (the same convergence test; see "
        "docs/performance.md)",
        allowed="'full' or 'modified'",
    )
    max_step_halvings: int = F(6, "Step halvings on a Newton failure", "-", "0 .. 20", ge=0, le=20)

    @model_validator(mode="after")
    def _newmark(self):
        if self.scheme == "newmark":
            bmin = (self.gamma + 0.5) ** 2 / 4
            if self.beta < bmin - 1e-12:
                raise ScenarioError(
                    f"solver.beta: {self.beta} with gamma = {self.gamma} is not "
                    f"unconditionally stable; allowed: beta >= (gamma + 0.5)^2/4 = {bmin:.6g}"
                )
        return self


class OutputSection(_Section):
    every: float = F(0.05, "Output interval", "s", ">= solver.dt and <= t_end", gt=0)
    # results.nc is always written: plots, exports and reruns read it
    paraview: bool = F(
        False,
        "Also write the ParaView series (paraview/crane.pvd) at the end",
        allowed="true/false",
    )
    paraview_every: float | None = F(
        None,
        "ParaView snapshot interval, rounded to a multiple of output.every (none: every output)",
        "s",
        ">= output.every",
        gt=0,
    )
    points: OutputPoints = points_field()  # observables (scenario/outputs.py, rooms)


# --------------------------------------------------------------------------------------
class Scenario(_Section):
    """A complete, validated scenario (frozen)."""

    scenario: ScenarioSection
    structure: StructureSection = StructureSection()
    rope: RopeSection = RopeSection()
    hook: HookSection = HookSection()
    trolley: TrolleySection = TrolleySection()
    motion: MotionSection
    solver: SolverSection = SolverSection()
    output: OutputSection = OutputSection()

    _base_dir: str = PrivateAttr(default="")

    @property
    def base_dir(self) -> pathlib.Path:
        return pathlib.Path(self._base_dir or ".")

    # -- motion objects ----------------------------------------------------------------
    def _z_track(self, z_track):
        return self.structure.track_height if z_track is None else z_track

    def payload_path(self, z_track=None) -> Path:
        """The ideal payload path (for a path scenario the path itself; for separate
        laws the path they imply).  ``z_track``: track height (number or callable, see
        :func:`cranedyn.motion.track_function`); default ``structure.track_height``."""
        zt = self._z_track(z_track)
        m = self.motion
        if m.path is None:
            tl = _build_law(m.trolley, self.base_dir, "motion.trolley")
            hl = _build_law(m.hoist, self.base_dir, "motion.hoist")
            return DrivesPath(tl, hl, zt)
        return _build_path(m.path, self.base_dir, zt)

    def motion_laws(self, z_track=None) -> tuple[MotionLaw, MotionLaw]:
        """``(trolley_law, rope_length_law)``: x_T(t) [m] along the jib and the free rope
        length L(t) [m]."""
        m = self.motion
        if m.path is None:
            return (
                _build_law(m.trolley, self.base_dir, "motion.trolley"),
                _build_law(m.hoist, self.base_dir, "motion.hoist"),
            )
        return drives_from_path(self.payload_path(z_track), self._z_track(z_track))

    @property
    def payload_weight(self) -> float:
        return self.hook.payload_mass * lc.G

    @model_validator(mode="after")
    def _check_motion(self, info: ValidationInfo):
        ctx = info.context or {}
        self._base_dir = str(ctx.get("base_dir", "") or "")
        errors = check_scenario(self)
        if errors:
            raise ScenarioError(errors)
        return self


def _csv_path(base: pathlib.Path, csv: str) -> pathlib.Path:
    p = pathlib.Path(csv)
    return p if p.is_absolute() else base / p


def _build_law(spec, base: pathlib.Path, where: str) -> MotionLaw:
    try:
        if isinstance(spec, ConstantLaw):
            return Constant(spec.value)
        if isinstance(spec, JerkLimitedLaw):
            return JerkLimited(
                spec.start, spec.end, spec.v_max, spec.a_max, spec.j_max, spec.t_start
            )
        if isinstance(spec, TrapezoidalLaw):
            return Trapezoidal(spec.start, spec.end, spec.v_max, spec.a_max, spec.t_start)
        if isinstance(spec, ConstantSpeedLaw):
            return ConstantSpeed(spec.start, spec.speed, spec.t_start, spec.ramp, spec.distance)
        if isinstance(spec, TableLaw):
            if spec.csv is not None:
                return Table.from_csv(_csv_path(base, spec.csv), spec.column, spec.kind)
            return Table(spec.t, spec.x, spec.kind, name="inline table")
    except (ValueError, TableError) as err:
        raise ScenarioError(f"{where}: {err}") from None
    raise TypeError(f"unknown law spec {spec!r}")  # pragma: no cover


def _build_path(spec, base: pathlib.Path, z_track) -> Path:
    where = "motion.path"
    try:
        if isinstance(spec, StraightPathSpec):
            path: Path = StraightPath(
                spec.start, spec.end, spec.v_max, spec.a_max, spec.j_max, spec.t_start, spec.along
            )
        elif isinstance(spec, CurvePathSpec):
            path = CurvePath(
                spec.points, spec.v_max, spec.a_max, spec.j_max, spec.t_start, spec.along
            )
        elif isinstance(spec, TablePathSpec):
            if spec.csv is not None:
                path = TablePath.from_csv(_csv_path(base, spec.csv), spec.kind)
            else:
                path = TablePath(spec.t, spec.x, spec.z, spec.kind, name="inline table path")
        else:  # pragma: no cover
            raise TypeError(f"unknown path spec {spec!r}")
    except (ValueError, TableError) as err:
        raise ScenarioError(f"{where}: {err}") from None
    if spec.heights == "track":
        x0 = float(path.start_point[0])
        z0 = float(track_function(z_track)(np.array([x0]))[0][0])
        path = OffsetPath(path, 0.0, z0)
    return path


# --------------------------------------------------------------------------------------
def _fmt(v: float, unit: str = "") -> str:
    return f"{v:.6g}{(' ' + unit) if unit else ''}"


def _default_note(section: BaseModel, name: str, key: str) -> str:
    """' (the default; set [name] key = ...)' when ``key`` was not written in the file."""
    if key in section.model_fields_set:
        return ""
    return f" (the default: not set in the file; set [{name}] {key} = ...)"


def check_scenario(s: Scenario) -> list[str]:
    """Cross-field checks of a scenario (rules in docs/scenarios.md); returns messages."""
    errors: list[str] = []
    m = s.motion
    style = "motion.path" if m.path is not None else None
    tw, hw = (style, style) if style else ("motion.trolley", "motion.hoist")
    if m.path is not None:
        try:
            trolley, rope = s.motion_laws()
        except ScenarioError as err:
            return err.errors
    else:
        built = []
        for spec, where in ((m.trolley, "motion.trolley"), (m.hoist, "motion.hoist")):
            try:
                built.append(_build_law(spec, s.base_dir, where))
            except ScenarioError as err:
                errors.extend(err.errors)
        if errors:
            return errors
        trolley, rope = built
    dt, t_end = s.solver.dt, s.scenario.t_end
    # a value the user never wrote is named as the default, with the key to set
    dt_s = _fmt(dt, "s") + _default_note(s.solver, "solver", "dt")

    # motion end
    t_motion = max(trolley.t_end, rope.t_end)
    if math.isfinite(t_motion) and t_end < t_motion - 1e-9:
        errors.append(
            f"scenario.t_end: {_fmt(t_end, 's')} is shorter than the motion, which "
            f"ends at t = {_fmt(t_motion, 's')}; allowed: t_end >= "
            f"{_fmt(t_motion, 's')} (about 10 s more recommended for the residual "
            f"sway)"
        )

    # dense sampling over [0, max(t_end, end of the motion)] plus every breakpoint inside
    t_hi = max(t_end, t_motion) if math.isfinite(t_motion) else t_end
    n = int(min(max(math.ceil(t_hi / dt) + 1, 2001), 20001))
    extra = [
        b for law in (trolley, rope) for b in law.breakpoints if math.isfinite(b) and 0 <= b <= t_hi
    ]
    t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    x, _, _ = trolley.sample(t)
    L, Ld, _ = rope.sample(t)

    def first_bad(mask):
        i = int(np.argmax(mask))
        return i, t[i]

    lo, hi = lc.JIB_MIN_RADIUS, lc.JIB_MAX_RADIUS
    bad = (x < lo - 1e-9) | (x > hi + 1e-9)
    if bad.any():
        i, ti = first_bad(bad)
        errors.append(
            f"{tw}: the trolley leaves the jib: x_T = {_fmt(x[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (range visited {_fmt(x.min())} .. "
            f"{_fmt(x.max(), 'm')}); allowed: {lo} m .. {hi} m (T8063 jib)"
        )
    rlo, rhi = lc.MIN_ROPE_LENGTH, lc.MAX_ROPE_LENGTH
    bad = (rlo - 1e-9 > L) | (rhi + 1e-9 < L)
    if bad.any():
        i, ti = first_bad(bad)
        errors.append(
            f"{hw}: the free rope length L = {_fmt(L[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (range visited {_fmt(L.min())} .. "
            f"{_fmt(L.max(), 'm')}) is out of range; allowed: {rlo} m .. {rhi} m"
        )
    zt = s.structure.track_height
    zp = zt - L
    bad = zp < -1e-9
    if bad.any() and not (rhi + 1e-9 < L).any():
        i, ti = first_bad(bad)
        errors.append(
            f"{hw}: the payload goes below the ground: z = {_fmt(zp[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (track height {_fmt(zt, 'm')}, rope "
            f"{_fmt(L[i], 'm')}); allowed: rope length <= track height"
        )

    # load chart at every radius visited
    W = s.payload_weight
    if W > 0:
        on_jib = (x >= lo - 1e-9) & (x <= hi + 1e-9)
        q = np.asarray(lc.capacity(np.clip(x, lo, hi)))
        bad = on_jib & (q * (1 + 1e-12) < W)
        if bad.any():
            i = int(np.argmin(np.where(on_jib, q, np.inf)))
            errors.append(
                f"hook.payload_mass: {_fmt(s.hook.payload_mass, 'kg')} "
                f"({_fmt(W / 1e3, 'kN')}) exceeds the T8063 load chart at radius "
                f"{_fmt(x[i], 'm')} (t = {_fmt(t[i], 's')}); allowed there: <= "
                f"{_fmt(q[i] / 1e3, 'kN')} ({_fmt(q[i] / lc.G, 'kg')}); the chart allows "
                f"125 kN up to {lc.R_FULL_LOAD:.1f} m and 36 kN at 80 m"
            )

    # time-step rules
    phases = [p for law in (trolley, rope) for p in law.accel_phases if p > 1e-9]
    if phases:
        pmin = min(phases)
        if dt > pmin / DT_PHASE_FRACTION * (1 + 1e-9):
            errors.append(
                f"solver.dt: {dt_s} cannot resolve the shortest "
                f"acceleration phase of the motion ({_fmt(pmin, 's')}); allowed: "
                f"dt <= phase/{DT_PHASE_FRACTION} = "
                f"{_fmt(pmin / DT_PHASE_FRACTION, 's')}"
            )
    spacings = [getattr(law, "min_knot_spacing", math.inf) for law in (trolley, rope)]
    smin = min(spacings)
    if math.isfinite(smin) and dt > smin * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} is larger than the shortest time interval "
            f"of the motion table ({_fmt(smin, 's')}); allowed: dt <= "
            f"{_fmt(smin, 's')}"
        )
    Lmin = float(np.clip(L.min(), rlo, None))
    T_pend = 2 * math.pi * math.sqrt(Lmin / lc.G)
    if dt > T_pend / DT_PERIOD_FRACTION * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} cannot resolve the pendulum swing of the "
            f"shortest rope (L = {_fmt(Lmin, 'm')}, period {_fmt(T_pend, 's')}); "
            f"allowed: dt <= period/{DT_PERIOD_FRACTION} = "
            f"{_fmt(T_pend / DT_PERIOD_FRACTION, 's')}"
        )

    # rope flow per step: the remesher merges the top element after a step once it is
    # shorter than merge_factor*Ls, so in one step it must not lose more than half of
    # that (it then never gets shorter than merge_factor*Ls/2 and never reaches zero
    # length, which would end the run: docs/scenarios.md, "Time step")
    r = s.rope
    flow_max = float(np.max(np.abs(Ld))) if Ld.size else 0.0
    l_merge = r.merge_factor * r.element_length
    if flow_max * dt > 0.5 * l_merge * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} lets the hoist move {_fmt(flow_max * dt, 'm')} of "
            f"rope per step (|dL/dt| up to {_fmt(flow_max, 'm/s')}), more than half "
            f"the merge length rope.merge_factor*rope.element_length = "
            f"{_fmt(l_merge, 'm')}; allowed: dt <= {_fmt(0.5 * l_merge / flow_max, 's')}"
            f", or a longer rope.element_length"
        )

    # trolley initial position cross-check
    ip = s.trolley.initial_position
    if ip is not None:
        x0 = trolley(0.0)[0]
        if abs(ip - x0) > 1e-6:
            errors.append(
                f"trolley.initial_position: {_fmt(ip, 'm')} differs from the "
                f"motion's trolley position at t = 0 ({_fmt(x0, 'm')}); allowed: "
                f"{_fmt(x0, 'm')} or leave it out"
            )

    # output
    o = s.output
    if o.every < dt * (1 - 1e-9) or o.every > t_end:
        errors.append(
            f"output.every: {_fmt(o.every, 's')}"
            f"{_default_note(o, 'output', 'every')}; allowed: solver.dt "
            f"({dt_s}) <= every <= t_end ({_fmt(t_end, 's')})"
        )
    if o.paraview_every is not None and o.paraview_every < o.every * (1 - 1e-9):
        errors.append(
            f"output.paraview_every: {_fmt(o.paraview_every, 's')}; allowed: "
            f">= output.every ({_fmt(o.every, 's')})"
        )
    return errors


# --------------------------------------------------------------------------------------
_TAGS = {"constant", "trapezoidal", "jerk_limited", "constant_speed", "table", "straight", "curve"}


def _clean_loc(loc) -> list:
    out = []
    for i, part in enumerate(loc):
        if (
            isinstance(part, str)
            and part in _TAGS
            and i > 0
            and loc[i - 1] in ("trolley", "hoist", "path")
        ):
            continue
        out.append(part)
    return out


def _unwrap(ann):
    """Strip Optional/Annotated; return a list of candidate types."""
    origin = typing.get_origin(ann)
    if origin is Annotated:
        return _unwrap(typing.get_args(ann)[0])
    if origin is Union:
        out = []
        for a in typing.get_args(ann):
            if a is not type(None):
                out.extend(_unwrap(a))
        return out
    return [ann]


def _resolve(loc) -> tuple[Any, Any]:
    """(model class at loc[:-1], FieldInfo of loc[-1]) as far as they can be found."""
    model: Any = Scenario
    field = None
    i = 0
    loc = list(loc)
    while i < len(loc):
        part = loc[i]
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return None, None
        if part not in model.model_fields:
            return model, None
        field = model.model_fields[part]
        if i == len(loc) - 1:
            return model, field
        cands = [
            c for c in _unwrap(field.annotation) if isinstance(c, type) and issubclass(c, BaseModel)
        ]
        if len(cands) > 1 and i + 1 < len(loc):
            tag = loc[i + 1]
            match = [
                c
                for c in cands
                if "type" in c.model_fields
                and tag in typing.get_args(c.model_fields["type"].annotation)
            ]
            if match:
                model = match[0]
                i += 2
                continue
        if not cands:
            return model, field
        model = cands[0]
        i += 1
    return model, field


def _shown(v) -> str:
    """repr of a bad value for a message: escaped (safe on a terminal) and short."""
    r = repr(v)
    return r if len(r) <= _MAX_SHOWN_INPUT else r[: _MAX_SHOWN_INPUT - 3] + "..."


def _convert(err: ValidationError) -> list[str]:
    msgs: list[str] = []
    for e in err.errors():
        loc = tuple(e.get("loc", ()))
        name = ".".join(str(p) for p in _clean_loc(loc)) or "scenario file"
        ctx = e.get("ctx") or {}
        inner = ctx.get("error")
        if isinstance(inner, ScenarioError):
            prefix = ".".join(str(p) for p in _clean_loc(loc))
            for m in inner.errors:
                head = m.split(":", 1)[0]
                # messages from sections name their own field; from sub-models prefix loc
                if prefix and not head.startswith(prefix.split(".")[0]):
                    m = f"{prefix}: {m}"
                msgs.append(m)
            continue
        typ = e.get("type")
        if typ == "extra_forbidden":
            model, _ = _resolve(loc[:-1] + ("__none__",))
            allowed = ", ".join(model.model_fields) if model is not None else "?"
            msgs.append(
                f"{name}: unknown key (value {_shown(e.get('input'))}); allowed keys "
                f"here: {allowed}"
            )
            continue
        if typ == "missing":
            msgs.append(f"{name}: missing required key")
            continue
        if typ == "union_tag_invalid":
            msgs.append(
                f"{name}: unknown type {ctx.get('tag')!r}; allowed: {ctx.get('expected_tags')}"
            )
            continue
        if typ == "union_tag_not_found":
            msgs.append(f"{name}: missing key 'type'; allowed: {ctx.get('expected_tags', '')}")
            continue
        _, field = _resolve(loc)
        if typ == "value_error":  # our own checks (strings): the message says what is allowed
            msg = str(e.get("msg", "")).removeprefix("Value error, ")
            msgs.append(f"{name}: {msg} (got {_shown(e.get('input'))})")
            continue
        allowed = ""
        if field is not None and isinstance(field.json_schema_extra, dict):
            a = field.json_schema_extra.get("allowed") or ""
            u = field.json_schema_extra.get("unit") or ""
            allowed = f"; allowed: {a}" if a else ""
            if u and u != "-":
                allowed += f" [{u}]"
        msgs.append(f"{name}: {e.get('msg')} (got {_shown(e.get('input'))}){allowed}")
    return msgs


# the TOML tokens that matter for nesting; strings and comments are skipped whole
_NEST_TOKEN = re.compile(r'"""|\'\'\'|["\'#\[\]{}]')
_STRING_END = {
    '"': re.compile(r'(?:[^"\\\n]|\\.)*"'),
    "'": re.compile(r"[^'\n]*'"),
    '"""': re.compile(r'(?:[^\\]|\\.)*?"""(?:"{0,2})', re.S),
    "'''": re.compile(r".*?'''(?:'{0,2})", re.S),
}


def _nesting_line(text: str, limit: int) -> int | None:
    """The line where arrays / inline tables first nest deeper than ``limit`` (a scan of
    the brackets outside strings and comments); None if they never do."""
    depth, i, n = 0, 0, len(text)
    while i < n:
        m = _NEST_TOKEN.search(text, i)
        if m is None:
            return None
        tok, j = m.group(), m.end()
        if tok == "#":
            k = text.find("\n", j)
            i = n if k < 0 else k + 1
        elif tok in _STRING_END:
            e = _STRING_END[tok].match(text, j)
            if e is None:
                return None  # unterminated string: the parser reports it
            i = e.end()
        elif tok in "[{":
            depth += 1
            if depth > limit:
                return text.count("\n", 0, m.start()) + 1
            i = j
        else:
            depth = max(depth - 1, 0)
            i = j
    return None


def _shape_problem(data) -> str | None:
    """What is wrong with the shape of the parsed data, found without recursion: a value
    nested deeper than MAX_NESTING (dotted keys and [a.b.c] headers nest without
    brackets), an array longer than a table may be, or more values in all than a
    scenario can hold (so that validation, which reports every bad element, stays
    bounded in time and memory); None if nothing is."""
    from ..motion.tables import MAX_TABLE_ROWS

    max_values = 4 * MAX_TABLE_ROWS + 10_000  # four inline table columns and the rest
    stack, n_values = [(data, (), 0)], 0
    while stack:
        v, keys, d = stack.pop()
        shown = ".".join(str(k) for k in keys[: MAX_NESTING + 1])
        if d > MAX_NESTING:
            return (
                f"{shown}...: keys nested more than {MAX_NESTING} deep; allowed: at "
                f"most {MAX_NESTING} levels (a scenario needs 4)"
            )
        n_values += len(v)
        if isinstance(v, list) and len(v) > MAX_TABLE_ROWS:
            return (
                f"{shown}: an array of {len(v)} values; allowed: at most "
                f"{MAX_TABLE_ROWS} (the longest table)"
            )
        if n_values > max_values:
            return (
                f"scenario file: more than {max_values} values in all; allowed: at "
                f"most {max_values} (four table columns of {MAX_TABLE_ROWS})"
            )
        items = v.items() if isinstance(v, dict) else enumerate(v)
        for k, c in items:
            if isinstance(c, (dict, list)):
                stack.append((c, keys + (k,), d + 1))
    return None


def _parse_toml(text: str, source: str | None) -> dict:
    """tomllib.loads with every failure as a ScenarioError (no traceback ever)."""
    if len(text) > MAX_SCENARIO_BYTES:
        raise ScenarioError(
            f"scenario file: {len(text)} characters; allowed: at most "
            f"{MAX_SCENARIO_BYTES} ({MAX_SCENARIO_BYTES // 2**20} MiB)",
            source,
        )
    text = text.removeprefix("\ufeff")  # a byte-order mark (some Windows editors write one)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError(f"TOML syntax error: {err}", source) from None
    except (RecursionError, MemoryError):
        # tomllib recurses once per level of arrays / inline tables (a few hundred deep
        # exhaust the stack; Python unwinds it cleanly): say where it happened
        line = _nesting_line(text, MAX_NESTING)
        where = f"line {line}" if line is not None else "scenario file"
        raise ScenarioError(
            f"{where}: arrays or inline tables nested more than "
            f"{MAX_NESTING} deep; allowed: at most {MAX_NESTING} levels (a "
            f"scenario needs 4)",
            source,
        ) from None
    except ValueError as err:  # an integer of more than sys.get_int_max_str_digits()
        m = re.search(r"\d{1000,}", text)
        where = f"line {text.count(chr(10), 0, m.start()) + 1}" if m else "scenario file"
        raise ScenarioError(
            f"{where}: a number the TOML parser cannot read ({err}); "
            f"allowed: numbers of fewer than 1000 digits",
            source,
        ) from None
    problem = _shape_problem(data)
    if problem is not None:
        raise ScenarioError(problem, source)
    return data


def load_scenario_text(text: str, base_dir=".", source: str | None = None) -> Scenario:
    """Parse and validate a scenario from TOML text; CSV paths are relative to
    ``base_dir``.  Raises :class:`ScenarioError` (for any text whatsoever)."""
    data = _parse_toml(text, source)
    # validate the JSON image of the TOML data in strict mode: no silent coercion of
    # strings to numbers or booleans (TOML dates become strings and are rejected)
    blob = json.dumps(data, default=str)
    try:
        return Scenario.model_validate_json(blob, strict=True, context={"base_dir": str(base_dir)})
    except ValidationError as err:
        raise ScenarioError(_convert(err), source) from None
    except ScenarioError as err:  # pragma: no cover - raised outside pydantic
        raise ScenarioError(err.errors, source) from None


def load_scenario(path) -> Scenario:
    """Load and validate a scenario TOML file (CSV paths relative to its folder).

    Only a regular file of at most ``MAX_SCENARIO_BYTES`` bytes of UTF-8 text is read
    (a directory, FIFO, device or socket is refused before reading)."""
    path = pathlib.Path(path)
    where = f"scenario file {str(path)!r}"
    text = read_text_file(
        path,
        MAX_SCENARIO_BYTES,
        where,
        error=lambda msg: ScenarioError(msg, str(path)),
        unreadable="cannot read {where}: {reason}",
    )
    return load_scenario_text(text, base_dir=path.resolve().parent, source=str(path))


# --- TOML writer ------------------------------------------------------------------------
_TOML_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def _toml_string(v: str) -> str:
    """A TOML basic string that reads back as ``v``: quotes, backslashes and the short
    escapes written as such, every other non-printable character (control characters,
    DEL, C1, format and separator characters) as \\uXXXX / \\UXXXXXXXX, so the text is
    printable whatever the string; printable unicode is kept as it is."""
    if v.isprintable() and '"' not in v and "\\" not in v:
        return '"' + v + '"'
    out = []
    for ch in v:
        if ch in _TOML_ESCAPES:
            out.append(_TOML_ESCAPES[ch])
        elif ch.isprintable():
            out.append(ch)
        elif 0xD800 <= ord(ch) <= 0xDFFF:
            raise ValueError(f"cannot write the lone surrogate U+{ord(ch):04X} to TOML")
        elif ord(ch) <= 0xFFFF:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(f"\\U{ord(ch):08X}")
    return '"' + "".join(out) + '"'


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _toml_string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        if "type" in v:
            v = {"type": v["type"], **{k: x for k, x in v.items() if k != "type"}}
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _inline_table_data(spec: dict, base: pathlib.Path, cols: list[str]) -> dict:
    from ..motion.tables import read_csv_columns

    csv = spec.pop("csv")
    column = spec.pop("column", "x")
    names = ["t", column] if cols == ["t", "x"] else cols
    data = read_csv_columns(_csv_path(base, csv), names)
    spec["t"] = [float(v) for v in data["t"]]
    if cols == ["t", "x"]:
        spec["x"] = [float(v) for v in data[column]]
    else:
        for c in cols[1:]:
            spec[c] = [float(v) for v in data[c]]
    return spec


def scenario_to_toml(scenario: Scenario, inline_tables: bool = False) -> str:
    """The complete TOML of ``scenario`` (every key, defaults written out).

    ``inline_tables=True`` replaces CSV file references by inline ``t``/``x``(/``z``)
    arrays, so the text is self-contained (e.g. stored next to the results)."""
    d = scenario.model_dump(mode="python", exclude_none=True)
    if inline_tables:
        mo = d["motion"]
        for key in ("trolley", "hoist"):
            if key in mo and mo[key].get("type") == "table" and "csv" in mo[key]:
                mo[key] = _inline_table_data(dict(mo[key]), scenario.base_dir, ["t", "x"])
        if "path" in mo and mo["path"].get("type") == "table" and "csv" in mo["path"]:
            mo["path"] = _inline_table_data(dict(mo["path"]), scenario.base_dir, ["t", "x", "z"])
    lines = [
        f"# cranedyn scenario {_toml_string(scenario.scenario.name)} (all keys written "
        f"out, SI units)"
    ]
    for section in (
        "scenario",
        "structure",
        "rope",
        "hook",
        "trolley",
        "motion",
        "solver",
        "output",
    ):
        body = d.get(section, {})
        lines.append("")
        lines.append(f"[{section}]")
        for k, v in body.items():
            lines.append(f"{k} = {_toml_value(v)}")
    return "\n".join(lines) + "\n"


# --- documentation --------------------------------------------------------------------
def keys_markdown() -> str:
    """Markdown tables of every key (from the Field descriptions) for docs/scenarios.md."""
    groups = [
        ("[scenario]", ScenarioSection),
        ("[structure]", StructureSection),
        ("[rope]", RopeSection),
        ("[hook]", HookSection),
        ("[trolley]", TrolleySection),
        ("[motion]", MotionSection),
        ('law type = "constant"', ConstantLaw),
        ('law type = "trapezoidal"', TrapezoidalLaw),
        ('law type = "jerk_limited"', JerkLimitedLaw),
        ('law type = "constant_speed"', ConstantSpeedLaw),
        ('law type = "table"', TableLaw),
        ('path type = "straight"', StraightPathSpec),
        ('path type = "curve"', CurvePathSpec),
        ('path type = "table"', TablePathSpec),
        ("[solver]", SolverSection),
        ("[output]", OutputSection),
    ]
    out = []
    for title, model in groups:
        out.append(f"#### {title}\n")
        out.append("| key | unit | default | allowed | meaning |")
        out.append("|---|---|---|---|---|")
        for name, f in model.model_fields.items():
            if name == "type":
                continue
            extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
            desc = (f.description or "").split(". Unit:")[0]
            dv = f.default
            default = (
                "required"
                if f.is_required()
                else "none"
                if dv is None
                else _toml_value(dv)
                if isinstance(dv, (bool, str))
                else f"{dv:.10g}"
                if isinstance(dv, float)
                else repr(dv)
            )
            out.append(
                f"| `{name}` | {extra.get('unit', '-')} | {default} | "
                f"{extra.get('allowed', '') or 'any'} | {desc} |"
            )
        out.append("")
    return "\n".join(out)
