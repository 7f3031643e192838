"""``cranedyn compare``: several controllers on one scenario, a table and overlay plots.

Register it with ``add_parser(sub)`` (as ``cranedyn.cli`` does for the other rooms).
A bad scenario, controller or model name is a one-line error and exit status 2. A run
whose physics fails (solver failure, plausibility limit) does not stop the comparison:
its row says so (status column and a note under the table), every table and plot is
still written, and the exit status is 1 (as for ``cranedyn run``); 0 when every run
completed.
"""

from __future__ import annotations

import argparse
import functools
import math
import pathlib
import sys

from .common import add_variant_options, usage_error, variant_overrides

__all__ = ["add_parser"]

_BASELINE_NAMES = ("open-loop", "zv", "zvd", "smoother", "lowpass", "pd", "lqr")


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "compare",
        help="run several controllers on one scenario; table + overlay plots",
        description="Run controllers in closed loop on one scenario, on the flexible crane "
        "(ALE-ANCF rope on the scenario's structure) and on the rigid reference pendulum "
        "(same geometry), and write OUT/<model>/<controller>/{summary.json,timeseries.csv}, "
        "OUT/comparison.{md,csv,json} (every metric of every run and the flexible - rigid "
        "differences) and the overlay plots OUT/{sway,payload,trolley_speed,residual_sway}.png "
        "(see docs/control.md). Controllers: " + ", ".join(_BASELINE_NAMES) + ".\n\n"
        "examples:\n"
        "  cranedyn compare paper-straight --out cmp\n"
        "  cranedyn compare paper-curve --controllers open-loop,zv,zvd,lqr --models rigid\n"
        "  cranedyn compare paper-straight --rigid-structure --element-length 6 --dt 0.05 "
        "--out cmp-fast   # quick look\n"
        "  cranedyn compare my-case.toml --period 0.05 --t-end 90",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "scenario",
        nargs="?",
        default="paper-straight",
        help="built-in scenario name or TOML file (default: paper-straight)",
    )
    p.add_argument(
        "--out", default="compare-out", metavar="DIR", help="output folder (default: compare-out)"
    )
    p.add_argument(
        "--controllers",
        default="open-loop,zv,zvd,smoother,pd,lqr",
        help="comma-separated baselines (default: open-loop,zv,zvd,smoother,pd,lqr)",
    )
    p.add_argument(
        "--models",
        default=None,
        help="comma-separated plants: flexible, rigid, windy (the flexible crane in the "
        "wind of paper-straight-wind; docs/wind.md) (default: flexible,rigid; with "
        "[payload] flexible, the crane with its hook block and payload bodies: the rigid "
        "reference pendulum has none)",
    )
    p.add_argument("--period", type=float, default=0.1, help="control period [s] (default: 0.1)")
    p.add_argument(
        "--t-end",
        default="auto",
        help="simulated time [s]; 'auto' (default): motion end + 3 sway periods, "
        "at least the scenario's t_end; 'scenario': the scenario's t_end",
    )
    add_variant_options(
        p,
        element_help="rope element length Ls [m] (coarser = faster)",
        dt_help="integrator time step [s] (default: the scenario's)",
    )
    p.add_argument("--no-plots", action="store_true", help="tables only")
    p.set_defaults(func=_compare)


_fail = functools.partial(usage_error, "compare")


def _compare(args: argparse.Namespace) -> int:
    from ..control.compare import BASELINES, compare
    from ..io.folders import make_output_folder
    from ..scenario import ScenarioError

    names = [n.strip() for n in args.controllers.split(",") if n.strip()]
    bad = [n for n in names if n not in BASELINES]
    if not names or bad:
        return _fail(f"unknown controller(s) {bad or names}; available: {', '.join(BASELINES)}")
    models: tuple[str, ...] | None = None  # None: compare's default for the scenario
    if args.models is not None:
        models = tuple(m.strip() for m in args.models.split(",") if m.strip())
        badm = [m for m in models if m not in ("flexible", "rigid", "windy")]
        if not models or badm:
            return _fail(
                f"unknown model(s) {badm or list(models)}; available: flexible, rigid, windy"
            )
    if not (args.period > 0 and math.isfinite(args.period)):
        return _fail(f"--period = {args.period}: must be > 0 [s]")
    t_end: float | str | None
    if args.t_end == "auto":
        t_end = "auto"
    elif args.t_end == "scenario":
        t_end = None
    else:
        try:
            t_end = t = float(args.t_end)
        except ValueError:
            return _fail(f"--t-end = {args.t_end!r}: a time in s, 'auto' or 'scenario'")
        if not t > 0:
            return _fail(f"--t-end = {t}: must be > 0 [s]")
    ov = variant_overrides(args)
    try:
        make_output_folder(args.out)
        results = compare(
            args.scenario,
            {n: BASELINES[n] for n in names},
            args.out,
            models,
            args.period,
            ov,
            plots=not args.no_plots,
            t_end=t_end,
        )
    except (ScenarioError, FileNotFoundError, ValueError) as err:
        return _fail(" ".join(str(err).split()) or repr(err))
    print((pathlib.Path(args.out) / "comparison.md").read_text(), end="")
    print(f"cranedyn compare: results in {args.out}")
    failed = [
        f"{name} ({model}): {res.status} after t = {res.failure['t']:.4g} s"
        for model, runs in results.items()
        for name, res in runs.items()
        if res.failure is not None
    ]
    if failed:
        print(
            f"cranedyn compare: {len(failed)} run(s) ended early, their results up to the "
            "failure are written: " + "; ".join(failed),
            file=sys.stderr,
        )
        return 1
    return 0
