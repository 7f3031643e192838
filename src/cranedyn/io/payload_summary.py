"""The summary keys of a ``[payload]`` run (docs/payload.md, "Outputs"), from the
recorded columns of ``system.payload_observables``, read in chunks as the run's other
summary keys are.

* ``peak_sling_tension_N`` [N]: the largest axial force of any sling over the run;
  ``peak_sling_tensions_N`` [N]: per sling; ``min_sling_tension_N`` [N]: the smallest
  (0: a sling went slack at some output); ``final_sling_tensions_N`` [N]: at the last output.
* ``peak_payload_pitch_deg`` / ``peak_payload_roll_deg`` [deg]: the largest |pitch| /
  |roll| of the payload; ``payload_yaw_change_deg`` [deg]: the largest |yaw - yaw(0)|
  (the yaw is unwrapped, so whole turns count).
* ``peak_hook_pitch_deg`` / ``peak_hook_roll_deg`` [deg]: the same of the hook block
  (only with a hook block).
* ``residual_payload_sway_m`` [m]: after the motion ends (``motion_end``), the largest
  horizontal distance of the payload's centre from its mean position there (NaN if the
  run stops before); ``residual_payload_pitch_deg`` / ``residual_payload_roll_deg``
  [deg]: the largest |pitch| / |roll| there.
* ``payload_energy_residual_J`` [J]: the whole system's energy balance residual
  E - E(t_0) - W (crane + bodies against the drives' net work; ``energy_residual_system``)
  at the last output; ``payload_energy_residual_max_J`` [J]: its largest magnitude;
  ``payload_energy_residual_rel`` [-]: that over the largest |E - E(t_0)|, |W_trolley|,
  |W_hoist| (the winch's ``winch_energy_residual_*`` keys' meaning, on this system).
"""

from __future__ import annotations

import math

import numpy as np

from ..system.payload_observables import sling_column
from .results import Recorder

__all__ = ["payload_summary"]


def payload_summary(recorder: Recorder, motion_end: float, n_slings: int, hook_block: bool) -> dict:
    """The payload run's summary keys (module docstring) over everything recorded."""
    slings = [sling_column(i) for i in range(n_slings)]
    angles = ["payload_yaw", "payload_pitch", "payload_roll"]
    hook = ["hook_pitch", "hook_roll"] if hook_block else []
    energy = ["energy_residual_system", "energy_system_total", "work_trolley", "work_hoist"]
    # a file written before the energy residual was recorded (recover): keys NaN
    recorded = {name for name, _, _ in recorder.series}
    energy = energy if all(k in recorded for k in energy) else []
    names = ["time", *slings, *angles, *hook, "payload_centre_x", "payload_centre_y", *energy]
    peak_T = np.zeros(n_slings)
    min_T = np.full(n_slings, math.inf)
    last_T = np.full(n_slings, math.nan)
    peak = dict.fromkeys(["payload_pitch", "payload_roll", *hook], 0.0)
    yaw0, yaw_change = math.nan, 0.0
    after_xy: list[np.ndarray] = []
    after_peak = {"payload_pitch": math.nan, "payload_roll": math.nan}
    e0, res_max, res_last, scale = math.nan, 0.0, math.nan, 0.0
    for c in recorder.columns(names):
        if not len(c["time"]):
            continue
        if energy:
            res = np.asarray(c["energy_residual_system"], float)
            if np.isfinite(res).any():
                res_max = max(res_max, float(np.nanmax(np.abs(res))))
            res_last = float(res[-1])
            if math.isnan(e0):
                e0 = float(c["energy_system_total"][0])
            total = np.asarray(c["energy_system_total"], float)
            for arr in (total - e0, c["work_trolley"], c["work_hoist"]):
                a = np.abs(np.asarray(arr, float))
                if np.isfinite(a).any():
                    scale = max(scale, float(np.nanmax(a)))
        T = np.column_stack([np.asarray(c[k], float) for k in slings])
        peak_T = np.fmax(peak_T, np.nanmax(T, axis=0))
        min_T = np.fmin(min_T, np.nanmin(T, axis=0))
        last_T = T[-1]
        for k in peak:
            peak[k] = max(peak[k], float(np.nanmax(np.abs(c[k]))))
        yaw = np.asarray(c["payload_yaw"], float)
        if math.isnan(yaw0):
            yaw0 = float(yaw[0])
        yaw_change = max(yaw_change, float(np.nanmax(np.abs(yaw - yaw0))))
        after = np.asarray(c["time"]) > motion_end + 1e-9
        if after.any():
            after_xy.append(np.column_stack([c["payload_centre_x"], c["payload_centre_y"]])[after])
            for k in after_peak:
                r = float(np.nanmax(np.abs(c[k][after])))
                after_peak[k] = r if not (after_peak[k] >= r) else after_peak[k]
    if math.isnan(yaw0):  # nothing recorded
        peak_T[:] = math.nan
        peak = dict.fromkeys(peak, math.nan)
        yaw_change = math.nan
    out: dict = {
        "peak_sling_tension_N": float(np.max(peak_T)) if n_slings else math.nan,
        "peak_sling_tensions_N": [float(v) for v in peak_T],
        "min_sling_tension_N": float(np.min(min_T)) if n_slings else math.nan,
        "final_sling_tensions_N": [float(v) for v in last_T],
        "peak_payload_pitch_deg": math.degrees(peak["payload_pitch"]),
        "peak_payload_roll_deg": math.degrees(peak["payload_roll"]),
        "payload_yaw_change_deg": math.degrees(yaw_change),
    }
    for k in hook:
        out[f"peak_{k}_deg"] = math.degrees(peak[k])
    sway = math.nan
    if after_xy:
        xy = np.concatenate(after_xy)
        sway = float(np.nanmax(np.hypot(*(xy - np.nanmean(xy, axis=0)).T)))
    out["residual_payload_sway_m"] = sway
    out["residual_payload_pitch_deg"] = math.degrees(after_peak["payload_pitch"])
    out["residual_payload_roll_deg"] = math.degrees(after_peak["payload_roll"])
    out["payload_energy_residual_J"] = res_last
    out["payload_energy_residual_max_J"] = res_max if not math.isnan(e0) else math.nan
    out["payload_energy_residual_rel"] = res_max / scale if scale > 0 else math.nan
    return out
