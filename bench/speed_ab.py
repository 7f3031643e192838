"""Interleaved before/after timings of the speed levers (issue 12, "Speed"), one process.

Each lever that can be switched at run time is switched here, so the variants see the
same machine load; every variant runs ``--repeat`` times, interleaved, the fastest counts
(CPU time for the rope pendulum, as bench/vs_exudyn.py; wall time for paper-straight,
end to end with recording as bench/paper_rtf.py --builtin).

- tol: NewtonOptions' old default tol_q = 1e-10 m against the current default.
- memo (paper-straight only): the rope's material state and the rope-length law looked
  up per call (as before) against the workspace's per-step memo
  (``CraneWorkspace.material_state`` / ``rope_length_at``).
- Exudyn (sparse, its defaults as bench/vs_exudyn.py) on the same pendulum, if installed.

``--current``: no switching, the tree's defaults only, one timed run of each (after a
warm-up), printed as one JSON line: what bench/speed_trees.py runs in each source tree
to compare commits (the levers that cannot be switched at run time).

Run: .venv/bin/python bench/speed_ab.py [--repeat 3] [--t-end 5] [--skip-paper] [--current]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from dataclasses import replace
from typing import Any

import _common  # noqa: F401  (sys.path)
import cranedyn.scenario.build as build_mod
import vs_exudyn
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario
from cranedyn.system.crane import CraneWorkspace

OLD = NewtonOptions(tol_q=1e-10)  # the default before issue 12
NEW = NewtonOptions()
# the workspace memos (absent in trees before issue 12's speed work: --current only)
_MEMO = (getattr(CraneWorkspace, "material_state", None), CraneWorkspace.rope_length_at)


def _no_memo(on: bool) -> None:
    # setattr: a benchmark's monkeypatch of a method (the type checker rightly objects to
    # assigning methods in library code)
    plain = {
        "material_state": lambda self, t: self.rope.material_state(t),
        "rope_length_at": lambda self, t: self.parts.rope_length(t),
    }
    memo = dict(zip(plain, _MEMO))
    for name, f in (plain if on else memo).items():
        setattr(CraneWorkspace, name, f)


def _set_options(make: Any, name: str = "NewtonOptions") -> None:
    """The NewtonOptions maker scenario.build calls (a benchmark's monkeypatch)."""
    setattr(build_mod, name, make)


def paper(tol: NewtonOptions, memo: bool) -> tuple[float, dict]:
    real = NewtonOptions

    def options(*a: Any, **k: Any) -> NewtonOptions:
        return replace(real(*a, **k), tol_q=tol.tol_q)

    _set_options(options)
    _no_memo(not memo)
    out = tempfile.mkdtemp()
    try:
        t0 = time.perf_counter()
        res = run_scenario(builtin_scenario("paper-straight"), out)
        total = time.perf_counter() - t0
    finally:
        _set_options(real)
        _no_memo(False)
        shutil.rmtree(out, ignore_errors=True)
    s = res.summary
    return total - s["setup_time_s"], s


def current(a: argparse.Namespace) -> None:
    """One warm run of each with the tree's defaults, as a JSON line."""
    import json

    r: dict[str, float] = {}
    steps = round(a.t_end / vs_exudyn.DT)
    if not a.skip_pendulum:
        vs_exudyn.ours(0.2, vs_exudyn.DT, record=False)  # compile
        (_w, cpu), st, _, _ = vs_exudyn.ours(a.t_end, vs_exudyn.DT, NewtonOptions(), record=False)
        r["pendulum_ms_cpu"] = 1e3 * cpu / steps
        r["pendulum_it"] = st.newton_iterations / st.steps
        if vs_exudyn.HAVE_EXUDYN:
            (_w, cpu), n, _it, _j, _, _ = vs_exudyn.exudyn_run(a.t_end, vs_exudyn.DT, record=False)
            r["exudyn_ms_cpu"] = 1e3 * cpu / n
    if not a.skip_paper:
        for _ in range(2):  # compile + caches, then the timed one
            out = tempfile.mkdtemp()
            t0 = time.perf_counter()
            res = run_scenario(builtin_scenario("paper-straight"), out)
            total = time.perf_counter() - t0
            shutil.rmtree(out, ignore_errors=True)
        s = res.summary
        r["paper_wall_s"] = total - s["setup_time_s"]
        r["paper_rtf"] = s["t_end_reached_s"] / r["paper_wall_s"]
        r["paper_rmse_m"] = s["rmse_m"]
        r["paper_it"] = s["newton_iterations"] / s["cranedyn_steps"]
    print("RESULT " + json.dumps(r), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--t-end", type=float, default=5.0, help="pendulum run [s]")
    ap.add_argument("--skip-paper", action="store_true")
    ap.add_argument("--skip-pendulum", action="store_true")
    ap.add_argument("--current", action="store_true", help="the tree's defaults, JSON")
    a = ap.parse_args()
    if a.current:
        current(a)
        return
    best: dict[str, float] = {}
    info: dict[str, str] = {}

    def keep(k: str, v: float, txt: str) -> None:
        if v < best.get(k, float("inf")):
            best[k], info[k] = v, txt

    if not a.skip_pendulum:
        vs_exudyn.ours(0.2, vs_exudyn.DT, record=False)  # compile
    if not a.skip_paper:
        paper(NEW, True)  # compile, caches
    for _ in range(a.repeat):
        if not a.skip_pendulum:
            steps = round(a.t_end / vs_exudyn.DT)
            for name, tol in (("pendulum old tol", OLD), ("pendulum new tol", NEW)):
                (_w, cpu), st, _, _ = vs_exudyn.ours(a.t_end, vs_exudyn.DT, tol, record=False)
                keep(name, 1e3 * cpu / steps, f"{st.newton_iterations / st.steps:.2f} it/step")
            if vs_exudyn.HAVE_EXUDYN:
                (_w, cpu), n, it, _j, _, _ = vs_exudyn.exudyn_run(
                    a.t_end, vs_exudyn.DT, record=False
                )
                keep("pendulum Exudyn", 1e3 * cpu / n, f"{it / n:.2f} it/step")
        if not a.skip_paper:
            for name, tol, memo in (
                ("paper old tol, no memo", OLD, False),
                ("paper new tol, no memo", NEW, False),
                ("paper new tol, memo", NEW, True),
            ):
                w, s = paper(tol, memo)
                keep(
                    name,
                    w,
                    f"rtf {s['t_end_reached_s'] / w:.1f}, "
                    f"{s['newton_iterations'] / s['cranedyn_steps']:.2f} it/step, "
                    f"rmse {s['rmse_m']:.6f} m",
                )
    for k, v in best.items():
        unit = "ms CPU/step" if k.startswith("pendulum") else "s wall"
        print(f"{k:28s} {v:8.4f} {unit}  ({info[k]})")
    if "pendulum Exudyn" in best:
        for k in ("pendulum old tol", "pendulum new tol"):
            print(f"{k} / Exudyn = {best[k] / best['pendulum Exudyn']:.3f}")


if __name__ == "__main__":
    main()
