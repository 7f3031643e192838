"""``cranedyn run [SCENARIO.toml | BUILTIN] --out DIR``."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "run",
        help="run a crane scenario (default: the built-in paper-straight T8063 case)",
        description="Run a scenario file or a built-in scenario and write results.nc, "
        "timeseries.csv, summary.json and scenario.toml into --out, then the figures into "
        "--out/figures (as `cranedyn plot` does) unless --no-plots. An earlier run's outputs in "
        "--out are replaced; a folder another run is writing is refused.\n\n"
        "exit status: 0 completed, 1 solver failure, 2 refused before the run (bad input, "
        "folder not writable, not enough free space, folder locked), 3 a plausibility limit "
        "reached (rope/structure overloaded, hook on the ground/at the sheave), 4 the "
        "results could not be written (disk full), 128+N interrupted by signal N (130 "
        "Ctrl-C, 143 SIGTERM, 129 SIGHUP); every ending but 2 writes the results so far "
        "and a summary.json saying how (docs/outputs.md).\n\n"
        "examples:\n  cranedyn run                          # paper-straight, into results/\n"
        "  cranedyn run paper-curve --out curve\n  cranedyn run my_case.toml --out my_case",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "scenario",
        nargs="?",
        default="paper-straight",
        help="scenario TOML file or built-in name (see `cranedyn scenarios`)",
    )
    p.add_argument("--out", default="results", help="output folder (default: results)")
    p.add_argument(
        "--t-end",
        type=float,
        default=None,
        help="stop early at this time [s] (0 < t <= scenario.t_end)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-cache", action="store_true", help="rebuild the structure's modes")
    p.add_argument("--no-plots", action="store_true", help="write no figures (see `cranedyn plot`)")
    p.add_argument(
        "--animate", action="store_true", help="also an animation (figures/animation.gif)"
    )
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    # The scenario and the --out folder are checked before ``runner`` is imported: a
    # refusal then costs 0.4 s of CPU instead of 1.7 s (no numba, scipy, h5py; issue 12).
    from ..io.folders import check_writable, make_output_folder
    from ..scenario import ScenarioError, load_any_scenario

    try:
        scenario = load_any_scenario(args.scenario)
    except (ScenarioError, FileNotFoundError) as err:
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 2
    t_stop = scenario.scenario.t_end if args.t_end is None else args.t_end
    if not (0 < t_stop <= scenario.scenario.t_end):
        print(
            f"cranedyn run: error: --t-end = {args.t_end}: must be in (0, "
            f"{scenario.scenario.t_end}] s (the scenario's t_end)",
            file=sys.stderr,
        )
        return 2
    try:  # again in run_scenario (which then finds them done); same message, exit 2
        make_output_folder(args.out)
        check_writable(args.out)
    except ValueError as err:
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 2
    from ..runner import RunRefused, StartError, describe, run_scenario

    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(
            total=t_stop,
            unit="s",
            desc=scenario.scenario.name,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.2f}/{total:.1f} s{postfix}",
        )

        def progress(p):
            bar.set_postfix_str(
                f"steps {p.steps}, Newton {p.newton_iterations}, "
                f"rope elements {p.rope_elements}, real time x{p.real_time_factor:.1f}",
                refresh=False,
            )
            bar.update(p.t - bar.n)  # redraws at most every bar.mininterval

    def warn(msg):
        print(f"cranedyn run: warning: {msg}", file=sys.stderr)

    try:
        outcome = run_scenario(
            scenario,
            args.out,
            progress if bar else None,
            use_cache=not args.no_cache,
            t_stop=t_stop,
            warn=warn,
        )
    except RunRefused as err:
        if bar:
            bar.close()
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 2
    except StartError as err:
        if bar:
            bar.close()
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 1
    finally:
        if bar:
            bar.close()
    s = outcome.summary
    print("\n".join(describe(outcome, scenario, args.out)))
    if outcome.status != "completed":
        lost = s.get("files_not_written") or {}
        if lost:
            for name, why in lost.items():
                print(f"cranedyn run: {name} not written: {why}", file=sys.stderr)
        what = (
            "the results up to t = "
            + f"{s.get('t_end_reached_s') or 0.0:.3f} s are written and readable"
            if "results.nc" not in lost
            else "the results could not be completed"
        )
        print(
            f"cranedyn run: {what}; the run did not finish ({outcome.status}, exit status "
            f"{outcome.exit_code}; docs/outputs.md)",
            file=sys.stderr,
        )
    if args.no_plots:
        pass
    elif outcome.signal is not None or outcome.status in ("out-of-disk", "write-failure"):
        print(f"  figures               skipped (run `cranedyn plot {args.out}`)")
    else:
        _plots(args)
    return outcome.exit_code


def _plots(args: argparse.Namespace) -> None:
    """The figures of the run; a plotting problem is reported but never loses the results."""
    from ..viz import ResultsError, plot_results

    try:
        paths = plot_results(args.out, animate=args.animate)
    except (ResultsError, ValueError, OSError) as err:
        print(
            f"cranedyn run: warning: no figures ({err}); the results are unaffected",
            file=sys.stderr,
        )
        return
    if paths:
        print(f"  figures in            {paths[0].parent.resolve()} ({len(paths)} files)")
