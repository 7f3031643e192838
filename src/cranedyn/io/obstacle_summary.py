"""The obstacle part of a run's summary (a scenario with ``[site]`` obstacles).

* ``obstacle_clearance_min_m`` [m]: the closest the simulated payload's envelope (a
  sphere of ``site.payload_radius`` about the recorded hook point payload_x/y/z) came to
  any obstacle over the run: min (distance - payload_radius); negative: it reached into
  one. The required clearance (``site.clearance``) is not subtracted, so the value
  compares with it directly;
* ``obstacle_clearance_min_t_s`` [s] and ``obstacle_clearance_min_obstacle`` (its name):
  when and which;
* ``obstacle_clearance_planned_min_m`` [m]: the same of the planned (ideal) path at the
  recorded times, so the sway's share is the difference;
* ``obstacle_clearance_rope_min_m`` [m], ``obstacle_clearance_rope_min_t_s`` [s] and
  ``obstacle_clearance_rope_min_obstacle``: the closest the simulated rope came, its
  surface (the recorded nodes joined by chords, less the rope radius) against every
  obstacle, at the recorded times. Each chord is sampled at most ``ROPE_SAMPLE`` apart:
  the distance to a convex obstacle changes by at most the distance moved along the
  chord (it is 1-Lipschitz), so the sampled minimum is at most ROPE_SAMPLE / 2 above the
  chord's; a chord stands for the element's curve, whose sag between two nodes of a
  taut rope is millimetres.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..motion import Path
from ..motion.obstacles import Obstacle, min_clearance, path_positions
from .results import Recorder

__all__ = ["ROPE_SAMPLE", "obstacle_summary", "rope_clearance"]

ROPE_SAMPLE = 0.05  # [m] the largest spacing of the samples along a rope chord
_ROPE_CHUNK = 128  # rows read at a time (the rope: n_nodes x samples x 3 points each)


def rope_clearance(
    obstacles: Sequence[Obstacle], nodes: np.ndarray, rope_radius: float
) -> tuple[float, int, int]:
    """(clearance [m], obstacle index, row index) of the closest approach of the rope
    surface to any obstacle over the rows of ``nodes`` (rows, n_nodes, 3) [m], NaN-padded
    rope node positions; the nodes joined by chords sampled at most ROPE_SAMPLE apart
    (module docstring). (inf, -1, -1) when no row has two nodes."""
    best = (math.inf, -1, -1)
    for r, p in enumerate(np.asarray(nodes, float)):
        p = p[np.isfinite(p).all(axis=1)]
        if len(p) < 2:
            continue
        a, b = p[:-1], p[1:]
        m = max(1, math.ceil(float(np.linalg.norm(b - a, axis=1).max()) / ROPE_SAMPLE))
        s = np.linspace(0.0, 1.0, m + 1)[None, :, None]
        q = (a[:, None, :] + s * (b - a)[:, None, :]).reshape(-1, 3)
        d, i, _ = min_clearance(obstacles, q, rope_radius)
        if d < best[0]:
            best = (d, i, r)
    return best


def obstacle_summary(
    recorder: Recorder,
    obstacles: Sequence[Obstacle],
    payload_radius: float,
    path: Path,
    rope_radius: float = 0.0,
) -> dict[str, Any]:
    """The summary keys above from the recorded hook and rope positions (read in chunks);
    ``rope_radius`` [m] is subtracted from the rope's axis distance."""
    best = (math.inf, -1, math.nan)  # the hook: clearance [m], obstacle, time [s]
    rope = (math.inf, -1, math.nan)  # the rope: the same
    planned = math.inf
    names = ["time", "payload_x", "payload_y", "payload_z", "rope_position"]
    for c in recorder.columns(names, chunk=_ROPE_CHUNK):  # one pass over the file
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
        d, i, r = rope_clearance(obstacles, c["rope_position"], rope_radius)
        if d < rope[0]:
            rope = (d, i, float(t[r]))
    return {
        "obstacle_clearance_min_m": best[0] if best[1] >= 0 else math.nan,
        "obstacle_clearance_min_t_s": best[2],
        "obstacle_clearance_min_obstacle": obstacles[best[1]].name if best[1] >= 0 else None,
        "obstacle_clearance_planned_min_m": planned if math.isfinite(planned) else math.nan,
        "obstacle_clearance_rope_min_m": rope[0] if rope[1] >= 0 else math.nan,
        "obstacle_clearance_rope_min_t_s": rope[2],
        "obstacle_clearance_rope_min_obstacle": obstacles[rope[1]].name if rope[1] >= 0 else None,
    }
