"""``cranedyn demo rope-pendulum``: the built-in standalone cable demo."""

from __future__ import annotations

import json
import pathlib
import sys

from .. import __version__


def add_parser(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="the standalone cable demo: the 60 m rope pendulum",
        description="Run the built-in cable demo: the T8063's 60 m hoisting rope with its "
        "30.44 kN hook swinging from the trolley; prints the period against the "
        "heavy-string reference and saves results.nc and summary.json.\n\n"
        "example: cranedyn demo --out demo --elements 20",
        formatter_class=lambda prog: __import__("argparse").RawDescriptionHelpFormatter(prog),
    )
    p.add_argument("--out", default="results", help="output folder (default: results)")
    p.add_argument("--elements", type=int, default=10, help="rope elements (default 10)")
    p.add_argument("--t-end", type=float, default=35.0, help="simulated time [s] (default 35)")
    p.add_argument("--dt", type=float, default=0.02, help="time step [s] (default 0.02)")
    p.add_argument("--amplitude", type=float, default=0.02,
                   help="initial swing angle [rad] (default 0.02)")
    p.set_defaults(func=_run)


def _run(args) -> int:
    from ..io.cable_results import write_cable_netcdf
    from .demo import rope_pendulum

    try:
        demo = rope_pendulum(args.elements, args.t_end, args.dt, args.amplitude)
    except ValueError as err:
        print(f"cranedyn demo: error: {err}", file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    nc = write_cable_netcdf(demo.result, out / "results.nc",
                            attrs={"case": "rope-pendulum", "cranedyn_version": __version__})
    err = demo.period / demo.period_reference - 1.0
    summary = {
        "case": "rope-pendulum",
        "cranedyn_version": __version__,
        "elements": args.elements,
        "dt_s": args.dt,
        "t_end_s": args.t_end,
        "period_s": demo.period,
        "period_reference_s": demo.period_reference,
        "period_relative_error": err,
        "steps": demo.result.stats.steps,
        "newton_iterations": demo.result.stats.newton_iterations,
        "wall_time_s": demo.wall_time,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print("cranedyn rope pendulum: 60 m rope (r = 10 mm, E = 50 GPa), hook 30.44 kN")
    print(f"  period        {demo.period:.5f} s")
    print(f"  reference     {demo.period_reference:.5f} s  (heavy extensible string)")
    print(f"  error         {100 * err:+.4f} %")
    print(f"  steps         {demo.result.stats.steps}  "
          f"(Newton iterations {demo.result.stats.newton_iterations}), wall {demo.wall_time:.2f} s")
    print(f"  results       {nc}  and  {out / 'summary.json'}")
    return 0
