"""The slewing part of a closed-loop run's summary (a plant with the slew drive).

* ``peak_sway_radial_deg`` / ``peak_sway_tangential_deg``: max |sway| in the vertical
  planes through / normal to the jib over the run;
* ``residual_sway_radial_deg`` / ``residual_sway_tangential_deg``: the same over the
  residual window ``[t_residual_slew, t_end]``, which starts when all three drives have
  stopped (``metrics.residual_window_start`` with the slew drive counted by the
  trolley's tangential speed x_T |theta'| [m/s] against the same 1 mm/s); when a drive
  still moves at the end, the last sway period of the run (as ``metrics.summarize``);
* ``rmse_3d_m``: RMSE [m] of the payload's 3D distance from the ideal path: the
  scenario's 3D path where it has one (``motion.paths3d``), else its (x, z) path turned
  about z by the reference slew angle (the initial angle without a slewing law);
* ``effort_slew`` [rad/s]: integral of |slew acceleration|; ``slew_angle_final_deg``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .drives import speed_variation
from .metrics import residual_start

if TYPE_CHECKING:  # loop.py imports this module
    from .loop import LoopInfo, LoopResult
    from .plant import Plant

__all__ = ["ideal_payload_3d", "slew_summary"]


def ideal_payload_3d(info: LoopInfo, t: np.ndarray) -> np.ndarray:
    """(n, 3) ideal payload positions [m] at the times t [s] (module docstring)."""
    t = np.atleast_1d(np.asarray(t, float))
    p = info.path
    tt = np.minimum(t, p.t_end) if math.isfinite(p.t_end) else t
    sample3d = getattr(p, "sample3d", None)
    if sample3d is not None:  # a scenario's 3D path (motion.paths3d)
        return np.asarray(sample3d(tt)[0], float)
    xz = p.sample(tt)[0]
    if info.slew_ref is not None:
        th = np.array([float(info.slew_ref(float(ti))[0]) for ti in t])
    else:
        th = np.full(len(t), info.theta0)
    return np.column_stack([xz[:, 0] * np.cos(th), xz[:, 0] * np.sin(th), xz[:, 1]])


def slew_summary(res: LoopResult, plant: Plant | None = None) -> dict[str, Any]:
    """The slewing summary keys of a closed-loop run (module docstring; angles in deg)."""
    s, info = res.series, res.info
    t = s["t"]
    rad = np.degrees(s["sway_angle"])
    tan = np.degrees(s["sway_tangential"])
    tangential_speed = np.abs(s["slew_rate"]) * np.abs(s["trolley_position"])
    other = np.maximum(np.abs(s["rope_speed"]), tangential_speed)
    t_stop, t_res = residual_start(t, s["trolley_speed"], other, s["rope_length"], info)
    after = t >= t_res - 1e-9
    p = np.column_stack([s["payload_x"], s["payload_y"], s["payload_z"]])
    err = np.linalg.norm(p - ideal_payload_3d(info, t), axis=1)
    out: dict[str, Any] = {
        "t_residual_slew": float(t_res),
        "drives_stopped_slew": bool(math.isfinite(t_stop)),
        "rmse_3d_m": float(np.sqrt(np.mean(err**2))),
        "peak_sway_radial_deg": float(np.abs(rad).max()),
        "peak_sway_tangential_deg": float(np.abs(tan).max()),
        "residual_sway_radial_deg": float(np.abs(rad[after]).max()) if after.any() else math.nan,
        "residual_sway_tangential_deg": (
            float(np.abs(tan[after]).max()) if after.any() else math.nan
        ),
        "slew_angle_final_deg": float(np.degrees(s["slew_angle"][-1])),
    }
    if plant is not None and plant.slew is not None:
        out["effort_slew"] = speed_variation(plant.slew, t[0], t[-1])
    return out
