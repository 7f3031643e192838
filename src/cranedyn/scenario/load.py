"""The one scenario loader: a built-in name, a TOML file or a Scenario, plus overrides.

``cranedyn run``, ``cranedyn compare`` / :class:`cranedyn.control.loop.ClosedLoop`,
``cranedyn scenarios check`` and the results reader (which rebuilds a run's crane from
its scenario.toml) all load through :func:`load_any_scenario`.
"""

from __future__ import annotations

import os
import pathlib
from collections.abc import Mapping

from .builtin import builtin_names, builtin_scenario
from .schema import Scenario
from .toml_io import load_scenario
from .validate import validate_scenario

__all__ = ["load_any_scenario"]


def load_any_scenario(
    source: Scenario | str | os.PathLike[str],
    overrides: Mapping[str, object] | None = None,
    *,
    builtins: bool = True,
) -> Scenario:
    """A validated Scenario from a Scenario, a built-in name or a TOML file path.

    overrides: dotted keys set on a copy before it is validated again, e.g.
    ``{"structure.model": "rigid", "rope.element_length": 3.0, "solver.dt": 0.05}``.
    builtins: whether a built-in name is accepted (False: ``source`` is a file).

    ScenarioError for a file that is not a valid scenario (every problem, each naming
    its key); FileNotFoundError "scenario 'x': no such file and not a built-in
    (built-ins: ...)" for a name that is neither (with ``builtins``)."""
    if isinstance(source, Scenario):
        scenario = source
    elif builtins and str(source) in builtin_names():
        scenario = builtin_scenario(str(source))
    else:
        path = pathlib.Path(source)
        if builtins and not path.exists():
            raise FileNotFoundError(
                f"scenario {str(source)!r}: no such file and not a built-in "
                f"(built-ins: {', '.join(builtin_names())})"
            )
        scenario = load_scenario(path)
    if not overrides:
        return scenario
    d = scenario.model_dump(mode="python", exclude_none=True)
    for key, value in overrides.items():
        parts = key.split(".")
        node = d
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return validate_scenario(d, base_dir=scenario.base_dir)
