"""``cranedyn scenarios``: list, show and check scenarios.

* ``cranedyn scenarios`` (or ``scenarios list``): the built-in scenarios;
* ``cranedyn scenarios show NAME``: print the complete, commented TOML of a built-in
  (redirect it to a file to start a scenario of your own);
* ``cranedyn scenarios check FILE``: validate a scenario file; prints a summary of the
  motion, or every problem found (exit status 2).

examples:
  cranedyn scenarios
  cranedyn scenarios show paper-straight > my_case.toml
  cranedyn scenarios check my_case.toml && cranedyn run my_case.toml --out my_case
"""

from __future__ import annotations

import argparse
import sys

_DESCRIPTION = """\
List the built-in scenarios, print the complete TOML of one, or check a scenario file.

  cranedyn scenarios               list the built-in scenarios
  cranedyn scenarios show NAME     print the complete, commented TOML of a built-in
                                   (redirect it to a file to start a scenario of your own)
  cranedyn scenarios check FILE    validate a scenario file: a summary of the motion, or
                                   every problem found, each naming its key (exit status 2)

Every key with its unit, default and allowed range: docs/scenarios.md.

examples:
  cranedyn scenarios
  cranedyn scenarios show paper-straight > my_case.toml
  cranedyn scenarios check my_case.toml && cranedyn run my_case.toml --out my_case
"""

_CHECK_DESCRIPTION = """\
Validate a scenario file: exit status 0 and a summary of the motion, or exit status 2
and every problem found, each naming its key, the value found and what is allowed.
Only a regular file of UTF-8 text of at most 8 MiB is read (a CSV table: at most
16 MiB and 50000 rows); see docs/scenarios.md, "Limits".

example:
  cranedyn scenarios check my_case.toml
"""


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "scenarios",
        help="list, show and check scenarios",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.set_defaults(func=_list)
    ssub = p.add_subparsers(dest="scenarios_command", metavar="ACTION")
    pl = ssub.add_parser("list", help="list the built-in scenarios")
    pl.set_defaults(func=_list)
    ps = ssub.add_parser("show", help="print the TOML of a built-in scenario")
    ps.add_argument("name", help="built-in scenario name (see `cranedyn scenarios`)")
    ps.set_defaults(func=_show)
    pc = ssub.add_parser(
        "check",
        help="validate a scenario TOML file",
        description=_CHECK_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    pc.add_argument("file", help="scenario file (.toml)")
    pc.set_defaults(func=_check)


def _list(args: argparse.Namespace) -> int:
    from ..scenario.builtin import builtin_names, builtin_scenario

    for name in builtin_names():
        s = builtin_scenario(name)
        print(f"{name:16s} {s.scenario.description}")
    return 0


def _show(args: argparse.Namespace) -> int:
    from ..scenario.builtin import builtin_names, builtin_toml

    try:
        sys.stdout.write(builtin_toml(args.name))
    except KeyError:
        print(
            f"cranedyn scenarios show: unknown scenario {args.name!r}; available: "
            f"{', '.join(builtin_names())}",
            file=sys.stderr,
        )
        return 2
    return 0


def _check(args: argparse.Namespace) -> int:
    from ..scenario import ScenarioError, load_any_scenario

    try:
        s = load_any_scenario(args.file, builtins=False)
        from ..scenario.build import motion_laws  # the physics: only for a valid file

        trolley, rope = motion_laws(s)  # (reads the CSV tables again)
    except ScenarioError as err:
        print(f"cranedyn scenarios check: {err}", file=sys.stderr)
        return 2
    import numpy as np

    t = np.linspace(0.0, s.scenario.t_end, 2001)
    x = trolley.sample(t)[0]
    L = rope.sample(t)[0]
    print(f"{args.file}: valid scenario {s.scenario.name!r}")
    print(f"  t_end {s.scenario.t_end:g} s, dt {s.solver.dt:g} s ({s.solver.scheme})")
    print(f"  trolley {x[0]:.3f} m -> {x[-1]:.3f} m (range {x.min():.3f} .. {x.max():.3f} m)")
    print(f"  rope    {L[0]:.3f} m -> {L[-1]:.3f} m (range {L.min():.3f} .. {L.max():.3f} m)")
    print(f"  motion ends at t = {max(trolley.t_end, rope.t_end):g} s")
    return 0
