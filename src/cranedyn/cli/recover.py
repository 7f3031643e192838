"""``cranedyn recover DIR``: the results folder of a run that was killed."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``cranedyn recover DIR``: the results folder of a run that was killed."""
    p = sub.add_parser(
        "recover",
        help="turn a killed run's results.nc.part into a results folder (status 'killed')",
        description="A run killed outright (SIGKILL, out of memory, a crash) leaves "
        "DIR/results.nc.part (its outputs up to the last flush), scenario.toml and a "
        "summary.json that still says 'running'. `recover` writes results.nc, "
        "timeseries.csv and a summary.json whose status is 'killed' from it (a folder "
        "that a live run still holds is refused).\n\n"
        "exit status: 0 recovered, 1 results.nc.part unreadable, 2 nothing to recover "
        "(no such folder, no results.nc.part, the run finished, or it is still running).\n\n"
        "examples:\n  cranedyn recover results\n"
        "  cranedyn recover my_case && cranedyn plot my_case",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("folder", help="the output folder of the killed run")
    p.set_defaults(func=_recover)


def _recover(args: argparse.Namespace) -> int:
    from ..io.recover import RecoverError, recover

    try:
        s = recover(args.folder)
    except RecoverError as err:
        print(f"cranedyn recover: error: {err}", file=sys.stderr)
        return err.exit
    print(
        f"cranedyn recover {args.folder}: killed run recovered up to t = {s['t_end_reached_s']:.3f} s "
        f"({s['comparison_points']} outputs): results.nc, timeseries.csv, summary.json"
    )
    return 0
