"""Scenarios: a TOML file -> validated data -> the physics objects of a run.

The way of a scenario through the code, each step in its module:

1. :mod:`.toml_io` reads the file (``load_scenario(path)``, ``load_scenario_text(text,
   base_dir)``) within the input limits; ``scenario_to_toml(scenario)`` writes it back;
2. :mod:`.schema` is the data: pydantic models of every key (:class:`Scenario`);
3. :mod:`.validate` (``validate_scenario(data)``) validates the data against the schema
   and checks the motion it describes against the crane (``check_scenario``);
   :mod:`.errors` turns every problem into one message of a :class:`ScenarioError`;
4. :mod:`.build` is the one build step: ``build(scenario) -> Setup`` (structure, motion
   laws, ideal payload path, crane parts, mesh, scheme, Newton options, limits);
   ``motion_laws(scenario, z_track)`` and ``payload_path(scenario, z_track)`` the motion.

:mod:`.builtin` holds the built-in scenarios, :mod:`.loadchart` the T8063 jib and load
chart, :mod:`.reference` the key reference of docs/scenarios.md.
"""

from . import loadchart
from .builtin import builtin_names, builtin_scenario, builtin_toml
from .errors import ScenarioError
from .load import load_any_scenario
from .schema import Scenario
from .toml_io import load_scenario, load_scenario_text, scenario_to_toml
from .validate import check_scenario, validate_scenario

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
    "validate_scenario",
]
