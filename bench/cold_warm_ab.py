"""Warm speed of two (or more) trees, each with its own kept caches: did a compile-time
change (bench/cold_start.py) make the warm run slower?

Each variant is TREE:CACHES[:ENV=VALUE,...], CACHES the folder a ``bench/cold_start.py
--keep-caches CACHES`` run left (its cranedyn/ and numba/ caches, so the kernels the warm
runs load are the ones that cold run compiled). Per round, every variant runs in a fresh
process, variants interleaved: ``paper_rtf.builtin(1)`` (the built-in paper-straight end to
end with recording, set-up excluded, as ``bench/paper_rtf.py --builtin``) and
``rope_pendulum.per_step`` (60 elements, moving trolley, dt 5e-3 s, ``--t-end`` s, as
``bench/rope_pendulum.py``). The fastest of the rounds is printed (wall and process CPU
time); nothing is written into bench/results unless ``--json NAME``.

Run: .venv/bin/python bench/cold_warm_ab.py /tmp/base:/tmp/c_base .:/tmp/c_after [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {bench!r})
import _common  # noqa: F401  (one BLAS thread, before numpy)
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
import paper_rtf, rope_pendulum
out = {{}}
c0 = cpu()
r = paper_rtf.builtin(1)
out["paper_wall_s"] = r["wall_s"]
out["paper_setup_s"] = r["setup_s"]
out["paper_rmse_m"] = r["rmse_m"]
out["paper_newton_per_step"] = r["newton_per_step"]
rope_pendulum.per_step(60, 0.2, 5e-3, 1)  # load the pendulum's kernels
c0 = cpu()
rows = rope_pendulum.per_step(60, {t_end!r}, 5e-3, 1)
out["pendulum_cpu_ms_per_step"] = 1e3 * (cpu() - c0) / sum(x["steps"] for x in rows)
for x in rows:
    key = "mod" if x["newton"].startswith("modified") else "full"
    out[f"pendulum_{{key}}_ms_per_step"] = x["ms_per_step"]
    out[f"pendulum_{{key}}_hook_m"] = x["hook_final_m"]
print("RESULT " + json.dumps(out), flush=True)
"""


def once(tree: str, caches: str, extra_env: dict[str, str], t_end: float) -> dict:
    env = dict(os.environ, **extra_env)
    env["PYTHONPATH"] = str(pathlib.Path(tree).resolve() / "src")
    env["CRANEDYN_CACHE"] = os.path.join(caches, "cranedyn")
    env["NUMBA_CACHE_DIR"] = os.path.join(caches, "numba")
    code = CHILD.format(bench=str(HERE), t_end=t_end)
    p = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    line = next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("variants", nargs="+", help="TREE:CACHES[:K=V,...]")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=5.0, help="pendulum run [s]")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    parsed = []
    for v in a.variants:
        parts = v.split(":")
        env = dict(kv.split("=", 1) for kv in parts[2].split(",")) if len(parts) > 2 else {}
        parsed.append((v, parts[0], parts[1], env))
    best: dict[str, dict] = {}
    runs: dict[str, list] = {v: [] for v, *_ in parsed}
    for i in range(a.repeat):
        for v, tree, caches, env in parsed:
            r = once(tree, caches, env, a.t_end)
            runs[v].append(r)
            print(i, v, json.dumps({k: r[k] for k in r if not k.endswith("_m")}), flush=True)
            b = best.setdefault(v, dict(r))
            for k, x in r.items():
                if k.endswith(("_s", "_ms_per_step")) and k != "paper_setup_s":
                    b[k] = min(b[k], x)
    print("\nfastest of", a.repeat)
    for v in best:
        print(v, json.dumps(best[v]))
    if a.json:
        (HERE / "results" / f"{a.json}.json").write_text(
            json.dumps({"fastest": best, "runs": runs, "load_avg": os.getloadavg()}, indent=1)
            + "\n"
        )


if __name__ == "__main__":
    main()
