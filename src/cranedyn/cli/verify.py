"""``cranedyn verify [--quick] [--json FILE]``: the verification table."""

from __future__ import annotations

import argparse
import functools
import json
import pathlib

from .common import usage_error


def _counts() -> tuple[int, int]:
    """(fast cases, all cases), read from the case list so the help never goes stale."""
    from ..verify.cases import CASES  # every room, ~4 s of CPU: only when help is printed

    return sum(c.quick for c in CASES), len(CASES)


class _CountsHelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Fills ``{n_quick}`` / ``{n_all}`` into the description and the option help when
    the help is printed, not when the parser is built: every ``cranedyn`` command builds
    this parser, and reading the case list imports ``verify.cases`` and through it every
    room (numba, scipy.signal, xarray, the controllers: ~4 s of CPU, 3x what a bad
    scenario file needs to be refused)."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        return super()._fill_text(_with_counts(text), width, indent)

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = super()._get_help_string(action)
        return None if text is None else _with_counts(text)


def _with_counts(text: str) -> str:
    if "{n_" not in text:
        return text
    n_quick, n_all = _counts()
    return text.replace("{n_quick}", str(n_quick)).replace("{n_all}", str(n_all))


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    # Measured (2-core machine, shared): warm, --quick 5.7 s and all cases 8.6 s wall;
    # the first run after installing also compiles the Numba kernels: --quick 13 s
    # wall, then all cases 20 s of CPU, 67 s wall on the loaded machine. No fixed time is printed: it depends on the machine and
    # on that cache, so the help states the case counts and the orders of magnitude.
    p = sub.add_parser(
        "verify",
        help="run the verification cases and print case, reference, cranedyn, error, pass/fail",
        description="Compare cranedyn with independent references (closed forms, ODEs solved\n"
        "to tight tolerance, the full FE model, finite differences, energy balance).\n"
        "All {n_all} cases take seconds once the Numba kernels are compiled and cached; the\n"
        "first run after installing compiles them too (up to about a minute on 2 cores).\n\n"
        "examples:\n  cranedyn verify --quick\n  cranedyn verify --json verify.json",
        formatter_class=_CountsHelpFormatter,
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="only the {n_quick} fast cases of the {n_all} (skips the crane and "
        "shaper time histories)",
    )
    p.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    p.set_defaults(func=_verify)


_fail = functools.partial(usage_error, "verify")


def _json_target_problem(name: str) -> str | None:
    """Why --json FILE cannot be written (None if it looks writable); checked before
    the cases run so a bad path costs no waiting."""
    path = pathlib.Path(name)
    if path.is_dir():
        return (
            f"--json = {name!r} is a folder; give a file name, e.g. {str(path / 'verify.json')!r}"
        )
    parent = path.parent
    if not parent.is_dir():
        return f"--json = {name!r}: {str(parent)!r} is not an existing folder"
    return None


def _verify(args: argparse.Namespace) -> int:
    from ..verify.cases import run_cases

    if args.json:
        why = _json_target_problem(args.json)
        if why:
            return _fail(why)
    rows = run_cases(quick=args.quick)
    w = max(len(o.case.name) for o in rows)
    print(f"{'case':<{w}}  {'reference':>14}  {'cranedyn':>14}  {'error':>9}  {'tol':>7}  result")
    for o in rows:
        print(
            f"{o.case.name:<{w}}  {o.reference:>14.7g}  {o.value:>14.7g}  {o.error:>9.2e}  "
            f"{o.case.tolerance:>7.0e}  {'pass' if o.passed else 'FAIL'}   [{o.case.unit}; vs {o.case.reference}]"
        )
    n_fail = sum(not o.passed for o in rows)
    print(f"{len(rows) - n_fail} passed, {n_fail} failed")
    if args.json:
        try:
            with open(args.json, "w") as f:
                json.dump(
                    [
                        {
                            "case": o.case.name,
                            "reference_kind": o.case.reference,
                            "unit": o.case.unit,
                            "reference": o.reference,
                            "cranedyn": o.value,
                            "error": o.error,
                            "tolerance": o.case.tolerance,
                            "passed": o.passed,
                            "seconds": o.seconds,
                        }
                        for o in rows
                    ],
                    f,
                    indent=2,
                )
        except OSError as e:
            return _fail(
                f"--json = {args.json!r}: cannot write it ({e.strerror or e}); the table above "
                "is complete"
            )
    return 0 if n_fail == 0 else 1
