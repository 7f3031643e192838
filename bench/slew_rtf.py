"""Real-time factor of the built-in ``pick-and-place`` (slew + trolley + hoist along a 3D
path, flexible T8063, dt = 0.05 s, 90 s) end to end through ``runner.run_scenario`` (as
``cranedyn run pick-and-place`` runs it: recording with stresses and the slewing outputs,
results.nc/CSV/summary written, no figures), set-up excluded, and the cost of the
slewing terms: the same scenario with every waypoint's slew angle set to 0 (the same
trolley and hoist motion, the slew law at rest: the planar step), run the same length.

Targets (issue 13): real-time factor >= 40 on one core; slewing <= 30 % over planar.
The two runs are interleaved ``--repeat`` times and the one with the least CPU time of
each counts (a shared machine's load drifts); the figures are the process's CPU time
(set-up included: the per-core cost, robust to other processes' load) and wall time.

Run: .venv/bin/python bench/slew_rtf.py [--repeat 3] [--t-end T]
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time

import _common
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_toml, load_scenario_text


def scenario(planar: bool):
    text = builtin_toml("pick-and-place")
    if planar:  # the same path with theta = 0 at every waypoint
        text = re.sub(r"\[45\.0, 2\.0, ", "[45.0, 0.0, ", text)
        assert "2.0, 22.0" not in text
    return load_scenario_text(text)


def one(planar: bool, t_end: float | None) -> dict:
    with tempfile.TemporaryDirectory() as out:
        t0, c0 = time.perf_counter(), time.process_time()
        res = run_scenario(scenario(planar), out, t_stop=t_end, handle_signals=False)
        total, cpu = time.perf_counter() - t0, time.process_time() - c0
    s = res.summary
    wall = total - s["setup_time_s"]
    r = {
        "run": "planar (theta = 0)" if planar else "pick-and-place",
        "status": res.status,
        "t_end_s": s["t_end_reached_s"],
        "steps": s["cranedyn_steps"],
        "newton_per_step": s["newton_iterations"] / s["cranedyn_steps"],
        "jacobians_per_step": s["jacobians"] / s["cranedyn_steps"],
        "remeshes": s["remeshes"],
        "setup_s": s["setup_time_s"],
        "wall_s": wall,
        "ms_per_step": 1e3 * wall / s["cranedyn_steps"],
        "real_time_factor": s["t_end_reached_s"] / wall,
        # the process's CPU time, set-up included: the per-core figure on a loaded machine
        "cpu_s": cpu,
        "real_time_factor_cpu": s["t_end_reached_s"] / cpu,
        "rmse_3d_m": s.get("rmse_3d_m", s["rmse_m"]),
    }
    for k in ("peak_sway_radial_deg", "peak_sway_tangential_deg", "residual_sway_tangential_deg"):
        if k in s:
            r[k] = s[k]
    return r


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=None)
    a = ap.parse_args()
    best: dict = {}
    for _ in range(a.repeat):
        for planar in (False, True):
            r = one(planar, a.t_end)
            if planar not in best or r["cpu_s"] < best[planar]["cpu_s"]:
                best[planar] = r
    rows = [best[False], best[True]]
    overhead = best[False]["cpu_s"] / best[True]["cpu_s"] - 1.0
    overhead_wall = best[False]["wall_s"] / best[True]["wall_s"] - 1.0
    print(
        _common.table(
            [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows],
            list(rows[0]),
        )
    )
    print(
        f"slewing cost over planar: {100 * overhead:.1f} % (target <= 30 %); "
        f"real-time factor {best[False]['real_time_factor']:.1f} (target >= 40)"
    )
    print(
        "->",
        _common.write(
            "slew_rtf",
            {
                "target_real_time_factor": 40,
                "target_slew_overhead": 0.30,
                "slew_overhead": overhead,
                "slew_overhead_wall": overhead_wall,
                "runs": rows,
            },
        ),
    )


if __name__ == "__main__":
    main()
