"""Campaign throughput and overhead: cases per hour with 1 and 2 worker processes, the
speed-up, and the campaign machinery's per-case overhead against bare runs.

    python bench/campaign_bench.py [--cases 16] [--repeat 3] [--quick]

* Throughput: a LocalCluster of N worker processes (N = 1, 2), its workers set up by a
  first, untimed campaign (imports, kernels, the structure memo: paid once per
  worker), then the timed campaign on fresh folders: cases / wall time. Best of
  ``--repeat``; 1 and 2 workers alternate so that a change in the machine's load hits
  both. Also the cold time (cluster start and worker set-up included).
* Overhead: each case run in this process (a) through the campaign's per-case
  machinery (``run_case``: record, digests) and (b) bare -- ``ClosedLoop.from_scenario
  (...).run`` + ``LoopResult.write`` for closed-loop cases, ``run_scenario`` for
  scenario cases -- interleaved case by case, alternating which goes first, the
  fastest of ``--repeat`` of each, in CPU time and wall time: (a - b) / b; and the
  campaign's fixed costs (planning, the tables) per case.

The cases: paper-straight on a rigid track with 6 m rope elements and the scenario's
45 s (about 1 s per case), four controllers on the flexible plant; the scenario cases
the same scenario over payload mass. Writes bench/results/campaign_bench.json.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import shutil
import tempfile
import time

from _common import table, write  # first: one BLAS thread, before numpy

CLOSED = """\
[campaign]
name = "bench"
seed = 1
[base]
scenario = "paper-straight"
set = {{ "structure.model" = "rigid", "rope.element_length" = 6.0 }}
[run]
plants = ["flexible"]
controllers = ["open-loop", "zv", "pd", "lqr"]
[design]
type = "lhs"
samples = {samples}
[[factors]]
key = "hook.payload_mass"
range = [0.0, 5000.0]
"""

SCENARIO = """\
[campaign]
name = "bench-scenario"
seed = 1
[base]
scenario = "paper-straight"
set = {{ "structure.model" = "rigid", "rope.element_length" = 6.0 }}
[run]
kind = "scenario"
[design]
type = "lhs"
samples = {samples}
[[factors]]
key = "hook.payload_mass"
range = [0.0, 5000.0]
"""


def bare_closed_loop(cases, out: pathlib.Path) -> None:
    from cranedyn.campaign.controllers import make_controller
    from cranedyn.control import ClosedLoop
    from cranedyn.scenario import validate_scenario

    for c in cases:
        sc = validate_scenario(c.scenario, base_dir=c.base_dir)
        loop = ClosedLoop.from_scenario(sc, c.period, c.plant, seed=c.seeds["noise"])
        res = loop.run(make_controller(c.controller_type, c.controller_params))
        res.write(out / c.case_id)


def bare_run_scenario(cases, out: pathlib.Path) -> None:
    from cranedyn.runner import run_scenario
    from cranedyn.scenario import validate_scenario

    for c in cases:
        sc = validate_scenario(c.scenario, base_dir=c.base_dir)
        run_scenario(sc, out / c.case_id, handle_signals=False, warn=lambda m: None)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=16, help="cases per campaign (multiple of 4)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="8 cases, 2 repeats")
    ap.add_argument(
        "--part", choices=("all", "overhead", "throughput"), default="all", help="what to measure"
    )
    args = ap.parse_args()
    if args.quick:
        args.cases, args.repeat = 8, 2
    from distributed import Client, LocalCluster

    from cranedyn.campaign import Campaign
    from cranedyn.campaign.case import worker_setup

    tmp = pathlib.Path(tempfile.mkdtemp(prefix="campaign-bench-"))
    text = CLOSED.format(samples=max(1, args.cases // 4))
    camp = Campaign.from_text(text)
    n = len(camp.cases)
    load0 = os.getloadavg()

    # ---------------------------------------------------------------- overhead
    # per case, interleaved: the same case bare and through run_case (the campaign's
    # per-case machinery: record, digests, folder), alternating which goes first; the
    # fastest of the repeats of each, in CPU time (this process does all the work) and
    # wall time. The campaign's fixed costs (planning, tables) are timed apart.
    from cranedyn.campaign.case import run_case

    worker_setup(camp._warm_cases())  # this process set up as a worker would be
    over = {}
    if args.part != "throughput":
        for kind, t, bare in (
            ("closed-loop", text, bare_closed_loop),
            ("scenario", SCENARIO.format(samples=max(1, args.cases // 4)), bare_run_scenario),
        ):
            t0 = time.perf_counter()
            c = Campaign.from_text(t)
            plan_s = time.perf_counter() - t0
            best: dict[tuple[int, str], list[float]] = {}
            for r in range(args.repeat):
                for k in c.cases:
                    order = ("bare", "campaign") if (r + k.index) % 2 == 0 else ("campaign", "bare")
                    for what in order:
                        c0, w0 = time.process_time(), time.perf_counter()
                        if what == "bare":
                            bare([k], tmp / f"over-{kind}-bare-{r}")
                        else:
                            run_case(k.as_dict(), str(tmp / f"over-{kind}-camp-{r}"))
                        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
                        b_ = best.setdefault((k.index, what), [float("inf"), float("inf")])
                        b_[0], b_[1] = min(b_[0], cpu), min(b_[1], wall)
            t0 = time.perf_counter()
            res = Campaign.from_text(t).run(tmp / f"over-{kind}-full", serial=True, progress=False)
            tables_s = time.perf_counter() - t0 - sum(r_["wall_s"] for r_ in res.records)
            m = len(c.cases)
            cpu_b = sum(best[(i, "bare")][0] for i in range(m))
            cpu_c = sum(best[(i, "campaign")][0] for i in range(m))
            wall_b = sum(best[(i, "bare")][1] for i in range(m))
            wall_c = sum(best[(i, "campaign")][1] for i in range(m))
            over[kind] = {
                "cases": m,
                "bare_cpu_s": cpu_b,
                "campaign_cpu_s": cpu_c,
                "overhead_fraction_cpu": (cpu_c - cpu_b) / cpu_b,
                "bare_wall_s": wall_b,
                "campaign_wall_s": wall_c,
                "overhead_fraction_wall": (wall_c - wall_b) / wall_b,
                "per_case_fixed_s": (plan_s + tables_s) / m,
                "plan_s": plan_s,
                "tables_and_rest_s": tables_s,
            }

    # ---------------------------------------------------------------- throughput
    thr: dict[int, dict] = {}
    clusters = {}
    speedup = math.nan
    if args.part != "overhead":
        for w in (1, 2):
            t0 = time.perf_counter()
            cl = LocalCluster(
                n_workers=w,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=40,
            )
            cli = Client(cl)
            Campaign.from_text(text).run(tmp / f"warm-{w}", client=cli, progress=False)
            clusters[w] = (cl, cli)
            thr[w] = {"workers": w, "cold_s": time.perf_counter() - t0, "best_s": float("inf")}
        for r in range(args.repeat):
            for w in (1, 2):
                _, cli = clusters[w]
                t0 = time.perf_counter()
                Campaign.from_text(text).run(
                    tmp / f"run-{w}-{r}", client=cli, progress=False, resume=False
                )
                thr[w]["best_s"] = min(thr[w]["best_s"], time.perf_counter() - t0)
        for w, (cl, cli) in clusters.items():
            cli.close()
            cl.close()
            thr[w]["cases_per_hour"] = n / thr[w]["best_s"] * 3600
        speedup = thr[2]["cases_per_hour"] / thr[1]["cases_per_hour"]
    load1 = os.getloadavg()
    shutil.rmtree(tmp, ignore_errors=True)

    rows = [
        {
            "workers": w,
            "cases": n,
            "best [s]": f"{d['best_s']:.2f}",
            "cases/hour": f"{d['cases_per_hour']:.0f}",
            "cold incl. start [s]": f"{d['cold_s']:.1f}",
        }
        for w, d in thr.items()
    ]
    if rows:
        print(table(rows, list(rows[0])))
        print(f"speed-up with 2 workers: {speedup:.2f}x (target >= 1.7x)")
    for kind, o in over.items():
        print(
            f"overhead per case, {kind} ({o['cases']} cases, interleaved, best of {args.repeat}): "
            f"CPU {100 * o['overhead_fraction_cpu']:+.1f} % ({o['campaign_cpu_s']:.2f} vs "
            f"{o['bare_cpu_s']:.2f} s), wall {100 * o['overhead_fraction_wall']:+.1f} %; fixed "
            f"(plan + tables) {1e3 * o['per_case_fixed_s']:.0f} ms per case (target < 5 %)"
        )
    print(
        f"load average (1 min) at start / end: {load0[0]:.1f} / {load1[0]:.1f} on {os.cpu_count()} cores"
    )
    path = write(
        "campaign_bench" if args.part == "all" else f"campaign_bench_{args.part}",
        {
            "throughput": list(thr.values()),
            "speedup_2_workers": speedup,
            "overhead": over,
            "loadavg_start": load0,
            "loadavg_end": load1,
            "repeat": args.repeat,
        },
    )
    print(f"written {path}")


if __name__ == "__main__":
    main()
