"""Run a [payload] scenario (rigid hook block / payload on slings) and write its time
series (payload.csv) and a figure (payload.png) into --out (docs/payload.md).

    PYTHONPATH=src python examples/payload/run_payload.py examples/payload/beam-lift.toml --out /tmp/beam

The standard way is `cranedyn run examples/payload/beam-lift.toml --out DIR` (results.nc,
summary.json, figures, as every run); this script is the same equations and steps
through ``system.payload.run_payload`` in a few lines, for a quick look.
"""

from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

from cranedyn.scenario.build import build
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.load import load_any_scenario
from cranedyn.scenario.payload import run_payload_setup


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", help="a scenario TOML with a [payload] table")
    ap.add_argument("--out", default="payload-run", help="output folder")
    ap.add_argument("--t-end", type=float, default=None, help="stop time [s] (default: t_end)")
    args = ap.parse_args(argv)
    try:
        scenario = load_any_scenario(args.scenario)
    except ScenarioError as err:
        print(f"run_payload: error: {err}", file=sys.stderr)
        return 2
    if scenario.payload is None:
        print("run_payload: error: the scenario has no [payload] table", file=sys.stderr)
        return 2
    run = run_payload_setup(build(scenario), args.t_end)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    k = run.sling_tension.shape[1]
    cols = (
        ["t_s", "hook_x_m", "hook_y_m", "hook_z_m", "payload_x_m", "payload_y_m", "payload_z_m"]
        + ["payload_yaw_rad", "payload_pitch_rad", "payload_roll_rad"]
        + ["hook_yaw_rad", "hook_pitch_rad", "hook_roll_rad"]
        + [f"sling_{i + 1}_tension_N" for i in range(k)]
        + ["rope_tension_N", "energy_J"]
    )
    data = np.column_stack(
        [run.t, run.hook, run.payload, run.payload_angles, run.hook_angles]
        + [run.sling_tension, run.rope_tension, run.energy]
    )
    np.savetxt(out / "payload.csv", data, delimiter=",", header=",".join(cols), comments="")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(run.t, run.hook[:, 0], label="hook x")
    ax[0].plot(run.t, run.payload[:, 0], label="payload x")
    ax[0].set_ylabel("x [m]")
    ax[0].legend()
    ax[1].plot(run.t, np.degrees(run.payload_angles[:, 0]), label="payload yaw")
    ax[1].plot(run.t, np.degrees(run.hook_angles[:, 0]), label="hook block yaw")
    ax[1].plot(run.t, np.degrees(run.payload_angles[:, 1]), label="payload pitch")
    ax[1].set_ylabel("angle [deg]")
    ax[1].legend()
    for i in range(k):
        ax[2].plot(run.t, run.sling_tension[:, i] / 1e3, label=f"sling {i + 1}")
    ax[2].set_ylabel("tension [kN]")
    ax[2].set_xlabel("t [s]")
    ax[2].legend()
    fig.suptitle(f"{scenario.scenario.name}: hook block and payload")
    fig.tight_layout()
    fig.savefig(out / "payload.png", dpi=110)
    print(f"wrote {out / 'payload.csv'} and {out / 'payload.png'} ({len(run.t)} outputs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
