"""The winch figure of a winch-driven run (``cranedyn plot`` of results with the
winch's columns, ``system.winch_run.WinchOutputs``; docs/winch.md)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from ..io.results import Results
from .figures import _shade_brake, _title

__all__ = ["WINCH_FIGURES", "winch_drive", "winch_run"]


def winch_run(r: Results) -> bool:
    """True for results with the winch's columns."""
    return "winch_drum_speed" in r.ds and "winch_line_tension" in r.ds


def winch_drive(r: Results) -> Figure | None:
    """Drum speed, motor torque, motor power, line tension, brake torque and the
    energy balance residual against time."""
    if not winch_run(r):
        return None
    t = r.time
    fig, ax = plt.subplots(4, 1, figsize=(7.5, 9.0), sharex=True, constrained_layout=True)
    ax[0].plot(t, r.series("winch_drum_speed"), color="C0", lw=1.4, label="drum speed")
    ax[0].set_ylabel("drum speed [rad/s]")
    _shade_brake(ax[0], t, r.series("winch_brake") > 0.5)
    ax[0].legend(fontsize=8)
    ax[1].plot(t, r.series("winch_motor_torque"), color="C1", lw=1.4, label="motor torque")
    ax[1].set_ylabel("motor torque [N m]")
    a1 = ax[1].twinx()
    a1.plot(t, r.series("winch_brake_torque"), color="C5", lw=1.0, ls="--")
    a1.set_ylabel("brake torque [N m]", color="C5")
    ax[2].plot(t, r.series("winch_motor_power") / 1e3, color="C2", lw=1.4)
    ax[2].set_ylabel("motor power [kW]")
    a2 = ax[2].twinx()
    a2.plot(t, r.series("winch_line_tension") / 1e3, color="C3", lw=1.2, ls="--")
    a2.set_ylabel("line tension [kN]", color="C3")
    ax[3].plot(t, r.series("winch_energy_residual"), color="C4", lw=1.2)
    ax[3].set_ylabel("energy residual [J]")
    ax[3].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    _title(fig, r, "winch: drum, motor, brake, line tension, energy balance")
    return fig


# file stem -> figure function, written for a winch run (None otherwise)
WINCH_FIGURES = {"winch_drive": winch_drive}
