"""The campaign file's schema: pydantic models of a validated campaign (data only).

A campaign is a base scenario plus factors sampled by a design, crossed with the
controllers and the plants (docs/campaigns.md). Every key carries its unit and allowed
range (shown in the errors, :mod:`cranedyn.scenario.errors`); unknown keys are refused.
What needs the scenario schema (does a factor's key exist, is its range allowed there)
is checked by :mod:`.design`, which builds the cases' scenarios.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..control.sensors import MEASUREMENTS
from ..scenario.errors import ScenarioError

__all__ = [
    "CONTROLLER_TYPES",
    "CampaignFile",
    "CampaignSection",
    "ControllerSpec",
    "DesignSection",
    "FactorSpec",
    "RunSection",
    "SensorSpec",
]

# the baseline controllers a campaign can name (cranedyn.control; docs/control.md)
CONTROLLER_TYPES = ("open-loop", "zv", "zvd", "smoother", "lowpass", "pd", "lqr")
MAX_CASES = 1_000_000
MAX_SEED = 2**63 - 1

Scalar = float | int | str | bool


def F(default: Any, desc: str, unit: str = "-", allowed: str = "", **kw: Any) -> Any:
    """A Field whose description and json_schema_extra carry unit and allowed range."""
    d = desc.rstrip(".") + f". Unit: {unit}."
    if allowed:
        d += f" Allowed: {allowed}."
    return Field(default, description=d, json_schema_extra={"unit": unit, "allowed": allowed}, **kw)


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class CampaignSection(_Section):
    name: str = F(..., "Campaign name", allowed="1 .. 200 printable characters", min_length=1)
    description: str = F("", "Free text", allowed="text")
    seed: int = F(
        0,
        "Seed of the design's sampling and of every case's noise (and wind) seed",
        allowed=f"0 .. {MAX_SEED}",
        ge=0,
        le=MAX_SEED,
    )

    @field_validator("name")
    @classmethod
    def _printable(cls, v: str) -> str:
        if len(v) > 200 or not v.isprintable():
            raise ValueError("allowed: 1 .. 200 printable characters (no control characters)")
        return v


class BaseSection(_Section):
    scenario: str = F(
        ...,
        "Base scenario: a built-in name or a scenario TOML file (relative to the campaign file)",
        allowed="a built-in (cranedyn scenarios) or a file",
        min_length=1,
    )
    set: dict[str, Any] = F(
        {},
        "Scenario keys set on every case (dotted keys, an index in brackets: "
        "'motion.path.start[1]')",
        allowed="scenario keys (docs/scenarios.md)",
    )


class ControllerSpec(_Section):
    type: Literal[CONTROLLER_TYPES] = F(  # type: ignore[valid-type]
        ..., "Baseline controller", allowed=", ".join(CONTROLLER_TYPES)
    )
    name: str | None = F(
        None, "Label in the tables (default: the type)", allowed="1 .. 60 characters [A-Za-z0-9_.-]"
    )
    params: dict[str, Scalar | list[float]] = F(
        {}, "Keyword arguments of the controller's constructor (docs/control.md)"
    )

    @field_validator("name")
    @classmethod
    def _label(cls, v: str | None) -> str | None:
        if v is not None and not (0 < len(v) <= 60 and all(c.isalnum() or c in "_.-" for c in v)):
            raise ValueError("allowed: 1 .. 60 characters of letters, digits, '_', '.', '-'")
        return v

    @property
    def label(self) -> str:
        """The controller's name in the tables and folders."""
        return self.name or self.type


class RunSection(_Section):
    kind: Literal["closed-loop", "scenario"] = F(
        "closed-loop",
        "What a case is: 'closed-loop' a controller on a plant (cranedyn compare's runs, "
        "LoopResult.write), 'scenario' the scenario's own motion (cranedyn run's results folder)",
        allowed="'closed-loop' or 'scenario'",
    )
    plants: tuple[Literal["flexible", "rigid"], ...] = F(
        ("flexible",),
        "Plants every sample runs on (closed-loop): the flexible crane of the scenario, "
        "the rigid reference pendulum",
        allowed="'flexible', 'rigid' (one or both)",
        min_length=1,
    )
    period: float = F(0.1, "Control period", "s", "0 < period <= 10", gt=0, le=10)
    t_end: float | Literal["auto", "scenario"] = F(
        "scenario",
        "Simulated time: 'scenario' its t_end; 'auto' the motion end + 3 sway periods "
        "(at least the scenario's t_end, as cranedyn compare --t-end auto); or seconds",
        "s",
        "'scenario', 'auto' or 0 < t_end <= 3600",
    )

    controllers: tuple[str | ControllerSpec, ...] = F(
        ("open-loop",),
        "Controllers every sample runs with (closed-loop): type names, or tables "
        "{type, name, params}",
        allowed=", ".join(CONTROLLER_TYPES),
        min_length=1,
    )

    @field_validator("controllers")
    @classmethod
    def _controllers(cls, v: tuple[Any, ...]) -> tuple[ControllerSpec, ...]:
        out = []
        for c in v:
            if isinstance(c, str):
                if c not in CONTROLLER_TYPES:
                    raise ValueError(
                        f"unknown controller {c!r}; allowed: {', '.join(CONTROLLER_TYPES)}"
                    )
                c = ControllerSpec(type=c)
            out.append(c)
        labels = [c.label for c in out]
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise ValueError(f"controller label(s) {dup} used twice; allowed: give each a name")
        return tuple(out)

    @field_validator("t_end")
    @classmethod
    def _t_end(cls, v: Any) -> Any:
        if isinstance(v, float) and not (0 < v <= 3600):
            raise ValueError("allowed: 'scenario', 'auto' or 0 < t_end <= 3600 [s]")
        return v

    @field_validator("plants")
    @classmethod
    def _unique(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        if len(set(v)) != len(v):
            raise ValueError("a plant is named twice; allowed: each of 'flexible', 'rigid' once")
        return v


class SensorSpec(_Section):
    noise: float = F(
        0.0, "Gaussian noise standard deviation", "unit of the measurement", ">= 0", ge=0
    )
    delay: float = F(0.0, "Delay (rounded to whole control periods)", "s", "0 .. 60", ge=0, le=60)


class FactorSpec(_Section):
    key: str = F(
        ...,
        "What the factor sets: a scenario key ('hook.payload_mass', 'motion.path.start[1]'), "
        "'sensors.<measurement>.noise' / '.delay', or 'controller.<label>.<param>'",
        allowed="a scenario key, sensors.<measurement>.noise|delay, controller.<label>.<param>",
        min_length=1,
    )
    name: str | None = F(
        None, "Column name in the tables (default: the key)", allowed="1 .. 60 characters"
    )
    range: tuple[float, float] | None = F(
        None,
        "Interval [low, high] sampled (lhs, monte-carlo) or split into levels (grid)",
        "unit of the key",
        "low < high",
    )
    values: tuple[Scalar, ...] | None = F(
        None,
        "Discrete values (the grid's levels; lhs/monte-carlo pick one)",
        allowed=">= 1 values",
        min_length=1,
    )
    levels: int | None = F(
        None,
        "Grid levels over the range (evenly spaced, ends included)",
        allowed="2 .. 1000",
        ge=2,
        le=1000,
    )
    distribution: Literal["uniform", "log-uniform"] = F(
        "uniform",
        "How a range is sampled (log-uniform: uniform in log(value), needs low > 0)",
        allowed="'uniform' or 'log-uniform'",
    )

    @model_validator(mode="after")
    def _one_source(self) -> Any:
        if (self.range is None) == (self.values is None):
            raise ScenarioError(
                f"factors: {self.key!r}: give either range = [low, high] or values = [...]"
            )
        if self.range is not None:
            lo, hi = self.range
            if not lo < hi:
                raise ScenarioError(
                    f"factors: {self.key!r}: range = [{lo:g}, {hi:g}]; allowed: low < high"
                )
            if self.distribution == "log-uniform" and not lo > 0:
                raise ScenarioError(
                    f"factors: {self.key!r}: log-uniform range starts at {lo:g}; allowed: low > 0"
                )
        if self.levels is not None and self.range is None:
            raise ScenarioError(f"factors: {self.key!r}: levels = ... goes with range = [...]")
        return self

    @property
    def label(self) -> str:
        """The factor's column name."""
        return self.name or self.key


class DesignSection(_Section):
    type: Literal["grid", "lhs", "monte-carlo"] = F(
        "lhs",
        "How the factors are sampled: 'grid' every combination of the levels; 'lhs' a "
        "Latin hypercube (scipy.stats.qmc, seeded); 'monte-carlo' independent uniform draws",
        allowed="'grid', 'lhs' or 'monte-carlo'",
    )
    samples: int | None = F(
        None,
        "Number of samples (lhs, monte-carlo)",
        allowed=f"1 .. {MAX_CASES}",
        ge=1,
        le=MAX_CASES,
    )
    paired: bool = F(
        True,
        "Every controller and plant sees the same samples and noise seeds (a paired "
        "design); false: each controller draws its own",
        allowed="true/false",
    )
    replicates: int = F(
        1,
        "Noise seeds per sample (each replicate draws new sensor noise and, once the "
        "scenario has wind, a new wind seed)",
        allowed="1 .. 10000",
        ge=1,
        le=10000,
    )


class SeedsSection(_Section):
    wind: str | None = F(
        None,
        "Scenario key that receives each case's wind seed (e.g. 'wind.seed' once the "
        "scenario has a [wind] table); none: no wind seed",
        allowed="a scenario key of integer type",
    )


ControllerEntry = Annotated[ControllerSpec, Field()]


class CampaignFile(_Section):
    """A complete, validated campaign file (see the module docstring)."""

    campaign: CampaignSection
    base: BaseSection
    run: RunSection = RunSection()
    sensors: dict[str, SensorSpec] | None = F(
        None,
        "The crane's sensors: {measurement: {noise, delay}} (none: every measurement, ideal)",
        allowed=", ".join(MEASUREMENTS),
    )
    design: DesignSection = DesignSection()
    factors: tuple[FactorSpec, ...] = F((), "The factors (one table each)")
    seeds: SeedsSection = SeedsSection()

    @field_validator("sensors")
    @classmethod
    def _sensors(cls, v: dict[str, SensorSpec] | None) -> dict[str, SensorSpec] | None:
        bad = [k for k in (v or {}) if k not in MEASUREMENTS]
        if bad:
            raise ValueError(f"unknown measurement(s) {bad}; allowed: {', '.join(MEASUREMENTS)}")
        return v

    @model_validator(mode="after")
    def _design(self) -> Any:
        d = self.design
        if d.type in ("lhs", "monte-carlo") and d.samples is None:
            raise ScenarioError(
                f"design.samples: missing; allowed: 1 .. {MAX_CASES} (the {d.type} design's size)"
            )
        if d.type == "grid":
            if d.samples is not None:
                raise ScenarioError(
                    "design.samples: a grid's size is the product of its levels; "
                    "allowed: leave samples out, or type = 'lhs' / 'monte-carlo'"
                )
            bad = [f.key for f in self.factors if f.range is not None and f.levels is None]
            if bad:
                raise ScenarioError(
                    f"factors: {bad}: a grid needs levels = N with range = [...] (or values = [...])"
                )
        labels = [f.label for f in self.factors]
        dup = sorted({x for x in labels if labels.count(x) > 1})
        if dup:
            raise ScenarioError(f"factors: {dup} named twice; allowed: each key once (or a name)")
        n = self.n_samples * d.replicates * self.n_arms
        if n > MAX_CASES:
            raise ScenarioError(
                f"design: {n} cases (samples x replicates x controllers x plants); "
                f"allowed: at most {MAX_CASES}"
            )
        return self

    @property
    def controller_specs(self) -> tuple[ControllerSpec, ...]:
        """The controllers as specs (strings are turned into specs by the validator)."""
        return tuple(c for c in self.run.controllers if isinstance(c, ControllerSpec))

    @property
    def n_arms(self) -> int:
        """Controllers x plants (1 for scenario campaigns)."""
        if self.run.kind == "scenario":
            return 1
        return len(self.run.controllers) * len(self.run.plants)

    @property
    def n_samples(self) -> int:
        """Samples of the design (the grid: the product of its levels)."""
        d = self.design
        if d.type != "grid":
            return int(d.samples or 0)
        n = 1
        for f in self.factors:
            n *= len(f.values) if f.values is not None else int(f.levels or 1)
        return n

    @property
    def n_cases(self) -> int:
        return self.n_samples * self.design.replicates * self.n_arms


def finite(v: object) -> bool:
    """True for a finite float/int (not bool)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
