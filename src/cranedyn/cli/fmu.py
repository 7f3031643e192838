"""``cranedyn fmu export``: the crane of a scenario as an FMI 2.0 co-simulation FMU.

Register it with ``add_parser(sub)`` (as ``cranedyn.cli`` does for the other rooms).
A bad scenario, model, option or output file is a one-line error naming it, exit 2.
"""

from __future__ import annotations

import argparse
import functools
import math
import sys

from .common import add_variant_options, usage_error, variant_overrides

__all__ = ["add_parser"]


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    fmt = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser(
        "fmu",
        help="the crane as an FMI co-simulation FMU (fmpy, OpenModelica, OSP, Simulink)",
        description="FMI 2.0 co-simulation FMUs of the crane (docs/fmu.md).",
        epilog="example: cranedyn fmu export paper-straight --out crane.fmu",
        formatter_class=fmt,
    )
    ss = p.add_subparsers(dest="fmu_command", metavar="SUBCOMMAND")

    def bad(args: argparse.Namespace) -> int:
        p.print_help(sys.stderr)
        return _fail("choose a SUBCOMMAND: export")

    p.set_defaults(func=bad)
    pe = ss.add_parser(
        "export",
        help="write the FMU of a scenario",
        description="Write an FMI 2.0 co-simulation FMU of the scenario's crane: inputs "
        "trolley/hoist speed (or acceleration) commands through the drive models of "
        "ClosedLoop; outputs trolley position, rope length, payload position, sway angle "
        "and rate, rope tension, jib-tip deflection, peak von Mises stress, drive powers; "
        "parameters payload mass, initial trolley position and rope length, drive limits, "
        "structure damping, internal step (docs/fmu.md lists them with units). The FMU "
        "runs cranedyn in the host's Python (the same minor version as this one: "
        f"{sys.version_info.major}.{sys.version_info.minor}); it records where this "
        "cranedyn and its packages are, to find them when the host's Python lacks them.\n\n"
        "examples:\n"
        "  cranedyn fmu export paper-straight --out crane.fmu\n"
        "  cranedyn fmu export paper-straight --model rigid --out pendulum.fmu\n"
        "  cranedyn fmu export my-case.toml --rigid-structure --element-length 3 --out fast.fmu",
        formatter_class=fmt,
    )
    pe.add_argument(
        "scenario",
        nargs="?",
        default="paper-straight",
        help="built-in scenario name or TOML file (default: paper-straight); its crane, "
        "rope, payload and solver settings; its motion gives the start only",
    )
    pe.add_argument("--out", default="crane.fmu", help="the FMU file, *.fmu (default: crane.fmu)")
    pe.add_argument(
        "--model",
        choices=("flexible", "rigid"),
        default="flexible",
        help="flexible: the scenario's ALE-ANCF rope on its structure; rigid: the rigid "
        "reference pendulum (default: flexible)",
    )
    add_variant_options(
        pe,
        element_help="rope element length Ls [m]",
        dt_help="default internal integrator step [s] (the scenario's)",
    )
    pe.add_argument(
        "--step-size",
        type=float,
        default=0.1,
        help="suggested communication step of the DefaultExperiment [s] (default: 0.1)",
    )
    pe.set_defaults(func=_export)


_fail = functools.partial(usage_error, "fmu")


def _export(args: argparse.Namespace) -> int:
    import pathlib

    from ..scenario import ScenarioError

    if not args.out.endswith(".fmu"):
        return _fail(f"--out {args.out!r}: the FMU's file name must end in .fmu")
    for name in ("element_length", "dt", "step_size"):
        v = getattr(args, name)
        if v is not None and not (math.isfinite(v) and v > 0):
            return _fail(f"--{name.replace('_', '-')} = {v!r}: must be > 0")
    out = pathlib.Path(args.out)
    parent = out.resolve().parent
    if out.is_dir():
        return _fail(f"--out {args.out!r} is a folder; give a file name ending in .fmu")
    if parent.exists() and not parent.is_dir():
        return _fail(f"--out {args.out!r}: {parent} is not a folder")
    ov = variant_overrides(args)
    from ..fmu import export_fmu

    try:
        path = export_fmu(args.scenario, out, args.model, overrides=ov, step_size=args.step_size)
    except (ScenarioError, FileNotFoundError, ValueError) as err:
        return _fail(" ".join(str(err).split()) or repr(err))
    except OSError as err:
        return _fail(f"--out {args.out!r}: cannot write it: {err.strerror or err}")
    print(
        f"cranedyn fmu export: wrote {path} ({args.model} model, {path.stat().st_size} bytes); "
        f"it runs in Python {sys.version_info.major}.{sys.version_info.minor} with cranedyn "
        "importable (docs/fmu.md)"
    )
    return 0
