"""The summary keys of a winch-driven run (``cranedyn run`` with a [winch] table).

Read back from the recorded columns (``system.winch_run.WinchOutputs``), in chunks, as
``results.slew_summary`` does, so a recovered run (``cranedyn recover``) gets the same.
"""

from __future__ import annotations

import math

from .drive_summary import Columns, scan_drive_columns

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


def has_winch_columns(recorder: Columns) -> bool:
    """Whether the recorder's series hold the winch's columns."""
    return any(name == "winch_drum_speed" for name, _, _ in recorder.series)


def winch_summary(recorder: Columns) -> dict[str, float]:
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
    tq, p, T, w, res = (
        "winch_motor_torque",
        "winch_motor_power",
        "winch_line_tension",
        "winch_drum_speed",
        "winch_energy_residual",
    )
    terms = ("winch_work_motor", "winch_work_brake", "work_trolley")
    peak, last, scale = scan_drive_columns(recorder, names, (tq, p, T, w, res), terms)
    return {
        "winch_peak_motor_torque_Nm": peak[tq],
        "winch_peak_motor_power_W": peak[p],
        "winch_peak_line_tension_N": peak[T],
        "winch_peak_drum_speed_rad_s": peak[w],
        "winch_motor_work_J": last.get("winch_work_motor", math.nan),
        "winch_brake_work_J": last.get("winch_work_brake", math.nan),
        "winch_flux_work_J": last.get("winch_work_flux", math.nan),
        "winch_energy_residual_J": last.get("winch_energy_residual", math.nan),
        "winch_energy_residual_max_J": peak[res],
        "winch_energy_residual_rel": peak[res] / scale if scale > 0 else math.nan,
    }
