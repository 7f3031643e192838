"""``cranedyn run [SCENARIO.toml | BUILTIN] --out DIR``."""

from __future__ import annotations

import argparse
import pathlib
import sys


def add_parser(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run a crane scenario (default: the built-in paper-straight T8063 case)",
        description="Run a scenario file or a built-in scenario and write results.nc, "
        "timeseries.csv, summary.json and scenario.toml into --out, then the figures into "
        "--out/figures (as `cranedyn plot` does) unless --no-plots.\n\n"
        "examples:\n  cranedyn run                          # paper-straight, into results/\n"
        "  cranedyn run paper-curve --out curve\n  cranedyn run my_case.toml --out my_case",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("scenario", nargs="?", default="paper-straight",
                   help="scenario TOML file or built-in name (see `cranedyn scenarios`)")
    p.add_argument("--out", default="results", help="output folder (default: results)")
    p.add_argument("--t-end", type=float, default=None,
                   help="stop early at this time [s] (0 < t <= scenario.t_end)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-cache", action="store_true", help="rebuild the structure's modes")
    p.add_argument("--no-plots", action="store_true", help="write no figures (see `cranedyn plot`)")
    p.add_argument("--animate", action="store_true", help="also an animation (figures/animation.gif)")
    p.set_defaults(func=_run)


def load(name_or_path: str):
    """A validated Scenario from a built-in name or a TOML file (ScenarioError if bad)."""
    from .scenario import builtin_names, builtin_scenario, load_scenario

    if name_or_path in builtin_names():
        return builtin_scenario(name_or_path)
    path = pathlib.Path(name_or_path)
    if not path.exists():
        raise FileNotFoundError(
            f"scenario {name_or_path!r}: no such file and not a built-in "
            f"(built-ins: {', '.join(builtin_names())})")
    return load_scenario(path)


def _run(args) -> int:
    from .io.folders import make_output_folder
    from .runner import StartError, run_scenario
    from .scenario import ScenarioError

    try:
        scenario = load(args.scenario)
    except (ScenarioError, FileNotFoundError) as err:
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 2
    t_stop = scenario.scenario.t_end if args.t_end is None else args.t_end
    if not (0 < t_stop <= scenario.scenario.t_end):
        print(f"cranedyn run: error: --t-end = {args.t_end}: must be in (0, "
              f"{scenario.scenario.t_end}] s (the scenario's t_end)", file=sys.stderr)
        return 2
    try:
        make_output_folder(args.out)
    except ValueError as err:
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 2
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=t_stop, unit="s", desc=scenario.scenario.name,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.2f}/{total:.1f} s{postfix}")

        def progress(p):
            bar.set_postfix_str(f"steps {p.steps}, Newton {p.newton_iterations}, "
                                f"rope elements {p.rope_elements}, real time x{p.real_time_factor:.1f}",
                                refresh=False)
            bar.update(p.t - bar.n)  # redraws at most every bar.mininterval

    try:
        outcome = run_scenario(scenario, args.out, progress if bar else None,
                               use_cache=not args.no_cache, t_stop=t_stop)
    except StartError as err:
        if bar:
            bar.close()
        print(f"cranedyn run: error: {err}", file=sys.stderr)
        return 1
    if bar:
        bar.close()
    s = outcome.summary
    print(f"cranedyn run {scenario.scenario.name}: {outcome.status}"
          + (f" ({outcome.message})" if outcome.message else ""))
    print(f"  payload path RMSE     {s['rmse_m']:.4f} m   (paper: 0.4255 m straight, 0.4765 m curve)")
    print(f"  peak jib-tip dz       {s['peak_jib_tip_dz_m']:.4f} m")
    print(f"  peak von Mises        {s['peak_von_mises_Pa'] / 1e6:.1f} MPa (allowable "
          f"{s['allowable_stress_Pa'] / 1e6:.0f} MPa = 345/1.5)")
    print(f"  wall time             {s['wall_time_s']:.1f} s, real-time factor "
          f"{s['real_time_factor']:.2f}, remeshes {s['remeshes']}")
    print(f"  results in            {pathlib.Path(args.out).resolve()}")
    if "paraview" in outcome.files:
        print(f"  ParaView series       {outcome.files['paraview'].resolve()}")
    if outcome.status != "completed":
        print(f"cranedyn run: the results up to t = {s['t_end_reached_s']:.3f} s are written and "
              f"readable; the run did not finish ({outcome.status})", file=sys.stderr)
    if not args.no_plots:
        _plots(args)
    return {"completed": 0, "interrupted": 130}.get(outcome.status, 1)


def _plots(args) -> None:
    """The figures of the run; a plotting problem is reported but never loses the results."""
    from .viz import ResultsError, plot_results

    try:
        paths = plot_results(args.out, animate=args.animate)
    except (ResultsError, ValueError, OSError) as err:
        print(f"cranedyn run: warning: no figures ({err}); the results are unaffected", file=sys.stderr)
        return
    if paths:
        print(f"  figures in            {paths[0].parent.resolve()} ({len(paths)} files)")
