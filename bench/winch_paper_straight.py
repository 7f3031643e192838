"""paper-straight with the hoist driven by the winch instead of the prescribed rope length.

cranedyn run paper-straight --out /tmp/ps --no-plots
python bench/winch_paper_straight.py /tmp/ps [docs/figures/winch_paper_straight.png]

The winch's speed command is the prescribed law's own rate, omega_cmd = -L'(t) / r
(sampled every 0.05 s, piecewise linear), on an illustrative drive (0.3 m drum, 50:1
gear, 400 N m motor, PI loop with omega_n = 10 rad/s, zeta = 1 on the drum's inertia).
A drive that follows its command closely must give the prescribed run's payload path:
this prints both runs' RMSE against the ideal path (the same error measure as
summary.json's rmse_m, recomputed here from the two runs' hook positions) and the
largest distance between the two hooks.
"""

from __future__ import annotations

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run


def main(prescribed: str, out: str | None) -> None:
    setup = build(builtin_scenario("paper-straight"))
    parts = setup.parts
    r = 0.3
    t_end = float(setup.scenario.scenario.t_end)
    ts = np.arange(0.0, t_end + 1e-9, 0.05)
    cmd = SpeedCommand(tuple(ts), tuple(-parts.rope_length(t)[1] / r for t in ts))
    J = 100.0 + 50.0**2 * 0.5
    wn = 10.0
    w = WinchDrive(
        drum_radius=r,
        drum_inertia=100.0,
        motor_inertia=0.5,
        gear_ratio=50.0,
        rated_torque=400.0,
        base_speed=157.0,
        kp=2.0 * wn * J,
        ki=wn * wn * J,
        brake_torque=0.0,
        command=cmd,
    )
    model = WinchRope.on_crane(parts, setup.mesh, w)
    t0 = time.perf_counter()
    rec = run(model, t_end, float(setup.scenario.solver.dt), setup.scheme, setup.options)
    wall = time.perf_counter() - t0
    ds = xr.open_dataset(f"{prescribed}/results.nc")
    t = ds["time"].values
    px, pz = ds["payload_x"].values, ds["payload_z"].values
    hx = np.interp(t, rec.t, rec.hook_x)
    hz = np.interp(t, rec.t, rec.hook_z)
    print(
        f"winch run: {rec.stats.steps} steps in {wall:.1f} s, {rec.remeshes} remeshes, "
        f"{rec.stats.newton_iterations / rec.stats.steps:.2f} Newton iterations per step"
    )
    print(
        f"rmse_m prescribed (its results.nc) {np.sqrt(np.mean(ds['path_error'].values ** 2)):.10f}"
    )
    print(f"rmse_m winch {path_rmse(setup, rec):.10f}")
    print(f"max |hook_winch - hook_prescribed| {np.max(np.hypot(hx - px, hz - pz)):.4g} m")
    L_pre = np.array([parts.rope_length(x)[0] for x in rec.t])
    print(f"max |L_winch - L_prescribed| {np.max(np.abs(rec.rope_length - L_pre)):.4g} m")
    print(
        f"peak motor torque {np.max(np.abs(rec.motor_torque)):.1f} N m, "
        f"peak motor power {np.max(np.abs(rec.motor_power)) / 1e3:.1f} kW"
    )
    if out:
        fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
        ax[0].plot(rec.t, rec.rope_length - L_pre)
        ax[0].set_ylabel("L_winch - L_prescribed [m]")
        ax[1].plot(t, np.hypot(hx - px, hz - pz))
        ax[1].set_ylabel("|hook_winch - hook_prescribed| [m]")
        ax[2].plot(rec.t, rec.motor_power / 1e3)
        ax[2].set_ylabel("motor power [kW]")
        ax[2].set_xlabel("time [s]")
        fig.suptitle("paper-straight: winch-driven hoist against the prescribed length")
        fig.tight_layout()
        fig.savefig(out, dpi=110)


def path_rmse(setup, rec) -> float:
    """summary.json's rmse_m of a winch run: RMS over the outputs of |hook - ideal| [m]
    (io/results.py: the ideal point (x_i, 0, z_i) of setup.path(t); the run is planar)."""
    ideal = np.array([setup.path(t)[0] for t in rec.t])
    return float(
        np.sqrt(np.mean((rec.hook_x - ideal[:, 0]) ** 2 + (rec.hook_z - ideal[:, 1]) ** 2))
    )


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else None)
