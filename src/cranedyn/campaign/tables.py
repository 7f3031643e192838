"""The campaign's tables: the tidy case table (cases.parquet, or CSV), the xarray
Dataset with a ``case`` dimension (campaign.nc) and campaign.json.

One row per case that has a record: the design (sample, replicate, controller, plant,
the factors' values, the seeds), how it ended (status, message), every numeric summary
metric of the run (SI units; angles in deg as the summaries give them), the wall time
and the worker, and the digests of its results (for determinism checks).
"""

from __future__ import annotations

import json
import os
import pathlib
import typing
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..control.sensors import UNITS
from ..io.results import strict_json

__all__ = ["METRIC_UNITS", "factor_unit", "records_table", "write_tables"]

# units of the closed-loop summary metrics (control/metrics.py) and of the columns here
METRIC_UNITS = {
    "period": "s",
    "t_end": "s",
    "t_stop": "s",
    "t_residual": "s",
    "tracking_rmse": "m",
    "max_tracking_error": "m",
    "peak_sway_deg": "deg",
    "residual_sway_deg": "deg",
    "settling_time": "s",
    "settling_after_stop": "s",
    "final_position_error": "m",
    "final_trolley_error": "m",
    "peak_tip_deflection": "m",
    "peak_tension": "N",
    "sway_threshold_deg": "deg",
    "effort_trolley": "m/s",
    "effort_hoist": "m/s",
    "effort": "m/s",
    "peak_stress": "Pa",
    "final_stress": "Pa",
    "work_trolley": "J",
    "work_hoist": "J",
    "structure_damping_loss": "J",
    "max_remesh_energy_jump": "J",
    "t_failed": "s",
    "x0": "m",
    "L0": "m",
    "wall_s": "s",
    "worker_setup_s": "s",
}
_SUFFIX_UNITS = {"_m": "m", "_s": "s", "_deg": "deg", "_Pa": "Pa", "_N": "N", "_J": "J", "_W": "W"}


def metric_unit(name: str) -> str:
    if name in METRIC_UNITS:
        return METRIC_UNITS[name]
    for suf, u in _SUFFIX_UNITS.items():
        if name.endswith(suf):
            return u
    return "-"


def factor_unit(key: str) -> str:
    """The unit of a factor's key: the scenario schema's, the measurement's, or '-'."""
    parts = key.split(".")
    if parts[0] == "sensors" and len(parts) == 3:
        return "s" if parts[2] == "delay" else UNITS.get(parts[1], "-")
    if parts[0] == "controller":
        return "-"
    from ..scenario import Scenario
    from ..scenario.errors import _resolve

    loc = [p.partition("[")[0] for p in parts]
    try:
        _, field = _resolve(loc, Scenario)
    except Exception:  # an odd key: the unit is only a label
        return "-"
    extra = getattr(field, "json_schema_extra", None)
    return str(extra.get("unit", "-")) if isinstance(extra, dict) else "-"


_FIRST = ("case", "index", "sample", "replicate", "controller", "plant")
_AFTER = ("status", "message")
_LAST = ("wall_s", "worker_pid", "worker_host", "worker_setup_s", "series_digest", "summary_digest")


def records_table(records: Sequence[Mapping[str, Any]], factor_labels: Sequence[str]) -> Any:
    """The tidy table (pandas DataFrame) of case records, in case order."""
    import pandas as pd

    rows = []
    metric_names: list[str] = []
    for r in sorted(records, key=lambda r: r["index"]):
        spec = r["spec"]
        row: dict[str, Any] = {k: spec.get(k) for k in _FIRST}
        row["case"] = r["case"]
        for f in factor_labels:
            row[f] = spec["factors"].get(f)
        for name, s in spec["seeds"].items():
            row[f"seed_{name}"] = str(s)  # 63-bit integers: exact as text in every format
        row["status"] = r["status"]
        row["message"] = r.get("message", "")
        for k, v in r.get("metrics", {}).items():
            if k in row or k in ("exit_code",):
                continue
            if k not in metric_names:
                metric_names.append(k)
            row[k] = v
        row["wall_s"] = r.get("wall_s")
        row["worker_pid"] = r.get("worker", {}).get("pid")
        row["worker_host"] = r.get("worker", {}).get("host")
        row["worker_setup_s"] = r.get("worker_setup_s")
        row["series_digest"] = r.get("series_digest", "")
        row["summary_digest"] = r.get("summary_digest", "")
        rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    for m in metric_names:
        df[m] = pd.to_numeric(df[m], errors="coerce").astype(float)
    return df


def write_tables(
    out: pathlib.Path, df: Any, factors: Mapping[str, str], info: Mapping[str, Any]
) -> dict[str, pathlib.Path]:
    """cases.parquet (CSV if pyarrow is missing), campaign.nc and campaign.json in
    ``out``. ``factors``: label -> key (for the units). Each file is written to a
    temporary name and renamed, so a reader never sees half a table."""
    files: dict[str, pathlib.Path] = {}
    if not df.empty:
        try:
            import pyarrow  # noqa: F401

            path = out / "cases.parquet"
            _atomic(path, lambda p: df.to_parquet(p, index=False))
        except ImportError:
            path = out / "cases.csv"
            _atomic(path, lambda p: df.to_csv(p, index=False))
        files["table"] = path
        files["netcdf"] = out / "campaign.nc"
        _atomic(
            files["netcdf"], lambda p: _dataset(df, factors, info).to_netcdf(p, engine="h5netcdf")
        )
    files["json"] = out / "campaign.json"
    text = json.dumps(strict_json(dict(info)), indent=2, allow_nan=False) + "\n"
    _atomic(files["json"], lambda p: pathlib.Path(p).write_text(text))
    return files


def _atomic(path: pathlib.Path, write: typing.Callable[[str], object]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(str(tmp))
    os.replace(tmp, path)


def _dataset(df: Any, factors: Mapping[str, str], info: Mapping[str, Any]) -> Any:
    import xarray as xr

    coords: dict[str, Any] = {"case": ("case", df["case"].astype(str).to_numpy())}
    for k in ("sample", "replicate"):
        coords[k] = ("case", df[k].to_numpy(dtype=np.int64))
    for k in ("controller", "plant", "status"):
        coords[k] = ("case", df[k].astype(str).to_numpy())
    for label, key in factors.items():
        col = df[label]
        arr = (
            col.to_numpy(dtype=float)
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in col)
            else col.astype(str).to_numpy()
        )
        coords[label] = ("case", arr, {"units": factor_unit(key), "key": key, "factor": 1})
    data: dict[str, tuple] = {}
    skip = set(coords) | {"index", "message", "worker_host", "series_digest", "summary_digest"}
    for c in df.columns:
        if c in skip or c.startswith("seed_"):
            continue
        if df[c].dtype.kind in "fiu":
            data[c] = ("case", df[c].to_numpy(dtype=float), {"units": metric_unit(c)})
    for c in [c for c in df.columns if c.startswith("seed_")] + ["message"]:
        data[c] = ("case", df[c].astype(str).to_numpy())
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        title=f"cranedyn campaign {info.get('name', '')}",
        software="cranedyn",
        code=str(info.get("code", "")),
        seed=str(info.get("seed", "")),
    )
    return ds
