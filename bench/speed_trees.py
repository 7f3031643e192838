"""Two source trees side by side: ``bench/speed_ab.py --current`` run alternately with
PYTHONPATH=<before>/src and <after>/src (each in a fresh process, the load the same for
both), ``--repeat`` times; the fastest of each figure is printed, with the ratios.

Run: .venv/bin/python bench/speed_trees.py --before /tmp/base --after . [--repeat 3]
(``before``: e.g. ``git archive <commit> src | tar -x -C /tmp/base``.)
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def once(tree: str, extra: list[str]) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve() / "src"))
    p = subprocess.run(
        [sys.executable, str(HERE / "speed_ab.py"), "--current", *extra],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    line = next(x for x in p.stdout.splitlines() if x.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", default=str(HERE.parent))
    ap.add_argument("--repeat", type=int, default=3)
    a, extra = ap.parse_known_args()
    best: dict[str, dict[str, float]] = {"before": {}, "after": {}}
    for i in range(a.repeat):
        for name, tree in (("before", a.before), ("after", a.after)):
            r = once(tree, extra)
            print(i, name, r, flush=True)
            for k, v in r.items():
                b = best[name]
                if k.endswith(("_ms_cpu", "_wall_s")):
                    b[k] = min(b.get(k, float("inf")), v)
                elif k.endswith("_rtf"):
                    b[k] = max(b.get(k, 0.0), v)
                else:
                    b[k] = v
    for name in best:
        print(name, json.dumps(best[name]))
    for name in best:
        b = best[name]
        if "exudyn_ms_cpu" in b and "pendulum_ms_cpu" in b:
            print(f"{name}: pendulum / Exudyn = {b['pendulum_ms_cpu'] / b['exudyn_ms_cpu']:.3f}")
    for k in best["after"]:
        if k.endswith(("_ms_cpu", "_wall_s")) and not k.startswith("exudyn"):
            print(f"{k}: after / before = {best['after'][k] / best['before'][k]:.3f}")


if __name__ == "__main__":
    main()
