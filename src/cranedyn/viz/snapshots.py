"""Pictures of the crane in the x-z plane (Yu & Li 2025, Figs. 11-13 style), Agg backend.

The structure is drawn as its beam elements projected on the x-z plane, displaced by
``scale`` times the computed displacements (stated in every title); the rope is drawn
true-scale (its top is at the trolley's true, unscaled position). For a rigid-track
run only the track line and the rope are drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..io.results import Results

DISP_CMAP = "viridis"
STRESS_CMAP = "turbo"


def _nice_floor(x: float) -> float:
    """The largest of 1, 2, 5 x 10^k not above x."""
    if not (x > 0 and math.isfinite(x)):
        return 1.0
    k = math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * 10**k <= x:
            return float(m * 10**k)
    return float(10**k)


def auto_scale(r: Results, indices: Sequence[int]) -> float:
    """Displacement scale so the largest displacement shows as about 10 % of the
    structure's size (1, 2, 5 x 10^k; at least 1)."""
    if r.structure is None:
        return 1.0
    X = r.structure.model.nodes
    size = float(np.ptp(X[:, 0]) + np.ptp(X[:, 2])) / 2
    umax = max(float(np.linalg.norm(r.node_displacements(i), axis=1).max()) for i in indices)
    if umax <= 0:
        return 1.0
    return max(1.0, _nice_floor(0.1 * size / umax))


def snapshot_indices(r: Results, n: int = 6) -> list[int]:
    nt = len(r.time)
    return sorted({round(k) for k in np.linspace(0, nt - 1, min(n, nt))})


def peak_tip_index(r: Results) -> int:
    """Output index of the jib tip's peak |dz|."""
    return int(np.nanargmax(np.abs(r.series("jib_tip_dz"))))


def _segments(r: Results, i: int, scale: float) -> np.ndarray:
    st = r.flexible
    P = st.model.nodes + scale * r.node_displacements(i)
    e = st.model.elements
    return np.stack([P[e[:, 0]][:, [0, 2]], P[e[:, 1]][:, [0, 2]]], axis=1)


def _limits(r: Results, ax):
    if r.structure is not None:
        X = r.structure.model.nodes
        x0, x1, z1 = X[:, 0].min(), X[:, 0].max(), X[:, 2].max()
    else:
        tx, tz = r.track_line()
        x0, x1, z1 = tx[0], tx[1], tz[0]
    rp = np.asarray(r.ds["rope_position"].values, float)
    x0 = min(x0, np.nanmin(rp[..., 0]))
    x1 = max(x1, np.nanmax(rp[..., 0]))
    z0 = min(0.0, np.nanmin(rp[..., 2]))
    pad = 0.05 * (x1 - x0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(z0 - pad, z1 + 2 * pad)
    ax.set_aspect("equal")


def draw_rope(ax: Axes, rope: np.ndarray) -> tuple[Line2D, Line2D, Line2D]:
    """Draw the rope (n, 3) [m] in the x-z plane: the rope line, the hook marker at its
    end, the trolley marker at its top. Returns those three Line2D artists (line, hook,
    trolley) so an animation can move exactly them."""
    (line,) = ax.plot(rope[:, 0], rope[:, 2], color="k", lw=1.2)
    (hook,) = ax.plot(rope[-1, 0], rope[-1, 2], "s", color="k", ms=4)
    (trolley,) = ax.plot(rope[0, 0], rope[0, 2], "v", color="C1", ms=5)
    return line, hook, trolley


def set_rope(artists: tuple[Line2D, Line2D, Line2D], rope: np.ndarray) -> None:
    """Move the artists of ``draw_rope`` to the rope (n, 3) [m]."""
    line, hook, trolley = artists
    line.set_data(rope[:, 0], rope[:, 2])
    hook.set_data(rope[[-1], 0], rope[[-1], 2])
    trolley.set_data(rope[[0], 0], rope[[0], 2])


def draw_crane(
    ax: Axes,
    r: Results,
    i: int,
    scale: float,
    norm: Normalize | None = None,
    cmap: str = DISP_CMAP,
    values: np.ndarray | None = None,
    lw: float = 0.9,
    trace: bool = True,
    rope: bool = True,
) -> LineCollection | None:
    """Draw output i in the x-z plane; returns the structure's LineCollection (or None).

    values: per-element colour values (default |u| mean of the element's end nodes [m]).
    rope: also draw the rope, hook and trolley (``draw_rope``); an animation passes False
    and draws them itself so that it holds their artists."""
    lc = None
    if r.structure is not None:
        seg = _segments(r, i, scale)
        if values is None:
            un = np.linalg.norm(r.node_displacements(i), axis=1)
            e = r.flexible.model.elements
            values = 0.5 * (un[e[:, 0]] + un[e[:, 1]])
        order = np.argsort(values)  # largest drawn on top
        lc = LineCollection(list(seg[order]), cmap=cmap, norm=norm, linewidths=lw)
        lc.set_array(np.asarray(values)[order])
        ax.add_collection(lc)
    else:
        tx, tz = r.track_line()
        ax.plot(tx, tz, color="0.3", lw=2.5, solid_capstyle="butt", label="rigid track")
    if trace:
        ax.plot(r.series("ideal_x"), r.series("ideal_z"), color="0.5", ls="--", lw=0.8)
        ax.plot(r.series("payload_x")[: i + 1], r.series("payload_z")[: i + 1], color="C3", lw=0.8)
    if rope:
        draw_rope(ax, r.rope(i))
    _limits(r, ax)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    return lc


def legend_handles() -> list[Line2D]:
    return [
        Line2D([], [], color="k", lw=1.2, label="rope (true scale)"),
        Line2D([], [], color="k", marker="s", ls="", ms=4, label="hook"),
        Line2D([], [], color="C1", marker="v", ls="", ms=5, label="trolley"),
        Line2D([], [], color="C3", lw=0.8, label="payload path so far"),
        Line2D([], [], color="0.5", ls="--", lw=0.8, label="ideal path"),
    ]


def snapshot_sheet(
    r: Results, n: int = 6, scale: float | None = None
) -> tuple[Figure, float | None]:
    """Figs. 11-12: the deformed crane and rope at n times, coloured by |displacement|."""
    idx = snapshot_indices(r, n)
    if r.structure is not None and scale is None:
        scale = auto_scale(r, idx)
    scale = 1.0 if scale is None else scale
    ncol = min(3, len(idx))
    nrow = math.ceil(len(idx) / ncol)
    fig, axs = plt.subplots(
        nrow, ncol, figsize=(4.8 * ncol, 3.9 * nrow), constrained_layout=True, squeeze=False
    )
    norm = None
    if r.structure is not None:
        umax = max(float(np.linalg.norm(r.node_displacements(i), axis=1).max()) for i in idx)
        norm = Normalize(0.0, umax if umax > 0 else 1.0)
    lc = None
    for ax, i in zip(axs.flat, idx):
        lc = draw_crane(ax, r, i, scale, norm) or lc
        ax.set_title(f"t = {r.time[i]:.2f} s", fontsize=10)
        ax.grid(alpha=0.2)
    for ax in list(axs.flat)[len(idx) :]:
        ax.set_visible(False)
    axs.flat[0].legend(handles=legend_handles(), loc="lower right", fontsize=7, framealpha=0.8)
    if lc is not None:
        cb = fig.colorbar(lc, ax=axs, shrink=0.8)
        cb.set_label(f"structure displacement |u| [m]\nfrom {r.reference_state}")
        what = f"structure displacements x {scale:g} (rope true scale)"
    else:
        what = "rigid track (no structure model); rope true scale"
    fig.suptitle(f"{r.name}: crane and rope in the x-z plane, {what}", fontsize=11)
    return fig, scale


def von_mises_field(r: Results, scale: float | None = None) -> tuple[Figure | None, float | None]:
    """Fig. 13: von Mises stress of every member at the jib tip's peak |dz| (None if rigid)."""
    if r.structure is None:
        return None, None
    i = peak_tip_index(r)
    if scale is None:
        scale = auto_scale(r, [i])
    vm = r.von_mises(i) / 1e6
    fig, ax = plt.subplots(figsize=(10.0, 6.5), constrained_layout=True)
    norm = Normalize(0.0, max(float(np.nanmax(vm)), 1e-9))
    lc = draw_crane(ax, r, i, scale, norm, cmap=STRESS_CMAP, values=vm, lw=1.3, trace=False)
    assert lc is not None  # a flexible run (checked above)
    cb = fig.colorbar(lc, ax=ax, shrink=0.85)
    cb.set_label("von Mises stress [MPa]")
    k = int(np.nanargmax(vm))
    seg = _segments(r, i, scale)[k]
    mid = seg.mean(axis=0)
    ax.plot(*mid, "o", mfc="none", mec="r", ms=12, mew=1.5)
    groups = r.structure.model.element_group
    where = f"element {k}" + (f", {groups[k]}" if groups else "")
    ax.annotate(
        f"peak {vm[k]:.1f} MPa\n({where})",
        mid,
        xytext=(10, 12),
        textcoords="offset points",
        fontsize=9,
        color="r",
    )
    ax.grid(alpha=0.2)
    ax.set_title(
        f"{r.name}: von Mises stress at t = {r.time[i]:.2f} s (jib tip peak dz = "
        f"{r.series('jib_tip_dz')[i] * 1e3:.0f} mm); allowable {r.allowable / 1e6:.0f} MPa; "
        f"displacements x {scale:g}",
        fontsize=10,
    )
    return fig, i
