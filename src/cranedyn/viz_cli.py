"""``cranedyn plot DIR`` (figures) and ``cranedyn export DIR --vtk`` (ParaView series).

Register both with ``add_parser(sub)``. A missing or unreadable results folder is a
clear one-line error and exit status 2.
"""

from __future__ import annotations

import argparse
import sys


def add_parser(sub) -> None:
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

    e = sub.add_parser(
        "export",
        help="export a results folder for ParaView (--vtk)",
        description="Write DIR/paraview/crane.pvd and one .vtu per output time for the structure "
        "(line cells; point data displacement [m], velocity [m/s]; cell data von_mises [Pa]) "
        "and the rope (polyline; point data displacement [m], velocity [m/s]).\n\n"
        "examples:\n  cranedyn export results --vtk\n  cranedyn export results --vtk --every 10",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    e.add_argument(
        "folder", metavar="DIR", help="results folder written by `cranedyn run --out DIR`"
    )
    e.add_argument(
        "--vtk", action="store_true", help="ParaView time series (.vtu + .pvd) [the only format]"
    )
    e.add_argument(
        "--every", type=int, default=1, help="export every N-th output time (default: 1)"
    )
    e.set_defaults(func=_export)


def _fail(cmd: str, msg: str) -> int:
    print(f"cranedyn {cmd}: error: {msg}", file=sys.stderr)
    return 2


def _plot(args) -> int:
    from .viz import ResultsError, plot_results

    for name, v in (
        ("--snapshots", args.snapshots),
        ("--max-frames", args.max_frames),
        ("--dpi", args.dpi),
    ):
        if v < 1:
            return _fail("plot", f"{name} = {v}: must be a positive integer")
    if args.scale is not None and not args.scale > 0:
        return _fail("plot", f"--scale = {args.scale}: must be positive")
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


def _export(args) -> int:
    from .io.vtk import export_vtk
    from .viz import ResultsError

    if not args.vtk:
        return _fail("export", "nothing to export: give a format (--vtk)")
    if args.every < 1:
        return _fail("export", f"--every = {args.every}: must be a positive integer")
    try:
        pvd = export_vtk(args.folder, every=args.every)
    except ResultsError as err:
        return _fail("export", str(err))
    except OSError as err:  # e.g. DIR/paraview is a file, or the folder is read-only
        where = f" ({err.filename})" if err.filename else ""
        return _fail(
            "export",
            f"cannot write the ParaView series{where}: {err.strerror or err}; "
            f"allowed: a results folder whose paraview/ can be created and written",
        )
    n = len(list(pvd.parent.glob("*.vtu")))
    print(f"cranedyn export: {n} .vtu files and {pvd.name} in {pvd.parent}")
    print(f"  open {pvd} in ParaView (structure: Warp By Vector 'displacement')")
    return 0
