"""The obstacle part of a run's summary (a scenario with ``[site]`` obstacles).

* ``obstacle_clearance_min_m`` [m]: the closest the simulated payload's envelope (a
  sphere of ``site.payload_radius`` about the recorded hook point payload_x/y/z) came to
  any obstacle over the run: min (distance - payload_radius); negative: it reached into
  one. The required clearance (``site.clearance``) is not subtracted, so the value
  compares with it directly;
* ``obstacle_clearance_min_t_s`` [s] and ``obstacle_clearance_min_obstacle`` (its name):
  when and which;
* ``obstacle_clearance_planned_min_m`` [m]: the same of the planned (ideal) path at the
  recorded times, so the sway's share is the difference.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..motion import Path
from ..motion.obstacles import Obstacle, min_clearance, path_positions
from .results import Recorder

__all__ = ["obstacle_summary"]


def obstacle_summary(
    recorder: Recorder, obstacles: Sequence[Obstacle], payload_radius: float, path: Path
) -> dict[str, Any]:
    """The summary keys above from the recorded hook positions (read in chunks)."""
    best = (math.inf, -1, math.nan)  # clearance [m], obstacle, time [s]
    planned = math.inf
    for c in recorder.columns(["time", "payload_x", "payload_y", "payload_z"]):
        t = np.asarray(c["time"], float)
        if not t.size:
            continue
        p = np.column_stack(
            [np.asarray(c[k], float) for k in ("payload_x", "payload_y", "payload_z")]
        )
        ok = np.isfinite(p).all(axis=1)
        if ok.any():
            d, i, j = min_clearance(obstacles, p[ok], payload_radius)
            if d < best[0]:
                best = (d, i, float(t[ok][j]))
        pt = np.minimum(t, path.t_end) if math.isfinite(path.t_end) else t
        planned = min(
            planned, min_clearance(obstacles, path_positions(path, pt), payload_radius)[0]
        )
    return {
        "obstacle_clearance_min_m": best[0] if best[1] >= 0 else math.nan,
        "obstacle_clearance_min_t_s": best[2],
        "obstacle_clearance_min_obstacle": obstacles[best[1]].name if best[1] >= 0 else None,
        "obstacle_clearance_planned_min_m": planned if math.isfinite(planned) else math.nan,
    }
