"""Scenario files (TOML, validated with pydantic v2) and the built-in scenarios.

``load_scenario(path)``, ``load_scenario_text(text, base_dir)``, ``builtin_names()``,
``builtin_scenario(name)``, ``builtin_toml(name)``, ``scenario_to_toml(scenario)``;
``Scenario.motion_laws(z_track)`` gives ``(trolley_law, rope_length_law)``.
See docs/scenarios.md.
"""

from . import loadchart
from .builtin import builtin_names, builtin_scenario, builtin_toml
from .load import load_any_scenario
from .schema import (
    Scenario,
    ScenarioError,
    check_scenario,
    load_scenario,
    load_scenario_text,
    scenario_to_toml,
)

__all__ = [
    "Scenario",
    "ScenarioError",
    "builtin_names",
    "builtin_scenario",
    "builtin_toml",
    "check_scenario",
    "load_any_scenario",
    "load_scenario",
    "load_scenario_text",
    "loadchart",
    "scenario_to_toml",
]
