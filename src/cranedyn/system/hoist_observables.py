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
    (``Reeving.run_tensions`` / ``jib_loads``) [N], and the runs' stretch c |lambda| [m]."""

    reeving: Reeving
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
        return (*falls, *runs, stretch)

    def __call__(self, frame: Frame) -> np.ndarray:
        m, s = frame.model, frame.state
        rv = self.reeving
        N = float(np.linalg.norm(s.lam))
        rate = float(m.rope_length_at(s.t)[1])
        runs = rv.run_tensions(N, rate)
        jib = rv.jib_loads(N, rate)
        x_T = float(m.track_at(s.t)[4][0])
        return np.concatenate(
            [
                rv.fall_tensions(N, rate),
                [
                    runs["winch_line"],
                    runs["in_run"],
                    runs["out_run"],
                    jib["jib_compression"],
                    jib["trolley_x"],
                    rv.compliance(x_T) * N,
                ],
            ]
        )
