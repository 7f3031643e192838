"""Where the time of a ``paper-straight`` run goes: wall-clock timers (not cProfile, whose
per-call overhead distorts Python-heavy code) around the main functions of the step and
of the recording, in ms per time step; inclusive: a ">" row is part of the row above
it with one ">" less (the step contains the Newton loop, which contains the force
evaluations ...; the recorder contains the stresses and energies).

Run: .venv/bin/python bench/profile_breakdown.py [--dt 0.1] [--t-end 45] [--newton modified]
(``PYTHONPATH=<other checkout>/src`` times another version: functions it lacks are skipped.)
"""

from __future__ import annotations

import argparse
import tempfile
import time

import _common
import cranedyn.integrate.dynamics as dyn
import cranedyn.integrate.linear as linear
import cranedyn.io.results as results
import cranedyn.system.crane as crane
import cranedyn.system.simulation as sim
import paper_rtf
from cranedyn.runner import run_scenario

# (owner, attribute, label), outermost first
TIMED = [
    (dyn, "_structured_step", "step (Newton step incl. operator set-up)"),
    (crane.CraneWorkspace, "step_operator", "> step operator set-up (laws, mass, track)"),
    (dyn, "newton", "> newton"),
    (
        crane.CraneStepOperator,
        "saddle_residual",
        ">> step residual (one compiled call; forces, M qdd, constraint)",
    ),
    (crane.CraneStepOperator, "forces", ">> forces + tangents"),
    (crane.CraneStepOperator, "residual_forces", ">> forces only (converged check)"),
    (crane.CraneStepOperator, "jacobian", ">> jacobian assembly"),
    (linear.BorderedBandedSolver, "solve", ">> structured solve"),
    (sim.WorkMeter, "__call__", "work meter"),
    (sim.Remesher, "__call__", "remesher"),
    (results.Recorder, "__call__", "recorder (one output)"),
    (results.StressMap, "von_mises", "> stresses"),
    (results.StressMap, "von_mises_block", "> stresses (per output, computed per block of rows)"),
    (crane.CraneWorkspace, "_energies", "> energies (computed; the repeats are kept)"),
]


def instrument(acc: dict, clock=time.perf_counter) -> None:
    """Wrap every function of TIMED in a timer that adds its time (``clock``) to acc[label]."""
    for owner, name, label in TIMED:
        f = getattr(owner, name, None)
        if f is None:
            continue

        def timed(*a, _f=f, _label=label, **k):
            t0 = clock()
            try:
                return _f(*a, **k)
            finally:
                acc[_label] = acc.get(_label, 0.0) + clock() - t0

        setattr(owner, name, timed)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dt", type=float, default=0.1)
    ap.add_argument("--t-end", type=float, default=45.0)
    ap.add_argument(
        "--newton", choices=["full", "modified"], default="modified", help="solver.newton"
    )
    a = ap.parse_args()
    sc = paper_rtf.scenario(a.dt, max(a.dt, 0.05), a.newton)
    with tempfile.TemporaryDirectory() as out:
        run_scenario(sc, out, t_stop=1.0)  # compile / load kernels
    acc: dict[str, float] = {}
    instrument(acc)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        r = run_scenario(sc, out, t_stop=a.t_end)
        total = time.perf_counter() - t0
    s = r.summary
    n = s["cranedyn_steps"]
    after = total - s["setup_time_s"] - s["wall_time_s"]
    rows = [
        {"part": k, "ms_per_step": round(1e3 * v / n, 3)} for _, _, k in TIMED if (v := acc.get(k))
    ]
    rows.append(
        {"part": "writing results (summary, CSV, NetCDF)", "ms_per_step": round(1e3 * after / n, 3)}
    )
    rows.append(
        {
            "part": "total excluding set-up",
            "ms_per_step": round(1e3 * (total - s["setup_time_s"]) / n, 3),
        }
    )
    print(
        f"paper-straight dt = {a.dt} s, {n} steps, {s['newton_iterations']} Newton iterations, "
        f"timers on (a few % overhead)"
    )
    print(_common.table(rows, ["part", "ms_per_step"]))
    print(
        "->",
        _common.write(
            "profile_breakdown",
            {
                "dt_s": a.dt,
                "t_end_s": a.t_end,
                "steps": n,
                "newton_iterations": s["newton_iterations"],
                "rows": rows,
            },
        ),
    )


if __name__ == "__main__":
    main()
