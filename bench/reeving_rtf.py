"""Real-time factor of ``paper-straight`` on the reeved T8063 (issue 14, docs/hoisting.md):
the built-in scenario (dt = 0.05 s, output every 0.05 s, modified Newton) as it is (one
fall) and with ``[hoist] reeving = "2-fall"`` / ``"4-fall"``, run through
``runner.run_scenario`` exactly as ``cranedyn run`` runs it (recording, stresses,
results.nc/CSV/summary written; figures not drawn), set-up excluded. The variants are
interleaved and the fastest of ``--repeat`` runs of each counts (a shared machine's load
drifts: each variant sees the same). Target: >= 20x real time for 4-fall.
``--scenario pick-and-place`` runs the built-in pick-and-place (slewing, trolley and
hoist along a 3D path) instead. Besides the wall time the process CPU time of the whole
``run_scenario`` call is measured (set-up included, so its real-time factor is a lower
bound): on a shared machine CPU time is the figure that compares.

Run: .venv/bin/python bench/reeving_rtf.py [--repeat 3] [--falls single 2-fall 4-fall]
     [--scenario paper-straight|pick-and-place]
"""

from __future__ import annotations

import argparse
import tempfile
import time

import _common
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_toml, load_scenario_text


def scenario(reeving: str, name: str = "paper-straight"):
    text = builtin_toml(name)
    if reeving != "single":
        text += f'\n[hoist]\nreeving = "{reeving}"\n'
    return load_scenario_text(text)


def one(reeving: str, name: str = "paper-straight") -> dict:
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        c0 = time.process_time()
        res = run_scenario(scenario(reeving, name), out)
        cpu = time.process_time() - c0
        total = time.perf_counter() - t0
    s = res.summary
    wall = total - s["setup_time_s"]
    return {
        "reeving": reeving,
        "status": res.status,
        "steps": s["cranedyn_steps"],
        "newton_per_step": s["newton_iterations"] / s["cranedyn_steps"],
        "remeshes": s["remeshes"],
        "rmse_m": s["rmse_m"],
        "peak_fall_tension_N": s.get("peak_fall_tension_N", s["peak_rope_tension_N"]),
        "wall_s": wall,
        "ms_per_step": 1e3 * wall / s["cranedyn_steps"],
        "real_time_factor": s["t_end_reached_s"] / wall,
        "cpu_s": cpu,
        "cpu_real_time_factor": s["t_end_reached_s"] / cpu,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--falls", nargs="+", default=["single", "2-fall", "4-fall"])
    ap.add_argument("--scenario", default="paper-straight")
    a = ap.parse_args()
    best: dict[str, dict] = {}
    for _ in range(a.repeat):
        for r in a.falls:
            res = one(r, a.scenario)
            if r not in best or res["cpu_s"] < best[r]["cpu_s"]:
                best[r] = res
    rows = [best[r] for r in a.falls]
    print(_common.table(rows, ["reeving", "steps", "newton_per_step", "ms_per_step",
                               "real_time_factor", "cpu_s", "cpu_real_time_factor", "rmse_m",
                               "peak_fall_tension_N"]))  # fmt: skip
    stem = "reeving_rtf" if a.scenario == "paper-straight" else f"reeving_rtf_{a.scenario}"
    path = _common.write(stem, {"scenario": a.scenario, "repeat": a.repeat, "runs": rows})
    print(f"written {path}")


if __name__ == "__main__":
    main()
