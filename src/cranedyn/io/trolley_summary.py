"""The summary keys of a run with a driven trolley (``cranedyn run`` with a
[trolley_drive] table; docs/trolley.md).

Read back from the recorded columns (``system.trolley_run.TrolleyOutputs``), in chunks,
as ``winch_summary`` does, so a recovered run (``cranedyn recover``) gets the same.
"""

from __future__ import annotations

import math

import numpy as np

from .drive_summary import Columns, scan_drive_columns

__all__ = [
    "TROLLEY_ROPE_SUMMARY_KEYS",
    "TROLLEY_SUMMARY_KEYS",
    "has_trolley_columns",
    "has_trolley_rope_columns",
    "trolley_rope_summary",
    "trolley_summary",
]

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


def has_trolley_columns(recorder: Columns) -> bool:
    """Whether the recorder's series hold the driven trolley's columns."""
    return any(name == "trolley_drive_speed" for name, _, _ in recorder.series)


def trolley_summary(recorder: Columns) -> dict[str, float]:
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
    tq, p, F, R, v, res = (
        "trolley_motor_torque",
        "trolley_motor_power",
        "trolley_drive_force",
        "trolley_rope_force",
        "trolley_drive_speed",
        "trolley_energy_residual",
    )
    terms = ("trolley_work_motor", "trolley_work_brake", "trolley_work_rolling")
    peak, last, scale = scan_drive_columns(recorder, names, (tq, p, F, R, v, res), terms)
    return {
        "trolley_peak_motor_torque_Nm": peak[tq],
        "trolley_peak_motor_power_W": peak[p],
        "trolley_peak_drive_force_N": peak[F],
        "trolley_peak_rope_force_N": peak[R],
        "trolley_peak_speed_m_s": peak[v],
        "trolley_end_position_m": last.get("trolley_drive_position", math.nan),
        "trolley_motor_work_J": last.get("trolley_work_motor", math.nan),
        "trolley_brake_work_J": last.get("trolley_work_brake", math.nan),
        "trolley_rolling_work_J": last.get("trolley_work_rolling", math.nan),
        "trolley_energy_residual_J": last.get("trolley_energy_residual", math.nan),
        "trolley_energy_residual_max_J": peak[res],
        "trolley_energy_residual_rel": peak[res] / scale if scale > 0 else math.nan,
    }


TROLLEY_ROPE_SUMMARY_KEYS = (
    "trolley_rope_min_tension_N",
    "trolley_rope_max_tension_N",
    "trolley_rope_slack_rows",
    "trolley_peak_drum_speed_rad_s",
    "trolley_rope_damping_work_J",
)


def has_trolley_rope_columns(recorder: Columns) -> bool:
    """Whether the recorder's series hold the trolley rope's columns (transmission "rope")."""
    return any(name == "trolley_rope_tension_in" for name, _, _ in recorder.series)


def trolley_rope_summary(recorder: Columns) -> dict[str, float]:
    """The trolley rope's runs (transmission "rope"): the least and the largest tension
    of either run over the recorded rows [N], how many rows had a run slack (tension 0),
    the peak |drum speed| [rad/s] and the runs' damping loss at the last row [J]."""
    names = [
        "trolley_rope_tension_in",
        "trolley_rope_tension_out",
        "trolley_drum_speed",
        "trolley_work_rope_damping",
    ]
    lo, hi, peak, slack = math.inf, -math.inf, 0.0, 0
    last = math.nan
    for c in recorder.columns(names):  # type: ignore[attr-defined]
        T = np.concatenate([np.asarray(c[n], float) for n in names[:2]])
        if not T.size:
            continue
        lo, hi = min(lo, float(np.min(T))), max(hi, float(np.max(T)))
        slack += int(np.sum(T <= 0.0))
        peak = max(peak, float(np.max(np.abs(np.asarray(c["trolley_drum_speed"], float)))))
        last = float(np.asarray(c["trolley_work_rope_damping"], float)[-1])
    return {
        "trolley_rope_min_tension_N": lo if math.isfinite(lo) else math.nan,
        "trolley_rope_max_tension_N": hi if math.isfinite(hi) else math.nan,
        "trolley_rope_slack_rows": float(slack),
        "trolley_peak_drum_speed_rad_s": peak,
        "trolley_rope_damping_work_J": last,
    }
