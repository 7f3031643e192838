"""The summary keys of a run with a driven trolley (``cranedyn run`` with a
[trolley_drive] table; docs/trolley.md).

Read back from the recorded columns (``system.trolley_run.TrolleyOutputs``), in chunks,
as ``winch_summary`` does, so a recovered run (``cranedyn recover``) gets the same.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

__all__ = ["TROLLEY_SUMMARY_KEYS", "has_trolley_columns", "trolley_summary"]

TROLLEY_SUMMARY_KEYS = (
    "trolley_peak_motor_torque_Nm",
    "trolley_peak_motor_power_W",
    "trolley_peak_drive_force_N",
    "trolley_peak_rope_force_N",
    "trolley_peak_speed_m_s",
    "trolley_end_position_m",
    "trolley_motor_work_J",
    "trolley_brake_work_J",
    "trolley_rolling_work_J",
    "trolley_energy_residual_J",
    "trolley_energy_residual_max_J",
    "trolley_energy_residual_rel",
)


class _Columns(Protocol):
    @property
    def series(self) -> list[tuple[str, str, str]]: ...

    def columns(self, names: list[str], chunk: int = ...) -> object: ...


def has_trolley_columns(recorder: _Columns) -> bool:
    """Whether the recorder's series hold the driven trolley's columns."""
    return any(name == "trolley_drive_speed" for name, _, _ in recorder.series)


def trolley_summary(recorder: _Columns) -> dict[str, float]:
    """Peak |motor torque| [N m] (motor side), |motor power| [W], |drive force| and
    |rope force along the track| [N], |speed| [m/s]; the end position [m]; the motor's
    work, the brake's and the rolling resistance's losses [J] at the last row; the energy
    balance residual (system/trolley_run.py) at the last row, its largest magnitude over
    the run [J] and that over the largest |energy term| (motor work, losses, |E - E0|)."""
    names = [
        "time",
        "trolley_motor_torque",
        "trolley_motor_power",
        "trolley_drive_force",
        "trolley_rope_force",
        "trolley_drive_speed",
        "trolley_drive_position",
        "trolley_work_motor",
        "trolley_work_brake",
        "trolley_work_rolling",
        "trolley_energy_residual",
        "energy_total",
    ]
    cols = (
        ("tq", "trolley_motor_torque"),
        ("p", "trolley_motor_power"),
        ("F", "trolley_drive_force"),
        ("R", "trolley_rope_force"),
        ("v", "trolley_drive_speed"),
        ("res", "trolley_energy_residual"),
    )
    peak = dict.fromkeys((k for k, _ in cols), 0.0)
    last: dict[str, float] = {}
    e0 = math.nan
    scale = 0.0
    for c in recorder.columns(names):  # type: ignore[attr-defined]
        if not len(c["time"]):
            continue
        for key, col in cols:
            v = np.abs(np.asarray(c[col], float))
            if np.isfinite(v).any():
                peak[key] = max(peak[key], float(np.nanmax(v)))
        if math.isnan(e0):
            e0 = float(c["energy_total"][0])
        de = np.abs(np.asarray(c["energy_total"], float) - e0)
        for arr in (
            c["trolley_work_motor"],
            c["trolley_work_brake"],
            c["trolley_work_rolling"],
            de,
        ):
            a = np.abs(np.asarray(arr, float))
            if np.isfinite(a).any():
                scale = max(scale, float(np.nanmax(a)))
        last = {k: float(np.asarray(v)[-1]) for k, v in c.items()}
    return {
        "trolley_peak_motor_torque_Nm": peak["tq"],
        "trolley_peak_motor_power_W": peak["p"],
        "trolley_peak_drive_force_N": peak["F"],
        "trolley_peak_rope_force_N": peak["R"],
        "trolley_peak_speed_m_s": peak["v"],
        "trolley_end_position_m": last.get("trolley_drive_position", math.nan),
        "trolley_motor_work_J": last.get("trolley_work_motor", math.nan),
        "trolley_brake_work_J": last.get("trolley_work_brake", math.nan),
        "trolley_rolling_work_J": last.get("trolley_work_rolling", math.nan),
        "trolley_energy_residual_J": last.get("trolley_energy_residual", math.nan),
        "trolley_energy_residual_max_J": peak["res"],
        "trolley_energy_residual_rel": peak["res"] / scale if scale > 0 else math.nan,
    }
