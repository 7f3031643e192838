"""Running one case (in a worker process or in this one) and its record.

:func:`run_case` builds the case's scenario, runs it -- a controller on a plant
(``ClosedLoop``, written with ``LoopResult.write``) or the scenario's own motion
(``run_scenario``, the folder ``cranedyn run`` writes) -- into ``<out>/cases/<id>/``, and
writes ``case.json`` there last (atomically): the case, its status, its metrics and a
digest of its results. A case.json with the case's key is what resuming skips.

It never raises for the case's own failure (a bad sampled value, a solver failure, any
exception from the physics): the record says so. KeyboardInterrupt is not caught.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import pathlib
import socket
import time
import traceback
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..io.results import strict_json

__all__ = [
    "CASE_FILE",
    "RERUN_STATUSES",
    "read_record",
    "run_case",
    "worker_setup",
]

CASE_FILE = "case.json"
# records that resuming runs again: errors outside the physics (a crash, a worker that
# died) and cases stopped by Ctrl-C; every other status is the case's result
RERUN_STATUSES = ("error", "interrupted")
# summary keys that measure the machine, not the case (left out of the digest)
TIMING_KEYS = ("wall_time_s", "setup_time_s", "real_time_factor", "started", "pid")

_SETUP: dict[str, Any] = {}


def worker_setup(warm: Sequence[Mapping[str, Any]] = ()) -> dict:
    """The once-per-process set-up of a campaign worker (idempotent): the structure
    memo on (``scenario.build.memoize_structures``: the reduced T8063 is made once per
    process) and the compiled kernels loaded (or compiled) by one control period of
    each case in ``warm`` (one per kind of plant the campaign runs), so that no case
    pays them. Returns {"pid", "host", "setup_s"}."""
    if _SETUP:
        return dict(_SETUP)
    t0 = time.perf_counter()
    from ..scenario.build import memoize_structures

    memoize_structures(True)
    for case in warm:
        _warm(case)
    _SETUP.update(pid=os.getpid(), host=socket.gethostname(), setup_s=time.perf_counter() - t0)
    return dict(_SETUP)


def _warm(case: Mapping[str, Any]) -> None:
    """One short stretch of ``case`` (nothing written): its structure, kernels and
    controller code loaded in this process."""
    if case["error"]:
        return
    from ..control import OpenLoop
    from ..control.payload_plant import closed_loop
    from ..scenario import validate_scenario

    scenario = validate_scenario(case["scenario"], base_dir=case["base_dir"])
    period = float(case["period"]) if case["kind"] == "closed-loop" else 0.1
    plant = case["plant"] or "flexible"
    loop = closed_loop(scenario, period, plant, t_end=period)
    loop.run(OpenLoop())


def _digest_series(series: Mapping[str, Any]) -> str:
    h = hashlib.sha256()
    for k in sorted(series):
        a = np.ascontiguousarray(np.asarray(series[k], dtype=float))
        h.update(k.encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _digest_summary(summary: Mapping[str, Any]) -> str:
    s = {k: v for k, v in summary.items() if k not in TIMING_KEYS}
    blob = json.dumps(strict_json(s), sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def _metrics(summary: Mapping[str, Any]) -> dict:
    """The numeric scalars of a summary (the tidy table's metric columns)."""
    out = {}
    for k, v in summary.items():
        if isinstance(v, (bool, int, float, np.integer, np.floating)):
            out[k] = float(v)
    return out


def read_record(case_dir: str | os.PathLike[str]) -> dict | None:
    """The case.json of a case folder (None if there is none or it is unreadable)."""
    p = pathlib.Path(case_dir) / CASE_FILE
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):
        return None


def _write_record(case_dir: pathlib.Path, record: dict) -> None:
    tmp = case_dir / (CASE_FILE + ".tmp")
    tmp.write_text(json.dumps(strict_json(record), indent=1, allow_nan=False) + "\n")
    tmp.replace(case_dir / CASE_FILE)


def _run_closed_loop(case: Mapping[str, Any], scenario: Any, case_dir: pathlib.Path) -> dict:
    from ..control import Sensor
    from ..control.payload_plant import closed_loop
    from .controllers import make_controller

    sensors = None
    if case["sensors"] is not None:
        sensors = {
            k: Sensor(float(v["noise"]), float(v["delay"])) for k, v in case["sensors"].items()
        }
    t_end = case["t_end"]
    # with [payload] the flexible plant carries the bodies (payload_plant.PayloadPlant)
    loop = closed_loop(
        scenario,
        float(case["period"]),
        case["plant"],
        sensors=sensors,
        seed=int(case["seeds"]["noise"]),
    )
    if t_end == "auto":
        loop.set_t_end(loop.settle_t_end())
    elif t_end != "scenario":
        loop.set_t_end(float(t_end))
    ctrl = make_controller(case["controller_type"], case["controller_params"])
    res = loop.run(ctrl)
    res.name = case["controller"]
    res.summary["controller"] = case["controller"]
    res.summary["x0"] = loop.info.x0
    res.summary["L0"] = loop.info.L0
    res.write(case_dir)
    return {
        "status": res.status,
        "message": res.summary.get("message", ""),
        "summary": res.summary,
        "series_digest": _digest_series(res.series),
    }


def _run_scenario_case(scenario: Any, case_dir: pathlib.Path) -> dict:
    from ..runner import run_scenario

    outcome = run_scenario(
        scenario, case_dir, handle_signals=False, warn=lambda m: None, option="case folder"
    )
    digest = ""
    nc = case_dir / "results.nc"
    if nc.exists():
        # every dataset of the file, read with h5py (xarray's decoding costs ~10x more)
        import h5py

        arrays: dict[str, Any] = {}
        with h5py.File(nc, "r") as f:
            f.visititems(
                lambda name, obj: (
                    arrays.__setitem__(name, obj[()])
                    if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu"
                    else None
                )
            )
        digest = _digest_series(arrays)
    return {
        "status": outcome.status,
        "message": outcome.message,
        "summary": outcome.summary,
        "series_digest": digest,
    }


def run_case(case: Mapping[str, Any], out_dir: str) -> dict:
    """Run one case (a :meth:`~.design.Case.as_dict`) into ``out_dir/cases/<id>/`` and
    return its record (also written there as case.json)."""
    setup = worker_setup()
    case_dir = pathlib.Path(out_dir) / "cases" / case["case"]
    case_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    record = {
        "case": case["case"],
        "index": case["index"],
        "key": case["key"],
        "spec": case,
        "worker": {"pid": setup["pid"], "host": setup["host"]},
        "worker_setup_s": setup["setup_s"],
    }
    result: dict
    if case["error"]:
        result = {"status": "refused", "message": case["error"], "summary": {}, "series_digest": ""}
    else:
        try:
            from ..scenario import validate_scenario

            scenario = validate_scenario(case["scenario"], base_dir=case["base_dir"])
            if case["kind"] == "scenario":
                result = _run_scenario_case(scenario, case_dir)
            else:
                result = _run_closed_loop(case, scenario, case_dir)
        except Exception as err:  # the case's failure, whatever it is: recorded
            tb = traceback.format_exception_only(type(err), err)
            result = {
                "status": "error",
                "message": " ".join("".join(tb).split())[:1000],
                "summary": {},
                "series_digest": "",
            }
    wall = time.perf_counter() - t0
    summary = result.pop("summary")
    record.update(result)
    record["metrics"] = _metrics(summary)
    record["summary_digest"] = _digest_summary(summary) if summary else ""
    record["wall_s"] = wall
    record["finished"] = time.time()
    if result["status"] == "interrupted":  # run_scenario caught the Ctrl-C: not a result
        raise KeyboardInterrupt
    _write_record(case_dir, record)
    return record


def is_finite_number(v: object) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(float(v))
