"""The key reference of docs/scenarios.md ("All keys"), generated from the schema."""

from __future__ import annotations

from pydantic import BaseModel

from .schema import (
    AxisLimitsSpec,
    BoxObstacle,
    ConstantLaw,
    ConstantSpeedLaw,
    CurvePathSpec,
    CylinderObstacle,
    HookSection,
    JerkLimitedLaw,
    MotionSection,
    OutputSection,
    Path3DSpec,
    Path3DTableSpec,
    RopeSection,
    ScenarioSection,
    SiteSection,
    SlewDriveLaw,
    SolverSection,
    StraightPathSpec,
    StructureSection,
    TableLaw,
    TablePathSpec,
    TrapezoidalLaw,
    TrolleySection,
)
from .toml_io import toml_value

__all__ = ["keys_markdown"]


def keys_markdown() -> str:
    """Markdown tables of every key (from the Field descriptions) for docs/scenarios.md."""
    groups: list[tuple[str, type[BaseModel]]] = [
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
        ('path3d type = "waypoints"', Path3DSpec),
        ("[motion.path3d.trolley], [motion.path3d.slew], [motion.path3d.hoist]", AxisLimitsSpec),
        ('path3d type = "table"', Path3DTableSpec),
        ('slew law type = "drive" ([motion.slew] only)', SlewDriveLaw),
        ("[solver]", SolverSection),
        ("[output]", OutputSection),
        ("[site]", SiteSection),
        ('site obstacle type = "box"', BoxObstacle),
        ('site obstacle type = "cylinder"', CylinderObstacle),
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
                else toml_value(dv)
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
