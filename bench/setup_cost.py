"""One-time set-up cost of ``paper-straight`` (T8063 model, 100 modes + static
correction, static equilibrium), cold and warm.

Cold: a fresh subprocess with empty structure and numba caches (``CRANEDYN_CACHE``,
``NUMBA_CACHE_DIR`` pointed at a new temporary folder): the model is built and reduced,
and every kernel compiled. Warm: a second fresh subprocess on the same caches (the
reduced structure read from disk, the kernels loaded from numba's cache). Reported:
the run's ``setup_time_s`` (build + static start) and the wall time from interpreter
start to the end of a 0.1 s run (imports, compilation or cache loads included).
Run: .venv/bin/python bench/setup_cost.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

import _common

CHILD = r"""
import time
t0 = time.perf_counter()
import os, json, tempfile
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario
t_import = time.perf_counter() - t0
with tempfile.TemporaryDirectory() as out:
    r = run_scenario(builtin_scenario("paper-straight"), out, t_stop=0.1)
print(json.dumps({"import_s": t_import, "setup_time_s": r.summary["setup_time_s"],
                  "start_to_end_s": time.perf_counter() - t0}))
"""


def child(env) -> dict:
    t0 = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", CHILD], capture_output=True, text=True, env=env, check=True
    )
    r = json.loads(out.stdout.strip().splitlines()[-1])
    r["process_wall_s"] = time.perf_counter() - t0
    return r


def main():
    with tempfile.TemporaryDirectory() as cache:
        env = dict(
            os.environ,
            CRANEDYN_CACHE=os.path.join(cache, "cranedyn"),
            NUMBA_CACHE_DIR=os.path.join(cache, "numba"),
        )
        cold = {"case": "cold (empty caches)", **child(env)}
        warm = {"case": "warm (cached)", **child(env)}
    rows = [cold, warm]
    fmt = [{k: (f"{v:.3g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows]
    print(_common.table(fmt, list(fmt[0])))
    print(
        "->",
        _common.write(
            "setup_cost", {"scenario": "paper-straight", "target_setup_s": 10.0, "rows": rows}
        ),
    )


if __name__ == "__main__":
    main()
