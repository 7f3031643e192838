"""Real-time factor of the ``paper-straight`` scenario (T8063, 100 modes + static
correction, 60-element rope with remeshing, 45 s), end to end (integration, recording
with stresses at every output, writing results.nc/CSV) excluding the one-time set-up
(model build from the disk cache and static equilibrium), and the time-step study:
the payload-path change when the step is halved (RMS over the common output times).

dt = 0.1 s is the largest step the scenario schema allows; halving it moves the payload
path by ~2 mm RMS (< 1 cm), so it is the step the real-time target is measured at.
Output every max(--every, dt) s (the scenario's 0.05 s, so every step at dt = 0.1 s).

Both Newton variants (``solver.newton`` = "modified", the default, and "full") are run
at every dt, with the payload-path difference between them (docs/performance.md).

``--builtin``: the built-in scenario unchanged (dt = 0.05 s, output every 0.05 s, modified
Newton), run through ``runner.run_scenario`` exactly as ``cranedyn run paper-straight``
runs it (recording, stresses, energies, results.nc/CSV/summary written; figures are not
drawn): the real-time factor end to end with recording, set-up excluded and included.

Run: .venv/bin/python bench/paper_rtf.py [--dt 0.1 0.05 0.025] [--t-end 45] [--newton full modified]
     .venv/bin/python bench/paper_rtf.py --builtin [--repeat 3]
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time

import numpy as np

import _common
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_toml, load_scenario_text


def scenario(dt: float, every: float, newton: str = "modified"):
    text = builtin_toml("paper-straight")
    text = re.sub(r"(?m)^newton = \"[a-z]+\"", f'newton = "{newton}"', text)
    text = re.sub(r"(?m)^dt = [0-9.e-]+", f"dt = {dt!r}", text)
    text = re.sub(r"(?m)^every = [0-9.e-]+", f"every = {every!r}", text)
    return load_scenario_text(text)


def one(dt: float, every: float, t_end: float | None, newton: str = "modified"):
    """One run: its figures (wall times in s, excluding the set-up) and time series."""
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        res = run_scenario(scenario(dt, every, newton), out, t_stop=t_end)
        total = time.perf_counter() - t0
        ts = np.genfromtxt(f"{out}/timeseries.csv", delimiter=",", skip_header=1)
    s = res.summary
    run_wall = total - s["setup_time_s"]
    return {
        "newton": newton,
        "dt_s": dt,
        "output_every_s": every,
        "t_end_s": float(s["t_end_reached_s"]),
        "status": res.status,
        "steps": s["cranedyn_steps"],
        "newton_per_step": s["newton_iterations"] / s["cranedyn_steps"],
        "jacobians_per_step": s["jacobians"] / s["cranedyn_steps"],
        "remeshes": s["remeshes"],
        "setup_s": s["setup_time_s"],
        "integration_wall_s": s["wall_time_s"],
        "wall_s": run_wall,
        "ms_per_step": 1e3 * run_wall / s["cranedyn_steps"],
        "real_time_factor": s["t_end_reached_s"] / run_wall,
        "rmse_m": s["rmse_m"],
        "_ts": ts,
    }


def builtin(repeat: int) -> dict:
    """The fastest of ``repeat`` runs of the built-in ``paper-straight``, end to end."""
    from cranedyn.scenario import builtin_scenario

    best: dict = {}
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            res = run_scenario(builtin_scenario("paper-straight"), out)
            total = time.perf_counter() - t0
        s = res.summary
        r = {
            "scenario": "paper-straight (built-in)",
            "steps": s["cranedyn_steps"],
            "newton_per_step": s["newton_iterations"] / s["cranedyn_steps"],
            "jacobians_per_step": s["jacobians"] / s["cranedyn_steps"],
            "remeshes": s["remeshes"],
            "rmse_m": s["rmse_m"],
            "setup_s": s["setup_time_s"],
            "wall_s": total - s["setup_time_s"],
            "ms_per_step": 1e3 * (total - s["setup_time_s"]) / s["cranedyn_steps"],
            "real_time_factor": s["t_end_reached_s"] / (total - s["setup_time_s"]),
            "real_time_factor_with_setup": s["t_end_reached_s"] / total,
        }
        if not best or r["wall_s"] < best["wall_s"]:
            best = r
    return best


def best_of(configs, t_end, repeat):
    """The fastest of ``repeat`` runs of every (dt, every, newton) config, the configs
    interleaved (a shared machine's load drifts: each config sees the same)."""
    best: dict = {}
    for _ in range(repeat):
        for c in configs:
            r = one(c[0], c[1], t_end, c[2])
            if c not in best or r["wall_s"] < best[c]["wall_s"]:
                best[c] = r
    return [best[c] for c in configs]


def path_change(a, b):
    """RMS distance [m] of the payload (x, y, z) between two runs at their common times."""
    ta, tb = np.round(a["_ts"][:, 0], 9), np.round(b["_ts"][:, 0], 9)
    common, ia, ib = np.intersect1d(ta, tb, return_indices=True)
    d = a["_ts"][ia, 1:4] - b["_ts"][ib, 1:4]
    return float(np.sqrt(np.mean(np.sum(d * d, axis=1)))), int(common.size)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dt", type=float, nargs="+", default=[0.1, 0.05, 0.025])
    ap.add_argument("--every", type=float, default=0.05, help="output interval [s]")
    ap.add_argument("--t-end", type=float, default=None)
    ap.add_argument(
        "--repeat", type=int, default=4, help="runs of each config (the fastest counts)"
    )
    ap.add_argument(
        "--newton",
        nargs="+",
        choices=["full", "modified"],
        default=["full", "modified"],
        help="Newton variants (solver.newton) to run at every dt",
    )
    ap.add_argument(
        "--builtin", action="store_true", help="the built-in scenario unchanged (see above)"
    )
    a = ap.parse_args()
    if a.builtin:
        r = builtin(a.repeat)
        print(
            _common.table(
                [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()}], list(r)
            )
        )
        print("->", _common.write("paper_rtf_builtin", {"target_real_time_factor": 100, **r}))
        return
    runs = best_of(
        [(dt, max(a.every, dt), nw) for nw in a.newton for dt in sorted(a.dt, reverse=True)],
        a.t_end,
        a.repeat,
    )
    for r in runs:
        same = [h for h in runs if h["newton"] == r["newton"]]
        half = next((h for h in same if abs(h["dt_s"] - r["dt_s"] / 2) < 1e-12), None)
        if half is not None:
            r["path_change_when_halved_m"], r["compared_points"] = path_change(r, half)
        full = next((h for h in runs if h["newton"] == "full" and h["dt_s"] == r["dt_s"]), None)
        if full is not None and r["newton"] != "full":
            r["path_difference_to_full_newton_m"] = path_change(r, full)[0]
    rows = [
        {k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items() if k != "_ts"}
        for r in runs
    ]
    print(
        _common.table(
            rows,
            [
                "newton",
                "dt_s",
                "steps",
                "newton_per_step",
                "jacobians_per_step",
                "remeshes",
                "ms_per_step",
                "real_time_factor",
                "rmse_m",
                "path_change_when_halved_m",
                "path_difference_to_full_newton_m",
            ],
        )
    )
    clean = [{k: v for k, v in r.items() if k != "_ts"} for r in runs]
    print(
        "->",
        _common.write(
            "paper_rtf",
            {
                "scenario": "paper-straight",
                "target_real_time_factor": 50,
                "accuracy_criterion_m": 0.01,
                "runs": clean,
            },
        ),
    )


if __name__ == "__main__":
    main()
