"""The scenario file's observables: points of the structure and of the rope to record.

``[output] points`` lists them (docs/outputs.md, "Observables"); each becomes one time
series per component in results.nc and timeseries.csv, with its unit::

    [output]
    points = [
      { type = "structure", name = "mast_top", node = 120 },
      { type = "structure", name = "jib_mid", near = [40.0, 0.0, 66.5], components = "xz" },
      { type = "rope", name = "rope_mid", s = 30.0 },
      { type = "rope", name = "hook_v", hook = true, quantity = "velocity" },
    ]

The paper's outputs (``DEFAULT_POINTS``: the jib tip's and the cab's displacements, the
hook's position) are always recorded; the listed points come in addition. What each
spec measures is defined by ``cranedyn.system.observables``, which builds the
observables from these specs.
"""

from __future__ import annotations

import re
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, field_validator, model_validator

__all__ = [
    "DEFAULT_POINTS",
    "OutputPoint",
    "OutputPoints",
    "RopePointSpec",
    "StructurePointSpec",
    "points_field",
]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,39}$")


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    name: str = Field(
        description="Column prefix in results.nc and timeseries.csv (a letter, then letters, "
        "digits or _; at most 40)"
    )
    components: str = Field(
        default="xyz", description='Which components to record: any of "x", "y", "z", in that order'
    )

    @field_validator("name")
    @classmethod
    def _name_ok(cls, v: str) -> str:
        if not _NAME.match(v):
            raise ValueError(
                f"{v!r}: allowed: a letter, then letters, digits or _ (at most 40 characters)"
            )
        return v

    @field_validator("components")
    @classmethod
    def _components_ok(cls, v: str) -> str:
        if not v or any(c not in "xyz" for c in v) or list(v) != sorted(set(v)):
            raise ValueError(f'{v!r}: allowed: "x", "y", "z" or several of them in that order')
        return v


class StructurePointSpec(_Spec):
    """A point of the structure: a node (a named point such as "jib_tip", or a node
    index), or the node nearest to given coordinates [m] of the reference geometry.

    quantity "displacement" [m]: from the reference state (the as-built self-weight
    state for ``[structure] as_built = true``, else the stress-free geometry), as the
    recorded jib_tip_dz; "velocity" [m/s]."""

    type: Literal["structure"]
    node: str | int | None = Field(
        default=None, description='A named point ("jib_tip", "cab") or a node index (0-based)'
    )
    near: tuple[float, float, float] | None = Field(
        default=None, description="Coordinates (x, y, z) [m]: the nearest node is recorded"
    )
    quantity: Literal["displacement", "velocity"] = "displacement"

    @model_validator(mode="after")
    def _one_place(self) -> StructurePointSpec:
        if (self.node is None) == (self.near is None):
            raise ValueError("give exactly one of node (a name or index) and near = [x, y, z]")
        return self


class RopePointSpec(_Spec):
    """A point of the rope: the material point at unstretched arc length ``s`` [m]
    (the material coordinate of docs/model.md §2: 0 at the sheave at t = 0, growing
    towards the hook, which is at s = the initial free length), or the hook.

    quantity "position" [m] or "velocity" [m/s]. A material point above the sheave
    (hoisted in past it) has no position in the free rope: NaN."""

    type: Literal["rope"]
    s: float | None = Field(default=None, ge=0.0, description="Material coordinate [m]")
    hook: bool = Field(default=False, description="The hook (the rope's bottom node)")
    quantity: Literal["position", "velocity"] = "position"

    @model_validator(mode="after")
    def _one_place(self) -> RopePointSpec:
        if (self.s is None) == (not self.hook):
            raise ValueError("give exactly one of s = <material coordinate [m]> and hook = true")
        return self


OutputPoint = Annotated[StructurePointSpec | RopePointSpec, Field(discriminator="type")]

# The paper's outputs, always recorded (the figures and summary.json read them): the
# column names of results.nc/timeseries.csv they give are payload_x, payload_y,
# payload_z, jib_tip_dx, jib_tip_dz, cab_dx, cab_dz.
DEFAULT_POINTS: tuple[StructurePointSpec | RopePointSpec, ...] = (
    RopePointSpec(type="rope", name="payload", hook=True),
    StructurePointSpec(type="structure", name="jib_tip", node="jib_tip", components="xz"),
    StructurePointSpec(type="structure", name="cab", node="cab", components="xz"),
)


# names whose columns would be those of other series (ideal_x, trolley_x)
_RESERVED = ("ideal", "trolley")


def _unique(points: tuple[Any, ...]) -> tuple[Any, ...]:
    """Names unique, also against the built-in points and the other series."""
    names = [p.name for p in (*DEFAULT_POINTS, *points)]
    dup = sorted({n for n in names if names.count(n) > 1 or n in _RESERVED})
    if dup:
        raise ValueError(
            f"point name(s) {dup} used twice or reserved (taken: "
            f"{', '.join(p.name for p in DEFAULT_POINTS)}, {', '.join(_RESERVED)})"
        )
    return points


# the type of ``[output] points``: at most 200 points, names unique
OutputPoints = Annotated[tuple[OutputPoint, ...], Field(max_length=200), AfterValidator(_unique)]


def points_field() -> Any:
    """The ``[output] points`` field of the scenario schema (its one line there:
    ``points: OutputPoints = points_field()``)."""
    return Field(
        (),
        description="Extra points to record (docs/outputs.md, Observables): "
        '{ type = "structure", name, node or near, quantity, components } or '
        '{ type = "rope", name, s or hook, quantity, components }. Unit: m (m/s).',
        json_schema_extra={"unit": "m", "allowed": "a list of point tables"},
    )
