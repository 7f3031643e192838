"""Where the CPU time of a built-in run goes outside the Newton step: process-CPU-time
timers (``time.process_time``: steadier than wall time on a shared machine) around the
energy check, the work meter, the remesher, the recorder and its parts, each
observable, the limit checker, and the writing after the time loop (summary, CSV,
results.nc), in ms per time step. Inclusive: a ">" row is part of the row above it
with one ">" less; the rows marked "(all)" count every call, whoever makes it.

Run: .venv/bin/python bench/record_breakdown.py [--scenario pick-and-place]
(``PYTHONPATH=<other tree>/src`` times another version: functions it lacks are skipped;
the timers add a few % to what they time.)
"""

from __future__ import annotations

import argparse
import tempfile
import time

import _common
import cranedyn.integrate.dynamics as dyn
import cranedyn.io.results as results
import cranedyn.runner as runner
import cranedyn.system.crane as crane
import cranedyn.system.limits as limits
import cranedyn.system.observables as obs
import cranedyn.system.simulation as sim
import cranedyn.system.slewing as slewing
from cranedyn.scenario import builtin_scenario

# (owner, attribute, label), outermost first
TIMED = [
    (dyn, "_structured_step", "step (Newton step incl. operator set-up; not this script's)"),
    (crane.CraneWorkspace, "energy_account", "energy check (energy_account, computed)"),
    (crane.CraneWorkspace, "_energies", "> energies"),
    (crane.CraneWorkspace, "drive_power", "> drive power"),
    (crane.CraneWorkspace, "slew_torque", "slew torque (all)"),
    (slewing.SlewTerms, "angular_momentum_rate", "> SlewTerms.angular_momentum_rate (all)"),
    (slewing.SlewTerms, "kinetic_extra", "SlewTerms.kinetic_extra (all)"),
    (sim.WorkMeter, "__call__", "work meter"),
    (sim.Remesher, "__call__", "remesher (incl. the remeshes)"),
    (limits.LimitChecker, "check", "limit checker"),
    (results.Recorder, "__call__", "recorder (per output)"),
    (results.Recorder, "flush", "> flush (stresses of the block, append)"),
    (results.Recorder, "_resolve_stresses", ">> member stresses of the block"),
    (results._Store, "append", ">> append to results.nc.part"),
]
TIMED += [
    (getattr(obs, c), "__call__", f"> observable {c}")
    for c in ("StructurePoint", "RopeHook", "RopePoint", "SlewState", "SlewDrive", "Sway")
    + ("IdealPayload3D",)
    if hasattr(obs, c)
]
AFTER = [
    (results.Recorder, "summary", "summary (path measures, peaks)"),
    (runner, "slew_summary", "slew summary"),
    (runner, "obstacle_summary", "obstacle summary (site obstacles: hook, path, rope)"),
    (runner, "write_csv", "timeseries.csv"),
    (results._Store, "finish", "results.nc finished and moved"),
    (runner, "write_summary", "summary.json"),
]


def instrument(acc: dict, table: list) -> None:
    for owner, name, label in table:
        f = getattr(owner, name, None)
        if f is None:
            continue

        def timed(*a, _f=f, _label=label, **k):
            t0 = time.process_time()
            try:
                return _f(*a, **k)
            finally:
                acc[_label] = acc.get(_label, 0.0) + time.process_time() - t0

        setattr(owner, name, timed)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default="paper-straight")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as out:  # compile / load kernels and modes
        runner.run_scenario(builtin_scenario(a.scenario), out, t_stop=0.2, handle_signals=False)
    acc: dict[str, float] = {}
    instrument(acc, TIMED + AFTER)
    loop = sim.simulate
    marks: list[float] = []

    def timed_loop(*args, **kw):
        marks.append(time.process_time())
        try:
            return loop(*args, **kw)
        finally:
            marks.append(time.process_time())

    sim.simulate = timed_loop
    with tempfile.TemporaryDirectory() as out:
        res = runner.run_scenario(builtin_scenario(a.scenario), out, handle_signals=False)
        end = time.process_time()
    n = res.summary["cranedyn_steps"]
    rows = [
        {"part": k, "ms_per_step": round(1e3 * acc[k] / n, 4)}
        for _, _, k in TIMED + AFTER
        if k in acc
    ]
    rows.append(
        {"part": "time loop (CPU)", "ms_per_step": round(1e3 * (marks[1] - marks[0]) / n, 4)}
    )
    rows.append(
        {
            "part": "writing after the loop (CPU)",
            "ms_per_step": round(1e3 * (end - marks[1]) / n, 4),
        }
    )
    print(f"{a.scenario}: {n} steps, CPU time per step, timers on")
    print(_common.table(rows, ["part", "ms_per_step"]))
    print(
        "->",
        _common.write(
            f"record_breakdown_{a.scenario}", {"scenario": a.scenario, "steps": n, "rows": rows}
        ),
    )


if __name__ == "__main__":
    main()
