"""``cranedyn run``: for now the built-in cable demo."""


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="run the main job (built-in cable demo)")
    p.add_argument("--out", default="results", help="output folder")
    p.set_defaults(func=lambda args: 0)
