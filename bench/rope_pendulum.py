"""Rope-only pendulum per-step cost: rigid track, 60-element rope (60 m, hook 3103 kg),
trolley running out at 1 m/s, 20 s at dt = 5e-3 s (the problem of bench/vs_exudyn.py;
``--dt`` changes it), generalized-alpha (rho_inf 0.8).

Target (issue): <= 0.2 ms per step. Both Newton variants are measured, back to back:
full Newton (a tangent and a factorisation per iteration) and modified Newton (the
default, ``NewtonOptions(reuse_jacobian=True)``: the factorised Jacobian kept across
iterations and steps), with the difference of their final hook positions.

Run: .venv/bin/python bench/rope_pendulum.py [--t-end 20] [--dt 5e-3] [--repeat 5]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import _common
from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
M_HOOK = 30440.0 / 9.81


def setup(n_elements: int = 60, length: float = 60.0):
    p = CraneParts(
        RigidTrack(66.5),
        ROPE,
        ConstantSpeed(14.0, 1.0, ramp=2.0),
        Constant(length),
        M_HOOK,
        rule=RemeshRule(length / n_elements),
    )
    mesh = RopeMesh.initial(length, p.rule, n_elements)
    return p, mesh, static_start(CraneModel(p, mesh))


def per_step(n_elements=60, t_end=20.0, dt=0.01, repeat=5):
    """Both Newton variants, ``repeat`` runs each, interleaved (a shared machine's load
    drifts: each variant sees the same); the fastest run of each counts."""
    p, mesh, st = setup(n_elements)
    best: dict = {}
    for _ in range(repeat):
        for reuse in (False, True):
            t0 = time.perf_counter()
            res = run(
                p,
                mesh,
                t_end,
                dt,
                generalized_alpha(0.8),
                output_every=10**9,
                state=st,
                options=NewtonOptions(reuse_jacobian=reuse),
            )
            wall = time.perf_counter() - t0
            if reuse not in best or wall < best[reuse][0]:
                best[reuse] = (wall, res)
    rows = []
    for reuse, (wall, res) in best.items():
        steps = res.stats.steps
        rows.append(
            {
                "newton": "modified (default)" if reuse else "full",
                "n_elements": n_elements,
                "t_end_s": t_end,
                "dt_s": dt,
                "steps": steps,
                "newton_iterations_per_step": res.stats.newton_iterations / steps,
                "jacobians_per_step": res.stats.jacobians / steps,
                "wall_s": wall,
                "ms_per_step": 1e3 * wall / steps,
                "real_time_factor": t_end / wall,
                "hook_final_m": [
                    float(x) for x in res.final_model.rope.positions(res.final_state.q)[-1]
                ],
            }
        )
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--dt", type=float, default=5e-3)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    rows = per_step(60, a.t_end, a.dt, a.repeat)
    for r in rows:
        r.update(target_ms_per_step=0.2)
    hook = np.array([r["hook_final_m"] for r in rows])
    print(
        _common.table(
            [
                {
                    k: (f"{v:.4g}" if isinstance(v, float) else v)
                    for k, v in r.items()
                    if not isinstance(v, list)
                }
                for r in rows
            ],
            [
                "newton",
                "n_elements",
                "steps",
                "newton_iterations_per_step",
                "jacobians_per_step",
                "ms_per_step",
                "real_time_factor",
                "target_ms_per_step",
            ],
        )
    )
    diff = float(np.abs(hook[0] - hook[1]).max())
    print(f"final hook position, full vs modified Newton: {diff:.2e} m apart")
    print("->", _common.write("rope_pendulum", {"runs": rows, "hook_difference_m": diff}))


if __name__ == "__main__":
    main()
