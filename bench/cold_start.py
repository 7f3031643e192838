"""Where a cold ``cranedyn run paper-straight`` spends its time (empty caches).

Run in a fresh process with empty caches (the script re-executes itself so):
    .venv/bin/python bench/cold_start.py [--out DIR]
It sets CRANEDYN_CACHE and NUMBA_CACHE_DIR to new temporary folders, then times the
imports, the CLI run (``cranedyn.cli.main(["run", "paper-straight", ...])``) and, through
numba's compile events (``numba.core.event``, kind "numba:compile"), the compilation of
every kernel: exclusive time (callees compiled inside a caller's compilation are
subtracted from the caller), the number of signatures compiled per kernel (a kernel
compiled for several argument types pays each), grouped by module. With ``--profile``
the run is under cProfile too (the top phases by cumulative time are printed).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

T_START = time.perf_counter()


def child(out: str, profile: bool) -> None:
    from numba.core import event

    stack: list[list] = []  # [name, t0, child time]
    excl: dict[str, float] = defaultdict(float)
    sigs: dict[str, list[str]] = defaultdict(list)

    class L(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            d = ev.data["dispatcher"]
            name = f"{d.py_func.__module__}.{d.py_func.__qualname__}"
            stack.append([name, time.perf_counter(), 0.0])
            sigs[name].append(str(ev.data.get("args")))

        def on_end(self, ev: event.Event) -> None:
            name, t0, inner = stack.pop()
            dt = time.perf_counter() - t0
            excl[name] += dt - inner
            if stack:
                stack[-1][2] += dt

    lis = L()
    event.register("numba:compile", lis)
    phases: dict[str, float] = defaultdict(float)

    def timed(mod: object, name: str, label: str) -> None:
        f = getattr(mod, name, None)
        if f is None:
            return

        def wrapper(*a: object, **k: object) -> object:
            t0 = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                phases[label] += time.perf_counter() - t0

        setattr(mod, name, wrapper)

    t0 = time.perf_counter()
    import cranedyn.cli as cli
    import cranedyn.cli.run as run_cli
    import cranedyn.runner as runner

    t_import = time.perf_counter() - t0
    timed(runner, "build", "build (T8063, modes: disk cache empty)")
    timed(runner, "static_start", "static start")
    timed(runner, "run", "time loop (system.simulation.run)")
    timed(runner, "run_scenario", "run_scenario (build + start + loop + files)")
    timed(run_cli, "_plots", "figures (matplotlib imports included)")
    t0 = time.perf_counter()
    argv = ["run", "paper-straight", "--out", out]
    if profile:
        import cProfile
        import pstats

        pr = cProfile.Profile()
        pr.enable()
        rc = cli.main(argv)
        pr.disable()
    else:
        rc = cli.main(argv)
    t_run = time.perf_counter() - t0
    event.unregister("numba:compile", lis)
    total_c = sum(excl.values())
    by_mod: dict[str, float] = defaultdict(float)
    for k, v in excl.items():
        by_mod[k.rsplit(".", 1)[0].split(".<locals>")[0]] += v
    print(f"rc {rc}; imports {t_import:.2f} s; run {t_run:.2f} s; numba compile {total_c:.2f} s")
    for k, v in phases.items():
        print(f"  {v:7.2f} s  {k}")
    print("\ncompile by module [s]:")
    for k, v in sorted(by_mod.items(), key=lambda kv: -kv[1]):
        print(f"  {v:7.2f}  {k}")
    print("\nkernels [s exclusive, signatures]:")
    for k, v in sorted(excl.items(), key=lambda kv: -kv[1])[:40]:
        print(f"  {v:7.2f}  {len(sigs[k]):2d}  {k}")
    print("\nkernels compiled for more than one signature:")
    for k, s in sigs.items():
        if len(s) > 1:
            print(f"  {k}:")
            for x in s:
                print(f"      {x}")
    if profile:
        st = pstats.Stats(pr)
        st.sort_stats("cumulative").print_stats(45)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=None)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.out, a.profile)
        return
    env = dict(os.environ)
    env["CRANEDYN_CACHE"] = tempfile.mkdtemp()
    env["NUMBA_CACHE_DIR"] = tempfile.mkdtemp()
    out = a.out or tempfile.mkdtemp()
    t0 = time.perf_counter()
    args = [sys.executable, __file__, "--child", "--out", out] + (
        ["--profile"] if a.profile else []
    )
    subprocess.run(args, env=env, check=True)
    print(
        f"\nwall of the whole process (interpreter start included): {time.perf_counter() - t0:.2f} s"
    )


if __name__ == "__main__":
    main()
