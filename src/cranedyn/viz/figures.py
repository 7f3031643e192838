"""Time-series figures of a crane run (Yu & Li 2025, Figs. 7-10 style), Agg backend.

Each function takes a ``Results`` and returns a matplotlib Figure (or None when the
figure does not apply, e.g. structure figures of a rigid-track run).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..io.results import Results

ACTUAL = dict(color="C0", lw=1.6, label="simulated")
IDEAL = dict(color="k", lw=1.2, ls="--", label="ideal")


def _fig(nrows=1, ncols=1, **kw):
    fig, ax = plt.subplots(
        nrows, ncols, figsize=kw.pop("figsize", (7.0, 4.2)), constrained_layout=True, **kw
    )
    return fig, ax


def _title(fig, r: Results, what: str):
    fig.suptitle(f"{r.name}: {what}", fontsize=11)


def _shade_brake(ax, t: np.ndarray, engaged: np.ndarray) -> None:
    """Shade the times [s] where a drive's brake is ``engaged`` over the axes' y range
    (kept as it was), labelled for the legend (the winch's and the trolley's figures)."""
    if engaged.any():
        lo, hi = ax.get_ylim()
        ax.fill_between(t, lo, hi, where=engaged, color="0.85", step="mid", label="brake engaged")
        ax.set_ylim(lo, hi)


def payload_path_xz(r: Results) -> Figure | None:
    """Payload path in the x-z plane, simulated vs ideal."""
    fig, ax = _fig(figsize=(6.5, 5.0))
    ax.plot(r.series("ideal_x"), r.series("ideal_z"), **IDEAL)
    ax.plot(r.series("payload_x"), r.series("payload_z"), **ACTUAL)
    ax.plot(
        r.series("payload_x")[0], r.series("payload_z")[0], "o", color="C0", ms=5, label="start"
    )
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend()
    _title(fig, r, "payload path in the x-z plane")
    return fig


def payload_time(r: Results) -> Figure | None:
    """Payload x(t), z(t) vs ideal, and the path error."""
    t = r.time
    fig, ax = _fig(3, 1, figsize=(7.0, 7.5), sharex=True)
    for a, c in zip(ax[:2], "xz"):
        a.plot(t, r.series(f"ideal_{c}"), **IDEAL)
        a.plot(t, r.series(f"payload_{c}"), **ACTUAL)
        a.set_ylabel(f"payload {c} [m]")
        a.grid(alpha=0.3)
        a.legend()
    ax[2].plot(t, r.series("path_error"), color="C3", lw=1.4)
    ax[2].set_ylabel("path error [m]")
    ax[2].set_xlabel("time [s]")
    ax[2].grid(alpha=0.3)
    _title(fig, r, "payload position vs time")
    return fig


def payload_height(r: Results) -> Figure | None:
    """Fig. 7: payload height vs the ideal height."""
    t = r.time
    fig, ax = _fig()
    ax.plot(t, r.series("ideal_z"), **IDEAL)
    ax.plot(t, r.series("payload_z"), **ACTUAL)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("payload height z [m]")
    ax.grid(alpha=0.3)
    ax.legend()
    _title(fig, r, "payload height (cf. paper Fig. 7)")
    return fig


def rope_length_elements(r: Results) -> Figure | None:
    """Fig. 8: free rope length and number of rope elements."""
    t = r.time
    fig, ax = _fig(2, 1, figsize=(7.0, 5.5), sharex=True)
    ax[0].plot(t, r.series("rope_length"), color="C0", lw=1.6)
    ax[0].set_ylabel("rope length L [m]")
    ax[0].grid(alpha=0.3)
    ax[1].step(t, r.series("rope_elements"), where="post", color="C2", lw=1.6)
    ax[1].set_ylabel("rope elements [-]")
    ax[1].set_xlabel("time [s]")
    ax[1].yaxis.get_major_locator().set_params(integer=True)
    ax[1].grid(alpha=0.3)
    _title(fig, r, "rope length and number of elements (cf. paper Fig. 8)")
    return fig


def _history(r: Results, name: str, factor: float, ylabel: str, color: str, title: str):
    """One recorded series vs time, scaled by ``factor`` (units in ``ylabel``)."""
    fig, ax = _fig()
    ax.plot(r.time, r.series(name) * factor, color=color, lw=1.4)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    _title(fig, r, title)
    return fig


def rope_tension(r: Results) -> Figure | None:
    return _history(
        r, "rope_tension", 1e-3, "rope tension at the trolley [kN]", "C1", "rope tension"
    )


def cab_dx(r: Results) -> Figure | None:
    """Fig. 9: x displacement of the driver's cab."""
    if not r.has_structure:
        return None
    return _history(
        r,
        "cab_dx",
        1e3,
        "cab displacement x [mm]",
        "C4",
        "driver's cab x displacement (cf. paper Fig. 9)",
    )


def jib_tip_dz(r: Results) -> Figure | None:
    """Fig. 10: z displacement of the jib tip."""
    if not r.has_structure:
        return None
    return _history(
        r,
        "jib_tip_dz",
        1e3,
        "jib tip displacement z [mm]",
        "C5",
        "jib tip z displacement (cf. paper Fig. 10)",
    )


def von_mises_history(r: Results) -> Figure | None:
    """Peak von Mises stress over all members vs time, with the allowable stress."""
    if not r.has_structure:
        return None
    vm = r.series("max_von_mises")
    if not np.isfinite(vm).any():
        return None
    fig, ax = _fig()
    ax.plot(r.time, vm / 1e6, color="C3", lw=1.4, label="peak over all members")
    ax.axhline(
        r.allowable / 1e6,
        color="k",
        ls="--",
        lw=1.2,
        label=f"allowable {r.allowable / 1e6:.0f} MPa (345/1.5)",
    )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("von Mises stress [MPa]")
    ax.set_ylim(bottom=0, top=max(np.nanmax(vm), r.allowable) / 1e6 * 1.1)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    _title(fig, r, "peak von Mises stress")
    return fig


def energies(r: Results) -> Figure | None:
    """Energy balance: total mechanical energy and the work of the drives and damping."""
    names = [
        n
        for n in ("energy_total", "energy_kinetic", "work_trolley", "work_hoist", "work_damping")
        if n in r.ds
    ]
    if not names:
        return None
    fig, ax = _fig()
    for n in names:
        v = r.series(n)
        ax.plot(
            r.time,
            (v - (v[0] if n == "energy_total" else 0.0)) / 1e3,
            lw=1.3,
            label=n.replace("_", " ") + (" - initial" if n == "energy_total" else ""),
        )
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [kJ]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _title(fig, r, "energies and work")
    return fig


# file stem -> figure function (time series)
SERIES_FIGURES = {
    "payload_path_xz": payload_path_xz,
    "payload_xz_time": payload_time,
    "payload_height": payload_height,
    "rope_length_elements": rope_length_elements,
    "rope_tension": rope_tension,
    "cab_dx": cab_dx,
    "jib_tip_dz": jib_tip_dz,
    "von_mises_history": von_mises_history,
    "energies": energies,
}
