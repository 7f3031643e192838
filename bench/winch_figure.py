"""Figure of docs/hoisting.md ("The winch"): a hoist cycle of the T8063's rope and hook on
the winch drive (system/winch.py, system/winch_rope.py), with the energy balance.

python bench/winch_figure.py docs/figures/winch_cycle.png

The rope and hook are the T8063's (r = 10 mm, E = 50 GPa: EA = 15.7 MN, rhoA = 2.47 kg/m;
3103 kg hook), one fall of 40 m from a fixed sheave. The winch data are illustrative
(a 38 kW motor, 240 N m up to 1500 rpm, through a 50:1 gear onto a 0.3 m drum), not the
maker's. The command hoists at 4 rad/s (1.2 m/s, above the base speed 3.14 rad/s: the
constant-power range, where the curve leaves just enough torque for the hook), stops
with the brake, lowers at 3 rad/s and stops again. The drum lags the command while the
motor is clipped and then overruns it: the integral winds up (no anti-windup, stated in
system/winch.py); the brake then catches a moving drum, which the rope feels.
"""

from __future__ import annotations

import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.rope import RemeshRule, RopeMesh
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run


def main(out: str) -> None:
    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    rule = RemeshRule(Ls=2.0)
    cmd = SpeedCommand(
        (0.5, 1.5, 6.0, 7.0, 8.0, 9.0, 12.0, 13.0, 15.0),
        (0.0, 4.0, 4.0, 0.0, 0.0, -3.0, -3.0, 0.0, 0.0),
    )
    w = WinchDrive(
        drum_radius=0.3,
        drum_inertia=100.0,
        motor_inertia=0.5,
        gear_ratio=50.0,
        rated_torque=240.0,
        base_speed=157.0,
        kp=2e4,
        ki=6e4,
        brake_torque=2.5e4,
        brake_slip_speed=0.01,
        command=cmd,
    )
    model = WinchRope(RopeMesh.initial(40.0, rule), sec, w, hook_mass=3103.0, rule=rule)
    t0 = time.perf_counter()
    dt = 1e-2  # the hook's bounce on 40 m: 11 rad/s, omega h = 0.11
    rec = run(model, 15.0, dt, generalized_alpha(0.9))
    wall = time.perf_counter() - t0
    t = rec.t

    def trap(y: np.ndarray) -> float:
        return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))

    W_m, W_b, X = trap(rec.motor_power), trap(rec.brake_torque * rec.omega), trap(rec.hoist_flux)
    dE = rec.energy[-1] - rec.energy[0]
    print(
        f"{rec.stats.steps} steps of {dt} s in {wall:.1f} s, {rec.remeshes} remeshes; "
        f"energy change {dE:.1f} J, motor work {W_m:.1f} J, brake loss {W_b:.1f} J, "
        f"convected {X:.1f} J; the rest {dE - (W_m - W_b + X):.1f} J (generalized-alpha "
        "rho_inf = 0.9 dissipates)"
    )
    lim = np.array([w.torque_limit(om)[0] / w.gear_ratio for om in rec.omega])
    fig, ax = plt.subplots(5, 1, figsize=(8, 12), sharex=True)
    ax[0].plot(t, [cmd(x)[0] for x in t], "k--", label="command")
    ax[0].plot(t, rec.omega, label="drum")
    ax[0].set_ylabel("drum speed [rad/s]")
    ax[0].legend()
    ax[1].plot(t, rec.motor_torque, label="motor")
    ax[1].plot(t, lim, "r:", label="torque-speed curve")
    ax[1].plot(t, -lim, "r:")
    ax[1].set_ylabel("motor torque [N m]")
    ax[1].legend()
    ax[2].plot(t, rec.motor_power / 1e3)
    ax[2].set_ylabel("motor power [kW]")
    ax[3].plot(t, rec.tension / 1e3)
    ax[3].set_ylabel("line tension [kN]")
    ax[4].plot(t, rec.rope_length, label="free rope length [m]")
    ax4 = ax[4].twinx()
    ax4.fill_between(t, 0, rec.brake.astype(float), color="0.85", step="post")
    ax4.set_ylabel("brake engaged")
    ax4.set_ylim(0, 4)
    ax[4].set_ylabel("rope length [m]")
    ax[4].set_xlabel("time [s]")
    fig.suptitle("winch drive on the T8063 rope and hook (one fall, 40 m)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "bench/results/winch_cycle.png")
