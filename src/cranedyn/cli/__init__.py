"""The ``cranedyn`` command line: thin, it parses arguments and calls the package's rooms.

One module per command in this package, each with ``add_parser(subparsers)`` that
registers its sub-command and sets ``func`` on it; ``main`` only dispatches. The rooms
below (scenario, structure, cable, control, io, viz, ...) never import ``cranedyn.cli``.

The command modules import only the standard library at module level; the physics
(numpy, numba, xarray, matplotlib, through the rooms) is imported inside each
command's ``func``, so ``cranedyn --help`` and a bad argument answer at once.
"""

from __future__ import annotations

import argparse
import os
import sys

# One BLAS thread per run unless the user says otherwise: the per-step products are
# small (a few MB) and thread hand-offs cost more than they save; studies parallelise
# across runs instead.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from .. import __version__  # noqa: E402 (after the thread settings, which must come first)
from . import (  # noqa: E402
    cable,
    campaign,
    control,
    export,
    fmu,
    plot,
    recover,
    run,
    scenario,
    structure,
    verify,
)

# in the order `cranedyn --help` lists them
COMMANDS = (run, recover, cable, scenario, structure, verify, plot, export, control, campaign, fmu)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="cranedyn",
        description="Flexible multibody dynamics of tower cranes (SI units).",
    )
    parser.add_argument("--version", action="version", version=f"cranedyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


# Exit status when the reader of stdout went away (``cranedyn ... | head``): 128 +
# SIGPIPE (13), what a shell reports for a C tool killed by SIGPIPE in the same place,
# so ``set -o pipefail`` scripts treat cranedyn like ``cat``/``seq``. Quiet: no message.
EXIT_BROKEN_PIPE = 141


def main(argv: list[str] | None = None) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)  # --help prints here: inside the try too
        if not getattr(args, "func", None):
            parser.print_help()
            rc = 0
        else:
            rc = int(args.func(args) or 0)
        # a closed pipe shows at the flush; at interpreter exit it would be an
        # "Exception ignored" message instead of this quiet exit
        sys.stdout.flush()
        return rc
    except KeyboardInterrupt:
        print("cranedyn: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The Python docs' recipe (library/signal, "Note on SIGPIPE"): point stdout at
        # devnull so the final flush at exit cannot raise again.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError):  # stdout without a file descriptor (embedded use)
            pass
        return EXIT_BROKEN_PIPE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
