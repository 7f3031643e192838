"""``cranedyn structure`` sub-commands (filled in by the structure work)."""


def add_parser(sub) -> None:
    p = sub.add_parser("structure", help="the crane's steel structure (beam FE model)")
    p.set_defaults(func=lambda args: p.print_help())
