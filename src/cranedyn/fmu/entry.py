"""The script pythonfmu packs into the FMU (as ``resources/cranedyn_towercrane.py``).

pythonfmu's binary imports this module from the FMU's ``resources`` folder into the
host's Python (a Python host such as fmpy: its own interpreter; a C host: the
interpreter of the libpython it loads) and finds the slave class by the pattern
``class X(Fmi2Slave):``; so the class is written here, and only delegates to
:class:`cranedyn.fmu.slave.CraneCore`.

Finding cranedyn at run time, in this order (docs/fmu.md):

1. the folders in ``$CRANEDYN_FMU_PYTHONPATH`` (``os.pathsep``-separated), put first;
2. whatever the host's interpreter already imports (an installed cranedyn);
3. the folders recorded at export (``runtime.paths`` of ``cranedyn_fmu.json``: the
   folder that held the exporting cranedyn and the exporting environment's
   site-packages), appended, when 2 fails.

A different Python minor version than the exporting one, or cranedyn not found, is an
ImportError naming what was tried; pythonfmu reports it through the host's logger
and fmi2Instantiate returns NULL. A cranedyn whose code differs from the exported one
(``runtime.code_digest``) runs but logs a warning.
"""

from __future__ import annotations

import json
import os
import pathlib
import sys
from typing import Any

_HERE = pathlib.Path(__file__).resolve().parent
_CONFIG = _HERE / "cranedyn_fmu.json"


def _find_cranedyn() -> None:
    runtime = json.loads(_CONFIG.read_text())["runtime"] if _CONFIG.exists() else {}
    extra = [p for p in os.environ.get("CRANEDYN_FMU_PYTHONPATH", "").split(os.pathsep) if p]
    for p in reversed(extra):
        if p not in sys.path:
            sys.path.insert(0, p)
    try:
        import cranedyn

        return
    except ImportError:
        pass
    want = runtime.get("python", "")
    have = f"{sys.version_info.major}.{sys.version_info.minor}"
    recorded = [p for p in runtime.get("paths", []) if pathlib.Path(p).is_dir()]
    if want and want != have:
        raise ImportError(
            f"cranedyn FMU: exported with Python {want}, running in Python {have} "
            f"({sys.executable}), which has no cranedyn; run it in a Python {want} "
            "that has cranedyn installed, or set CRANEDYN_FMU_PYTHONPATH"
        )
    sys.path.extend(p for p in recorded if p not in sys.path)
    try:
        import cranedyn  # noqa: F401
    except ImportError as err:
        raise ImportError(
            f"cranedyn FMU: cannot import cranedyn in {sys.executable} (Python {have}); "
            f"tried CRANEDYN_FMU_PYTHONPATH = {extra}, the interpreter's own path and the "
            f"exporting environment's {runtime.get('paths', [])}: {err}"
        ) from None


_find_cranedyn()

from pythonfmu import Fmi2Slave  # noqa: E402
from pythonfmu.default_experiment import DefaultExperiment  # noqa: E402


class TowerCrane(Fmi2Slave):
    """The cranedyn tower crane (see cranedyn.fmu.slave)."""

    author = "cranedyn"
    license = "see the cranedyn project"

    def __init__(self, **kwargs: Any) -> None:
        # the physics (numba kernels, the scenario room) loads with the first instance,
        # not with the module: finding cranedyn stays cheap to check
        from cranedyn.fmu.slave import CraneCore

        super().__init__(**kwargs)
        res = pathlib.Path(kwargs.get("resources") or _HERE)
        cfg = json.loads((res / "cranedyn_fmu.json").read_text())
        self.description = cfg["description"]
        self.version = cfg["runtime"].get("cranedyn_version")
        de = cfg.get("default_experiment", {})
        self.default_experiment = DefaultExperiment(
            start_time=0.0, stop_time=de.get("stop_time"), step_size=de.get("step_size")
        )
        self.core = CraneCore(self, res)
        digest = cfg["runtime"].get("code_digest")
        if digest:
            from pythonfmu.enums import Fmi2Status

            from cranedyn.fmu.export import cranedyn_digest

            if cranedyn_digest() != digest:
                self.log(
                    "cranedyn FMU: the cranedyn imported ("
                    + str(pathlib.Path(sys.modules["cranedyn"].__file__ or "").parent)
                    + ") is not the code this FMU was exported with; results may differ",
                    Fmi2Status.warning,
                    "logStatusWarning",
                )

    def to_xml(self, model_options: dict[str, str] | None = None) -> Any:
        from cranedyn.fmu.xml import complete_model_description

        return complete_model_description(super().to_xml(model_options or {}))

    def setup_experiment(self, start_time: float, *args: Any) -> None:
        self.core.setup_experiment(start_time)

    def exit_initialization_mode(self) -> None:
        self.core.exit_initialization_mode()

    def do_step(self, current_time: float, step_size: float) -> bool:
        return self.core.do_step(current_time, step_size)
