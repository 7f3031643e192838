"""Where a cold ``cranedyn run paper-straight`` spends its time (empty caches).

Run in a fresh process with empty caches (the script re-executes itself so):
    .venv/bin/python bench/cold_start.py [--tree DIR] [--opt N] [--json NAME] [--out DIR]
It sets CRANEDYN_CACHE and NUMBA_CACHE_DIR to new empty folders (``--keep-caches DIR``:
DIR/cranedyn and DIR/numba, left for warm runs), then times the
imports, the CLI run (``cranedyn.cli.main(["run", "paper-straight", ...])``) and, through
numba's compile events (``numba.core.event``, kind "numba:compile"), the compilation of
every kernel: exclusive time (callees compiled inside a caller's compilation are
subtracted from the caller), the number of signatures compiled per kernel (a kernel
compiled for several argument types pays each), grouped by module. The time spent holding
numba's LLVM lock (LLVM's optimisation passes and machine-code generation; the rest of a
compile is numba's typing and lowering to LLVM IR) is summed from the "numba:llvm_lock"
events (outermost only). Each phase is given in wall and in this process's CPU time
(user + system; on a shared machine the CPU time is the steadier figure).

``--tree DIR`` runs the ``src`` of another tree (e.g. the session's start extracted with
``git archive``); ``--opt N`` sets NUMBA_OPT in the child; ``--json NAME`` writes
``bench/results/NAME.json``. "to results" is the wall time from the start of the child
process until ``run_scenario`` returned (results.nc, timeseries.csv, summary.json written);
"whole process" is until the child exited (figures included). With ``--profile`` the run
is under cProfile too (the top phases by cumulative time are printed).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

T_START = time.perf_counter()
HERE = pathlib.Path(__file__).resolve().parent


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def child(out: str, profile: bool, t0_epoch: float, report: str) -> None:
    from numba.core import event

    stack: list[list] = []  # [name, t0, child time, cpu0, child cpu]
    excl: dict[str, float] = defaultdict(float)
    excl_cpu: dict[str, float] = defaultdict(float)
    sigs: dict[str, list[str]] = defaultdict(list)
    llvm = {"depth": 0, "t0": 0.0, "total": 0.0, "c0": 0.0, "cpu": 0.0}

    class L(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            d = ev.data["dispatcher"]
            name = f"{d.py_func.__module__}.{d.py_func.__qualname__}"
            stack.append([name, time.perf_counter(), 0.0, _cpu(), 0.0])
            sigs[name].append(str(ev.data.get("args")))

        def on_end(self, ev: event.Event) -> None:
            name, t0, inner, c0, inner_c = stack.pop()
            dt, dc = time.perf_counter() - t0, _cpu() - c0
            excl[name] += dt - inner
            excl_cpu[name] += dc - inner_c
            if stack:
                stack[-1][2] += dt
                stack[-1][4] += dc

    class LL(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            if llvm["depth"] == 0:
                llvm["t0"], llvm["c0"] = time.perf_counter(), _cpu()
            llvm["depth"] += 1

        def on_end(self, ev: event.Event) -> None:
            llvm["depth"] -= 1
            if llvm["depth"] == 0:
                llvm["total"] += time.perf_counter() - llvm["t0"]
                llvm["cpu"] += _cpu() - llvm["c0"]

    lis, lis_llvm = L(), LL()
    event.register("numba:compile", lis)
    event.register("numba:llvm_lock", lis_llvm)
    phases: dict[str, float] = defaultdict(float)
    phases_cpu: dict[str, float] = defaultdict(float)
    phases_compile: dict[str, float] = defaultdict(float)
    marks: dict[str, float] = {}

    def timed(mod: object, name: str, label: str) -> None:
        f = getattr(mod, name, None)
        if f is None:
            return

        def wrapper(*a: object, **k: object) -> object:
            t0, c0, k0 = time.perf_counter(), _cpu(), sum(excl_cpu.values())
            try:
                return f(*a, **k)
            finally:
                phases[label] += time.perf_counter() - t0
                phases_cpu[label] += _cpu() - c0
                phases_compile[label] += sum(excl_cpu.values()) - k0
                marks[label] = time.time() - t0_epoch

        setattr(mod, name, wrapper)

    t0, c0 = time.perf_counter(), _cpu()
    import cranedyn.cli as cli
    import cranedyn.cli.run as run_cli
    import cranedyn.runner as runner

    t_import, c_import = time.perf_counter() - t0, _cpu() - c0
    timed(runner, "build", "build (T8063, modes: disk cache empty)")
    timed(runner, "static_start", "static start")
    timed(runner, "run", "time loop (system.simulation.run)")
    timed(runner, "run_scenario", "run_scenario (build + start + loop + files)")
    timed(run_cli, "_plots", "figures (matplotlib imports included)")
    t0, c0 = time.perf_counter(), _cpu()
    argv = ["run", "paper-straight", "--out", out, "--quiet"]
    if profile:
        import cProfile
        import pstats

        pr = cProfile.Profile()
        pr.enable()
        rc = cli.main(argv)
        pr.disable()
    else:
        rc = cli.main(argv)
    t_run, c_run = time.perf_counter() - t0, _cpu() - c0
    event.unregister("numba:compile", lis)
    event.unregister("numba:llvm_lock", lis_llvm)
    total_c, total_cc = sum(excl.values()), sum(excl_cpu.values())
    by_mod: dict[str, float] = defaultdict(float)
    for k, v in excl.items():
        by_mod[k.rsplit(".", 1)[0].split(".<locals>")[0]] += v
    summary = json.loads((pathlib.Path(out) / "summary.json").read_text())
    rmse = summary.get("rmse_m")
    print(
        f"rc {rc}; imports {t_import:.2f} s (CPU {c_import:.2f}); run {t_run:.2f} s "
        f"(CPU {c_run:.2f}); numba compile {total_c:.2f} s, of which LLVM {llvm['total']:.2f} s"
        f" (CPU: compile {total_cc:.2f} s, LLVM {llvm['cpu']:.2f} s)"
    )
    t_res = marks.get("run_scenario (build + start + loop + files)", float("nan"))
    print(f"to results (run_scenario returned), from child start: {t_res:.2f} s wall")
    for k, v in phases.items():
        print(
            f"  {v:7.2f} s  (CPU {phases_cpu[k]:6.2f}, compiling CPU {phases_compile[k]:6.2f})  {k}"
        )
    print("\ncompile by module [s]:")
    for k, v in sorted(by_mod.items(), key=lambda kv: -kv[1]):
        print(f"  {v:7.2f}  {k}")
    print("\nkernels [s exclusive, signatures]:")
    for k, v in sorted(excl.items(), key=lambda kv: -kv[1])[:40]:
        print(f"  {v:7.2f}  {len(sigs[k]):2d}  {k}")
    print(f"\n{len(excl)} dispatchers compiled, {sum(len(s) for s in sigs.values())} signatures")
    print("kernels compiled for more than one signature:")
    for k, s in sigs.items():
        if len(s) > 1:
            print(f"  {k}:")
            for x in s:
                print(f"      {x}")
    pathlib.Path(report).write_text(
        json.dumps(
            {
                "rc": rc,
                "imports_s": t_import,
                "imports_cpu_s": c_import,
                "cli_run_s": t_run,
                "cli_run_cpu_s": c_run,
                "to_results_s": marks.get("run_scenario (build + start + loop + files)"),
                "numba_compile_s": total_c,
                "numba_llvm_lock_s": llvm["total"],
                "numba_compile_cpu_s": total_cc,
                "numba_llvm_lock_cpu_s": llvm["cpu"],
                "kernels_cpu_s": dict(sorted(excl_cpu.items(), key=lambda kv: -kv[1])),
                "phases_s": phases,
                "phases_cpu_s": phases_cpu,
                "phases_compile_s": phases_compile,
                "compile_by_module_s": by_mod,
                "kernels_s": dict(sorted(excl.items(), key=lambda kv: -kv[1])),
                "signatures": {k: len(s) for k, s in sigs.items()},
                "summary": {
                    k: summary.get(k)
                    for k in summary
                    if isinstance(summary.get(k), (int, float, str)) and "time" not in k
                },
                "rmse_m": rmse,
            }
        )
    )
    if profile:
        st = pstats.Stats(pr)
        st.sort_stats("cumulative").print_stats(45)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=None)
    ap.add_argument("--tree", default=None, help="tree whose src/ to run (default: this one)")
    ap.add_argument("--opt", default=None, help="NUMBA_OPT for the child (default: unset)")
    ap.add_argument("--json", default=None, help="write bench/results/NAME.json")
    ap.add_argument(
        "--keep-caches",
        default=None,
        help="empty folder for the caches (cranedyn/, numba/), kept for warm runs after",
    )
    ap.add_argument(
        "--warm-numba",
        default=None,
        help="a filled numba cache (NOT a cold start: the floor without compilation)",
    )
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--t0", type=float, default=0.0, help=argparse.SUPPRESS)
    ap.add_argument("--report", default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.out, a.profile, a.t0, a.report)
        return
    env = dict(os.environ)
    for d in (a.keep_caches,) if a.keep_caches else ():
        if os.path.exists(d) and os.listdir(d):
            sys.exit(f"--keep-caches {d}: must be empty or absent (the run starts cold)")
    base = a.keep_caches or tempfile.mkdtemp()
    env["CRANEDYN_CACHE"] = os.path.join(base, "cranedyn")
    env["NUMBA_CACHE_DIR"] = a.warm_numba or os.path.join(base, "numba")
    tree = pathlib.Path(a.tree).resolve() if a.tree else HERE.parent
    env["PYTHONPATH"] = str(tree / "src")
    if a.opt is not None:
        env["NUMBA_OPT"] = a.opt
    else:
        env.pop("NUMBA_OPT", None)
    out = a.out or tempfile.mkdtemp()
    report = tempfile.mktemp(suffix=".json")
    t0e, t0 = time.time(), time.perf_counter()
    args = [sys.executable, __file__, "--child", "--out", out, "--t0", repr(t0e)]
    args += ["--report", report] + (["--profile"] if a.profile else [])
    subprocess.run(args, env=env, check=True)
    wall = time.perf_counter() - t0
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = ru.ru_utime + ru.ru_stime
    print(f"\nwhole process (interpreter start included): {wall:.2f} s wall, {cpu:.2f} s CPU")
    rep = json.loads(pathlib.Path(report).read_text())
    rep.update(
        whole_process_s=wall,
        whole_process_cpu_s=cpu,
        tree=str(tree),
        numba_opt=a.opt,
        callee_opt_env=os.environ.get("CRANEDYN_CALLEE_OPT"),
        warm_numba_cache=a.warm_numba,
        load_avg=os.getloadavg(),
        date_utc=time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
    )
    if a.json:
        try:
            head = subprocess.run(
                ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
                capture_output=True,
                text=True,
            ).stdout.strip()
        except OSError:
            head = ""
        rep["git_head"] = head
        (HERE / "results" / f"{a.json}.json").write_text(json.dumps(rep, indent=1) + "\n")


if __name__ == "__main__":
    main()
