"""The summary keys of a winch-driven run (``cranedyn run`` with a [winch] table).

Read back from the recorded columns (``system.winch_run.WinchOutputs``), in chunks, as
``results.slew_summary`` does, so a recovered run (``cranedyn recover``) gets the same.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

__all__ = ["WINCH_SUMMARY_KEYS", "has_winch_columns", "winch_summary"]

WINCH_SUMMARY_KEYS = (
    "winch_peak_motor_torque_Nm",
    "winch_peak_motor_power_W",
    "winch_peak_line_tension_N",
    "winch_peak_drum_speed_rad_s",
    "winch_motor_work_J",
    "winch_brake_work_J",
    "winch_flux_work_J",
    "winch_energy_residual_J",
    "winch_energy_residual_max_J",
    "winch_energy_residual_rel",
)


class _Columns(Protocol):
    @property
    def series(self) -> list[tuple[str, str, str]]: ...

    def columns(self, names: list[str], chunk: int = ...) -> object: ...


def has_winch_columns(recorder: _Columns) -> bool:
    """Whether the recorder's series hold the winch's columns."""
    return any(name == "winch_drum_speed" for name, _, _ in recorder.series)


def winch_summary(recorder: _Columns) -> dict[str, float]:
    """Peak |motor torque| [N m] (motor side), |motor power| [W], line tension [N] and
    |drum speed| [rad/s]; the motor's work, the brake's loss and the convected energy
    [J] at the last row; the energy balance residual (docs/winch.md, "Energy") at the last
    row and its largest magnitude over the run [J], and the latter over the largest
    |energy term| of the balance (motor work, brake loss, trolley work, |E - E0|)."""
    names = [
        "time",
        "winch_motor_torque",
        "winch_motor_power",
        "winch_line_tension",
        "winch_drum_speed",
        "winch_work_motor",
        "winch_work_brake",
        "winch_work_flux",
        "winch_energy_residual",
        "work_trolley",
        "energy_total",
    ]
    peak = dict.fromkeys(("tq", "p", "T", "w", "res"), 0.0)
    last: dict[str, float] = {}
    e0 = math.nan
    scale = 0.0
    for c in recorder.columns(names):  # type: ignore[attr-defined]
        if not len(c["time"]):
            continue
        for key, col in (
            ("tq", "winch_motor_torque"),
            ("p", "winch_motor_power"),
            ("T", "winch_line_tension"),
            ("w", "winch_drum_speed"),
            ("res", "winch_energy_residual"),
        ):
            v = np.abs(np.asarray(c[col], float))
            if np.isfinite(v).any():
                peak[key] = max(peak[key], float(np.nanmax(v)))
        if math.isnan(e0):
            e0 = float(c["energy_total"][0])
        de = np.abs(np.asarray(c["energy_total"], float) - e0)
        for arr in (c["winch_work_motor"], c["winch_work_brake"], c["work_trolley"], de):
            a = np.abs(np.asarray(arr, float))
            if np.isfinite(a).any():
                scale = max(scale, float(np.nanmax(a)))
        last = {k: float(np.asarray(v)[-1]) for k, v in c.items()}
    return {
        "winch_peak_motor_torque_Nm": peak["tq"],
        "winch_peak_motor_power_W": peak["p"],
        "winch_peak_line_tension_N": peak["T"],
        "winch_peak_drum_speed_rad_s": peak["w"],
        "winch_motor_work_J": last.get("winch_work_motor", math.nan),
        "winch_brake_work_J": last.get("winch_work_brake", math.nan),
        "winch_flux_work_J": last.get("winch_work_flux", math.nan),
        "winch_energy_residual_J": last.get("winch_energy_residual", math.nan),
        "winch_energy_residual_max_J": peak["res"],
        "winch_energy_residual_rel": peak["res"] / scale if scale > 0 else math.nan,
    }
