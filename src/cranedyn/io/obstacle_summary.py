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

  Not every chord is sampled: by the same Lipschitz bound no sample of a chord of length
  L is closer than (c_a + c_b - L) / 2, c_a and c_b the clearances of its end nodes, and
  each chord's start node is one of its samples. A chord whose bound lies above the
  closest node (or the rows already read) by more than ``_SLACK`` cannot hold the
  minimum, nor tie it, and is skipped; the others are sampled as all were (the same
  points, the same distance), so the minimum, its time and its obstacle are the full
  sampling's bit for bit. ``_SLACK`` (1 um) covers the round-off of the bound (1e-14 m
  at site coordinates of 100 m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..motion import Path
from ..motion.obstacles import Obstacle, clearances, min_clearance, path_positions
from .results import Recorder

__all__ = ["ROPE_SAMPLE", "obstacle_summary", "rope_clearance"]

ROPE_SAMPLE = 0.05  # [m] the largest spacing of the samples along a rope chord
_ROPE_CHUNK = 128  # rows read at a time (the rope: n_nodes x samples x 3 points each)
_SLACK = 1e-6  # [m] margin on the chord bounds for round-off (module docstring)


def rope_clearance(
    obstacles: Sequence[Obstacle],
    nodes: np.ndarray,
    rope_radius: float,
    bound: float = math.inf,
) -> tuple[float, int, int]:
    """(clearance [m], obstacle index, row index) of the closest approach of the rope
    surface to any obstacle over the rows of ``nodes`` (rows, n_nodes, 3) [m], NaN-padded
    rope node positions; the nodes joined by chords sampled at most ROPE_SAMPLE apart
    (module docstring). (inf, -1, -1) when no row has two nodes.

    Only chords that can hold a sample at or below ``bound`` [m] and the rows' own node
    values are sampled (module docstring): the result is the full sampling's whenever that
    is below ``bound``, and otherwise some clearance >= ``bound`` (or (inf, -1, -1))."""
    p = np.asarray(nodes, float)
    none = (math.inf, -1, -1)
    if not (len(p) and p.shape[1] > 1 and obstacles):
        return none
    fin = np.isfinite(p).all(axis=2)
    # each row's finite nodes to its front, in order: the chords join consecutive ones
    if not (fin[:, :-1] | ~fin[:, 1:]).all():
        order = np.argsort(~fin, axis=1, kind="stable")
        p = np.take_along_axis(p, order[:, :, None], axis=1)
        fin = np.take_along_axis(fin, order, axis=1)
    rows, n_nodes = fin.shape
    chord = fin[:, 1:]  # (rows, n_nodes - 1): a chord from node j to j + 1
    # a chord's samples are no closer than (c_a + c_b - length) / 2, c_a and c_b its ends'
    # clearances (1-Lipschitz); its start node is a sample itself (s = 0)
    with np.errstate(invalid="ignore"):  # the padding (NaN, or an inf node left out)
        a, ab = p[:, :-1], p[:, 1:] - p[:, :-1]
        length = np.linalg.norm(ab, axis=2)
        c = clearances(obstacles, p.reshape(-1, 3), rope_radius).reshape(-1, rows, n_nodes)
        low = np.where(chord, (c[:, :, :-1] + c[:, :, 1:] - length) * 0.5, math.inf).min(0)
        start = np.where(chord, c[:, :, :-1], math.inf).min(0)
    threshold = min(bound, float(start.min())) + _SLACK
    if not math.isfinite(threshold):  # no chord in any row
        return none
    pick = chord & (low <= threshold)
    # samples per chord: each row's own, from its longest chord (as if all were sampled)
    longest = np.where(chord, length, -math.inf).max(axis=1)
    per_row = np.maximum(1, np.ceil(longest / ROPE_SAMPLE))
    found = []  # per sampled chord: row, closest clearance, first obstacle at it
    for m in np.unique(per_row[pick.any(axis=1)]):
        rr, jj = np.nonzero(pick & (per_row == m)[:, None])  # in row order
        s = np.linspace(0.0, 1.0, int(m) + 1)[None, :, None]
        q = a[rr, jj][:, None, :] + s * ab[rr, jj][:, None, :]
        d = clearances(obstacles, q.reshape(-1, 3), rope_radius).reshape(-1, len(rr), int(m) + 1)
        d = d.min(axis=2)  # (obstacles, chords)
        found.append((rr, d.min(axis=0), d.argmin(axis=0)))
    if not found:  # nothing at or below the bound
        return none
    rr, d, ob = (np.concatenate(x) for x in zip(*found))
    # the first row at the minimum, and its first obstacle there (min_clearance's order)
    at = d == d.min()
    r = int(rr[at].min())
    return float(d.min()), int(ob[at & (rr == r)].min()), r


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
        d, i, r = rope_clearance(obstacles, c["rope_position"], rope_radius, rope[0])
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
