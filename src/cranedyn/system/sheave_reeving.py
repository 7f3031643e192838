"""The reeving of docs/hoisting.md §1 as a rope over ALE sheaves (docs/sheave.md §9, a
rope-level step towards the crane): every fall and run is a span of its own, so the
falls' tensions may differ in the dynamics and the runs have their mass and sag.

The path in the jib's plane (x along the jib, z up; the rope line at z = 0): the drum
(a rope end, on the winch line's extension at x_r - L_w), the root sheave at x_r, the
trolley's first sheave at x_T, then n falls down and up between the trolley (x_T, 0) and
the hook block (x_T, -L_f), the trolley's last sheave, the out-run to the dead end at
x_h (a rope end). The trolley's and the block's sheaves are points (docs/sheave.md §6):
the n falls hang between the same two points. The drum end is held fixed (a winch
standing), moved along the winch line (a kinematic stand-in for reeling in) or reels the
rope in (its material coordinate prescribed).

The trolley stands at x_T or travels along the (rigid) jib with a prescribed law
x_T(t): its sheaves are then ``moving`` holds on the trolley point (x_T(t), 0, 0), the
block follows through the falls, and the material flows over the trolley's and the
block's sheaves as the in-run and the out-run change their length (docs/sheave.md §10).
With ``RopePath(both_runs_to_head=True)`` (the issue's literal path, kept to show the
difference, docs/hoisting.md §1) the line runs from the root sheave to a sheave at the
jib head and back to the trolley, and the dead end is at the jib head.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..cable.section import CableSection
from ..cable.sheave import (
    Body,
    Hold,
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
from ..integrate.dynamics import State
from .reeving import RopePath

TrolleyLaw = Callable[[float], tuple[float, float, float]]
"""A trolley law t -> (x_T [m], x_T' [m/s], x_T'' [m/s^2]), e.g. a ``motion.profiles`` law."""


@dataclass(frozen=True)
class ReevedSheaveRope:
    """A ``SheaveRope`` of an n-fall reeving and where its parts are: ``fall_spans``
    (span indices from the winch side, fall n, to the dead-end side, fall 1), the
    stations of the trolley's first sheave, of the block's sheaves and of the trolley's
    last sheave, and the block's body index (0); ``trolley_stations``: every station on
    the trolley; ``trolley``: the trolley's law (None: standing at ``trolley_x``);
    ``path``: the rope path."""

    rope: SheaveRope
    falls: int
    fall_spans: tuple[int, ...]
    root_station: int
    first_trolley_station: int
    last_trolley_station: int
    trolley_stations: tuple[int, ...] = ()
    trolley: TrolleyLaw | None = None
    trolley_x: float = math.nan
    path: RopePath = field(default_factory=RopePath)

    def trolley_position(self, t: float) -> float:
        """x_T(t) [m]."""
        return self.trolley_x if self.trolley is None else float(self.trolley(t)[0])

    def quasi_static_state(self, t: float = 0.0, delta: float = 0.05) -> State:
        """The state at t of the rope following the trolley quasi-statically: the static
        equilibrium at x_T(t), its rate x_T'(t) times the derivative of the static
        equilibria along the travel, by central differences between t -+ delta [s] (the
        runs' material at rest up to their sag's change, the falls
        translating with the trolley while the material flows through them), x'' and
        lambda from the equations of motion (``SheaveRope.consistent_state``). For a
        trolley at constant speed this is the steady travel (up to the rope's flux terms,
        order rhoA v^2, docs/sheave.md §10); standing, the static state at rest."""
        rope = self.rope
        x, _ = rope.static_equilibrium(t=t)
        v = 0.0 if self.trolley is None else float(self.trolley(t)[1])
        if v == 0.0:
            return rope.consistent_state(t, x, np.zeros_like(x))
        # dx/dx_T x_T': the static family's derivative along the trolley's travel
        dxT = self.trolley_position(t + delta) - self.trolley_position(t - delta)
        xp, _ = rope.static_equilibrium(x0=x, t=t + delta)
        xm, _ = rope.static_equilibrium(x0=x, t=t - delta)
        return rope.consistent_state(t, x, (xp - xm) * (v / dxT))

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
    trolley_x: float | TrolleyLaw,
    path: RopePath | None = None,
    friction: SheaveFriction | None = None,
    drum: Motion | None = None,
    reel_in: Motion | None = None,
    elements: Sequence[int] = (2, 6, 4, 12),
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81),
) -> ReevedSheaveRope:
    """The reeving of the module docstring. falls: 2, 4, 6 or 8; fall_length L_f [m] (the
    unstretched length of each fall at t = 0); block_mass [kg]; trolley_x: x_T [m], or
    the trolley's law t -> (x_T, x_T', x_T'') [m, m/s, m/s^2] (e.g. a
    ``motion.profiles.ConstantSpeed``), strictly between path.root_sheave_x and
    path.jib_head_x at all times (path: the T8063's ``RopePath()`` by default; with
    ``both_runs_to_head`` a jib-head sheave turns the line back to the trolley, and the
    root-to-head span and the in-run take the out-run's element count); friction: the same law at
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
    law = None if isinstance(trolley_x, int | float) else trolley_x
    x_T = float(trolley_x) if law is None else float(law(0.0)[0])  # type: ignore[arg-type]

    def check_x(x: float, t: float | None) -> None:
        if not (path.root_sheave_x < x < path.jib_head_x):
            at = "" if t is None else f"({t!r} s)"
            raise ValueError(
                f"trolley_x{at} = {x!r}: must lie between root_sheave_x = "
                f"{path.root_sheave_x} and jib_head_x = {path.jib_head_x} [m]"
            )

    check_x(x_T, None if law is None else 0.0)
    if path.winch_line <= 0.0:
        raise ValueError("path.winch_line: a winch line > 0 is modelled here [m]")
    if not fall_length > 0.0:
        raise ValueError(f"fall_length = {fall_length!r}: must be > 0 [m]")
    x_r, x_h = path.root_sheave_x, path.jib_head_x

    def trolley_point(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        assert law is not None
        x, v, a = (float(u) for u in law(t))
        check_x(x, t)
        return np.array([x, 0.0, 0.0]), np.array([v, 0.0, 0.0]), np.array([a, 0.0, 0.0])

    def on_trolley() -> Hold:
        return fixed(top) if law is None else moving(trolley_point)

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
    ]
    spans = [Span(path.winch_line / (1.0 + e0), n_w)]
    if path.both_runs_to_head:  # root sheave -> jib-head sheave -> back to the trolley
        stations.append(sheave(fixed((x_h, 0.0, 0.0)), friction))
        spans += [Span((x_h - x_r) / (1.0 + e0), n_out), Span((x_h - x_T) / (1.0 + e0), n_out)]
    else:
        spans.append(Span((x_T - x_r) / (1.0 + e0), n_in))
    first = len(stations)
    stations.append(sheave(on_trolley(), friction))
    fall_spans = []
    for k in range(falls):
        on_block = k % 2 == 0  # the first fall runs down to the block
        if k < falls - 1:
            stations.append(sheave(on_body(0, bottom) if on_block else on_trolley(), friction))
        else:  # the last fall ends at the trolley's last sheave
            stations.append(sheave(on_trolley(), friction))
        fall_spans.append(len(spans))
        spans.append(Span(fall_length, n_f))
    if falls % 2 == 1:
        raise ValueError(
            f"falls = {falls}: an odd number ends the rope on the block (not modelled)"
        )
    stations.append(rope_end(fixed((x_h, 0.0, 0.0))))
    spans.append(Span((x_h - x_T) / (1.0 + e0), n_out))
    rope = SheaveRope(section, stations, spans, bodies=[Body(block_mass, bottom)], gravity=gravity)
    last = len(stations) - 2
    return ReevedSheaveRope(
        rope,
        falls,
        tuple(fall_spans),
        root_station=1,
        first_trolley_station=first,
        last_trolley_station=last,
        trolley_stations=tuple(range(first, last + 1, 2)),
        trolley=law,
        trolley_x=x_T,
        path=path,
    )
