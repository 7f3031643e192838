"""``cranedyn plot DIR``: the figures of a results folder.

A missing or unreadable results folder is a clear one-line error and exit status 2.
"""

from __future__ import annotations

import argparse
import sys

from .common import usage_error


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "plot",
        help="figures (PNG) of a `cranedyn run` results folder",
        description="Write the figures of a results folder into DIR/figures: payload path and "
        "height vs ideal, rope length/elements, rope tension, cab x and jib-tip z displacements, "
        "peak von Mises stress, snapshots of the deformed crane, the von Mises field at the jib "
        "tip's peak deflection (see docs/outputs.md).\n\n"
        "examples:\n  cranedyn run --out results && cranedyn plot results\n"
        "  cranedyn plot results --animate          # also figures/animation.gif",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "folder", metavar="DIR", help="results folder written by `cranedyn run --out DIR`"
    )
    p.add_argument(
        "--animate", action="store_true", help="also an animation of the crane and rope (GIF)"
    )
    p.add_argument(
        "--format",
        default="png",
        choices=("png", "pdf", "svg"),
        help="figure file format (default: png)",
    )
    p.add_argument(
        "--dpi", type=int, default=120, help="resolution of raster figures (default: 120)"
    )
    p.add_argument(
        "--scale",
        type=float,
        default=None,
        help="structure displacement scale in the crane pictures (default: automatic)",
    )
    p.add_argument("--snapshots", type=int, default=6, help="number of snapshot times (default: 6)")
    p.add_argument(
        "--max-frames",
        type=int,
        default=120,
        help="at most this many animation frames (time steps are thinned; default: 120)",
    )
    p.set_defaults(func=_plot)


_fail = usage_error


def _plot(args: argparse.Namespace) -> int:
    for name, v in (
        ("--snapshots", args.snapshots),
        ("--max-frames", args.max_frames),
        ("--dpi", args.dpi),
    ):
        if v < 1:
            return _fail("plot", f"{name} = {v}: must be a positive integer")
    if args.scale is not None and not args.scale > 0:
        return _fail("plot", f"--scale = {args.scale}: must be positive")
    from ..viz import ResultsError, plot_results  # after the option checks (answer at once)

    notes: list = []
    try:
        paths = plot_results(
            args.folder,
            animate=args.animate,
            fmt=args.format,
            dpi=args.dpi,
            scale=args.scale,
            snapshots=args.snapshots,
            max_frames=args.max_frames,
            notes=notes,
        )
    except ResultsError as err:
        return _fail("plot", str(err))
    for n in notes:
        print(f"cranedyn plot: note: {n}", file=sys.stderr)
    print(f"cranedyn plot: {len(paths)} files in {paths[0].parent if paths else args.folder}")
    for p in paths:
        print(f"  {p.name}")
    return 0
