"""``cranedyn recover DIR``: the results folder of a run that could not finish it itself.

A run killed outright (SIGKILL, the OOM killer, a power cut) leaves ``results.nc.part``
(the outputs up to its last flush, every 256 outputs or 10 s of wall time),
``scenario.toml`` (written when the run started) and a ``summary.json`` that still says
"running". ``recover`` turns that into a results folder as a finished run leaves it:
``results.nc`` (rows beyond an interrupted append cut off), ``timeseries.csv`` and a
``summary.json`` whose status is "killed", with the figures of merit of the rows kept.
The solver statistics of the lost run are unknown (null).
"""

from __future__ import annotations

import json
import math
import os
import pathlib

from ..motion import motion_end
from ..scenario import load_any_scenario
from ..scenario.build import motion_laws
from ..scenario.schema import PayloadSection
from .lock import FolderLocked, RunLock
from .payload_summary import payload_summary
from .results import Recorder, write_results
from .trolley_summary import (
    has_trolley_columns,
    has_trolley_rope_columns,
    trolley_rope_summary,
    trolley_summary,
)
from .winch_summary import has_winch_columns, winch_summary


class RecoverError(RuntimeError):
    """Nothing to recover, or it cannot be (``exit`` is the exit status to use)."""

    def __init__(self, message: str, exit: int = 1):
        super().__init__(message)
        self.exit = exit


def _scenario(folder: pathlib.Path):
    """(scenario name, motion end [s]) from folder/scenario.toml (None, inf if unknown)."""
    path = folder / "scenario.toml"
    if not path.exists():
        return None, math.inf, "no scenario.toml"
    try:
        sc = load_any_scenario(path, builtins=False)
    except Exception as err:
        return None, math.inf, f"scenario.toml unreadable ({err})"
    try:
        end = motion_end(motion_laws(sc), sc.scenario.t_end)
    except Exception:
        end = math.inf
    return sc, end, ""


def _payload_keys(rec: Recorder, motion_end: float, payload: PayloadSection) -> dict:
    """The [payload] summary keys of the recovered rows (``io.payload_summary``)."""
    n = len(payload.slings)
    return payload_summary(rec, motion_end, n, payload.hook_block is not None)


def recover(folder: str | os.PathLike[str]) -> dict:
    """Recover ``folder`` (see the module docstring); returns the summary written.
    RecoverError (exit 2) if there is nothing to recover or a run is still writing it."""
    out = pathlib.Path(folder)
    if not out.is_dir():
        raise RecoverError(f"{folder}: no such folder", exit=2)
    part = out / "results.nc.part"
    if not part.exists():
        if (out / "results.nc").exists():
            raise RecoverError(
                f"{folder}: nothing to recover: the run finished and wrote results.nc "
                f"(see summary.json)",
                exit=2,
            )
        raise RecoverError(
            f"{folder}: nothing to recover: no results.nc.part (a run that was killed "
            f"before its first flush leaves none)",
            exit=2,
        )
    lock = RunLock(out)
    try:
        lock.acquire()
    except FolderLocked as err:
        raise RecoverError(
            f"{err}: it is not dead, so there is nothing to recover yet", exit=2
        ) from None
    try:
        (out / ".cranedyn-reserve").unlink(missing_ok=True)  # the killed run's reserve file
        try:
            previous = json.loads((out / "summary.json").read_text())
        except (OSError, ValueError):
            previous = {}
        sc, motion_end, why = _scenario(out)
        try:
            rec = Recorder.from_file(part, path=None)
        except Exception as err:
            raise RecoverError(
                f"{part}: not readable ({type(err).__name__}: {err}); the run was "
                f"probably killed while writing it, and nothing can be recovered"
            ) from None
        t_last = rec.rows[-1]["time"] if len(rec.rows) else 0.0
        extra = {
            "status": "killed",
            "message": (
                f"the run ended without writing its results (killed: SIGKILL, out of memory, "
                f"a crash); recovered by `cranedyn recover` from results.nc.part up to "
                f"t = {t_last:.3f} s (outputs after the last flush are lost)"
            ),
            "exit_code": None,
            "signal": None,
            "error": None,
            "scenario": sc.scenario.name if sc is not None else previous.get("scenario"),
            "cranedyn_steps": None,
            "newton_iterations": None,
            "jacobians": None,
            "step_halvings": None,
            "remeshes": None,
            "max_remesh_energy_jump_J": None,
            "wall_time_s": None,
            "setup_time_s": None,
            "real_time_factor": None,
            "dt_s": sc.solver.dt if sc is not None else None,
            "limits_reached": [],
            "warnings": [],
            "rows_lost": None,
            "started": previous.get("started"),
            "pid": previous.get("pid"),
            "recovered": True,
        }
        if has_winch_columns(rec):  # a [winch] run (docs/winch.md): its summary keys
            extra.update(winch_summary(rec))
        if has_trolley_columns(rec):  # [trolley_drive] (docs/trolley.md): its keys
            extra.update(trolley_summary(rec))
            if has_trolley_rope_columns(rec):
                extra.update(trolley_rope_summary(rec))
        if why:
            extra["warnings"].append(
                {"kind": "no-scenario", "message": f"{why}: the RMSE is over all outputs"}
            )
        summary = rec.summary(motion_end, extra)
        if sc is not None and sc.payload is not None:  # [payload]: its keys (docs/payload.md)
            summary.update(_payload_keys(rec, motion_end, sc.payload))
        write_results(
            out,
            rec,
            summary,
            None,
            attrs={
                "status": "killed",
                "recovered": 1,
                **({"scenario": extra["scenario"]} if extra["scenario"] else {}),
            },
        )
        return summary
    finally:
        lock.release()
