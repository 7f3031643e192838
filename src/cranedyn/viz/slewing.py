"""Figures of a slewing run (results with ``slew_angle``): a plan (top) view of the
payload and trolley paths, the sway components against time, 3D snapshots of the rope
under the turning jib. Each returns None for a planar run (no ``slew_angle``), so a
planar run's figures are unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..io.results import Results
from .figures import ACTUAL, IDEAL, _title

__all__ = ["SLEW_FIGURES", "plan_view", "slewing", "snapshots_3d", "sway_components"]


def slewing(r: Results) -> bool:
    """True for results with the slewing variables."""
    return "slew_angle" in r.ds and "sway_tangential" in r.ds


def trolley_xy(r: Results) -> np.ndarray:
    """(n, 2) trolley point in the plan [m]: radius trolley_x turned by slew_angle."""
    x, th = r.series("trolley_x"), r.series("slew_angle")
    return np.column_stack([x * np.cos(th), x * np.sin(th)])


def plan_view(r: Results) -> Figure | None:
    """Plan (top) view: payload path (simulated, ideal) and the trolley's path, the
    jib drawn at the start and the end, the mast at the origin."""
    if not slewing(r):
        return None
    fig, ax = plt.subplots(figsize=(6.5, 6.0), constrained_layout=True)
    tr = trolley_xy(r)
    if "payload_ideal_x" in r.ds:
        ax.plot(r.series("payload_ideal_x"), r.series("payload_ideal_y"), **IDEAL)  # type: ignore[arg-type]
    ax.plot(r.series("payload_x"), r.series("payload_y"), **ACTUAL)  # type: ignore[arg-type]
    ax.plot(tr[:, 0], tr[:, 1], color="C1", lw=1.2, ls=":", label="trolley")
    R = 1.1 * float(np.max(np.hypot(tr[:, 0], tr[:, 1])))
    for i, alpha in ((0, 0.35), (-1, 0.8)):
        th = float(r.series("slew_angle")[i])
        ax.plot([0, R * np.cos(th)], [0, R * np.sin(th)], color="0.3", lw=2.5, alpha=alpha)
    ax.plot([0], [0], "s", color="0.2", ms=7, label="mast")
    ax.plot(r.series("payload_x")[0], r.series("payload_y")[0], "o", color="C0", ms=5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _title(fig, r, "plan view: payload and trolley paths (jib at start, end)")
    return fig


def sway_components(r: Results) -> Figure | None:
    """Radial and tangential sway [deg] against time, with the slew angle and rate."""
    if not slewing(r):
        return None
    t = r.time
    fig, ax = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True, constrained_layout=True)
    ax[0].plot(t, np.degrees(r.series("sway_radial")), color="C0", lw=1.4, label="radial")
    ax[0].plot(t, np.degrees(r.series("sway_tangential")), color="C3", lw=1.4, label="tangential")
    ax[0].set_ylabel("sway [deg]")
    ax[0].legend()
    ax[1].plot(t, np.degrees(r.series("slew_angle")), color="C2", lw=1.4, label="slew angle")
    ax[1].set_ylabel("slew angle [deg]")
    ax2 = ax[1].twinx()
    ax2.plot(t, 60 / (2 * np.pi) * r.series("slew_rate"), color="C4", lw=1.1, ls="--")
    ax2.set_ylabel("slew rate [rpm]", color="C4")
    ax[1].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    _title(fig, r, "sway components and slewing")
    return fig


def snapshot_indices_3d(r: Results, n: int) -> list[int]:
    """n output indices spread over the run."""
    return sorted({int(i) for i in np.linspace(0, len(r.time) - 1, max(1, n))})


def snapshots_3d(r: Results, n: int = 6, indices: Sequence[int] | None = None) -> Figure | None:
    """3D view of the rope and hook at n instants under the jib turned by the slew
    angle (the jib as a line from the mast axis through the rope's top point)."""
    if not slewing(r) or "rope_position" not in r.ds:
        return None
    idx = list(indices) if indices is not None else snapshot_indices_3d(r, n)
    fig = plt.figure(figsize=(7.5, 6.5), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    cmap = plt.get_cmap("viridis")
    th_all = r.series("slew_angle")
    for k, i in enumerate(idx):
        c = cmap(k / max(1, len(idx) - 1))
        rope = r.rope(i)
        top = rope[0]
        th = float(th_all[i])
        reach = 1.1 * float(np.hypot(top[0], top[1]))
        ax.plot([0, reach * np.cos(th)], [0, reach * np.sin(th)], [top[2], top[2]], color=c, lw=2.5)
        ax.plot(rope[:, 0], rope[:, 1], rope[:, 2], color=c, lw=1.2)
        ax.plot(
            [rope[-1, 0]],
            [rope[-1, 1]],
            [rope[-1, 2]],
            "o",
            color=c,
            ms=4,
            label=f"t = {float(r.time[i]):.1f} s",
        )
    ztop = float(r.rope(idx[0])[0, 2])
    ax.plot([0, 0], [0, 0], [0, ztop], color="0.3", lw=3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=7, loc="upper left")
    _title(fig, r, "3D snapshots: rope and hook under the turning jib")
    return fig


# file stem -> figure function, written after the planar figures for a slewing run
SLEW_FIGURES = {
    "plan_view": plan_view,
    "sway_components": sway_components,
    "snapshots_3d": snapshots_3d,
}
