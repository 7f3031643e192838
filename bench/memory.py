"""Memory of a long run: peak resident memory of ``paper-straight`` run to T simulated
seconds with output every 0.01 s (dt = 0.01 s, stresses and energies at every output,
results streamed to results.nc), for a few T; the growth per simulated second,
extrapolated to a 1-hour run, should be ~0 (bounded memory).

Each T runs in a fresh subprocess (peak RSS from getrusage, which includes the
interpreter, numpy, numba and the structure model: the fixed part). Run:
.venv/bin/python bench/memory.py [--t-end 20 60] [--every 0.01]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

import _common

CHILD = r"""
import os, sys, re, json, resource, tempfile, time
for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(v, "1")
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_toml
from cranedyn.scenario import load_scenario_text
T, every, dt = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
text = builtin_toml("paper-straight")
text = re.sub(r"(?m)^t_end = [0-9.e-]+", f"t_end = {max(T, 45.0)!r}", text)
text = re.sub(r"(?m)^dt = [0-9.e-]+", f"dt = {dt!r}", text)
text = re.sub(r"(?m)^every = [0-9.e-]+", f"every = {every!r}", text)
sc = load_scenario_text(text)
with tempfile.TemporaryDirectory() as out:
    run_scenario(sc, out, t_stop=0.5)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
with tempfile.TemporaryDirectory() as out:
    t0 = time.perf_counter()
    r = run_scenario(sc, out, t_stop=T)
    wall = time.perf_counter() - t0
    size = os.path.getsize(os.path.join(out, "results.nc"))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"t_end_s": T, "outputs": r.summary["comparison_points"], "status": r.status,
                  "rss_after_warmup_MiB": base / 1024, "peak_rss_MiB": peak / 1024,
                  "results_nc_MiB": size / 2**20, "wall_s": wall}))
"""


def measure(T: float, every: float, dt: float) -> dict:
    env = dict(os.environ)
    out = subprocess.run(
        [sys.executable, "-c", CHILD, str(T), str(every), str(dt)],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--t-end", type=float, nargs="+", default=[20.0, 60.0])
    ap.add_argument("--every", type=float, default=0.01, help="output interval [s]")
    ap.add_argument("--dt", type=float, default=0.01)
    a = ap.parse_args()
    rows = [measure(T, a.every, a.dt) for T in sorted(a.t_end)]
    first, last = rows[0], rows[-1]
    span = last["t_end_s"] - first["t_end_s"]
    slope = (last["peak_rss_MiB"] - first["peak_rss_MiB"]) / span if span > 0 else 0.0
    fmt = [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows]
    print(_common.table(fmt, list(fmt[0])))
    print(
        f"peak RSS growth {slope * 1024:.1f} KiB per simulated second -> "
        f"{slope * 3600:.1f} MiB over a 1-hour run (output every {a.every} s)"
    )
    print(
        "->",
        _common.write(
            "memory",
            {
                "scenario": "paper-straight",
                "dt_s": a.dt,
                "output_every_s": a.every,
                "rows": rows,
                "rss_growth_MiB_per_s": slope,
                "extrapolated_growth_1h_MiB": slope * 3600,
            },
        ),
    )


if __name__ == "__main__":
    main()
