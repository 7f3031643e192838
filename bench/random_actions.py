"""Random actions on the Gymnasium env: per-episode outcome, peak rope tension and strain.

The reproduction of issue 11 ("the testbed survives anything a controller throws at
it"): ``gymnasium.make("cranedyn/TowerCrane-v0")`` with ``env.action_space.seed(k)``
and ``action_space.sample()`` every control period. For each episode it prints how it
ended (truncated at t_end, terminated by the env, or the exception the physics raised),
the time reached, the peak tension at the sheave |lambda| [N] and the extreme axial
strains of the rope over all elements and Gauss points [-], with the hook's weight for
scale, and the worst tension jump between two control steps.

    python bench/random_actions.py                       # flexible T8063, 8 episodes
    python bench/random_actions.py --quick               # rigid track, Ls = 6 m, period 0.2 s
    python bench/random_actions.py --quick --seeds 0 3 --trace   # per-step lines

``--trace`` prints t, trolley x, rope L, its rate and the drive's acceleration, the
sway, tension and the strain range at every control step (the numbers of docs/crane.md,
"Random actions: root cause").
"""

from __future__ import annotations

import argparse
import math
import time

import gymnasium
import numpy as np

import _common  # one BLAS thread; results written by _common.write
import cranedyn.control  # noqa: F401  (registers the env id)
from cranedyn.cable.assembly import gather
from cranedyn.cable.element import axial_strain, gauss_rule

QUICK = {"structure.model": "rigid", "rope.element_length": 6.0}


def strain_range(plant) -> tuple[float, float]:
    """(min, max) axial strain eps = |r'| - 1 [-] over the rope's axial Gauss points."""
    m, s = plant.model, plant.state
    _, q = m.split(s.q)
    rope = m.rope
    l = rope.material_state(plant.t)[3]
    xi = np.concatenate([[0.0], gauss_rule(rope.quadrature.axial)[0], [1.0]])
    eps = axial_strain(gather(q, rope.n_elements), l, xi)
    return float(eps.min()), float(eps.max())


def episode(seed: int, overrides, period: float, t_end: float | None, trace: bool) -> dict:
    kw = {"period": period}
    if overrides:
        kw["overrides"] = overrides
    if t_end is not None:
        kw["t_end"] = t_end
    env = gymnasium.make("cranedyn/TowerCrane-v0", **kw)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    base = env.unwrapped
    plant = base.loop.plant
    w_hook = base.loop.info.hook_mass * base.loop.info.g
    out = {
        "seed": seed,
        "outcome": "truncated",
        "t": 0.0,
        "peak_tension": 0.0,
        "eps_min": math.inf,
        "eps_max": -math.inf,
        "max_jump": 0.0,
        "w_hook": w_hook,
    }
    last_T = None
    t0 = time.perf_counter()
    while True:
        a = env.action_space.sample()
        try:
            _, _, term, trunc, _info = env.step(a)
        except Exception as err:
            out["outcome"] = f"{type(err).__name__}: {str(err)[:90]}"
            out["t"] = plant.t
            break
        tr = base.loop.truth
        T = tr["tension"]
        e0, e1 = strain_range(plant)
        out["peak_tension"] = max(out["peak_tension"], T)
        out["eps_min"] = min(out["eps_min"], e0)
        out["eps_max"] = max(out["eps_max"], e1)
        if last_T is not None:
            out["max_jump"] = max(out["max_jump"], abs(T - last_T))
        last_T = T
        out["t"] = tr["t"]
        if trace:
            L, Ld, Ldd = plant.hoist(plant.t)
            x, xd, xdd = plant.trolley(plant.t)
            print(
                f"  t {tr['t']:6.2f}  x {x:6.2f} {xd:+.2f} {xdd:+.2f}  L {L:6.2f} {Ld:+.2f} "
                f"{Ldd:+.2f}  sway {math.degrees(tr['sway_angle']):+7.2f} deg  "
                f"T {T / 1e3:9.2f} kN  eps [{e0:+.2e}, {e1:+.2e}]  ne {tr['n_elements']}  "
                f"a {a[0]:+.2f} {a[1]:+.2f}"
            )
        if term or trunc:
            out["outcome"] = "terminated" if term else "truncated"
            break
    out["wall"] = time.perf_counter() - t0
    env.close()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--quick", action="store_true", help="rigid track, Ls = 6 m (issue 11's quick variant)"
    )
    ap.add_argument("--seeds", type=int, nargs="*", default=list(range(8)))
    ap.add_argument("--period", type=float, default=None, help="control period [s] (default 0.2)")
    ap.add_argument(
        "--t-end", type=float, default=None, help="episode length [s] (default: scenario)"
    )
    ap.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="further scenario overrides, e.g. rope.tension_only=false",
    )
    ap.add_argument("--trace", action="store_true")
    args = ap.parse_args(argv)
    overrides = dict(QUICK) if args.quick else {}
    for kv in args.set:
        k, v = kv.split("=", 1)
        overrides[k] = {"true": True, "false": False}.get(v.lower(), None if v == "" else v)
        if overrides[k] is None or isinstance(overrides[k], bool):
            continue
        try:
            overrides[k] = float(v)
        except ValueError:
            overrides[k] = v
    period = args.period if args.period is not None else 0.2
    print(f"overrides {overrides or '{}'}  period {period} s")
    rows = []
    for k in args.seeds:
        r = episode(k, overrides, period, args.t_end, args.trace)
        rows.append(r)
        print(
            f"seed {k}: {r['outcome']:<40s} t {r['t']:6.2f} s  peak T {r['peak_tension'] / 1e3:9.2f} kN "
            f"({r['peak_tension'] / r['w_hook']:6.2f} x hook weight)  eps [{r['eps_min']:+.2e}, "
            f"{r['eps_max']:+.2e}]  max step jump {r['max_jump'] / 1e3:8.2f} kN  ({r['wall']:.1f} s wall)",
            flush=True,
        )
    bad = sum(1 for r in rows if r["outcome"] not in ("truncated", "terminated"))
    print(
        f"{bad} of {len(rows)} episodes raised; worst peak tension "
        f"{max(r['peak_tension'] for r in rows) / 1e3:.2f} kN"
    )
    path = _common.write(
        "random_actions_quick" if args.quick else "random_actions",
        {"overrides": overrides, "period_s": period, "episodes": rows},
    )
    print(f"-> {path}")


if __name__ == "__main__":
    main()
