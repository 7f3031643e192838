"""The rope pendulum of ``vs_exudyn.py`` (60 elements, moving trolley, dt 5e-3 s) per step,
several cranedyn source trees side by side and Exudyn (sparse solver) in the same loop:
each of ours a fresh process with ``PYTHONPATH=<tree>/src`` (warmed up first: no
compilation timed), the trees and Exudyn interleaved ``--repeat`` times (a shared
machine's load drifts: each sees the same), the least CPU time of each kept. Ours as
``vs_exudyn.ours`` runs it (``system.run``: the energy check per step, the hook recorded
every 0.04 s), Exudyn as ``vs_exudyn.exudyn_run`` (its time integration only).

Figures: CPU ms per step (``time.process_time``), Newton iterations and Jacobians per
step, and each tree's ratio to Exudyn (target of issue 12: at most 0.8).

Run: .venv/bin/python bench/pendulum_trees.py --tree before=/tmp/base --tree after=. \\
         [--t-end 10] [--repeat 3]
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
import json, sys
sys.path.insert(0, {bench!r})
import _common  # one thread for BLAS / numba, before numpy
import vs_exudyn
vs_exudyn.ours(0.5, vs_exudyn.DT)  # compile / load the kernels
(wall, cpu), stats, _, hook = vs_exudyn.ours({t_end!r}, vs_exudyn.DT)
n = stats.steps
print("RESULT " + json.dumps(dict(
    cpu_s=cpu, wall_s=wall, steps=n, ms_per_step=1e3 * cpu / n,
    newton_per_step=stats.newton_iterations / n, jacobians_per_step=stats.jacobians / n,
    hook_end_m=[float(v) for v in hook[-1]],
)))
"""


def ours(tree: Path, t_end: float) -> dict:
    env = dict(
        os.environ,
        PYTHONPATH=str(tree / "src"),
        NUMBA_CACHE_DIR=os.environ.get("NUMBA_CACHE_DIR", "/tmp/numba-bench") + "-" + tree.name,
    )
    p = subprocess.run(
        [sys.executable, "-c", CHILD.format(bench=str(HERE), t_end=t_end)],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if p.returncode:
        raise RuntimeError(f"{tree}: {p.stderr[-2000:]}")
    line = next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :])


def main() -> None:
    sys.path.insert(0, str(HERE))
    import _common
    import vs_exudyn

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--tree", action="append", required=True, help="label=path")
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default="pendulum_trees")
    a = ap.parse_args()
    if not vs_exudyn.HAVE_EXUDYN:
        raise SystemExit("exudyn is not installed (the optional bench extra)")
    trees = [(lab, Path(p).resolve()) for lab, p in (t.split("=", 1) for t in a.tree)]
    best: dict[str, dict] = {}
    cpu_all: dict[str, list[float]] = {}
    for _ in range(a.repeat):
        for lab, tree in trees:
            r = ours(tree, a.t_end)
            cpu_all.setdefault(lab, []).append(r["cpu_s"])
            if lab not in best or r["cpu_s"] < best[lab]["cpu_s"]:
                best[lab] = r
        (wall, cpu), steps, its, jacs, _, _ = vs_exudyn.exudyn_run(a.t_end, vs_exudyn.DT)
        r = dict(
            cpu_s=cpu, wall_s=wall, steps=steps, ms_per_step=1e3 * cpu / steps,
            newton_per_step=its / steps, jacobians_per_step=jacs / steps,
        )  # fmt: skip
        cpu_all.setdefault("exudyn", []).append(cpu)
        if "exudyn" not in best or cpu < best["exudyn"]["cpu_s"]:
            best["exudyn"] = r
    ex = best["exudyn"]["ms_per_step"]
    rows = []
    for lab in [lab for lab, _ in trees] + ["exudyn"]:
        r = {"run": lab, **best[lab], "cpu_s_all": cpu_all[lab]}
        r["ratio_to_exudyn"] = r["ms_per_step"] / ex
        rows.append(r)
    cols = ["run", "ms_per_step", "ratio_to_exudyn", "newton_per_step", "jacobians_per_step"]
    print(
        _common.table(
            [{k: (f"{r[k]:.4g}" if isinstance(r[k], float) else r[k]) for k in cols} for r in rows],
            cols,
        )
    )
    info = {"trees": {lab: str(p) for lab, p in trees}, "t_end_s": a.t_end, "dt_s": vs_exudyn.DT}
    print("->", _common.write(a.out, {**info, "runs": rows}))


if __name__ == "__main__":
    main()
