"""What a reeved run records (docs/hoisting.md §5, docs/outputs.md): the tension in every
fall and run, the runs' loads on the jib and their stretch, per output [N], [m]."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .observables import Column, Frame
from .reeving import Reeving

# the runs' and jib's columns after the falls: (name, long name), all in N
_RUNS = (
    ("winch_line_tension", "rope tension from the winch drum to the root sheave (winch pull)"),
    ("in_run_tension", "rope tension from the root sheave to the trolley"),
    ("out_run_tension", "rope tension from the trolley to the dead end at the jib head"),
    ("jib_compression", "largest jib compression from the runs (in-run / out-run tension)"),
    ("trolley_run_force_x", "net pull of the runs on the trolley along the jib (+ outwards)"),
)


@dataclass(frozen=True)
class ReevingTensions:
    """Fall tensions (fall 1 at the dead-end side) from the bundle tension |lambda| at the
    trolley (``Reeving.fall_tensions``, with the sheave efficiency's quasi-static series
    for the direction of the fall-length rate L_f'), the runs' tensions and jib loads
    (``Reeving.run_tensions`` / ``jib_loads``) [N], the runs' stretch c |lambda| [m] and
    the sheaves' friction loss (``Reeving.friction_power``) [W]; the rope's speeds over
    the sheaves from L_f' and the trolley's x_T'."""

    reeving: Reeving
    # False: leave the quasi-static winch_line_tension out (a [winch] run records the
    # drum's own line pull under that name, system/winch_run.py)
    winch_line: bool = True
    name: str = "reeving"

    @property
    def columns(self) -> tuple[Column, ...]:
        n = self.reeving.falls
        falls = tuple(
            Column(f"fall_tension_{k + 1}", "N", f"tension in fall {k + 1} (1: dead-end side)", k)
            for k in range(n)
        )
        runs = tuple(Column(c, "N", d, n + i) for i, (c, d) in enumerate(_RUNS))
        stretch = Column(
            "runs_stretch", "m", "hook drop from the runs' stretch (their stretch / n)", n + 5
        )
        loss = Column("sheave_friction_power", "W", "power dissipated by sheave friction", n + 6)
        cols = (*falls, *runs, stretch, loss)
        if self.winch_line:
            return cols
        kept = [c for c in cols if c.name != "winch_line_tension"]
        return tuple(Column(c.name, c.unit, c.long_name, k) for k, c in enumerate(kept))

    def __call__(self, frame: Frame) -> np.ndarray:
        m, s = frame.model, frame.state
        rv = self.reeving
        N = float(np.linalg.norm(s.lam))
        rate = float(m.rope_length_at(s.t)[1])
        x_T, v_T, _ = m.track_at(s.t)[4]
        v_T = float(v_T)
        runs = rv.run_tensions(N, rate, v_T)
        jib = rv.jib_loads(N, rate, v_T)
        line = [runs["winch_line"]] if self.winch_line else []
        return np.concatenate(
            [
                rv.fall_tensions(N, rate, v_T),
                [
                    *line,
                    runs["in_run"],
                    runs["out_run"],
                    jib["jib_compression"],
                    jib["trolley_x"],
                    rv.compliance(float(x_T)) * N,
                    rv.friction_power(N, rate, v_T),
                ],
            ]
        )
