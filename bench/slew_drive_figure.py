"""Figure of docs/scenarios.md ("The slewing drive"): slew-90 on the flexible T8063 with
its kinematic jerk-limited slew law and with the scenario's slewing drive
([motion.slew] type = "drive"): the same speed command (0.8 rpm from t = 1 s, 0 from
t = 19.75 s) through the jerk-limited drive and through a lagged one (tau = 2 s).

PYTHONPATH=src .venv/bin/python bench/slew_drive_figure.py /tmp/slew_drive docs/figures/slew_drive.png
(three 50 s runs; --rigid: on the rigid crane, seconds each)
"""

from __future__ import annotations

import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from cranedyn.cli import main as cli
from cranedyn.scenario import builtin_toml

W = 0.8 * 2 * math.pi / 60  # [rad/s] 0.8 rpm
# the built-in's 90 degrees at 0.8 rpm: the command held for (pi/2)/W = 18.75 s
T_OFF = 1.0 + (math.pi / 2) / W
DRIVES = {
    "kinematic jerk_limited (built-in)": None,
    "drive, j_max = 0.004 rad/s^3": "j_max = 0.004",
    "drive, tau = 2 s": "tau = 2.0",
}


def _scenario(extra: str | None, rigid: bool) -> str:
    txt = builtin_toml("slew-90")
    if rigid:
        txt = txt.replace('model = "T8063" ', 'model = "rigid" ')
    if extra is None:
        return txt
    i = txt.index("[motion.slew]")
    j = txt.index("\n[", i + 5)
    drive = (
        '[motion.slew]\ntype = "drive"\nv_max = 0.08377580409572781\na_max = 0.008\n'
        f"{extra}\nt = [1.0, {T_OFF!r}]\nspeed = [0.08377580409572781, 0.0]\n"
    )
    return txt[:i] + drive + txt[j + 1 :]


def main(work: str, out: str, rigid: bool = False) -> None:
    root = pathlib.Path(work)
    root.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(4, 1, figsize=(8, 11), sharex=True)
    for k, (label, extra) in enumerate(DRIVES.items()):
        f = root / f"case{k}.toml"
        f.write_text(_scenario(extra, rigid))
        rc = cli(["run", str(f), "--out", str(root / f"case{k}"), "--quiet", "--no-plots"])
        if rc != 0:
            raise SystemExit(f"{label}: cranedyn run exited {rc}")
        d = xr.open_dataset(root / f"case{k}" / "results.nc")
        t = d["time"].values
        ax[0].plot(t, d["slew_rate"] * 60 / (2 * math.pi), label=label)
        ax[1].plot(t, d["slew_torque"] / 1e6)
        ax[2].plot(t, d["slew_power"] / 1e3)
        ax[3].plot(t, np.degrees(d["sway_tangential"]))
    ax[0].set_ylabel("slew speed [rpm]")
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel("slew torque [MN m]")
    ax[2].set_ylabel("slew power [kW]")
    ax[3].set_ylabel("tangential sway [deg]")
    ax[3].set_xlabel("t [s]")
    crane = "rigid crane" if rigid else "flexible T8063"
    fig.suptitle(f"slew-90 ({crane}): kinematic slew law and the slewing drive")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--rigid"]
    main(args[0], args[1], rigid="--rigid" in sys.argv)
