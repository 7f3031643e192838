"""Write the crane as an FMI 2.0 co-simulation FMU with pythonfmu.

What the FMU holds (``export_fmu``): ``modelDescription.xml`` (every variable of
``variables.py`` with unit and description), pythonfmu's binaries for linux64 and
win64 (they run the Python slave), and in ``resources/``: the slave script
(``entry.py`` as ``cranedyn_towercrane.py``), pythonfmu's own Python files, the
validated scenario (``scenario.toml``, CSV tables written inline) and
``cranedyn_fmu.json`` (the model kind, every parameter's default, and how to find
cranedyn at run time: the Python version, the exporting cranedyn's folder and the
exporting environment's site-packages, the code digest). cranedyn itself and its
dependencies are **not** packed: the FMU runs them in the host's Python
(docs/fmu.md says which Python and how it is found).
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import site
import sys
import sysconfig
import tempfile
from collections.abc import Mapping

from ..control.loop import closed_loop_refusals
from ..scenario import Scenario, ScenarioError, load_any_scenario, scenario_to_toml
from .slave import CONFIG_FILE, SCENARIO_FILE, export_defaults, fmu_features

__all__ = ["SCRIPT_NAME", "cranedyn_digest", "export_fmu", "runtime_paths"]

SCRIPT_NAME = "cranedyn_towercrane.py"
MODELS = ("flexible", "rigid")


def cranedyn_digest() -> str:
    """SHA-256 of every source file of the cranedyn package (``io.cache.code_digest``)."""
    from ..io.cache import code_digest

    return code_digest(("",))


def runtime_paths() -> list[str]:
    """The folders the FMU appends to ``sys.path`` when the host's Python lacks
    cranedyn: the folder that holds this cranedyn package, then the site-packages of
    the exporting environment (numpy, scipy, numba, ... and pythonfmu)."""
    import cranedyn

    pkg_parent = str(pathlib.Path(cranedyn.__file__).resolve().parent.parent)
    paths = [pkg_parent]
    for p in [sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]] + list(
        site.getsitepackages() if hasattr(site, "getsitepackages") else []
    ):
        if p and p not in paths and os.path.isdir(p):
            paths.append(p)
    return paths


def export_fmu(
    scenario: Scenario | str | os.PathLike[str],
    out: str | os.PathLike[str],
    model: str = "flexible",
    *,
    overrides: Mapping[str, object] | None = None,
    step_size: float = 0.1,
) -> pathlib.Path:
    """Write the FMU of ``scenario`` (a Scenario, built-in name or TOML file, with
    dotted-key ``overrides``) to ``out`` (a ``.fmu`` file name) and return its path.

    model: 'flexible' (the scenario's ALE-ANCF rope on its structure) or 'rigid' (the
    rigid reference pendulum); step_size [s]: the DefaultExperiment's suggested
    communication step. ValueError for a bad model or file name, ScenarioError /
    FileNotFoundError for a bad scenario."""
    from pythonfmu import FmuBuilder

    if model not in MODELS:
        raise ValueError(f"model = {model!r}: 'flexible' or 'rigid'")
    out = pathlib.Path(out)
    if out.suffix != ".fmu":
        raise ValueError(f"--out {str(out)!r}: the FMU's file name must end in .fmu")
    if not (step_size > 0):
        raise ValueError(f"step_size = {step_size!r}: must be > 0 [s]")
    sc = load_any_scenario(scenario, overrides)
    # the FMU is the closed loop: refused at export; the flexible model carries [payload]
    refused = closed_loop_refusals(sc, payload=model == "flexible")
    if refused:
        raise ScenarioError(refused, f"{sc.scenario.name!r} (FMU)")
    defaults = export_defaults(sc)
    features = fmu_features(sc)
    drives = "trolley, hoist and slew drives" if "slew" in features else "trolley and hoist drives"
    cfg = {
        "model": model,
        "scenario": sc.scenario.name,
        "description": (
            f"cranedyn tower crane ({model} model) of scenario {sc.scenario.name!r}: "
            f"{drives} in{', wind parameters' if 'wind' in features else ''}, payload, "
            "sway, rope, structure and drive powers out (SI units)"
        ),
        "features": list(features),
        "defaults": defaults,
        "default_experiment": {"stop_time": float(sc.scenario.t_end), "step_size": step_size},
        "runtime": {
            "python": f"{sys.version_info.major}.{sys.version_info.minor}",
            "python_executable": sys.executable,
            "paths": runtime_paths(),
            "cranedyn_version": _version(),
            "code_digest": cranedyn_digest(),
        },
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="cranedyn-fmu-") as tmp:
        d = pathlib.Path(tmp)
        script = d / SCRIPT_NAME
        shutil.copyfile(pathlib.Path(__file__).with_name("entry.py"), script)
        (d / SCENARIO_FILE).write_text(scenario_to_toml(sc, inline_tables=True))
        (d / CONFIG_FILE).write_text(json.dumps(cfg, indent=2) + "\n")
        # pythonfmu imports the script by its stem; a stale module of that name from an
        # earlier export in this process would describe the wrong folder
        sys.modules.pop(script.stem, None)
        try:
            built = FmuBuilder.build_FMU(
                script, dest=out, project_files=[d / SCENARIO_FILE, d / CONFIG_FILE]
            )
        finally:
            sys.modules.pop(script.stem, None)
            if str(d) in sys.path:
                sys.path.remove(str(d))
    return pathlib.Path(built)


def _version() -> str:
    from .. import __version__

    return __version__
