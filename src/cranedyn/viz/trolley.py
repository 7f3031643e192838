"""The trolley drive figure of a run with a driven trolley (``cranedyn plot`` of results
with the drive's columns, ``system.trolley_run.TrolleyOutputs``; docs/trolley.md)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from ..io.results import Results
from .figures import _shade_brake, _title

__all__ = ["TROLLEY_FIGURES", "trolley_drive", "trolley_rope", "trolley_run"]


def trolley_run(r: Results) -> bool:
    """True for results with the driven trolley's columns."""
    return "trolley_drive_speed" in r.ds and "trolley_drive_force" in r.ds


def trolley_drive(r: Results) -> Figure | None:
    """Trolley position and speed, motor torque and power, the drive's force against
    the rope's pull along the track and the rolling resistance, and the energy balance
    residual against time."""
    if not trolley_run(r):
        return None
    t = r.time
    fig, ax = plt.subplots(4, 1, figsize=(7.5, 9.0), sharex=True, constrained_layout=True)
    ax[0].plot(t, r.series("trolley_drive_speed"), color="C0", lw=1.4, label="speed")
    ax[0].set_ylabel("trolley speed [m/s]")
    _shade_brake(ax[0], t, r.series("trolley_brake") > 0.5)
    ax[0].legend(fontsize=8, loc="upper left")
    a0 = ax[0].twinx()
    a0.plot(t, r.series("trolley_drive_position"), color="C7", lw=1.0, ls="--")
    a0.set_ylabel("position s_T [m]", color="C7")
    ax[1].plot(t, r.series("trolley_motor_torque"), color="C1", lw=1.4)
    ax[1].set_ylabel("motor torque [N m]")
    a1 = ax[1].twinx()
    a1.plot(t, r.series("trolley_motor_power") / 1e3, color="C2", lw=1.0, ls="--")
    a1.set_ylabel("motor power [kW]", color="C2")
    ax[2].plot(t, r.series("trolley_drive_force") / 1e3, color="C3", lw=1.4, label="drive")
    ax[2].plot(t, r.series("trolley_rope_force") / 1e3, color="C4", lw=1.2, label="rope's pull")
    ax[2].plot(t, -r.series("trolley_rolling_force") / 1e3, color="C5", lw=1.0, label="rolling")
    ax[2].set_ylabel("force along the track [kN]")
    ax[2].legend(fontsize=8)
    ax[3].plot(t, r.series("trolley_energy_residual"), color="C6", lw=1.2)
    ax[3].set_ylabel("energy residual [J]")
    ax[3].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    _title(fig, r, "trolley drive: speed, motor, forces along the track, energy balance")
    return fig


def trolley_rope(r: Results) -> Figure | None:
    """The trolley rope's runs (transmission "rope", docs/trolley.md §9): the two runs'
    tensions against time (zero: slack) and the drum's speed against the trolley's
    (s_T' / r would be a rigid rope). None for results without the rope's columns."""
    if "trolley_rope_tension_in" not in r.ds:
        return None
    t = r.time
    fig, ax = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True, constrained_layout=True)
    ax[0].plot(t, r.series("trolley_rope_tension_in") / 1e3, color="C0", lw=1.2,
               label="in run (drum - trolley)")  # fmt: skip
    ax[0].plot(t, r.series("trolley_rope_tension_out") / 1e3, color="C3", lw=1.2,
               label="out run (drum - head sheave - trolley)")  # fmt: skip
    ax[0].axhline(0.0, color="0.3", lw=0.8)
    ax[0].set_ylabel("run tension [kN]")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, r.series("trolley_drum_speed"), color="C1", lw=1.4, label="drum speed")
    ax[1].set_ylabel("drum speed [rad/s]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend(fontsize=8, loc="upper left")
    a1 = ax[1].twinx()
    a1.plot(t, r.series("trolley_drive_speed"), color="C7", lw=1.0, ls="--")
    a1.set_ylabel("trolley speed [m/s]", color="C7")
    for a in ax:
        a.grid(alpha=0.3)
    _title(fig, r, "trolley rope: the runs' tensions and the drum speed")
    return fig


# file stem -> figure function, written for a driven-trolley run (None otherwise)
TROLLEY_FIGURES = {"trolley_drive": trolley_drive, "trolley_rope": trolley_rope}
