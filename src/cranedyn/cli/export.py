"""``cranedyn export DIR --vtk``: a results folder as a ParaView series.

A missing or unreadable results folder is a clear one-line error and exit status 2.
"""

from __future__ import annotations

import argparse

from .common import usage_error


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    e = sub.add_parser(
        "export",
        help="export a results folder for ParaView (--vtk)",
        description="Write DIR/paraview/crane.pvd and one .vtu per output time for the structure "
        "(line cells; point data displacement [m], velocity [m/s]; cell data von_mises [Pa]) "
        "and the rope (polyline; point data displacement [m], velocity [m/s]); with [payload] "
        "the hook block and payload (hexahedra) and slings (lines; cell data part, tension "
        "[N]).\n\n"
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


_fail = usage_error


def _export(args: argparse.Namespace) -> int:
    if not args.vtk:
        return _fail("export", "nothing to export: give a format (--vtk)")
    if args.every < 1:
        return _fail("export", f"--every = {args.every}: must be a positive integer")
    from ..io.vtk import export_vtk  # after the option checks: a bad option answers at once
    from ..viz import ResultsError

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
