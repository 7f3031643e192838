"""The scenario file's schema: pydantic v2 models of validated scenario data.

Only data: every key with its type, unit, default and allowed range (the same text is in
each Field's description and in docs/scenarios.md), unknown keys refused, and the checks
that need nothing but the data (string characters, rope split/merge factors, Newmark
stability, one motion style, one table source).  Building the physics objects from the
data is :mod:`.build`; the checks of the motion those objects describe (trolley off the
jib, rope too short or long, payload over the load chart, time step too coarse, ...) are
:mod:`.validate`; reading and writing TOML is :mod:`.toml_io`; the rewriting of pydantic's
errors into messages naming the key and what is allowed is :mod:`.errors`.
"""

from __future__ import annotations

import math
import pathlib
from collections.abc import Sequence
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationInfo,
    model_validator,
)

from . import loadchart as lc
from .errors import ScenarioError
from .outputs import OutputPoints, points_field

__all__ = [
    "DT_MIN",
    "MAX_DRIVE_COMMANDS",
    "MAX_NAME_CHARS",
    "MAX_TEXT_CHARS",
    "ConstantLaw",
    "ConstantSpeedLaw",
    "CurvePathSpec",
    "HookSection",
    "JerkLimitedLaw",
    "LawSpec",
    "MotionSection",
    "OutputSection",
    "Path3DTableSpec",
    "PathSpec",
    "RopeSection",
    "Scenario",
    "ScenarioSection",
    "SiteSection",
    "SlewDriveLaw",
    "SlewLawSpec",
    "SolverSection",
    "StraightPathSpec",
    "StructureSection",
    "TableLaw",
    "TablePathSpec",
    "TrapezoidalLaw",
    "TrolleyCommand",
    "TrolleyDriveSection",
    "TrolleySection",
    "WinchCommand",
    "WinchSection",
    "WindSection",
    "drive_command_problems",
]

# Smallest time step [s].  The state holds absolute positions (up to ~100 m), whose
# round-off is eps*100 m = 2.2e-14 m; a step moves a node by about g*dt^2/2 under
# gravity.  At dt = 1e-5 s that is 4.9e-10 m, 2e4 times the round-off, so accelerations
# are still resolved to ~1e-4; at dt = 1e-7 s to ~50 % only (and t + dt == t for
# dt < eps*t).  No crane motion needs a step below 1e-5 s (the dt rules ask for
# phase/20 and period/40, i.e. milliseconds).
DT_MIN = 1e-5
MAX_NAME_CHARS = 200
MAX_TEXT_CHARS = 10_000  # description, csv path, column name


def F(default: Any, desc: str, unit: str = "-", allowed: str = "", **kw: Any) -> Any:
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


def _text_check(allowed_extra: str, max_chars: int, what: str) -> AfterValidator:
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
    preset: Literal["T8063", "T8063-paper"] = F(
        "T8063",
        "Crane data of the T8063 model: 'T8063' the realistic crane (balanced ballast, "
        "members sized to pass the strength check, P-Delta on), 'T8063-paper' the "
        "paper's stated values, first order (docs/structure.md, Presets)",
        allowed="'T8063' or 'T8063-paper'",
    )
    p_delta: bool | None = F(
        None,
        "Second order: the geometric stiffness of the static axial forces (self-weight "
        "and the hung load at the trolley's start) in the reduced model; unset: the "
        "preset's (on for T8063, off for T8063-paper)",
        allowed="true/false",
    )
    counterweight_mass: float | None = F(
        None,
        "Ballast mass on the counter-jib; unset: the preset's (T8063 52000, T8063-paper 10194)",
        "kg",
        "0 .. 200000",
        ge=0,
        le=200000,
    )
    counterweight_blocks: int | None = F(
        None,
        "Number of ballast blocks (crane data; the block mass is mass / blocks); unset: "
        "the preset's (T8063 8, T8063-paper 4)",
        allowed="1 .. 100",
        ge=1,
        le=100,
    )
    counterweight_frames: int | None = F(
        None,
        "The ballast sits on the last n counter-jib frames (its position: n = 2 puts "
        "its centroid at x = -21.1 m); unset: 2",
        allowed="1 .. 12",
        ge=1,
        le=12,
    )
    chart_max_load: float = F(
        lc.MAX_LOAD,
        "Load chart: the maximum payload weight (up to chart_rated_moment / "
        "chart_max_load); the hook block hangs in addition",
        "N",
        "0 < Q <= 1e6 and chart_tip_load <= Q",
        gt=0,
        le=1e6,
    )
    chart_rated_moment: float = F(
        lc.RATED_MOMENT,
        "Load chart: the rated load moment (the full load's outermost radius is "
        "chart_rated_moment / chart_max_load)",
        "N m",
        "0 < M <= 1e8, with M / chart_max_load in (2.5 m, 80 m]",
        gt=0,
        le=1e8,
    )
    chart_tip_load: float = F(
        lc.TIP_LOAD,
        "Load chart: the payload weight allowed at the jib tip (80 m)",
        "N",
        "0 < Q <= chart_max_load",
        gt=0,
        le=1e6,
    )
    # the crane's slewing limits (issue 13): the scenario's slew law is validated against
    # speed and acceleration, the closed loop's slew drive commands within all three
    # (control/crane_limits.py)
    slew_max_speed: float = F(
        lc.SLEW_MAX_SPEED,
        "Crane data: the top slewing speed (0.8 rpm for the T8063)",
        "rad/s",
        "0 < w <= 0.5",
        gt=0,
        le=0.5,
    )
    slew_max_accel: float = F(
        lc.SLEW_MAX_ACCEL,
        "Crane data: the slewing acceleration limit (a model value: docs/crane.md §7.4)",
        "rad/s^2",
        "0 < a <= 0.1",
        gt=0,
        le=0.1,
    )
    slew_max_jerk: float = F(
        lc.SLEW_MAX_JERK,
        "Crane data: the slewing drive's jerk limit (the closed loop's slew drive; "
        "scenario laws are not checked against it)",
        "rad/s^3",
        "0 < j <= 1",
        gt=0,
        le=1,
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

    @model_validator(mode="after")
    def _chart(self) -> Any:
        """The chart keys make a load chart (structure.chart.LoadChart's rules)."""
        r1 = self.chart_rated_moment / self.chart_max_load
        if not lc.JIB_MIN_RADIUS < r1 <= lc.JIB_MAX_RADIUS:
            raise ValueError(
                f"structure.chart_rated_moment / structure.chart_max_load = {r1:.3f} m must "
                f"lie in ({lc.JIB_MIN_RADIUS}, {lc.JIB_MAX_RADIUS}] m (the full load's "
                f"outermost radius)"
            )
        if not self.chart_tip_load <= self.chart_max_load:
            raise ValueError(
                f"structure.chart_tip_load ({self.chart_tip_load:g} N) must be <= "
                f"structure.chart_max_load ({self.chart_max_load:g} N)"
            )
        return self

    def load_chart(self) -> Any:
        """The scenario's load chart (a ``structure.chart.LoadChart``)."""
        return lc.chart(self.chart_max_load, self.chart_rated_moment, self.chart_tip_load)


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
    def _split_merge(self) -> Any:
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


# --- [hoist]: the reeving of the hoist rope (system/reeving.py, docs/hoisting.md) ---------
class HoistSection(_Section):
    reeving: Literal["single", "2-fall", "4-fall"] = F(
        "single",
        "Reeving of the hoist rope: 'single' = one fall hanging from a fixed point on the "
        "trolley (the paper's model); '2-fall', '4-fall' = the rope from the winch over the "
        "root sheave along the jib to the trolley, n falls to the hook block, back to the "
        "trolley and along the jib to the dead end at the jib head (the motion's hoist law "
        "is then the fall length; the winch pays out n times its rate)",
        allowed="'single', '2-fall' or '4-fall'",
    )
    sheave_efficiency: float = F(
        1.0,
        "Efficiency of one turning sheave: the tension ratio across it is 1/eta where the "
        "rope runs towards the winch, eta where it runs away (regularised around zero "
        "speed by sheave_slip_speed); shapes the fall and run tensions and, with a "
        "[winch], the line pull on the drum (docs/hoisting.md §3); 1 = frictionless",
        "-",
        "0.5 <= eta <= 1; only with reeving '2-fall' or '4-fall'",
        ge=0.5,
        le=1.0,
    )
    sheave_slip_speed: float = F(
        1e-3,
        "Rope speed over a sheave below which the friction law is smoothed "
        "(eta^(-tanh(w / w_s))): the regularisation that gives the step its tangent",
        "m/s",
        "1e-5 <= w_s <= 1",
        ge=1e-5,
        le=1.0,
    )
    winch_line_load: bool = F(
        False,
        "Apply the winch line's pull to the structure: the line from the drum on the "
        "counter-jib to the root sheave loads both through the trolley constraint "
        "(docs/hoisting.md §3); false: only the runs' pair on root sheave and jib head",
        "-",
        "true or false",
    )
    root_sheave_x: float = F(
        1.0,
        "Position of the sheave at the jib root that turns the winch line onto the jib "
        "(model value for the T8063)",
        "m",
        "-5 <= x <= 10 and < the trolley's positions",
        ge=-5.0,
        le=10.0,
    )
    jib_head_x: float = F(
        80.0,
        "Position of the rope's dead end at the jib head (model value for the T8063)",
        "m",
        "40 <= x <= 90 and > the trolley's positions",
        ge=40.0,
        le=90.0,
    )
    winch_line: float = F(
        6.0,
        "Length of the rope from the winch drum on the counter-jib to the root sheave "
        "(model value for the T8063)",
        "m",
        "0 <= L <= 40",
        ge=0.0,
        le=40.0,
    )

    @model_validator(mode="after")
    def _efficiency_needs_falls(self) -> Any:
        if self.reeving == "single" and self.sheave_efficiency != 1.0:
            raise ScenarioError(
                f"hoist.sheave_efficiency = {self.sheave_efficiency}: the single fall has no "
                f"sheaves in the model; allowed: 1.0 with reeving 'single', or reeving "
                f"'2-fall' / '4-fall'"
            )
        return self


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
    def _nonzero(self) -> Any:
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
    def _one_source(self) -> Any:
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
    def _one_source(self) -> Any:
        inline = [v is not None for v in (self.t, self.x, self.z)]
        if (self.csv is None) != all(inline) or (self.csv is not None and any(inline)):
            raise ScenarioError(
                "table: give either csv = 'file.csv' or all of the inline arrays t, x and z"
            )
        return self


PathSpec = Annotated[StraightPathSpec | CurvePathSpec | TablePathSpec, Field(discriminator="type")]


# --- slewing (issue 13): the 3D path and its axes' limits -----------------------------
class AxisLimitsSpec(_Section):
    v_max: float = F(..., "Maximum speed of the axis", "m/s or rad/s", "> 0", gt=0)
    a_max: float = F(..., "Maximum acceleration of the axis", "m/s^2 or rad/s^2", "> 0", gt=0)
    j_max: float = F(..., "Maximum jerk of the axis", "m/s^3 or rad/s^3", "> 0", gt=0)


class Path3DSpec(_Section):
    type: Literal["waypoints"]
    points: tuple[tuple[float, float, float], ...] = F(
        ...,
        "Waypoints [[r, theta, z], ...]: radius along the jib [m], slew angle [rad] "
        "(counter-clockwise from above, 0 = +x), payload height [m]",
        "m, rad, m",
        ">= 2 points",
        min_length=2,
    )
    trolley: AxisLimitsSpec = F(..., "Limits of the radius (trolley) axis", allowed="a table")
    slew: AxisLimitsSpec = F(..., "Limits of the slew axis", allowed="a table")
    hoist: AxisLimitsSpec = F(..., "Limits of the height (hoist) axis", allowed="a table")
    blend: float = F(
        0.0,
        "Overlap of consecutive segments (rounds the corners; 0: stop at every waypoint)",
        "s",
        ">= 0, <= half the shorter segment",
        ge=0,
    )
    t_start: float = F(0.0, "Start time of the move", "s", ">= 0", ge=0)
    heights: Heights = F("ground", _HEIGHTS, allowed="'ground' or 'track'")


class Path3DTableSpec(_Section):
    """``[motion.path3d] type = "table"``: a 3D payload path through samples
    (motion.paths3d.TablePath3D)."""

    type: Literal["table"]
    coordinates: Literal["cartesian", "cylindrical"] = F(
        "cartesian",
        "Columns of the table: 'cartesian' t, x, y, z (ground frame) or 'cylindrical' "
        "t, r, theta, z (radius along the jib, slew angle counter-clockwise from +x)",
        allowed="'cartesian' or 'cylindrical'",
    )
    csv: PathStr | None = F(
        None,
        "CSV file with header 't,x,y,z' (or 't,r,theta,z'; SI units: s, m, rad) relative "
        "to the scenario file",
        allowed="a readable CSV file (regular file, <= 16 MiB, <= 50000 rows); or give the "
        "inline arrays",
    )
    t: tuple[float, ...] | None = F(None, "Inline times", "s", "strictly increasing, >= 3")
    x: tuple[float, ...] | None = F(None, "Inline x values (cartesian)", "m", "as many as t")
    y: tuple[float, ...] | None = F(None, "Inline y values (cartesian)", "m", "as many as t")
    r: tuple[float, ...] | None = F(None, "Inline radii (cylindrical)", "m", "as many as t")
    theta: tuple[float, ...] | None = F(
        None, "Inline slew angles (cylindrical)", "rad", "as many as t"
    )
    z: tuple[float, ...] | None = F(None, "Inline payload heights", "m", "as many as t")
    kind: TableKind = F(
        "rest",
        "Interpolation of each column (see the trolley/hoist table)",
        allowed="'rest', 'clamped', 'natural'",
    )
    heights: Heights = F("ground", _HEIGHTS, allowed="'ground' or 'track'")

    @model_validator(mode="after")
    def _one_source(self) -> Any:
        cols = ("t", "x", "y", "z") if self.coordinates == "cartesian" else ("t", "r", "theta", "z")
        others = [c for c in ("x", "y", "r", "theta") if c not in cols]
        given = [c for c in cols if getattr(self, c) is not None]
        wrong = [c for c in others if getattr(self, c) is not None]
        if wrong:
            raise ScenarioError(
                f"{', '.join(wrong)}: not columns of coordinates = {self.coordinates!r}; "
                f"allowed: {', '.join(cols)}"
            )
        if (self.csv is None) != (len(given) == len(cols)) or (self.csv is not None and given):
            raise ScenarioError(
                f"give either csv = 'file.csv' (header {','.join(cols)!r}) or all of the "
                f"inline arrays {', '.join(cols)}"
            )
        return self


Path3DSpecs = Annotated[Path3DSpec | Path3DTableSpec, Field(discriminator="type")]


# --- the slewing drive (issue 13): a speed command through the drive's limits ---------
MAX_DRIVE_COMMANDS = 50_000  # as many as a motion table's rows (motion.tables)


class SlewDriveLaw(_Section):
    """``[motion.slew] type = "drive"``: the slewing drive commanded by speed
    (motion.speed_drive.CommandedDrive; the crane's limits in validate.check_slew)."""

    type: Literal["drive"]
    start: float = F(0.0, "Slew angle at rest before the first command", "rad")
    v_max: float = F(
        ...,
        "Drive's top speed",
        "rad/s",
        "> 0 and <= the crane's slew speed (0.0838 rad/s = 0.8 rpm)",
        gt=0,
    )
    a_max: float = F(
        ...,
        "Drive's acceleration limit",
        "rad/s^2",
        "> 0 and <= the crane's slew acceleration (0.01 rad/s^2)",
        gt=0,
    )
    j_max: float | None = F(
        None,
        "Jerk limit of the speed changes (none: no jerk limit)",
        "rad/s^3",
        "> 0; not with tau",
        gt=0,
    )
    tau: float = F(
        0.0,
        "Time constant of the drive's first-order speed lag (0: no lag)",
        "s",
        "0 <= tau <= 60; not with j_max",
        ge=0,
        le=60,
    )
    t: tuple[float, ...] | None = F(
        None,
        "Command times (the command steps to speed[k] at t[k] and holds it)",
        "s",
        f">= 0, strictly increasing, 1 .. {MAX_DRIVE_COMMANDS} values; or give csv",
    )
    speed: tuple[float, ...] | None = F(
        None,
        "Speed commands (signed; counter-clockwise from above > 0)",
        "rad/s",
        "as many as t, abs(speed) <= v_max",
    )
    csv: PathStr | None = F(
        None,
        "CSV file of the commands, header 't,speed' (s, rad/s), relative to the scenario file",
        allowed="a readable CSV file (regular file, <= 16 MiB, <= 50000 rows); or give t and speed",
    )

    @model_validator(mode="after")
    def _consistent(self) -> Any:
        inline = (self.t is not None, self.speed is not None)
        if (self.csv is None) != all(inline) or (self.csv is not None and any(inline)):
            raise ScenarioError(
                "give either csv = 'file.csv' (columns t, speed) or both inline "
                "arrays t = [...] [s] and speed = [...] [rad/s]"
            )
        if self.j_max is not None and self.tau > 0:
            raise ScenarioError(
                f"j_max = {self.j_max} rad/s^3 and tau = {self.tau} s; allowed: "
                "one of them (the lag already smooths the speed)"
            )
        if self.t is not None and self.speed is not None:
            for msg in drive_command_problems(self.t, self.speed, self.v_max, "motion.slew"):
                raise ScenarioError(msg)
        return self


def drive_command_problems(
    t: Sequence[float], speed: Sequence[float], v_max: float, where: str
) -> list[str]:
    """The problems of a drive's speed commands (times t [s], speeds [rad/s]): each
    names the key, the row and the allowed range."""
    if not 1 <= len(t) <= MAX_DRIVE_COMMANDS:
        return [f"{where}.t: {len(t)} values; allowed: 1 .. {MAX_DRIVE_COMMANDS}"]
    if len(speed) != len(t):
        return [f"{where}.speed: {len(speed)} values but t has {len(t)}; allowed: as many as t"]
    if t[0] < 0:
        return [f"{where}.t[0]: {t[0]!r} s; allowed: >= 0"]
    for k in range(1, len(t)):
        if not t[k] > t[k - 1]:
            return [
                f"{where}.t[{k}]: {t[k]!r} s after t[{k - 1}] = {t[k - 1]!r} s; allowed: "
                "strictly increasing times"
            ]
    for k, v in enumerate(speed):
        if abs(v) > v_max:
            return [
                f"{where}.speed[{k}]: {v!r} rad/s at t = {t[k]!r} s; allowed: |speed| <= "
                f"v_max = {v_max!r} rad/s"
            ]
    return []


SlewLawSpec = Annotated[
    ConstantLaw | TrapezoidalLaw | JerkLimitedLaw | ConstantSpeedLaw | TableLaw | SlewDriveLaw,
    Field(discriminator="type"),
]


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
    slew: SlewLawSpec | None = F(
        None,
        "Slew angle law theta(t) about the mast (values in rad, rates in rad/s; "
        "counter-clockwise from above, 0 = jib along +x), or the slewing drive "
        "(type = 'drive')",
        "rad",
        "with path or trolley + hoist; not with path3d",
    )
    path3d: Path3DSpecs | None = F(
        None,
        "Ideal payload path in 3D (the trolley, slew and hoist laws follow from it): "
        "waypoints or a table (CSV)",
        allowed="a path3d table; not with path, trolley, hoist or slew",
    )

    @model_validator(mode="after")
    def _one_style(self) -> Any:
        if self.path3d is not None:
            given = [
                n for n in ("path", "trolley", "hoist", "slew") if getattr(self, n) is not None
            ]
            if given:
                raise ScenarioError(
                    f"motion: give either path3d = {{...}} or the other motion keys, not "
                    f"both (also given: {', '.join(given)})"
                )
            return self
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
    def _newmark(self) -> Any:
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


# --- wind (issue 16; docs/wind.md): built into a WindField and RopeAero by scenario/wind.py
IN_SERVICE_WIND = 20.0  # m/s: the T8063's in-service limit, the 3-s gust at jib height


class WindSection(_Section):
    speed: float = F(
        0.0, "Mean wind speed at the reference height", "m/s", "0 <= v <= 60", ge=0, le=60
    )
    direction: float = F(
        0.0,
        "Direction the wind blows towards, from +x counter-clockwise seen from above "
        "(0: along the jib at zero slew)",
        "deg",
        "-360 .. 360",
        ge=-360,
        le=360,
    )
    reference_height: float = F(
        10.0, "Height of the reference speed above the ground", "m", "0 < z <= 300", gt=0, le=300
    )
    profile: Literal["power", "log"] = F(
        "power", "Mean speed over height: power law or logarithmic", allowed="'power' or 'log'"
    )
    alpha: float = F(0.2, "Power-law exponent (IEC 61400-1: 0.2)", "-", "0 .. 1", ge=0, le=1)
    roughness: float = F(
        0.05, "Roughness length z0 of the log profile", "m", "1e-5 <= z0 <= 0.5", ge=1e-5, le=0.5
    )
    turbulence: float = F(
        0.0, "Turbulence intensity sigma_u / U_ref", "-", "0 .. 0.5", ge=0, le=0.5
    )
    spectrum: Literal["kaimal", "von_karman"] = F(
        "kaimal",
        "Turbulence spectrum (IEC 61400-1 Kaimal, or isotropic von Karman)",
        allowed="'kaimal' or 'von_karman'",
    )
    length_scale: float | None = F(
        None,
        "Turbulence scale parameter Lambda_1 (none: IEC 0.7 z_ref below 60 m, else 42 m)",
        "m",
        "0 < L <= 500",
        gt=0,
        le=500,
    )
    seed: int = F(
        0, "Seed of the turbulence (reproducible)", "-", "0 .. 2^32 - 1", ge=0, le=2**32 - 1
    )
    sample_dt: float = F(
        0.2, "Time step of the turbulence samples", "s", "0.01 .. 1", ge=0.01, le=1
    )
    grid_dz: float = F(
        2.5, "Height spacing of the turbulence grid", "m", "0.5 .. 20", ge=0.5, le=20
    )
    gust_amplitude: float = F(
        0.0, "IEC extreme operating gust V_gust (0: none)", "m/s", "0 .. 30", ge=0, le=30
    )
    gust_start: float = F(0.0, "Start of the gust", "s", ">= 0", ge=0)
    gust_period: float = F(10.5, "Duration of the gust (IEC: 10.5 s)", "s", "1 .. 60", ge=1, le=60)
    table: PathStr | None = F(
        None,
        "CSV file with columns t [s] and U [m/s]: the reference speed over time (replaces speed)",
        allowed="a readable CSV file",
    )
    rho_air: float = F(1.25, "Air density", "kg/m^3", "1.0 .. 1.5", ge=1.0, le=1.5)
    CdA: float = F(1.0, "Drag area Cd A of the hook and payload", "m^2", "0 .. 200", ge=0, le=200)
    rope_Cdn: float = F(1.2, "Rope drag coefficient across the rope", "-", "0 .. 3", ge=0, le=3)
    rope_Cdt: float = F(
        0.01,
        "Rope skin-friction coefficient along the rope (on pi d)",
        "-",
        "0 .. 0.5",
        ge=0,
        le=0.5,
    )
    rope_diameter: float | None = F(
        None, "Rope diameter for the drag (none: 2 rope.radius)", "m", "0 < d <= 0.2", gt=0, le=0.2
    )
    in_service_limit: float = F(
        IN_SERVICE_WIND,
        "In-service wind limit of the crane: the 3-s gust at jib height (crane data)",
        "m/s",
        "5 .. 60",
        ge=5,
        le=60,
    )
    exceedance: bool = F(
        False,
        "The scenario studies a wind above the in-service limit (else that is an error)",
        allowed="true/false",
    )


# --- [payload]: hook block and payload as rigid bodies on slings (docs/payload.md) -----
Vec3 = tuple[float, float, float]


def _one_shape(where: str, box: Vec3 | None, inertia: Vec3 | None) -> None:
    """Exactly one of box / inertia, and an inertia of a body with volume."""
    if (box is None) == (inertia is None):
        raise ScenarioError(
            f"{where}: give exactly one of box (edges [a, b, c] in m) and inertia "
            f"(principal moments [Jx, Jy, Jz] in kg m^2)"
        )
    if box is not None and not all(d > 0 for d in box):
        raise ScenarioError(f"{where}.box: {list(box)}; allowed: three edges > 0 m")
    if inertia is not None:
        J = sorted(inertia)
        if not (J[0] > 0 and J[2] < J[0] + J[1]):
            raise ScenarioError(
                f"{where}.inertia: {list(inertia)} kg m^2; allowed: each > 0 and smaller "
                f"than the sum of the other two (a body with volume)"
            )


class SlingSpec(_Section):
    attach: Vec3 = F(
        ..., "Attachment point on the payload, body axes, from its centre of mass", "m"
    )
    length: float = F(..., "Unstretched sling length", "m", "0 < L <= 100", gt=0, le=100)
    EA: float | None = F(
        None, "Axial stiffness (none: payload.sling_EA)", "N", "1e3 .. 1e11", ge=1e3, le=1e11
    )
    breaking_load: float | None = F(
        None,
        "Tension at which the sling breaks: a run that reaches it ends with status "
        "'sling-overloaded' (none: EA times payload.sling_breaking_strain)",
        "N",
        "1e2 .. 1e9",
        ge=1e2,
        le=1e9,
    )
    working_load_limit: float | None = F(
        None,
        "Largest tension it may carry in service: above it the run warns "
        "(sling-above-working-load) and goes on (none: the breaking load over "
        "payload.sling_design_factor)",
        "N",
        "1e2 .. 1e9, at most the breaking load",
        ge=1e2,
        le=1e9,
    )
    hook_point: int = F(
        0,
        "Index of the hook point it hangs from (payload.hook_block.hook_points; "
        "0 with the point hook)",
        allowed=">= 0 and < the number of hook points",
        ge=0,
    )


class HookBlockSection(_Section):
    box: Vec3 | None = F(None, "Edges of the block as a box (or inertia)", "m", "> 0")
    inertia: Vec3 | None = F(
        None, "Principal moments of inertia along the block's axes (or box)", "kg m^2", "> 0"
    )
    rope_point: Vec3 = F(
        (0.0, 0.0, 0.5),
        "Where the rope's bottom node pins the block (body axes, from its centre of mass)",
        "m",
    )
    hook_points: tuple[Vec3, ...] = F(
        ((0.0, 0.0, -0.5),),
        "The points the slings hang from (body axes; two or more: a lifting beam)",
        "m",
        "1 .. 8 points",
        min_length=1,
        max_length=8,
    )
    # drag in [wind] (docs/payload.md §2): Cd A on the block's points instead of wind.CdA
    drag_coefficient: float = F(
        1.0, "Drag coefficient of the hook block (with drag_area, in [wind])", "-", "0 .. 3",
        ge=0, le=3,
    )  # fmt: skip
    drag_area: float = F(
        0.0,
        "Projected area of the hook block facing the wind (0: the block's drag is wind.CdA "
        "on the rope's end)",
        "m^2",
        "0 .. 50; > 0 only with wind.CdA = 0",
        ge=0,
        le=50,
    )

    @model_validator(mode="after")
    def _shape(self) -> Any:
        _one_shape("payload.hook_block", self.box, self.inertia)
        return self


class PayloadSection(_Section):
    mass: float = F(
        ...,
        "Payload mass as a rigid body (use instead of hook.payload_mass; checked against "
        "the load chart)",
        "kg",
        "0 < m <= 20000",
        gt=0,
        le=20000,
    )
    box: Vec3 | None = F(None, "Edges of the payload as a homogeneous box (or inertia)", "m", "> 0")
    inertia: Vec3 | None = F(
        None, "Principal central moments of inertia along the body axes (or box)", "kg m^2", "> 0"
    )
    yaw: float = F(
        0.0, "Initial turn of the payload (and hook block) about z", "rad", "-7 .. 7", ge=-7, le=7
    )
    sling_EA: float = F(
        5e7, "Default axial stiffness of the slings", "N", "1e3 .. 1e11", ge=1e3, le=1e11
    )
    rigidity_frequency: float = F(
        100.0,
        "Lowest deformation frequency of the bars that keep the bodies rigid",
        "Hz",
        "10 .. 1000",
        ge=10,
        le=1000,
    )
    slack_strain: float = F(
        1e-4, "Tension-only blend strain of the slings", "-", "0 < eps <= 1e-2", gt=0, le=1e-2
    )
    sling_breaking_strain: float = F(
        0.02,
        "Axial strain at which a sling without its own breaking_load breaks (its breaking "
        "load is EA times this): a run that reaches it ends with status 'sling-overloaded'",
        "-",
        "0 < eps <= 0.2",
        gt=0,
        le=0.2,
    )
    sling_design_factor: float = F(
        5.0,
        "Design factor of the slings: a sling without its own working_load_limit may carry "
        "its breaking load over this in service (5: EN 13414-1 and ASME B30.9 for steel "
        "wire rope slings)",
        "-",
        "1 .. 20",
        ge=1,
        le=20,
    )
    sling_break: Literal["stop", "drop"] = F(
        "stop",
        "What a sling above its breaking load does: 'stop' ends the run "
        "(sling-overloaded); 'drop' breaks it (it carries nothing from then on) and the "
        "run goes on with the others, or the payload falls",
        allowed="'stop' or 'drop' ('drop': single-fall reeving only)",
    )
    # the slings' material damping (docs/payload.md §2; 0: elastic slings)
    sling_damping_time: float = F(
        0.0, "Kelvin-Voigt damping time of the slings on their axial strain rate", "s",
        "0 <= t <= 1", ge=0, le=1,
    )  # fmt: skip
    slings: tuple[SlingSpec, ...] = F(
        ..., "The slings ([[payload.slings]] tables)", allowed="1 .. 8", min_length=1, max_length=8
    )
    hook_block: HookBlockSection | None = F(
        None,
        "The hook block as a rigid body of mass hook.hook_mass (none: today's point-mass hook)",
    )
    # drag in [wind] (docs/payload.md §2): Cd A shared by the payload's four points
    drag_coefficient: float = F(
        1.0, "Drag coefficient of the payload (with drag_area, in [wind])", "-", "0 .. 3",
        ge=0, le=3,
    )  # fmt: skip
    drag_area: float = F(
        0.0, "Projected area of the payload facing the wind", "m^2", "0 .. 200", ge=0, le=200
    )
    # what motion.path / motion.path3d places (docs/payload.md §5, "Planning")
    path_point: Literal["rope_end", "payload"] = F(
        "rope_end",
        "The point motion.path or motion.path3d gives: the rope's end, or the payload's "
        "centre of mass (the drives then planned with the rigging's drop)",
        allowed="'rope_end' or 'payload' (with motion.path or motion.path3d)",
    )

    @model_validator(mode="after")
    def _checks(self) -> Any:
        _one_shape("payload", self.box, self.inertia)
        n_hp = 1 if self.hook_block is None else len(self.hook_block.hook_points)
        for k, sg in enumerate(self.slings):
            if sg.hook_point >= n_hp:
                raise ScenarioError(
                    f"payload.slings[{k}].hook_point: {sg.hook_point}; allowed: 0 .. {n_hp - 1} "
                    f"(the number of hook points"
                    + (")" if self.hook_block else "; the point hook has one)")
                )
            EA = self.sling_EA if sg.EA is None else sg.EA
            brk = EA * self.sling_breaking_strain if sg.breaking_load is None else sg.breaking_load
            if sg.working_load_limit is not None and sg.working_load_limit > brk:
                raise ScenarioError(
                    f"payload.slings[{k}].working_load_limit: {sg.working_load_limit:g} N is "
                    f"above the sling's breaking load {brk:g} N; allowed: 1e2 .. {brk:g} N"
                )
        return self


# --- [winch] (issue 14, docs/winch.md): the hoist winch as a drive ---------------------
class WinchCommand(_Section):
    """The drum speed command: a piecewise-linear table, end values held."""

    times: list[float] = F(..., "Times of the table, strictly increasing", "s", "finite")
    speeds: list[float] = F(
        ..., "Drum speeds at the times (+ hoists)", "rad/s", "|w| <= 100", min_length=1
    )

    @model_validator(mode="after")
    def _table(self) -> WinchCommand:
        if len(self.times) != len(self.speeds):
            raise ValueError(
                f"times has {len(self.times)} entries, speeds {len(self.speeds)}: "
                "they must have the same length"
            )
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError(f"times = {self.times}: must increase strictly [s]")
        if any(abs(w) > 100.0 for w in self.speeds):
            raise ValueError(f"speeds = {self.speeds}: |speed| must be <= 100 rad/s")
        return self


class WinchSection(_Section):
    """The winch drive (system/winch.py; docs/winch.md). With this table the rope's
    length is the drum's; [motion]'s hoist (or path) is the reference: the ideal path
    and the start length L(0)."""

    drum_radius: float = F(..., "Drum radius (to the rope's centre)", "m", "0 < r <= 2", gt=0, le=2)
    drum_inertia: float = F(..., "Drum inertia", "kg m^2", "0 .. 1e6", ge=0, le=1e6)
    motor_inertia: float = F(0.0, "Motor inertia (motor side)", "kg m^2", "0 .. 1e3", ge=0, le=1e3)
    gear_ratio: float = F(1.0, "Motor speed / drum speed", "-", "1 .. 1000", ge=1, le=1000)
    rated_torque: float = F(
        ..., "Motor torque up to the base speed (motor side)", "N m", "0 < T <= 1e6", gt=0, le=1e6
    )
    base_speed: float = F(
        ..., "Motor base speed (constant power above)", "rad/s", "0 < w <= 1e4", gt=0, le=1e4
    )
    kp: float = F(
        ..., "Speed loop proportional gain (drum side)", "N m s/rad", "0 .. 1e9", ge=0, le=1e9
    )
    ki: float = F(
        0.0, "Speed loop integral gain (drum side)", "N m/rad", "0 .. 1e10", ge=0, le=1e10
    )
    brake_torque: float = F(
        0.0, "Brake holding torque (drum side)", "N m", "0 .. 1e8", ge=0, le=1e8
    )
    brake_slip_speed: float = F(
        1e-3, "Brake regularisation speed", "rad/s", "1e-6 .. 1", ge=1e-6, le=1.0
    )
    fault_time: float | None = F(
        None, "Time of a drive fault (motor off, brake on); none: no fault", "s", ">= 0", ge=0
    )
    falls: int = F(1, "Rope falls between trolley and hook", "-", "1 .. 8", ge=1, le=8)
    anti_windup: bool = F(
        False,
        "Hold the speed loop's integral at the torque limit while the motor is clipped "
        "(back-calculation after each step, docs/winch.md); false: no anti-windup",
        "-",
        "true or false",
    )
    command: WinchCommand


# --- the trolley drive (issue 14, docs/trolley.md): s_T a coordinate of the DAE --------
class TrolleyCommand(_Section):
    """The trolley speed command: a piecewise-linear table, end values held."""

    times: list[float] = F(..., "Times of the table, strictly increasing", "s", "finite")
    speeds: list[float] = F(
        ..., "Trolley speeds at the times (+ out along the jib)", "m/s", "|v| <= 5", min_length=1
    )

    @model_validator(mode="after")
    def _table(self) -> TrolleyCommand:
        if len(self.times) != len(self.speeds):
            raise ValueError(
                f"times has {len(self.times)} entries, speeds {len(self.speeds)}: "
                "they must have the same length"
            )
        if any(not math.isfinite(t) for t in self.times):
            raise ValueError(f"times = {self.times}: must be finite [s]")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError(f"times = {self.times}: must increase strictly [s]")
        if any(not abs(v) <= 5.0 for v in self.speeds):
            raise ValueError(f"speeds = {self.speeds}: |speed| must be <= 5 m/s")
        return self


class TrolleyDriveSection(_Section):
    """The trolley drive (system/trolley_drive.py; docs/trolley.md): the winch's motor,
    torque-speed curve, PI speed loop and brake through a gear and a wheel (or rope
    drum), with rolling resistance. With this table the trolley's position is the
    drive's; [motion]'s trolley law is the reference: the ideal path and the start."""

    wheel_radius: float = F(
        ..., "Wheel (or rope-drum) radius: travel per radian", "m", "0 < r <= 1", gt=0, le=1
    )
    drum_inertia: float = F(..., "Wheel / drum inertia", "kg m^2", "0 .. 1e5", ge=0, le=1e5)
    motor_inertia: float = F(0.0, "Motor inertia (motor side)", "kg m^2", "0 .. 1e3", ge=0, le=1e3)
    gear_ratio: float = F(1.0, "Motor speed / wheel speed", "-", "1 .. 1000", ge=1, le=1000)
    rated_torque: float = F(
        ..., "Motor torque up to the base speed (motor side)", "N m", "0 < T <= 1e5", gt=0, le=1e5
    )
    base_speed: float = F(
        ..., "Motor base speed (constant power above)", "rad/s", "0 < w <= 1e4", gt=0, le=1e4
    )
    kp: float = F(
        ..., "Speed loop proportional gain (wheel side)", "N m s/rad", "0 .. 1e9", ge=0, le=1e9
    )
    ki: float = F(
        0.0, "Speed loop integral gain (wheel side)", "N m/rad", "0 .. 1e10", ge=0, le=1e10
    )
    brake_torque: float = F(
        0.0, "Brake holding torque (wheel side)", "N m", "0 .. 1e7", ge=0, le=1e7
    )
    brake_slip_speed: float = F(
        1e-3, "Brake regularisation speed (wheel side)", "rad/s", "1e-6 .. 1", ge=1e-6, le=1.0
    )
    fault_time: float | None = F(
        None, "Time of a drive fault (motor off, brake on); none: no fault", "s", ">= 0", ge=0
    )
    rolling_resistance: float = F(
        0.0, "Rolling resistance coefficient (of the wheel load)", "-", "0 .. 0.1", ge=0, le=0.1
    )
    rolling_speed: float = F(
        1e-2, "Rolling resistance regularisation speed", "m/s", "1e-4 .. 1", ge=1e-4, le=1.0
    )
    # the drive through the trolley rope (docs/trolley.md §9): "wheel" keeps the drum
    # turning with the trolley; "rope" makes the drum angle a coordinate of its own
    transmission: Literal["wheel", "rope"] = F(
        "wheel",
        "Wheel: drum turns with the trolley; rope: drum pulls it by the trolley rope's runs",
        "-",
        "'wheel', 'rope'",
    )
    rope_ea: float | None = F(
        None, "Trolley rope axial stiffness EA (required with rope)", "N", "0 < EA <= 1e9",
        gt=0, le=1e9,
    )  # fmt: skip
    rope_pretension: float | None = F(
        None, "Trolley rope pretension of both runs at the start (required with rope)", "N",
        "0 < T0 <= 1e6", gt=0, le=1e6,
    )  # fmt: skip
    rope_drum_position: float = F(
        0.0, "Trolley rope drum position along the track", "m", "-50 .. 100", ge=-50, le=100
    )
    rope_head_position: float = F(
        80.0, "Jib-head sheave position along the track", "m", "-50 .. 200", ge=-50, le=200
    )
    rope_damping: float = F(
        0.0, "Trolley rope axial damping time (force beta EA/L e')", "s", "0 .. 1", ge=0, le=1
    )
    command: TrolleyCommand


# --------------------------------------------------------------------------------------
# --- the site's obstacles (issue 13): the payload path checked against them ----------
MAX_OBSTACLES = 100
Point3 = tuple[float, float, float]


class BoxObstacle(_Section):
    type: Literal["box"]
    name: NameStr = F(
        ..., "Obstacle name (in messages and the summary)", allowed=_NAME_CHARS, min_length=1
    )
    min: Point3 = F(..., "Lower corner [x, y, z] (ground frame)", "m", "< max on every axis")
    max: Point3 = F(..., "Upper corner [x, y, z] (ground frame)", "m", "> min on every axis")

    @model_validator(mode="after")
    def _ordered(self) -> Any:
        for ax, a, b in zip("xyz", self.min, self.max):
            if not b > a:
                raise ScenarioError(
                    f"max: {ax} = {b!r} m is not above min's {a!r} m; allowed: max > min on "
                    "every axis"
                )
        return self


class CylinderObstacle(_Section):
    type: Literal["cylinder"]
    name: NameStr = F(
        ..., "Obstacle name (in messages and the summary)", allowed=_NAME_CHARS, min_length=1
    )
    center: Point = F(..., "Axis position [x, y] (ground frame; vertical axis)", "m")
    radius: float = F(..., "Radius", "m", "0 < r <= 1000", gt=0, le=1000)
    z_min: float = F(0.0, "Bottom height", "m", "< z_max")
    z_max: float = F(..., "Top height", "m", "> z_min")

    @model_validator(mode="after")
    def _ordered(self) -> Any:
        if not self.z_max > self.z_min:
            raise ScenarioError(
                f"z_max: {self.z_max!r} m is not above z_min = {self.z_min!r} m; allowed: "
                "z_max > z_min"
            )
        return self


ObstacleSpec = Annotated[BoxObstacle | CylinderObstacle, Field(discriminator="type")]


class SiteSection(_Section):
    """``[site]``: obstacles the payload must keep clear of (scenario/site.py checks)."""

    clearance: float = F(
        1.0,
        "Clearance the payload's envelope and the rope must keep from every obstacle",
        "m",
        "0 <= c <= 100",
        ge=0,
        le=100,
    )
    payload_radius: float = F(
        1.0,
        "Radius of the sphere about the payload point that holds the hook block and the "
        "payload (their size)",
        "m",
        "0 <= r <= 50",
        ge=0,
        le=50,
    )
    obstacles: tuple[ObstacleSpec, ...] = F(
        (),
        "Obstacles: { type = 'box', name, min = [x, y, z], max = [x, y, z] } or "
        "{ type = 'cylinder', name, center = [x, y], radius, z_min, z_max }",
        allowed=f"at most {MAX_OBSTACLES}, names unique",
        max_length=MAX_OBSTACLES,
    )

    @model_validator(mode="after")
    def _unique(self) -> Any:
        names = [o.name for o in self.obstacles]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ScenarioError(
                f"the obstacle name(s) {dup} are given twice; allowed: unique names"
            )
        return self


class Scenario(_Section):
    """A complete, validated scenario (frozen): data only (see the module docstring)."""

    scenario: ScenarioSection
    structure: StructureSection = StructureSection()
    rope: RopeSection = RopeSection()
    hook: HookSection = HookSection()
    trolley: TrolleySection = TrolleySection()
    hoist: HoistSection | None = None  # [hoist]: reeving (docs/hoisting.md); None: single
    motion: MotionSection
    solver: SolverSection = SolverSection()
    output: OutputSection = OutputSection()
    wind: WindSection | None = None  # no [wind] table: no air (docs/wind.md)
    site: SiteSection | None = None  # no [site] table: no obstacles (docs/scenarios.md)
    payload: PayloadSection | None = None  # no [payload]: the point-mass hook (docs/payload.md)
    winch: WinchSection | None = None  # no [winch] table: the prescribed hoist
    trolley_drive: TrolleyDriveSection | None = None  # none: the prescribed trolley law

    _base_dir: str = PrivateAttr(default="")

    @property
    def base_dir(self) -> pathlib.Path:
        """The folder that relative CSV paths start from (the scenario file's)."""
        return pathlib.Path(self._base_dir or ".")

    def file_path(self, name: str) -> pathlib.Path:
        """The path of a file the scenario names (a CSV table): relative to
        :attr:`base_dir` unless absolute."""
        p = pathlib.Path(name)
        return p if p.is_absolute() else self.base_dir / p

    @property
    def payload_weight(self) -> float:
        """The payload's weight [N] (checked against the load chart)."""
        rigid = 0.0 if self.payload is None else self.payload.mass  # [payload] (docs/payload.md)
        return (self.hook.payload_mass + rigid) * lc.G

    @model_validator(mode="after")
    def _remember_base_dir(self, info: ValidationInfo) -> Scenario:
        ctx = info.context or {}
        self._base_dir = str(ctx.get("base_dir", "") or "")
        return self
