"""What several subcommands share: the usage-error ending and the quick-variant options."""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_variant_options", "usage_error", "variant_overrides"]


def usage_error(cmd: str, msg: object) -> int:
    """Print ``cranedyn CMD: error: MSG`` on stderr; the exit status of bad input, 2."""
    print(f"cranedyn {cmd}: error: {msg}", file=sys.stderr)
    return 2


def add_variant_options(p: argparse.ArgumentParser, *, element_help: str, dt_help: str) -> None:
    """--rigid-structure, --element-length LS [m] and --dt [s]: a quicker variant of the
    scenario (``variant_overrides`` turns them into scenario overrides)."""
    p.add_argument(
        "--rigid-structure",
        action="store_true",
        help="a rigid straight track instead of the T8063 structure (faster)",
    )
    p.add_argument("--element-length", type=float, metavar="LS", help=element_help)
    p.add_argument("--dt", type=float, help=dt_help)


def variant_overrides(args: argparse.Namespace) -> dict[str, object]:
    """The dotted scenario overrides of ``add_variant_options``' options (those given)."""
    ov: dict[str, object] = {}
    if args.rigid_structure:
        ov["structure.model"] = "rigid"
    if args.element_length:
        ov["rope.element_length"] = args.element_length
    if args.dt:
        ov["solver.dt"] = args.dt
    return ov
