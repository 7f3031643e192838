"""Built-in scenarios end to end (``runner.run_scenario`` as ``cranedyn run NAME`` runs them:
recording with stresses, results.nc/CSV/summary written, no figures), several source
trees side by side: each run a fresh process with ``PYTHONPATH=<tree>/src``, the trees
interleaved ``--repeat`` times (a shared machine's load drifts: each tree sees the same),
the run with the least CPU time of each (tree, scenario) kept.

Figures per run, set-up (model build, static start) excluded: wall and CPU time [s] from
the start of the time loop (``simulate``) to the end of ``run_scenario`` (recording, the
results written, the summary; CPU time of this process, the steadier figure on a shared
machine), real-time factors (simulated time /
that time), steps, Newton iterations and Jacobians per step, remeshes, and the summary's
headline numbers (payload RMSE, peak jib-tip dz, peak von Mises), so a speed change that
moves results shows.

Run: .venv/bin/python bench/builtin_trees.py --tree before=/tmp/base --tree after=. \\
         [--scenario paper-straight pick-and-place] [--repeat 3]
(``/tmp/base``: e.g. ``git archive <commit> src | tar -x -C /tmp/base``.)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = r"""
import json, sys, tempfile, time
sys.path.insert(0, {bench!r})
import _common  # one thread for BLAS / numba, before numpy
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario
name = {name!r}
with tempfile.TemporaryDirectory() as out:  # warm the caches (compiled kernels, modes)
    run_scenario(builtin_scenario(name), out, t_stop=0.2, handle_signals=False)
# the time loop's start: the set-up (build, static start) ends where simulate begins
import cranedyn.system.simulation as simulation
loop = simulation.simulate
start = []
def timed(*args, **kw):
    start.append((time.perf_counter(), time.process_time()))
    return loop(*args, **kw)
simulation.simulate = timed
with tempfile.TemporaryDirectory() as out:
    res = run_scenario(builtin_scenario(name), out, handle_signals=False)
    wall, cpu = time.perf_counter() - start[0][0], time.process_time() - start[0][1]
s = res.summary
n = s["cranedyn_steps"]
r = dict(
    status=res.status, t_end_s=s["t_end_reached_s"], steps=n,
    newton_per_step=s["newton_iterations"] / n, jacobians_per_step=s["jacobians"] / n,
    remeshes=s["remeshes"], setup_s=s["setup_time_s"], wall_s=wall, cpu_s=cpu,
    ms_per_step_cpu=1e3 * cpu / n,
    rtf_wall=s["t_end_reached_s"] / wall, rtf_cpu=s["t_end_reached_s"] / cpu,
)
r.update({{k: v for k, v in s.items() if k.startswith(("rmse", "peak_", "max_path", "residual_"))
          and isinstance(v, float)}})
print("RESULT " + json.dumps(r))
"""


def once(tree: Path, name: str) -> dict:
    env = dict(
        os.environ,
        PYTHONPATH=str(tree / "src"),
        NUMBA_CACHE_DIR=os.environ.get("NUMBA_CACHE_DIR", "/tmp/numba-bench") + "-" + tree.name,
    )
    code = CHILD.format(bench=str(HERE), name=name)
    p = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False
    )
    if p.returncode:
        raise RuntimeError(f"{tree} {name}: {p.stderr[-2000:]}")
    line = next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :])


def main() -> None:
    sys.path.insert(0, str(HERE))
    import _common

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--tree", action="append", required=True, help="label=path")
    ap.add_argument("--scenario", nargs="+", default=["paper-straight", "pick-and-place"])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default="builtin_trees")
    a = ap.parse_args()
    trees = [(lab, Path(p).resolve()) for lab, p in (t.split("=", 1) for t in a.tree)]
    best: dict[tuple[str, str], dict] = {}
    cpu_all: dict[tuple[str, str], list[float]] = {}
    for _ in range(a.repeat):
        for name in a.scenario:
            for lab, tree in trees:
                r = once(tree, name)
                cpu_all.setdefault((lab, name), []).append(r["cpu_s"])
                if (lab, name) not in best or r["cpu_s"] < best[lab, name]["cpu_s"]:
                    best[lab, name] = r
    rows = []
    for name in a.scenario:
        for lab, _ in trees:
            r = {"scenario": name, "tree": lab, **best[lab, name]}
            r["cpu_s_all"] = cpu_all[lab, name]
            rows.append(r)
    cols = [
        "scenario", "tree", "cpu_s", "wall_s", "rtf_cpu", "rtf_wall", "ms_per_step_cpu",
        "newton_per_step", "jacobians_per_step", "remeshes",
    ]  # fmt: skip
    print(
        _common.table(
            [{k: (f"{r[k]:.4g}" if isinstance(r[k], float) else r[k]) for k in cols} for r in rows],
            cols,
        )
    )
    for r in rows:
        extra = {k: r[k] for k in r if k.startswith(("rmse", "peak_", "max_path", "residual_"))}
        print(r["scenario"], r["tree"], json.dumps(extra))
    trees_info = {lab: str(p) for lab, p in trees}
    print("->", _common.write(a.out, {"trees": trees_info, "runs": rows}))


if __name__ == "__main__":
    main()
