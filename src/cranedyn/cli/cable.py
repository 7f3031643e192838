"""``cranedyn demo``: the built-in standalone cable demo (the 60 m rope pendulum)."""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import sys

from .. import __version__

# Not `results`, the default of `cranedyn run`: the demo must never replace a run.
DEFAULT_OUT = "demo-results"
DEMO_CASE = "rope-pendulum"  # the "case" key of the demo's own summary.json


def check_out(folder: str | os.PathLike[str]) -> str | None:
    """Why the demo may not write into ``folder`` (None if it may).

    The demo writes results.nc and summary.json. A folder that holds either, and is
    not an earlier demo's (its summary.json says case = "rope-pendulum"), is taken as
    a `cranedyn run` results folder (or something else of the user's) and refused:
    a run costs minutes, the demo seconds, so choosing another --out is the cheap fix
    and no --force is offered."""
    out = pathlib.Path(folder)
    if out.exists() and not out.is_dir():
        return f"--out = {str(folder)!r} is a file, not a folder; give a folder (default: {DEFAULT_OUT})"
    summary = out / "summary.json"
    case = None
    if summary.is_file():
        try:
            case = json.loads(summary.read_text()).get("case")
        except (OSError, ValueError, AttributeError):
            case = None
    if case == DEMO_CASE:
        return None
    held = [n for n in ("results.nc", "summary.json") if (out / n).exists()]
    if held:
        return (
            f"--out = {str(folder)!r} already holds {' and '.join(held)} of a `cranedyn run` "
            f"(or of something other than this demo), which the demo would overwrite; "
            f"give another --out (default: {DEFAULT_OUT})"
        )
    return None


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "demo",
        help="the standalone cable demo: the 60 m rope pendulum",
        description="Run the built-in cable demo: the T8063's 60 m hoisting rope with its\n"
        "30.44 kN hook swinging from the trolley; prints the period against the\n"
        "heavy-string reference and saves results.nc and summary.json into --out\n"
        f"(default {DEFAULT_OUT}/). A folder holding a `cranedyn run`'s results.nc or\n"
        "summary.json is refused (exit 2), never overwritten.\n\n"
        "example: cranedyn demo --out demo --elements 20",
        formatter_class=lambda prog: __import__("argparse").RawDescriptionHelpFormatter(prog),
    )
    p.add_argument(
        "--out",
        default=DEFAULT_OUT,
        help=f"output folder (default: {DEFAULT_OUT}); a `cranedyn run` results folder "
        "is refused, never overwritten",
    )
    p.add_argument("--elements", type=int, default=10, help="rope elements (default 10)")
    p.add_argument("--t-end", type=float, default=35.0, help="simulated time [s] (default 35)")
    p.add_argument("--dt", type=float, default=0.02, help="time step [s] (default 0.02)")
    p.add_argument(
        "--amplitude", type=float, default=0.02, help="initial swing angle [rad] (default 0.02)"
    )
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from ..cable.demo import rope_pendulum
    from ..io.cable_results import write_cable_netcdf
    from ..io.folders import make_output_folder

    # the folder is checked before the work, so a refused --out costs nothing; it is
    # made only after the arguments passed rope_pendulum's checks (no empty folder left
    # behind by a bad --elements)
    why = check_out(args.out)
    if why is not None:
        print(f"cranedyn demo: error: {why}", file=sys.stderr)
        return 2
    try:
        demo = rope_pendulum(args.elements, args.t_end, args.dt, args.amplitude)
        out = make_output_folder(args.out)
    except ValueError as err:
        print(f"cranedyn demo: error: {err}", file=sys.stderr)
        return 2
    # the period needs two upward zero crossings of the hook, the second at ~1.25
    # periods (~19 s): a shorter run measures none, reported as null, not NaN
    measured = math.isfinite(demo.period)
    rel_err = demo.period / demo.period_reference - 1.0 if measured else None
    summary = {
        "case": DEMO_CASE,
        "cranedyn_version": __version__,
        "elements": args.elements,
        "dt_s": args.dt,
        "t_end_s": args.t_end,
        "period_s": demo.period if measured else None,
        "period_reference_s": demo.period_reference,
        "period_relative_error": rel_err,
        "steps": demo.result.stats.steps,
        "newton_iterations": demo.result.stats.newton_iterations,
        "wall_time_s": demo.wall_time,
    }
    # summary.json first: it marks the folder as the demo's, so a rerun may refresh it
    # even if writing results.nc fails half-way
    try:
        (out / "summary.json").write_text(json.dumps(summary, indent=2))
        nc = write_cable_netcdf(
            demo.result,
            out / "results.nc",
            attrs={"case": DEMO_CASE, "cranedyn_version": __version__},
        )
    except OSError as e:
        print(
            f"cranedyn demo: error: --out = {str(args.out)!r}: cannot write the results "
            f"({e.strerror or e})",
            file=sys.stderr,
        )
        return 2
    print("cranedyn rope pendulum: 60 m rope (r = 10 mm, E = 50 GPa), hook 30.44 kN")
    if measured:
        print(f"  period        {demo.period:.5f} s")
    else:
        print(
            f"  period        not measured: --t-end = {args.t_end:g} s holds fewer than two "
            f"upward zero crossings (give --t-end > {1.3 * demo.period_reference:.0f} s)"
        )
    print(f"  reference     {demo.period_reference:.5f} s  (heavy extensible string)")
    if measured:
        print(f"  error         {100 * (rel_err or 0.0):+.4f} %")
    print(
        f"  steps         {demo.result.stats.steps}  "
        f"(Newton iterations {demo.result.stats.newton_iterations}), wall {demo.wall_time:.2f} s"
    )
    print(f"  results       {nc}  and  {out / 'summary.json'}")
    return 0
