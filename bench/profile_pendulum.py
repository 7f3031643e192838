"""Where the time of a rope-pendulum step goes (``rope_pendulum.py``'s run): timers
around the main functions of the step (``profile_breakdown.instrument``), in µs per time
step; inclusive, as in ``profile_breakdown.py`` (a ">" row is part of the row above it
with one ">" less). ``--clock cpu`` times process CPU time (``time.process_time``: on a
shared machine the time other jobs hold the core does not count; ≈ 1 µs per timed call),
``wall`` (default) ``time.perf_counter`` (≈ 0.2 µs per timed call). The energy check
(``EnergyAccounts``, run by ``dynamics.simulate`` after every step) has its own row.

Run: .venv/bin/python bench/profile_pendulum.py [--t-end 20] [--dt 5e-3] [--clock cpu]
         [--newton modified|full]
"""

from __future__ import annotations

import argparse
import time

import _common
import cranedyn.cable.element as element
import cranedyn.io.results as results
import cranedyn.system.crane as crane
import cranedyn.system.simulation as sim
import profile_breakdown
import rope_pendulum
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.system import run

# the rows of ``profile_breakdown.TIMED`` that a rope-only run has (no recorder), with
# the kernels and M qdd under the rows they belong to
EXTRA = {
    ">> forces + tangents": [
        (
            element.LengthTables,
            "chain_forces",
            ">>> rope force kernel (forces + tangents, forces only)",
        )
    ],
    ">> forces only (converged check)": [
        (crane.CraneStepOperator, "mass_times", ">> M qdd"),
    ],
}
TIMED = []
for owner, name, label in profile_breakdown.TIMED:
    if owner not in (results.Recorder, results.StressMap) and name != "_energies":
        TIMED += [(owner, name, label)] + EXTRA.get(label, [])
TIMED.insert(
    [label for _, _, label in TIMED].index("work meter"),
    (sim.EnergyAccounts, "__call__", "energy check (the step's energy account)"),
)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument(
        "--newton",
        choices=["full", "modified"],
        default="modified",
        help="Newton variant (modified: the default, NewtonOptions(reuse_jacobian=True))",
    )
    ap.add_argument("--dt", type=float, default=5e-3, help="time step [s] (vs_exudyn.py's)")
    ap.add_argument("--clock", choices=["wall", "cpu"], default="wall")
    a = ap.parse_args()
    options = NewtonOptions(reuse_jacobian=a.newton == "modified")
    p, mesh, st = rope_pendulum.setup(60)
    scheme = generalized_alpha(0.8)
    run(p, mesh, 1.0, a.dt, scheme, output_every=10**9, state=st, options=options)  # compile / load
    acc: dict[str, float] = {}
    clock = time.process_time if a.clock == "cpu" else time.perf_counter
    profile_breakdown.TIMED[:] = TIMED
    profile_breakdown.instrument(acc, clock)
    t0 = clock()
    res = run(p, mesh, a.t_end, a.dt, scheme, output_every=10**9, state=st, options=options)
    total = clock() - t0
    n = res.stats.steps
    rows = [
        {"part": k, "us_per_step": round(1e6 * v / n, 1)} for _, _, k in TIMED if (v := acc.get(k))
    ]
    rows.append({"part": "total (with timers)", "us_per_step": round(1e6 * total / n, 1)})
    print(_common.table(rows, ["part", "us_per_step"]))
    name = "profile_pendulum" + ("_full_newton" if a.newton == "full" else "")
    info = {"steps": n, "dt_s": a.dt, "clock": a.clock, "newton": a.newton}
    info.update(
        newton_per_step=res.stats.newton_iterations / n, jacobians_per_step=res.stats.jacobians / n
    )
    print("->", _common.write(name, {**info, "rows": rows}))


if __name__ == "__main__":
    main()
