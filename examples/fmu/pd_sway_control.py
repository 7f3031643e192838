"""Damp the payload sway of paper-straight with a PD controller coupled to the crane FMU.

The crane runs as an FMU in fmpy (``cranedyn fmu export``); this script is the
co-simulation master. Every communication step (0.1 s) it reads the FMU's outputs
(trolley position and speed, rope length, sway angle and rate), asks a controller for
trolley and hoist accelerations and sets them as the FMU's inputs
(``trolley_accel_mode`` / ``hoist_accel_mode`` on). Two controllers, both cranedyn's
own (``cranedyn.control.controllers``), so the FMU run can be checked against the
native one:

* ``OpenLoop``: the scenario's trolley and hoist laws as acceleration commands (the
  motion of ``cranedyn run paper-straight``): it leaves the payload swinging;
* ``PDSwayDamping``: the same reference with PD feedback on the sway angle and the
  trolley's tracking error (poles placed for sway damping ratio 0.5).

The FMU requires each input within its drive's limits (|accel| <= a_max): the master
saturates the command, as the drive itself would (``SpeedDrive`` clips to a_max), so
the native ClosedLoop run with the same controller must give the same numbers; the
script prints both.

    PYTHONPATH=src python examples/fmu/pd_sway_control.py             # flexible T8063
    PYTHONPATH=src python examples/fmu/pd_sway_control.py --model rigid --plot sway.png
"""

from __future__ import annotations

import argparse
import math
import pathlib
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from cranedyn.control.controllers import OpenLoop, PDSwayDamping
from cranedyn.control.loop import ClosedLoop
from cranedyn.control.metrics import residual_window_start
from cranedyn.control.sensors import Measurements
from cranedyn.fmu import export_fmu

PERIOD = 0.1  # [s] the communication step = the control period
MEASURED = ("trolley_position", "trolley_speed", "rope_length", "sway_angle", "sway_rate")


def cosimulate(fmu_path: pathlib.Path, controller, loop: ClosedLoop, t_end: float) -> dict:
    """Run the FMU with ``controller`` in the loop; the time series by output name."""
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(fmu_path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="crane",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setBoolean([vr["trolley_accel_mode"], vr["hoist_accel_mode"]], [True, True])
    fmu.exitInitializationMode()
    a_max = {
        d: fmu.getReal([vr[f"{d}_a_max"]])[0] for d in ("trolley", "hoist")
    }  # [m/s^2] the FMU's drive limits
    controller.reset(loop.info)
    names = (*MEASURED, "payload_x", "payload_z")
    rows, t = [], 0.0
    n = round(t_end / PERIOD)
    for k in range(n + 1):
        out = dict(zip(names, fmu.getReal([vr[m] for m in names])))
        rows.append((t, *out.values()))
        if k == n:
            break
        cmd = controller(t, Measurements({m: out[m] for m in MEASURED}))
        for d in ("trolley", "hoist"):
            u = float(np.clip(cmd[f"{d}_accel"], -a_max[d], a_max[d]))
            fmu.setReal([vr[f"{d}_accel_cmd"]], [u])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=PERIOD)
        t = (k + 1) * PERIOD
    fmu.terminate()
    fmu.freeInstance()
    data = np.array(rows)
    return {"t": data[:, 0], **{m: data[:, i + 1] for i, m in enumerate(names)}}


def residual_sway_deg(s: dict, motion_end: float) -> tuple[float, float]:
    """(max |sway| [deg] after the drives stopped, the instant that window starts [s])."""
    t_res = residual_window_start(
        s["t"], s["trolley_speed"], np.gradient(s["rope_length"], s["t"]), motion_end
    )
    after = s["t"] >= t_res
    th = np.degrees(np.abs(s["sway_angle"][after]))
    return (float(th.max()) if after.any() else math.nan), t_res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", choices=("flexible", "rigid"), default="flexible")
    ap.add_argument("--t-end", type=float, default=70.0, help="simulated time [s] (default 70)")
    ap.add_argument("--plot", help="write the sway over time to this PNG")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        fmu_path = export_fmu("paper-straight", pathlib.Path(tmp) / "crane.fmu", args.model)
        loop = ClosedLoop.from_scenario("paper-straight", PERIOD, args.model, t_end=args.t_end)
        results = {}
        for name, ctrl in (("open-loop", OpenLoop()), ("pd", PDSwayDamping())):
            s = cosimulate(fmu_path, ctrl, loop, args.t_end)
            native = loop.run(type(ctrl)())
            dx = float(np.max(np.abs(native["payload_x"] - s["payload_x"])))
            res, t_res = residual_sway_deg(s, loop.info.motion_end)
            results[name] = (s, res, t_res, dx, native.summary["residual_sway_deg"])

    print(f"paper-straight, {args.model} crane FMU in fmpy, communication step {PERIOD} s")
    print(
        f"{'controller':<11} {'peak sway':>10} {'residual sway':>14} {'from t':>8} "
        f"{'native residual':>16} {'|FMU - native| payload x':>25}"
    )
    for name, (s, res, t_res, dx, nat) in results.items():
        peak = float(np.degrees(np.abs(s["sway_angle"]).max()))
        print(
            f"{name:<11} {peak:>8.3f} deg {res:>10.4f} deg {t_res:>6.1f} s {nat:>12.4f} deg "
            f"{dx:>20.2e} m"
        )
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 3.5))
        for name, (s, *_rest) in results.items():
            ax.plot(s["t"], np.degrees(s["sway_angle"]), label=name)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("sway angle [deg]")
        ax.set_title(f"paper-straight, {args.model} crane FMU: open loop vs PD sway damping")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"figure: {args.plot}")


if __name__ == "__main__":
    main()
