"""``cranedyn campaign``: run a campaign of many cases, or report on one.

* ``cranedyn campaign FILE|BUILTIN --out DIR [--workers N | --scheduler ADDRESS | --serial]``
* ``cranedyn campaign report DIR``: box plots, paired differences, tornado plots;
* ``cranedyn campaign show NAME``: print a built-in campaign file;
* ``cranedyn campaign check FILE``: validate a campaign file and count its cases.

Exit status: 0 every case completed; 1 some case failed or ended early (each recorded
with its message, the others ran); 2 bad input (the field named), nothing ran;
130 Ctrl-C / 143 SIGTERM (what finished is kept; rerun the same command to resume).
"""

from __future__ import annotations

import argparse
import signal
import sys

from .common import usage_error

__all__ = ["add_parser"]

_DESCRIPTION = """\
Run a campaign: a base scenario and factors (scenario keys, sensor noise, controller
parameters) sampled on a grid, a Latin hypercube or Monte Carlo, every sample run with
every controller on every plant (a paired design), on this machine's cores (a Dask
LocalCluster, --workers N) or any Dask cluster (--scheduler ADDRESS). Each case writes
DIR/cases/<id>/ (its results and case.json); the campaign writes DIR/cases.parquet
(one row per case), DIR/campaign.nc (a Dataset with a 'case' dimension) and
DIR/campaign.json (what ran, versions, seeds, failures). Rerunning the same command
skips the cases that finished. See docs/campaigns.md.

  cranedyn campaign FILE|BUILTIN --out DIR   run (built-ins: baselines, baselines-quick)
  cranedyn campaign report DIR               figures and tables of a campaign folder
  cranedyn campaign show NAME                print a built-in campaign file
  cranedyn campaign check FILE               validate a campaign file, count its cases

examples:
  cranedyn campaign baselines-quick --out quick --workers 2
  cranedyn campaign show baselines > mine.toml
  cranedyn campaign mine.toml --out mine --scheduler tcp://10.0.0.5:8786
  cranedyn campaign report mine
"""


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "campaign",
        help="run many cases (a design over scenario keys, controllers, seeds) with Dask",
        description=_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "file", metavar="FILE|BUILTIN|report|show|check", help="campaign file or built-in"
    )
    p.add_argument("target", nargs="?", metavar="DIR|NAME", help="for report, show, check")
    p.add_argument("--out", metavar="DIR", help="output folder (run)")
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="LocalCluster worker processes (default: CPU count)",
    )
    where.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler's address")
    where.add_argument("--serial", action="store_true", help="run the cases in this process")
    p.add_argument("--no-resume", action="store_true", help="run every case again")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--metric",
        action="append",
        metavar="NAME",
        help="report: metric(s) to plot (default: residual_sway_deg, tracking_rmse, peak_sway_deg)",
    )
    p.add_argument(
        "--baseline", metavar="CONTROLLER", help="report: the paired differences' reference"
    )
    p.set_defaults(func=_main)


def _fail(msg: object) -> int:
    return usage_error("campaign", " ".join(str(msg).split()))  # one line


def _main(args: argparse.Namespace) -> int:
    if args.file == "report" and args.target:
        return _report(args)
    if args.file == "show" and args.target:
        return _show(args)
    if args.file == "check" and args.target:
        return _check(args)
    if args.target:
        return _fail(f"unexpected argument {args.target!r} (a run takes FILE --out DIR)")
    return _run(args)


def _load(name: str):  # -> Campaign
    import pathlib

    from ..campaign import Campaign, builtin_campaign_names

    if name in builtin_campaign_names() and not pathlib.Path(name).exists():
        return Campaign.builtin(name)
    return Campaign.from_file(name)


def _show(args: argparse.Namespace) -> int:
    from ..campaign import builtin_campaign_names, builtin_campaign_text

    if args.target not in builtin_campaign_names():
        return _fail(
            f"unknown built-in campaign {args.target!r}; available: {', '.join(builtin_campaign_names())}"
        )
    sys.stdout.write(builtin_campaign_text(args.target))
    return 0


def _check(args: argparse.Namespace) -> int:
    from ..campaign import CampaignError

    try:
        c = _load(args.target)
    except CampaignError as err:
        return _fail(err)
    refused = [k for k in c.cases if k.error]
    s = c.spec
    print(
        f"{args.target}: valid campaign {c.name!r}: {len(c.cases)} cases ({s.n_samples} samples "
        f"x {s.design.replicates} replicates x {s.n_arms} controller/plant arms, {s.design.type})"
    )
    if refused:
        print(
            f"  {len(refused)} sampled case(s) the scenario refuses (recorded as failed when run):"
        )
        for k in refused[:10]:
            print(f"  case {k.case_id} {k.factors}: {k.error}")
    return 0


def _run(args: argparse.Namespace) -> int:
    if not args.out:
        return _fail("--out DIR: missing (the campaign's output folder)")
    if args.workers is not None and not 1 <= args.workers <= 4096:
        return _fail(f"--workers = {args.workers}: allowed 1 .. 4096")
    from ..campaign import CampaignError, CampaignInterrupted, CampaignRefused

    try:
        c = _load(args.file)
    except CampaignError as err:
        return _fail(err)

    got_term: list[int] = []

    def term(signum, frame):  # SIGTERM stops like Ctrl-C: what finished is kept
        got_term.append(signum)
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, term)
    try:
        result = c.run(
            args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            serial=args.serial,
            progress=not args.quiet,
            resume=not args.no_resume,
        )
    except CampaignRefused as err:
        return _fail(err)
    except OSError as err:  # a scheduler that cannot be reached
        return _fail(f"--scheduler = {args.scheduler!r}: {err}" if args.scheduler else str(err))
    except CampaignInterrupted as err:
        result = err.result
    finally:
        signal.signal(signal.SIGTERM, old)
    n = result.counts
    print(
        f"cranedyn campaign {c.name}: {result.status}: {n.get('completed', 0)} of {n['cases']} "
        f"cases completed ({n['run']} run now, {n['skipped']} done before), "
        f"{n['cases'] - n.get('completed', 0) - n['pending']} failed, {n['pending']} not run"
    )
    for f in result.info.get("failures", [])[:10]:
        print(
            f"  case {f['case']} ({f['controller']}, {f['plant']}): {f['status']}: {f['message'][:200]}"
        )
    print(f"  results in {args.out} (cases.parquet, campaign.nc, campaign.json)")
    if result.status == "interrupted":
        print("  interrupted: run the same command again to resume", file=sys.stderr)
        return 143 if got_term else 130
    return 0 if n.get("completed", 0) == n["cases"] else 1


def _report(args: argparse.Namespace) -> int:
    from ..campaign.report import ReportError, report

    try:
        files = report(args.target, metrics=args.metric, baseline=args.baseline)
    except ReportError as err:
        return _fail(err)
    print((files["markdown"]).read_text(), end="")
    print(f"cranedyn campaign report: figures and tables in {files['folder']}")
    return 0
