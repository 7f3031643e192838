"""How the payload-path RMSE of paper-straight and paper-curve depends on the trolley's
speed ramp and on the error measure, and whether any of them gives the paper's
0.4255 m (straight) and 0.4765 m (curve) (docs/scenarios.md, "The paper's numbers").

The sweep uses the rigid variable-length pendulum (``verify.references.
variable_length_pendulum``: a point mass on an inextensible rope of length L(t) under a
trolley at x_T(t) on a level track), driven by the scenario's own laws
(``scenario.build.motion_laws``); the error measures are those of summary.json
(``cranedyn.path_error``). A few points are confirmed with the flexible crane
(``cranedyn.runner.run_scenario``: T8063 structure, ALE-ANCF rope), which also has the
rope's stretch and the jib's deflection that the rigid pendulum lacks (they set the
height error).

The ramp families (the trolley reaches v_max in the ramp time T_r [s], the same ramp
stops it; the path parameter is x, so this is the trolley's own law):

* ``trapezoidal``: a_max = v_max / T_r, no jerk limit (the acceleration jumps);
* ``s-curve``: the built-ins' shape scaled, jerk phase = constant phase = T_r / 3:
  a_max = 1.5 v_max / T_r, j_max = 4.5 v_max / T_r^2 (T_r = 3 s is the built-in);
* ``jerk-only``: no constant-acceleration phase, T_j = T_r / 2: a_max = 2 v_max / T_r,
  j_max = 4 v_max / T_r^2;
* ``v_max``: the built-in ramp (a_max = j_max = 0.5) at other top speeds;
* ``ZV``, ``ZVD``: the built-in move passed through a zero-vibration shaper for the
  pendulum at the mean rope length (``control.shapers.shaper_impulses``); the ideal
  path is then the shaped command (the crane's plan).

Each run keeps the built-in's time after the motion (11 s straight, 10 s curve).

Run: PYTHONPATH=src .venv/bin/python bench/rmse_study.py [--no-flexible] [--quick] [--replot]
Writes bench/results/rmse_study.json and docs/figures/rmse_study.png.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import pathlib
import tempfile
import time
import tomllib

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

import _common
from cranedyn.constants import G
from cranedyn.control.shapers import shaper_impulses
from cranedyn.motion.paths import Path
from cranedyn.path_error import PathErrorStats, path_polyline, rms
from cranedyn.scenario import Scenario, builtin_toml, validate_scenario
from cranedyn.scenario.build import motion_laws, payload_path
from cranedyn.verify.references import variable_length_pendulum

CASES = ("paper-straight", "paper-curve")
PAPER = {"paper-straight": 0.4255, "paper-curve": 0.4765}  # m (Yu & Li 2025, section 5)
AFTER = {"paper-straight": 11.0, "paper-curve": 10.0}  # s after the motion (built-ins)
Z_TRACK = 68.0  # m: the level track of the rigid pendulum (heights are relative to it)
EVERY = 0.05  # s: the comparison points (the built-ins' output interval)
FIG = pathlib.Path(__file__).resolve().parents[1] / "docs" / "figures" / "rmse_study.png"

# the measures (summary.json keys) the study compares
MEASURES = {
    "rmse_m": "synchronous",
    "rmse_horizontal_m": "sync., x only",
    "rmse_height_m": "sync., height only",
    "rmse_closest_m": "closest distance",
    "rmse_while_moving_m": "sync., while moving",
    "rmse_closest_while_moving_m": "closest, while moving",
    "rmse_height_while_moving_m": "height, while moving",
}


def ramp(family: str, T_r: float, v_max: float = 1.0) -> dict[str, float | None]:
    """v_max [m/s], a_max [m/s^2], j_max [m/s^3] (None: trapezoidal) of a ramp family
    (module docstring) with ramp time T_r [s]."""
    if family == "trapezoidal":
        return {"v_max": v_max, "a_max": v_max / T_r, "j_max": None}
    if family == "s-curve":
        return {"v_max": v_max, "a_max": 1.5 * v_max / T_r, "j_max": 4.5 * v_max / T_r**2}
    if family == "jerk-only":
        return {"v_max": v_max, "a_max": 2 * v_max / T_r, "j_max": 4 * v_max / T_r**2}
    raise ValueError(family)


def variant(name: str, v_max: float, a_max: float, j_max: float | None) -> Scenario:
    """The built-in ``name`` with another speed profile (validated like a file), its
    t_end the motion's end + the built-in's time after it."""
    data = tomllib.loads(builtin_toml(name))
    p = data["motion"]["path"]
    p.update(v_max=v_max, a_max=a_max)
    if j_max is None:
        p.pop("j_max", None)
    else:
        p["j_max"] = j_max
    data["scenario"]["t_end"] = 1e3  # placeholder: the motion's end is known once built
    s = validate_scenario(data, base_dir=".")
    path = payload_path(s, Z_TRACK)
    data["scenario"]["t_end"] = round(path.t_end + AFTER[name], 6)
    return validate_scenario(data, base_dir=".")


class Shaped:
    """sum_i A_i f(t - t_i) of a scalar law f(t) -> (f, f', f'') (an input shaper; with
    sum A_i = 1 the rope length L = Z_TRACK - z_p shapes as the height does)."""

    def __init__(self, law, amps: np.ndarray, times: np.ndarray):  # type: ignore[no-untyped-def]
        self.law, self.amps, self.times = law, amps, times

    def __call__(self, t: float) -> tuple[float, float, float]:
        out = np.zeros(3)
        for a, ti in zip(self.amps, self.times):
            out += a * np.asarray(self.law(t - ti), float)
        return float(out[0]), float(out[1]), float(out[2])

    def sample(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        return tuple(
            sum(a * v for a, v in zip(self.amps, vs))
            for vs in zip(*(self.law.sample(np.asarray(t) - ti) for ti in self.times))
        )


class ShapedPath(Path):
    """sum_i A_i p(t - t_i): a path command through an input shaper (x and z alike)."""

    def __init__(self, base: Path, amps: np.ndarray, times: np.ndarray):
        self.base, self.amps, self.times = base, amps, times
        self.t_start = base.t_start
        self.t_end = base.t_end + float(times[-1])

    def sample(self, t):  # type: ignore[no-untyped-def]
        t = np.asarray(t, float)
        out = [np.zeros(t.shape + (2,)) for _ in range(3)]
        for a, ti in zip(self.amps, self.times):
            for o, s in zip(out, self.base.sample(t - ti)):
                o += a * s
        return tuple(out)


def rigid_run(trolley, rope, path: Path, t_end: float, breaks: list[float]) -> dict:  # type: ignore[no-untyped-def]
    """The rigid pendulum under the trolley law x_T(t) and the rope-length law L(t) [m]
    (on the level track Z_TRACK): payload positions at the comparison points (every
    EVERY s) and the ideal path there."""
    t = np.round(np.arange(0.0, t_end + 1e-9, EVERY), 10)
    # restart at every breakpoint of the laws (their acceleration or jerk jumps there)
    edges = [0.0, *sorted({b for b in breaks if 0.0 < b < t_end}), t_end]
    th, om = 0.0, 0.0
    theta = np.zeros_like(t)
    for a, b in itertools.pairwise(edges):
        inside = t[(t > a) & (t < b)]
        te = np.concatenate([[a], inside, [b]])
        # the laws of a path cost a path evaluation per call (2 ms for the Bezier
        # curve): between two breakpoints it is smooth, so cubic Hermite interpolants of
        # L (with L') and of L' (with L'') on a 10 ms grid stand in for it (error
        # ~ h^4 max|d4L/dt4| / 384: the RMSEs agree with the direct laws to 1e-9 m)
        tg = np.linspace(a, b, max(3, math.ceil((b - a) / 0.01) + 1))
        # the laws' one-sided values at the piece's ends (an acceleration jumps there)
        ts = np.clip(tg, a + 1e-9, b - 1e-9)
        L, Ld, Ldd = rope.sample(ts)
        L_i = CubicHermiteSpline(tg, L, Ld)
        Ld_i = CubicHermiteSpline(tg, Ld, Ldd)
        xdd_i = CubicSpline(
            tg, trolley.sample(ts)[2]
        )  # the trolley's too (exact: piecewise linear)
        sol = variable_length_pendulum(
            te,
            lambda s: float(L_i(s)),
            lambda s: float(Ld_i(s)),
            lambda s: float(Ld_i(s, 1)),
            lambda s: float(xdd_i(s)),
            th,
            om,
            g=G,
            rtol=1e-10,
            atol=1e-12,
        )
        sel = (t >= a) & (t <= b)
        theta[sel] = np.interp(t[sel], te, sol.theta)  # te includes every t in [a, b]
        th, om = float(sol.theta[-1]), float(sol.theta_dot[-1])
    x = trolley.sample(t)[0]
    L = rope.sample(t)[0]
    return {
        "t": t,
        "actual": np.column_stack([x + L * np.sin(theta), Z_TRACK - L * np.cos(theta)]),
        "ideal": path.sample(t)[0],
    }


def measures(path: Path, run: dict[str, np.ndarray]) -> dict[str, float]:
    """The summary.json measures of a run, and the max synchronous error [m]."""
    st = PathErrorStats(path_polyline(path, float(run["t"][-1])), (path.t_start, path.t_end))
    st.add(run["t"], run["actual"], run["ideal"])
    e = np.linalg.norm(run["actual"] - run["ideal"], axis=1)
    out = {"rmse_m": rms(e), "max_path_error_m": float(e.max())}
    out.update({k: float(v) for k, v in st.result().items()})
    return out


def rigid_case(name: str, v_max: float, a_max: float, j_max: float | None) -> dict:
    s = variant(name, v_max, a_max, j_max)
    path = payload_path(s, Z_TRACK)
    trolley, rope = motion_laws(s, Z_TRACK)
    breaks = [*trolley.breakpoints, *rope.breakpoints]
    run = rigid_run(trolley, rope, path, s.scenario.t_end, breaks)
    return {"t_end_s": s.scenario.t_end, **measures(path, run)}


def shaped_case(name: str, kind: str) -> dict:
    s = variant(name, 1.0, 0.5, 0.5)
    base = payload_path(s, Z_TRACK)
    trolley, rope = motion_laws(s, Z_TRACK)
    L_mid = 0.5 * (rope(0.0)[0] + rope(base.t_end)[0])
    amps, times = shaper_impulses(kind, math.sqrt(G / L_mid))
    path = ShapedPath(base, amps, times)
    t_end = path.t_end + AFTER[name]
    breaks = [b + float(ti) for b in (*trolley.breakpoints, *rope.breakpoints) for ti in times]
    run = rigid_run(Shaped(trolley, amps, times), Shaped(rope, amps, times), path, t_end, breaks)
    return {"t_end_s": t_end, "L_design_m": L_mid, **measures(path, run)}


def flexible_case(name: str, v_max: float, a_max: float, j_max: float | None) -> dict:
    from cranedyn.runner import run_scenario

    s = variant(name, v_max, a_max, j_max)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        oc = run_scenario(s, pathlib.Path(out))
        wall = time.perf_counter() - t0
    if oc.status != "completed":
        raise RuntimeError(f"{name}: {oc.status} {oc.message}")
    keep = (*MEASURES, "max_path_error_m", "mean_height_error_m", "max_closest_distance_m")
    return {"wall_s": wall, **{k: oc.summary[k] for k in keep}}


# the flexible crane around the ramps where the rigid pendulum meets the paper's
# figures: the structure and rope add a height error (rope stretch, jib deflection,
# ~0.2 m whatever the ramp) and a few per cent of horizontal error, so the crane needs
# a somewhat gentler ramp than the rigid pendulum for the same figure
FLEX_SWEEP = {"trapezoidal": (12.5, 14.0, 15.5, 17.0), "s-curve": (17.0, 19.0, 21.0, 23.0)}


def flexible_sweep() -> dict:
    """{family: {case: [summary measures at each T_r of FLEX_SWEEP]}} of the flexible crane."""
    out: dict = {}
    for fam, trs in FLEX_SWEEP.items():
        out[fam] = {"T_r_s": list(trs)}
        for name in CASES:
            out[fam][name] = [flexible_case(name, **ramp(fam, tr)) for tr in trs]  # type: ignore[arg-type]
            print(
                f"flexible {fam} {name}: "
                + ", ".join(f"{r['rmse_m']:.4f}" for r in out[fam][name]),
                flush=True,
            )
    return out


def crossings(x: np.ndarray, y: np.ndarray, level: float) -> list[float]:
    """The x where the piecewise-linear y(x) crosses level."""
    out = []
    for i in range(len(x) - 1):
        a, b = y[i] - level, y[i + 1] - level
        if a == 0 or a * b < 0:
            out.append(float(x[i] + (x[i + 1] - x[i]) * a / (a - b)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-flexible", action="store_true", help="skip the flexible-crane runs")
    ap.add_argument("--quick", action="store_true", help="a coarse sweep (for a smoke test)")
    ap.add_argument(
        "--replot", action="store_true", help="redraw the table and figure from the saved JSON"
    )
    ap.add_argument(
        "--flexible-sweep-only",
        action="store_true",
        help="(re)compute only the flexible sweep, into the saved JSON",
    )
    args = ap.parse_args()
    families = ("trapezoidal", "s-curve", "jerk-only")
    if args.flexible_sweep_only:
        data = json.loads((_common.RESULTS / "rmse_study.json").read_text())
        data["flexible_sweep"] = flexible_sweep()
        analyse(data, families)
        report(data, families)
        print(
            f"\nwrote {_common.write('rmse_study', {k: v for k, v in data.items() if k not in ('benchmark', 'machine')})}"
        )
        figure(data, families)
        return
    if args.replot:
        data = json.loads((_common.RESULTS / "rmse_study.json").read_text())
        analyse(data, families)
        report(data, families)
        figure(data, families)
        print(f"wrote {FIG}")
        return
    t_wall = time.perf_counter()
    T_r = np.geomspace(1.0, 30.0, 12 if args.quick else 60)
    v_grid = np.linspace(0.2, 2.0, 5 if args.quick else 37)
    data: dict = {"T_r_s": T_r.tolist(), "v_max_mps": v_grid.tolist(), "paper_m": PAPER}
    for name in CASES:
        d: dict = {}
        for fam in families:
            d[fam] = [rigid_case(name, **ramp(fam, float(tr))) for tr in T_r]  # type: ignore[arg-type]
        d["v_max"] = [rigid_case(name, float(v), 0.5, 0.5) for v in v_grid]
        d["built-in"] = rigid_case(name, 1.0, 0.5, 0.5)
        for kind in ("ZV", "ZVD"):
            d[kind] = shaped_case(name, kind)
        data[name] = d
    analyse(data, families)
    match = data["matches_straight"]
    # the flexible crane at a few ramps: the built-in, and the ramps at which three
    # measures meet the paper's straight figure (rigid), to see them hold on the crane
    flex_points = [("s-curve", 3.0)]
    for m, fam in (
        ("rmse_m", "s-curve"),
        ("rmse_while_moving_m", "trapezoidal"),
        ("rmse_closest_while_moving_m", "s-curve"),
    ):
        hit = [mm for mm in match.get(m, []) if mm["family"] == fam]
        if hit:
            flex_points.append((fam, round(hit[0]["T_r_s"], 2)))
    if not args.no_flexible:
        flex: dict = {}
        for fam, tr in flex_points:
            for name in CASES:
                r = ramp(fam, tr)
                key = f"{name} {fam} T_r={tr:g}s"
                flex[key] = {
                    "ramp": r,
                    "flexible": flexible_case(name, **r),  # type: ignore[arg-type]
                    "rigid": rigid_case(name, **r),  # type: ignore[arg-type]
                }
        data["flexible_checks"] = flex
        data["flexible_sweep"] = flexible_sweep()
        analyse(data, families)  # now with the flexible sweep's crossings
    data["wall_s"] = time.perf_counter() - t_wall
    report(data, families)
    path = _common.write("rmse_study", data)
    print(f"\nwrote {path}")
    figure(data, families)
    print(f"wrote {FIG}")


def analyse(data: dict, families: tuple[str, ...]) -> None:
    """Where each measure meets the paper's straight figure along each sweep, and what
    the same ramp gives for the curve (into data)."""
    T_r, v_grid = np.array(data["T_r_s"]), np.array(data["v_max_mps"])
    # where each measure meets the paper's figure (straight), and what the same ramp
    # gives for the curve
    match: dict = {}
    for m in MEASURES:
        for fam in families:
            ys = np.array([r[m] for r in data["paper-straight"][fam]])
            yc = np.array([r[m] for r in data["paper-curve"][fam]])
            for tr in crossings(np.log(T_r), ys, PAPER["paper-straight"]):
                c = float(np.interp(tr, np.log(T_r), yc))
                match.setdefault(m, []).append({"family": fam, "T_r_s": math.exp(tr), "curve_m": c})
    data["matches_straight"] = match
    vm = {}
    for m in MEASURES:
        ys = np.array([r[m] for r in data["paper-straight"]["v_max"]])
        yc = np.array([r[m] for r in data["paper-curve"]["v_max"]])
        vm[m] = [
            {"v_max_mps": v, "curve_m": float(np.interp(v, v_grid, yc))}
            for v in crossings(v_grid, ys, PAPER["paper-straight"])
        ]
    data["matches_straight_v_max"] = vm
    fs = data.get("flexible_sweep")
    if fs:
        fm: dict = {}
        for m in MEASURES:
            for fam, d in fs.items():
                x = np.array(d["T_r_s"])
                ys = np.array([r[m] for r in d["paper-straight"]])
                yc = np.array([r[m] for r in d["paper-curve"]])
                for tr in crossings(x, ys, PAPER["paper-straight"]):
                    c = float(np.interp(tr, x, yc))
                    fm.setdefault(m, []).append({"family": fam, "T_r_s": tr, "curve_m": c})
        data["matches_straight_flexible"] = fm


def report(data: dict, families: tuple[str, ...]) -> None:
    print("rigid pendulum, the built-in ramp (S-curve, T_r = 3 s) and shaped, [m]:")
    cols = ["case", *MEASURES]
    rows = []
    for name in CASES:
        for k in ("built-in", "ZV", "ZVD"):
            r = data[name][k]
            rows.append({"case": f"{name} {k}", **{m: f"{r[m]:.4f}" for m in MEASURES}})
        rows.append({"case": f"{name} paper", **{m: f"{PAPER[name]:.4f}" for m in ("rmse_m",)}})
    print(_common.table(rows, cols))
    print("\nramp times at which a measure gives the paper's 0.4255 m for paper-straight, and")
    print("what the same ramp gives for paper-curve (paper: 0.4765 m):")
    rows = [
        {
            "measure": m,
            "family": x["family"],
            "T_r [s]": f"{x['T_r_s']:.2f}",
            "curve [m]": f"{x['curve_m']:.4f}",
        }
        for m, lst in data["matches_straight"].items()
        for x in lst
    ]
    print(_common.table(rows, ["measure", "family", "T_r [s]", "curve [m]"]) if rows else "none")
    if data.get("matches_straight_flexible") is not None:
        print("\nthe same on the flexible crane (ramps of FLEX_SWEEP; linear between them):")
        rows = [
            {
                "measure": m,
                "family": x["family"],
                "T_r [s]": f"{x['T_r_s']:.2f}",
                "curve [m]": f"{x['curve_m']:.4f}",
            }
            for m, lst in data["matches_straight_flexible"].items()
            for x in lst
        ]
        print(
            _common.table(rows, ["measure", "family", "T_r [s]", "curve [m]"]) if rows else "none"
        )
    print("\nthe built-in ramp (a_max = j_max = 0.5) at the top speed v_max that gives 0.4255 m")
    print("for paper-straight, and paper-curve at that speed:")
    rows = [
        {"measure": m, "v_max [m/s]": f"{x['v_max_mps']:.3f}", "curve [m]": f"{x['curve_m']:.4f}"}
        for m, lst in data["matches_straight_v_max"].items()
        for x in lst
    ]
    print(_common.table(rows, ["measure", "v_max [m/s]", "curve [m]"]) if rows else "none")
    if "flexible_checks" in data:
        print("\nflexible crane vs rigid pendulum [m]:")
        rows = []
        for key, v in data["flexible_checks"].items():
            f, r = v["flexible"], v["rigid"]
            rows.append(
                {
                    "case": key,
                    **{
                        m: f"{f[m]:.4f} / {r[m]:.4f}"
                        for m in (
                            "rmse_m",
                            "rmse_horizontal_m",
                            "rmse_height_m",
                            "rmse_closest_m",
                            "rmse_while_moving_m",
                        )
                    },
                }
            )
        print(
            _common.table(
                rows,
                [
                    "case",
                    "rmse_m",
                    "rmse_horizontal_m",
                    "rmse_height_m",
                    "rmse_closest_m",
                    "rmse_while_moving_m",
                ],
            )
        )


def figure(data: dict, families: tuple[str, ...]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    T_r = np.array(data["T_r_s"])
    fig, axs = plt.subplots(2, 2, figsize=(13, 10))
    styles = {"trapezoidal": "-", "s-curve": "--", "jerk-only": ":"}
    colors = {"paper-straight": "C0", "paper-curve": "C3"}
    T60 = 2 * math.pi * math.sqrt(60.0 / G)

    def marks(ax):  # type: ignore[no-untyped-def]
        ax.axvline(T60, color="k", lw=0.6, alpha=0.5)
        ax.text(
            T60,
            0.97,
            " pendulum period\n (60 m rope)",
            fontsize=7,
            va="top",
            transform=ax.get_xaxis_transform(),
        )
        ax.axvline(3.0, color="g", lw=0.6, alpha=0.6)
        ax.text(
            3.0,
            0.97,
            " built-in",
            fontsize=7,
            va="top",
            color="g",
            transform=ax.get_xaxis_transform(),
        )
        for name in CASES:
            ax.axhline(PAPER[name], color=colors[name], lw=0.8, alpha=0.6)
        ax.set_xscale("log")

    ax = axs[0, 0]
    for name in CASES:
        for fam in families:
            ax.plot(
                T_r,
                [r["rmse_m"] for r in data[name][fam]],
                styles[fam],
                color=colors[name],
                label=f"{name}, {fam}",
            )
    flex = data.get("flexible_checks", {})
    for name in CASES:
        fl = flex.get(f"{name} s-curve T_r=3s")
        if fl:
            ax.plot([3.0], [fl["flexible"]["rmse_m"]], "s", color=colors[name], mfc="none")
        for fam, d in data.get("flexible_sweep", {}).items():
            ax.plot(
                d["T_r_s"],
                [r["rmse_m"] for r in d[name]],
                "o" if fam == "trapezoidal" else "s",
                color=colors[name],
                mfc="none",
                label=f"{name}, {fam}, flexible crane",
            )
    marks(ax)
    ax.set_xlabel("ramp time T_r to v_max = 1 m/s [s]")
    ax.set_ylabel("synchronous RMSE [m]")
    ax.set_title(
        "(a) RMSE vs the trolley's ramp (curves: rigid pendulum, markers: flexible crane;\nhorizontal lines: paper)",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="lower left")
    ax = axs[0, 1]
    for name in CASES:
        for m, ls in (
            ("rmse_closest_m", "-"),
            ("rmse_while_moving_m", "--"),
            ("rmse_closest_while_moving_m", ":"),
        ):
            ax.plot(
                T_r,
                [r[m] for r in data[name]["s-curve"]],
                ls,
                color=colors[name],
                label=f"{name}, {MEASURES[m]}",
            )
    marks(ax)
    ax.set_xlabel("ramp time T_r [s] (S-curve family)")
    ax.set_ylabel("RMSE [m]")
    ax.set_title("(b) other measures vs the ramp (rigid pendulum)", fontsize=10)
    ax.legend(fontsize=7, loc="lower left")
    ax = axs[1, 0]
    mcol = {
        "rmse_m": "C0",
        "rmse_closest_m": "C1",
        "rmse_while_moving_m": "C2",
        "rmse_closest_while_moving_m": "C4",
    }
    for m, c in mcol.items():
        for fam in families:
            xs = [r[m] for r in data["paper-straight"][fam]]
            ys = [r[m] for r in data["paper-curve"][fam]]
            ax.plot(
                xs,
                ys,
                styles[fam],
                color=c,
                lw=1.0,
                label=MEASURES[m] if fam == "trapezoidal" else None,
            )
    for kind, mk in (("ZV", "o"), ("ZVD", "s")):
        ax.plot(
            [data["paper-straight"][kind]["rmse_m"]],
            [data["paper-curve"][kind]["rmse_m"]],
            mk,
            color="C0",
            mfc="none",
            label=f"synchronous, built-in ramp {kind}-shaped",
        )
    for fam, d in data.get("flexible_sweep", {}).items():
        ax.plot(
            [r["rmse_m"] for r in d["paper-straight"]],
            [r["rmse_m"] for r in d["paper-curve"]],
            "x",
            color="C0",
            label="synchronous, flexible crane" if fam == "trapezoidal" else None,
        )
    ax.plot([PAPER["paper-straight"]], [PAPER["paper-curve"]], "k*", ms=14, label="paper")
    ax.set_xlabel("paper-straight [m]")
    ax.set_ylabel("paper-curve [m]")
    ax.set_xlim(0, 1.7)
    ax.set_ylim(0, 2.0)
    ax.set_title(
        "(c) one ramp on both paths (T_r from 1 to 30 s along each line;\n"
        "line style: family as in (a); rigid pendulum)",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="upper left")
    ax = axs[1, 1]
    keys = list(MEASURES)
    x = np.arange(len(keys))
    w = 0.2
    flex = data.get("flexible_checks", {})
    for i, name in enumerate(CASES):
        x0 = x + (i - 0.5) * 2 * w
        ax.bar(
            x0 - w / 2,
            [data[name]["built-in"][k] for k in keys],
            w,
            color=colors[name],
            alpha=0.45,
            label=f"{name}, rigid pendulum",
        )
        fl = flex.get(f"{name} s-curve T_r=3s")
        if fl:
            ax.bar(
                x0 + w / 2,
                [fl["flexible"][k] for k in keys],
                w,
                color=colors[name],
                label=f"{name}, flexible crane",
            )
        ax.axhline(PAPER[name], color=colors[name], lw=0.8, alpha=0.6)
    ax.set_xticks(x, [MEASURES[k] for k in keys], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("[m]")
    ax.set_title("(d) the built-in ramp (S-curve, 3 s): every measure (lines: paper)", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    FIG.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIG, dpi=100)


if __name__ == "__main__":
    main()
