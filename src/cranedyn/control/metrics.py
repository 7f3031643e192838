"""Metrics of a closed-loop run, comparable across controllers and plants.

All from the time series at the control instants (``LoopResult.series``):

* ``tracking_rmse`` [m]: RMSE between the payload (x, z) and the scenario's ideal path
  at the control instants (docs/model.md §6), over the whole run (the path holds its end
  point after the motion);
* ``peak_sway_deg``: max |sway angle| over the run; ``residual_sway_deg``: max |sway|
  in the residual window ``[t_residual, t_end]``. ``t_stop`` is the instant the drives
  stopped for good (the later of the scenario's motion end and the last instant a
  drive ran faster than 1 mm/s; NaN if still moving at the end). ``t_residual`` =
  ``t_stop`` when the drives stopped; otherwise (a feedback controller still nudging
  the trolley at the end) the last sway period of the run, ``t_end - 2 pi/omega(L_end)``,
  but not before the motion end, and ``drives_stopped`` is false. Runs are comparable
  when t_end leaves every controller time to finish (``cranedyn compare`` extends it);
* ``settling_time`` [s]: last instant |sway| exceeds ``sway_threshold_deg`` (0.5 deg)
  (0 if never), and ``settling_after_stop`` = settling_time - t_stop (>= 0);
* ``final_position_error`` [m]: |payload - target| at the end, the target being the
  end point of the ideal path; ``final_trolley_error`` [m] of the trolley;
* ``effort_trolley`` / ``effort_hoist`` [m/s]: integral of |drive acceleration| (exact,
  from the drives' laws), ``effort`` their sum; drive work [J] where the plant meters it;
* ``peak_tip_deflection`` [m]: max |vertical jib-tip displacement| (0 on a rigid track);
  ``peak_stress`` [Pa]: von Mises peak at the state of peak tip deflection and at the
  end (NaN on a rigid track);
* ``limit_events``: the drives' limit interventions;
* ``status``: ``"completed"`` or, when the physics failed (``LoopResult.failure``), its
  status (``"solver-failure"``, ``"rope-overloaded"``, ...), with ``message`` and
  ``t_failed`` [s]; the metrics then cover the run up to the last good instant;
* ``notes``: {metric: why it is NaN} for every NaN metric (e.g. ``residual_sway_deg``
  when the run ends before the motion does: there is no residual window).

With the hook block and payload bodies (``payload_plant.PayloadPlant``, a [payload]
scenario) the payload point is the payload's centre of mass on the path lowered by the
rigging's drop (``tracking_rmse``, ``final_position_error``), ``peak_sway_deg`` /
``residual_sway_deg`` are the hook's (the rope's chord to its end), and the payload's
swing adds ``peak_payload_sway_deg`` / ``residual_payload_sway_deg`` (the line trolley
-> payload centre, in the jib's plane) and ``residual_payload_sway_tangential_deg``
(out of it), over the same residual window.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .drives import speed_variation

if TYPE_CHECKING:  # loop.py imports this module
    from .loop import LoopInfo, LoopResult
    from .plant import Plant

__all__ = ["METRIC_KEYS", "compare_summaries", "residual_window_start", "summarize"]

SWAY_THRESHOLD_DEG = 0.5

METRIC_KEYS = (
    "tracking_rmse",
    "peak_sway_deg",
    "residual_sway_deg",
    "settling_time",
    "settling_after_stop",
    "final_position_error",
    "final_trolley_error",
    "effort",
    "peak_tip_deflection",
    "peak_stress",
)


# [m/s] a drive slower than this counts as stopped: a drive still shedding a speed s
# changes the sway by at most s omega / g (2.5e-3 deg at s = 1 mm/s, omega = 0.4 rad/s)
STOP_SPEED = 1e-3


def residual_window_start(
    t: np.ndarray,
    trolley_speed: np.ndarray,
    rope_speed: np.ndarray,
    motion_end: float,
    *,
    tol: float = STOP_SPEED,
) -> float:
    """The later of the motion end and the last instant either drive moved (inf if the
    drives are still moving at the end)."""
    moving = (np.abs(trolley_speed) > tol) | (np.abs(rope_speed) > tol)
    if moving[-1]:
        return math.inf
    idx = np.nonzero(moving)[0]
    t_last = float(t[idx[-1] + 1]) if idx.size else float(t[0])
    me = motion_end if math.isfinite(motion_end) else t_last
    return max(me, t_last)


def residual_start(
    t: np.ndarray,
    trolley_speed: np.ndarray,
    other_speed: np.ndarray,
    rope_length: np.ndarray,
    info: LoopInfo,
) -> tuple[float, float]:
    """(t_stop, t_res) [s]: when the drives (trolley and ``other_speed``, e.g. the
    hoist's, or the tangential speed of a slew) last stopped (inf: never), and where the
    residual-sway window starts: t_stop, or if the drives never stop, the last pendulum
    period 2 pi sqrt(L_end / g) of the run (but not before the motion's end)."""
    t_stop = residual_window_start(t, trolley_speed, other_speed, info.motion_end)
    if math.isfinite(t_stop):
        return t_stop, t_stop
    w_end = math.sqrt(info.g / float(rope_length[-1]))
    return t_stop, max(
        float(t[-1]) - 2 * math.pi / w_end,
        info.motion_end if math.isfinite(info.motion_end) else float(t[0]),
    )


def summarize(
    res: LoopResult, plant: Plant | None = None, sway_threshold_deg: float = SWAY_THRESHOLD_DEG
) -> dict[str, Any]:
    """The summary metrics of a closed-loop run (module docstring; SI, angles in deg)."""
    s, info = res.series, res.info
    t = s["t"]
    th = np.degrees(s["sway_angle"])
    p = np.column_stack([s["payload_x"], s["payload_z"]])
    ideal = info.path.sample(
        np.minimum(t, info.path.t_end if math.isfinite(info.path.t_end) else t)
    )[0]
    err = np.linalg.norm(p - ideal, axis=1)
    t_stop, t_res = residual_start(t, s["trolley_speed"], s["rope_speed"], s["rope_length"], info)
    after = t >= t_res - 1e-9
    over = np.nonzero(np.abs(th) > sway_threshold_deg)[0]
    settle = float(t[over[-1]]) if over.size else 0.0
    target = np.array(info.target())
    x_target = float(
        info.trolley_ref(info.motion_end if math.isfinite(info.motion_end) else t[-1])[0]
    )
    out = {
        "controller": res.name,
        "plant": res.plant,
        "period": info.period,
        "t_end": float(t[-1]),
        "t_stop": t_stop if math.isfinite(t_stop) else math.nan,
        "drives_stopped": bool(math.isfinite(t_stop)),
        "t_residual": float(t_res),
        "tracking_rmse": float(np.sqrt(np.mean(err**2))),
        "max_tracking_error": float(err.max()),
        "peak_sway_deg": float(np.abs(th).max()),
        "residual_sway_deg": float(np.abs(th[after]).max()) if after.any() else math.nan,
        "settling_time": settle,
        "settling_after_stop": (max(0.0, settle - t_stop) if math.isfinite(t_stop) else math.nan),
        "final_position_error": float(np.linalg.norm(p[-1] - target)),
        "final_trolley_error": abs(float(s["trolley_position"][-1]) - x_target),
        "peak_tip_deflection": float(np.abs(s["tip_deflection"]).max()),
        "peak_tension": float(s["tension"].max()),
        "sway_threshold_deg": sway_threshold_deg,
    }
    if "payload_sway_angle" in s:  # the plant with the [payload] bodies
        ph = np.degrees(s["payload_sway_angle"])
        pt = np.degrees(s["payload_sway_tangential"])
        out.update(
            peak_payload_sway_deg=float(np.abs(ph).max()),
            residual_payload_sway_deg=float(np.abs(ph[after]).max()) if after.any() else math.nan,
            residual_payload_sway_tangential_deg=(
                float(np.abs(pt[after]).max()) if after.any() else math.nan
            ),
        )
    if plant is not None:
        et = speed_variation(plant.trolley, t[0], t[-1])
        eh = speed_variation(plant.hoist, t[0], t[-1])
        out.update(effort_trolley=et, effort_hoist=eh, effort=et + eh)
        out.update(plant.peak_stress())
        out.update(plant.extras())
    out["limit_events"] = [{"t": float(a), "event": b, "value": float(c)} for a, b, c in res.events]
    failure = res.failure
    out["status"] = res.status
    out["message"] = failure["message"] if failure else ""
    out["t_failed"] = failure["t"] if failure else math.nan
    out["notes"] = nan_notes(out, info.motion_end, failure)
    return out


def nan_notes(summary: dict, motion_end: float, failure: dict | None = None) -> dict:
    """{metric: one line saying why it is NaN} for the NaN metrics of a summary."""
    t_end = summary["t_end"]
    early = (
        f"the run failed at t = {t_end:.4g} s ({failure['status']})"
        if failure
        else f"the run ends at t_end = {t_end:.4g} s"
    )
    notes = {}

    def nan(k):
        v = summary.get(k)
        return isinstance(v, float) and math.isnan(v)

    for k in (
        "residual_sway_deg",
        "residual_payload_sway_deg",
        "residual_payload_sway_tangential_deg",
    ):
        if nan(k):
            me = f"{motion_end:.4g} s" if math.isfinite(motion_end) else "?"
            notes[k] = (
                f"n/a: {early}, before the motion ends ({me}): no "
                "residual window; give t_end past the motion end + a "
                "settle window (cranedyn compare --t-end auto)"
            )
    if nan("settling_after_stop"):
        notes["settling_after_stop"] = (
            f"n/a: the drives still move at the last instant, t = {t_end:.4g} s (no stop instant)"
        )
    for k in ("peak_stress", "final_stress"):
        if nan(k):
            notes[k] = (
                "n/a: no structure stresses (rigid track or rigid plant)"
                if summary.get("peak_tip_deflection", 0.0) == 0.0 or summary.get("plant") == "rigid"
                else "n/a: stress output disabled"
            )
    return notes


def compare_summaries(
    a: Mapping[str, object], b: Mapping[str, object], keys: Iterable[str] = METRIC_KEYS
) -> dict[str, float]:
    """b - a for every numeric metric in keys (e.g. flexible - rigid)."""
    out = {}
    for k in keys:
        va, vb = a.get(k), b.get(k)
        if isinstance(va, (int, float)) and isinstance(vb, (int, float)):
            out[k] = vb - va
    return out
