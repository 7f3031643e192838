"""Figures of a reeved run (results with ``fall_tension_1``; docs/hoisting.md): the tension
in every fall and in the winch line against time, and the runs' stretch. Each returns None
for a single-fall run, so its figures are unchanged."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from ..io.results import Results
from .figures import _title

__all__ = ["HOIST_FIGURES", "fall_tensions", "reeved"]


def reeved(r: Results) -> int:
    """The number of falls recorded (0: not a reeved run)."""
    n = 0
    while f"fall_tension_{n + 1}" in r.ds:
        n += 1
    return n


def fall_tensions(r: Results) -> Figure | None:
    """Tension in each fall and in the winch line [kN] (top), the hook's drop from the
    runs' stretch c |lambda| [mm] (bottom), against time."""
    n = reeved(r)
    if not n:
        return None
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7.0, 5.6), sharex=True, constrained_layout=True)
    t = r.time
    for k in range(n):
        ax.plot(t, r.series(f"fall_tension_{k + 1}") * 1e-3, lw=1.2, label=f"fall {k + 1}")
    ax.plot(t, r.series("winch_line_tension") * 1e-3, "k--", lw=1.0, label="winch line")
    ax.set_ylabel("tension [kN]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=min(n + 1, 5))
    ax2.plot(t, r.series("runs_stretch") * 1e3, color="C3", lw=1.2)
    ax2.set_ylabel("hook drop from the runs' stretch [mm]")
    ax2.set_xlabel("time [s]")
    ax2.grid(alpha=0.3)
    _title(fig, r, f"{n}-fall reeving: fall and line tensions")
    return fig


# file stem -> figure function (None for a single-fall run)
HOIST_FIGURES = {"fall_tensions": fall_tensions}
