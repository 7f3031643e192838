"""``cranedyn verify [--quick] [--json FILE]``: the verification table."""

from __future__ import annotations

import argparse
import json


def add_parser(sub) -> None:
    p = sub.add_parser(
        "verify",
        help="run the verification cases and print case, reference, cranedyn, error, pass/fail",
        description="Compare cranedyn with independent references (closed forms, ODEs solved "
        "to tight tolerance, the full FE model, finite differences, energy balance).\n\n"
        "examples:\n  cranedyn verify --quick\n  cranedyn verify --json verify.json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--quick", action="store_true", help="only the fast cases (about a minute)")
    p.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    p.set_defaults(func=_verify)


def _verify(args) -> int:
    from .verify.cases import run_cases

    rows = run_cases(quick=args.quick)
    w = max(len(o.case.name) for o in rows)
    print(f"{'case':<{w}}  {'reference':>14}  {'cranedyn':>14}  {'error':>9}  {'tol':>7}  result")
    for o in rows:
        print(f"{o.case.name:<{w}}  {o.reference:>14.7g}  {o.value:>14.7g}  {o.error:>9.2e}  "
              f"{o.case.tolerance:>7.0e}  {'pass' if o.passed else 'FAIL'}   [{o.case.unit}; vs {o.case.reference}]")
    n_fail = sum(not o.passed for o in rows)
    print(f"{len(rows) - n_fail} passed, {n_fail} failed")
    if args.json:
        with open(args.json, "w") as f:
            json.dump([{"case": o.case.name, "reference_kind": o.case.reference, "unit": o.case.unit,
                        "reference": o.reference, "cranedyn": o.value, "error": o.error,
                        "tolerance": o.case.tolerance, "passed": o.passed, "seconds": o.seconds}
                       for o in rows], f, indent=2)
    return 0 if n_fail == 0 else 1

