"""Scaling of the cost per time step with rope elements (60 -> 960, rigid track,
60 m rope, trolley running out) and with structural modes (T8063, 20 -> 400 modes
+ the static-correction vectors, 60-element rope, paper-straight's first seconds).
Fits the exponent p of cost ~ size^p (p = 1: linear). Run:
.venv/bin/python bench/scaling.py [--modes 20 50 100 200 400] [--elements 60 120 240 480 960]
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time

import numpy as np

import _common
import rope_pendulum
from cranedyn.integrate import generalized_alpha
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_toml, load_scenario_text
from cranedyn.system import run


def elements_curve(sizes, t_end=1.0, dt=0.01):
    rows = []
    for ne in sizes:
        p, mesh, st = rope_pendulum.setup(ne)
        best, res = float("inf"), None
        for _ in range(3):
            t0 = time.perf_counter()
            res = run(p, mesh, t_end, dt, generalized_alpha(0.8), output_every=10**9, state=st)
            best = min(best, time.perf_counter() - t0)
        its = res.stats.newton_iterations
        rows.append(
            {
                "n_elements": ne,
                "ndof": 6 * (ne + 1) + 3,
                "steps": res.stats.steps,
                "newton_per_step": its / res.stats.steps,
                "ms_per_step": 1e3 * best / res.stats.steps,
                "ms_per_newton_evaluation": 1e3 * best / (its + res.stats.steps),
            }
        )
    return rows


def modes_curve(sizes, t_end=1.0):
    rows = []
    for nm in sizes:
        text = re.sub(r"(?m)^n_modes = \d+", f"n_modes = {nm}", builtin_toml("paper-straight"))
        sc = load_scenario_text(text)
        best = None
        for _ in range(2):
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                res = run_scenario(sc, out, t_stop=t_end)
                total = time.perf_counter() - t0
            s = res.summary
            if best is None or s["wall_time_s"] < best["integration_wall_s"]:
                best = {
                    "n_modes": nm,
                    "n_struct": s["structure_modes"],
                    "steps": s["cranedyn_steps"],
                    "newton_per_step": s["newton_iterations"] / s["cranedyn_steps"],
                    "setup_s": s["setup_time_s"],
                    "integration_wall_s": s["wall_time_s"],
                    "ms_per_step": 1e3 * s["wall_time_s"] / s["cranedyn_steps"],
                    "ms_per_newton_evaluation": 1e3
                    * s["wall_time_s"]
                    / (s["newton_iterations"] + s["cranedyn_steps"]),
                    "total_s": total,
                }
        rows.append(best)
    return rows


def exponent(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--elements", type=int, nargs="*", default=[60, 120, 240, 480, 960])
    ap.add_argument("--modes", type=int, nargs="*", default=[20, 50, 100, 200, 400])
    ap.add_argument("--t-end", type=float, default=1.0)
    a = ap.parse_args()
    out = {}
    if a.elements:
        er = elements_curve(a.elements, a.t_end)
        fmt = [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in er]
        print(_common.table(fmt, list(fmt[0])))
        x = [r["n_elements"] for r in er]
        out["elements"] = {
            "rows": er,
            "exponent_ms_per_step": exponent(x, [r["ms_per_step"] for r in er]),
            "exponent_ms_per_evaluation": exponent(x, [r["ms_per_newton_evaluation"] for r in er]),
        }
        print(
            f"elements: cost ~ n^{out['elements']['exponent_ms_per_step']:.2f} per step, "
            f"n^{out['elements']['exponent_ms_per_evaluation']:.2f} per Newton evaluation"
        )
    if a.modes:
        mr = modes_curve(a.modes, a.t_end)
        fmt = [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in mr]
        print(_common.table(fmt, list(fmt[0])))
        x = [r["n_struct"] for r in mr]
        out["modes"] = {
            "rows": mr,
            "exponent_ms_per_step": exponent(x, [r["ms_per_step"] for r in mr]),
            "exponent_ms_per_evaluation": exponent(x, [r["ms_per_newton_evaluation"] for r in mr]),
        }
        print(f"modes: cost ~ n_struct^{out['modes']['exponent_ms_per_step']:.2f} per step")
    print("->", _common.write("scaling", out))


if __name__ == "__main__":
    main()
