"""The reeving of docs/hoisting.md §1 as a rope over ALE sheaves (docs/sheave.md §9, a
rope-level step towards the crane): every fall and run is a span of its own, so the
falls' tensions may differ in the dynamics and the runs have their mass and sag.

The path in the jib's plane (x along the jib, z up; the rope line at z = 0): the drum
(a rope end, on the winch line's extension at x_r - L_w), the root sheave at x_r, the
trolley's first sheave at x_T, then n falls down and up between the trolley (x_T, 0) and
the hook block (x_T, -L_f), the trolley's last sheave, the out-run to the dead end at
x_h (a rope end). The trolley's and the block's sheaves are points (docs/sheave.md §6):
the n falls hang between the same two points. The drum end is held fixed (a winch
standing) or moved along the winch line (a kinematic stand-in for reeling in).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..cable.section import CableSection
from ..cable.sheave import (
    Body,
    Motion,
    SheaveFriction,
    SheaveRope,
    Span,
    Station,
    fixed,
    moving,
    on_body,
    rope_end,
    sheave,
)
from .reeving import RopePath


@dataclass(frozen=True)
class ReevedSheaveRope:
    """A ``SheaveRope`` of an n-fall reeving and where its parts are: ``fall_spans``
    (span indices from the winch side, fall n, to the dead-end side, fall 1), the
    stations of the trolley's first sheave, of the block's sheaves and of the trolley's
    last sheave, and the block's body index (0)."""

    rope: SheaveRope
    falls: int
    fall_spans: tuple[int, ...]
    root_station: int
    first_trolley_station: int
    last_trolley_station: int

    def fall_tensions_at_block(self, x: np.ndarray) -> np.ndarray:
        """Each fall's axial force at its block end [N], fall 1 (dead-end side) first."""
        out = []
        for j in self.fall_spans:
            nodes = (self.rope.node0[j], self.rope.node0[j] + self.rope.spans[j].n_elements)
            # the fall's end at the block is its lower node
            z = [x[6 * nd + 2] for nd in nodes]
            out.append(self.rope.node_tension(x, nodes[int(np.argmin(z))]))
        return np.array(out[::-1])

    def block_position(self, x: np.ndarray) -> np.ndarray:
        """The hook block's position [m]."""
        return self.rope.body_position(x, 0)


def reeved_sheave_rope(
    falls: int,
    section: CableSection,
    fall_length: float,
    block_mass: float,
    trolley_x: float,
    path: RopePath | None = None,
    friction: SheaveFriction | None = None,
    drum: Motion | None = None,
    reel_in: Motion | None = None,
    elements: Sequence[int] = (2, 6, 4, 12),
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81),
) -> ReevedSheaveRope:
    """The reeving of the module docstring. falls: 2, 4, 6 or 8; fall_length L_f [m] (the
    unstretched length of each fall at t = 0); block_mass [kg]; trolley_x x_T [m],
    strictly between path.root_sheave_x and path.jib_head_x (path: the T8063's
    ``RopePath()`` by default); friction: the same law at
    every sheave (None: frictionless); drum: the drum end's path (None: fixed);
    reel_in: t -> (W, W', W'') [m, m/s, m/s^2], the rope reeled in at the drum since t = 0
    (its material leaves the system there; None: none);
    elements: per span of the winch line, the in-run, each fall and the out-run."""
    if not (isinstance(falls, int) and 1 <= falls <= 8):
        raise ValueError(f"falls = {falls!r}: must be an even integer in [2, 8]")
    if falls % 2 == 1:
        raise ValueError(
            f"falls = {falls}: an odd number ends the rope on the block (not modelled)"
        )
    path = RopePath() if path is None else path
    if not (path.root_sheave_x < trolley_x < path.jib_head_x):
        raise ValueError(
            f"trolley_x = {trolley_x!r}: must lie between root_sheave_x = "
            f"{path.root_sheave_x} and jib_head_x = {path.jib_head_x} [m]"
        )
    if path.both_runs_to_head or path.winch_line <= 0.0:
        raise ValueError("path: the standard rope path with a winch line > 0 is modelled here")
    if not fall_length > 0.0:
        raise ValueError(f"fall_length = {fall_length!r}: must be > 0 [m]")
    x_r, x_h, x_T = path.root_sheave_x, path.jib_head_x, trolley_x
    # the start: straight spans stretched by the share of the block's weight, eps0, so
    # that Newton starts from a taut rope (a horizontal run without tension has no
    # stiffness across itself); the falls' unstretched length is fall_length, the runs'
    # the chord over (1 + eps0)
    e0 = block_mass * float(np.linalg.norm(gravity)) / (falls * section.EA)
    drum_p = (x_r - path.winch_line, 0.0, 0.0)
    top, bottom = (x_T, 0.0, 0.0), (x_T, 0.0, -fall_length * (1.0 + e0))
    n_w, n_in, n_f, n_out = elements
    stations: list[Station] = [
        rope_end(fixed(drum_p) if drum is None else moving(drum), material=reel_in),
        sheave(fixed((x_r, 0.0, 0.0)), friction),
        sheave(fixed(top), friction),
    ]
    spans = [Span(path.winch_line / (1.0 + e0), n_w), Span((x_T - x_r) / (1.0 + e0), n_in)]
    fall_spans = []
    for k in range(falls):
        on_block = k % 2 == 0  # the first fall runs down to the block
        if k < falls - 1:
            stations.append(sheave(on_body(0, bottom) if on_block else fixed(top), friction))
        else:  # the last fall ends at the trolley's last sheave
            stations.append(sheave(fixed(top), friction))
        fall_spans.append(len(spans))
        spans.append(Span(fall_length, n_f))
    if falls % 2 == 1:
        raise ValueError(
            f"falls = {falls}: an odd number ends the rope on the block (not modelled)"
        )
    stations.append(rope_end(fixed((x_h, 0.0, 0.0))))
    spans.append(Span((x_h - x_T) / (1.0 + e0), n_out))
    rope = SheaveRope(section, stations, spans, bodies=[Body(block_mass, bottom)], gravity=gravity)
    return ReevedSheaveRope(
        rope,
        falls,
        tuple(fall_spans),
        root_station=1,
        first_trolley_station=2,
        last_trolley_station=len(stations) - 2,
    )
