"""The hook block and payload bodies in the ParaView series of a [payload] run
(``io.vtk.export_vtk``; docs/payload.md §5).

The results hold each body's pose (``payload_centre_x/y/z`` and ``payload_yaw/pitch/
roll``, ``hook_x/y/z`` and ``hook_yaw/pitch/roll``: centre of mass [m] and intrinsic
z-y'-x'' angles [rad]) and the slings' tensions; the bodies' shapes and the slings'
ends come from the run's scenario.toml (its [payload] table, ``scenario.payload``).
At each exported time a ``bodies_NNNNN.vtu`` holds

* each body as one hexahedron: the eight corners of its equimomental box
  (``RigidBody.corners``: the box itself for a ``box`` body) placed at c + R a;
* each sling as a line from its hook point (the rope's bottom node ``hook_x/y/z`` for a
  point hook; the block's hook point c_h + R_h p) to its attachment c + R p, but for a
  sling that has broken (summary.json's ``sling_breaks``, ``payload.sling_break =
  "drop"``) from its break on,

with cell data ``part`` (0 hook block, 1 payload, 2 sling) and ``tension`` [N] (the
sling's recorded axial force; 0 on the bodies). R = ``Rotation.from_euler("ZYX",
(yaw, pitch, roll))``, the inverse of how the angles were recorded.
"""

from __future__ import annotations

import pathlib

import numpy as np
from scipy.spatial.transform import Rotation

from ..scenario import ScenarioError, load_any_scenario
from ..scenario.payload import payload_spec
from ..system.payload import PayloadSpec
from .results import Results

__all__ = ["BODY_PREFIX", "BodyFrames", "body_frames"]

BODY_PREFIX = "bodies_"
_HEX = np.array([0, 4, 6, 2, 1, 5, 7, 3])  # RigidBody.corners order -> VTK hexahedron order


class BodyFrames:
    """The bodies of a results folder, frame by frame (``mesh(i)``: points, cells and
    cell data of output i for meshio)."""

    def __init__(self, r: Results, spec: PayloadSpec, breaks: dict[int, float] | None = None):
        self.spec = spec
        self._r = r
        # sling index -> the time [s] it broke (not drawn from then on)
        self.breaks = {} if breaks is None else dict(breaks)
        self._t = np.asarray(r.time, float)
        self._c = np.column_stack([r.series(f"payload_centre_{a}") for a in "xyz"])
        self._a = np.column_stack([r.series(f"payload_{a}") for a in ("yaw", "pitch", "roll")])
        self._h = np.column_stack([r.series(f"hook_{a}") for a in "xyz"])
        self._ha = (
            np.column_stack([r.series(f"hook_{a}") for a in ("yaw", "pitch", "roll")])
            if spec.hook is not None
            else None
        )
        self._N = np.column_stack(
            [r.series(f"sling_{k + 1}_tension") for k in range(len(spec.slings))]
        )

    def mesh(self, i: int) -> tuple[np.ndarray, list[tuple[str, np.ndarray]], dict]:
        """(points (n, 3) [m], cells [("hexahedron", ...), ("line", ...)], cell data
        {"part": [...], "tension": [...] [N]}) of output i."""
        spec = self.spec
        R = Rotation.from_euler("ZYX", self._a[i]).as_matrix()
        c = self._c[i]
        pts: list[np.ndarray] = []
        hexes: list[np.ndarray] = []
        parts: list[int] = []
        if spec.hook is not None:
            assert self._ha is not None
            Rh = Rotation.from_euler("ZYX", self._ha[i]).as_matrix()
            ch = self._h[i]
            hexes.append(len(pts) + _HEX)
            pts += list(ch + spec.hook.body.corners @ Rh.T)
            parts.append(0)
            tops = ch + np.asarray(spec.hook.hook_points, float) @ Rh.T
        else:
            tops = self._h[i][None, :]
        hexes.append(len(pts) + _HEX)
        pts += list(c + spec.body.corners @ R.T)
        parts.append(1)
        lines, drawn = [], []
        for k, sg in enumerate(spec.slings):
            if self._t[i] >= self.breaks.get(k, np.inf):
                continue
            drawn.append(k)
            lines.append([len(pts), len(pts) + 1])
            pts += [tops[sg.hook_point], c + R @ np.asarray(sg.attach, float)]
        cells = [("hexahedron", np.array(hexes, int))]
        data = {"part": [np.array(parts, float)], "tension": [np.zeros(len(hexes))]}
        if lines:  # none when every sling has broken
            cells.append(("line", np.array(lines, int)))
            data["part"].append(np.full(len(lines), 2.0))
            data["tension"].append(np.asarray(self._N[i], float)[drawn])
        return np.array(pts, float), cells, data


def body_frames(r: Results) -> BodyFrames | None:
    """The bodies of the results ``r`` (None without a [payload] table in its
    scenario.toml, or without the payload series: a run without bodies)."""
    if "payload_centre_x" not in r.ds:
        return None
    path = pathlib.Path(r.folder) / "scenario.toml"
    try:
        spec = payload_spec(load_any_scenario(path, builtins=False))
    except (OSError, ScenarioError):
        return None
    # the slings that broke (summary.json's sling_breaks, as Results read it): sling
    # index -> time [s]; none without a summary (a killed run: all are drawn)
    breaks = {int(b["sling"]): float(b["t_s"]) for b in r.summary.get("sling_breaks") or []}
    return None if spec is None else BodyFrames(r, spec, breaks)
