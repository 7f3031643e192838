"""Figure of docs/wind.md: paper-straight with and without its 15 m/s turbulent wind.

cranedyn run paper-straight --out /tmp/ps --no-plots
cranedyn run paper-straight-wind --out /tmp/psw --no-plots
python bench/wind_figure.py /tmp/ps /tmp/psw docs/figures/wind_paper_straight.png
"""

from __future__ import annotations

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr


def main(still: str, windy: str, out: str) -> None:
    a = xr.open_dataset(f"{still}/results.nc")
    w = xr.open_dataset(f"{windy}/results.nc")
    t = w["time"].values
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for name, label in (("wind_jib", "at the jib (rope top)"), ("wind_hook", "at the hook")):
        ax[0].plot(t, np.hypot(w[f"{name}_vx"], w[f"{name}_vy"]), label=label)
    ax[0].set_ylabel("horizontal wind speed [m/s]")
    ax[0].legend()
    ax[1].plot(t, w["drag_hook_y"], label="hook (C_dA = 2 m^2)")
    ax[1].plot(t, w["drag_rope_y"], label="rope (resultant)")
    ax[1].set_ylabel("drag across the jib, y [N]")
    ax[1].legend()

    def sway(d: xr.Dataset) -> np.ndarray:
        # the rope's angle across the jib, from its top point (the trolley, which moves
        # with the jib's lateral deflection under the structure's wind load) to the hook
        top = d["rope_position"].values[:, 0, 1]
        return np.rad2deg(np.arcsin((d["payload_y"].values - top) / d["rope_length"].values))

    ax[2].plot(a["time"], sway(a), label="still air")
    ax[2].plot(t, sway(w), label="15 m/s, 15 % turbulence")
    ax[2].plot(t, w["payload_y"], label="payload y [m] (jib deflection + sway)")
    ax[2].set_ylabel("sway across the jib [deg]; y [m]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend()
    fig.suptitle("paper-straight in a turbulent cross wind (paper-straight-wind, seed 3)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:4])
