"""``cranedyn structure`` sub-commands: ``info``, ``export``, ``check`` and ``balance``
(thin: parse, call, print)."""

from __future__ import annotations

import argparse
import functools
import json
import sys
import time

from .common import usage_error

PRESETS = ("T8063", "T8063-paper")
FORMATS = ("json", "vtk")
LOADS = ("none", "gravity", "tip", "gravity+tip")


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer in 1..500, got {text!r}") from None
    if not 1 <= v <= 500:
        raise argparse.ArgumentTypeError(f"must be an integer in 1..500, got {v}")
    return v


def _float(name):
    def conv(text):
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number [N], got {text!r}") from None

    return conv


_error = functools.partial(usage_error, "structure")


def _model(preset: str):
    from ..structure.crane import PRESETS as P
    from ..structure.crane import build_tower_crane

    return build_tower_crane(P[preset])


def _factor(lo: float, hi: float, what: str):
    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be a number in {lo} .. {hi}, got {text!r}"
            ) from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{what} must be in {lo} .. {hi}, got {v}")
        return v

    return conv


def check(args: argparse.Namespace) -> int:
    from ..structure.check import CheckFactors, strength_check
    from ..structure.crane import PRESETS as P

    params = P[args.preset]
    p_delta = params.p_delta if args.p_delta is None else args.p_delta == "on"
    if args.static:
        factors = CheckFactors(
            phi1_a=0.0, phi2=1.0, safety_factor=args.safety_factor, p_delta=p_delta
        )
    else:
        factors = CheckFactors(
            phi1_a=args.phi1_a, phi2=args.phi2, safety_factor=args.safety_factor, p_delta=p_delta
        )
    t0 = time.perf_counter()
    m = _model(args.preset)
    wind = _in_service_wind(m, args) if args.wind else None
    res = strength_check(m, params.load_chart, factors, step=args.step, wind=wind)
    wall = time.perf_counter() - t0
    worst, el, kc = res.worst()
    case = res.cases[kc]
    groups = res.by_section()
    out = {
        "preset": args.preset,
        "passes": res.passes,
        "factors": {
            "phi1": [1 + factors.phi1_a, 1 - factors.phi1_a],
            "phi2": factors.phi2,
            "safety_factor": factors.safety_factor,
            "p_delta": factors.p_delta,
        },
        "allowable_Pa": res.allowable,
        "wind": _wind_json(m, wind, res),
        "worst": {
            "utilisation": worst,
            "stress_Pa": res.stress(kc, el),
            "combination": res.governing(kc, el),
            "wind_direction_deg": res.direction_deg(kc, el)
            if res.governing(kc, el) == "B"
            else None,
            "element": el,
            "section": m.element_section[el],
            "part": m.element_group[el],
            "case": case.label,
            "radius_m": case.radius,
            "payload_N": case.payload,
            "hook_N": case.hook,
        },
        "member_groups": groups,
        "cases": [
            {
                "radius_m": c.radius,
                "payload_N": c.payload,
                "hook_N": c.hook,
                "phi1": c.phi1,
                "phi2": c.phi2,
                "peak_utilisation": float(res.utilisation[k].max()),
                "peak_section": m.element_section[int(res.utilisation[k].argmax())],
                "peak_utilisation_A": float(res.utilisation_a[k].max()),
                **(
                    {}
                    if res.utilisation_b is None
                    else {
                        "peak_utilisation_B": float(res.utilisation_b[k].max()),
                        "wind_direction_deg": res.direction_deg(k),
                        "governing": "B"
                        if res.utilisation_b[k].max() > res.utilisation_a[k].max()
                        else "A",
                    }
                ),
            }
            for k, c in enumerate(res.cases)
        ],
        "wall_s": wall,
    }
    if args.json:
        print(json.dumps(out, indent=1))
        return 0 if res.passes else 1
    f = out["factors"]
    print(
        f"{args.preset}: strength check over the load chart, {len(res.cases)} load cases, "
        f"phi1 = 1 +- {factors.phi1_a:g}, phi2 = {factors.phi2:g}, "
        f"{'second order (P-Delta)' if f['p_delta'] else 'first order'}; allowable "
        f"fy/{factors.safety_factor:g} = {res.allowable / 1e6:.1f} MPa ({wall:.1f} s)"
    )
    if wind is not None and res.wind_allowable is not None:
        w = out["wind"]
        print(
            f"  + combination B: in-service wind {w['speed_at_jib_m_s']:g} m/s at jib height "
            f"(power profile alpha {w['alpha']:g}), hook + rope drag {w['hoist_drag_N']:.0f} N, "
            f"worst of every {w['direction_step_deg']:g} deg refined; allowable "
            f"fy/{wind.safety_factor:.3f} = {res.wind_allowable / 1e6:.1f} MPa"
        )
    print(f"  {'member group':<22}{'part':<13}{'util.':>7}{'MPa':>8}  worst case")
    for name, g in sorted(groups.items(), key=lambda kv: -kv[1]["utilisation"]):
        comb = (
            ""
            if "combination" not in g
            else f" comb. {g['combination']}"
            + (f" wind {g['wind_direction_deg']:.1f} deg" if g["combination"] == "B" else "")
        )
        print(
            f"  {name:<22}{g['part']:<13}{g['utilisation']:7.3f}{g['stress_Pa'] / 1e6:8.1f}  "
            f"{g['case']}{comb}"
        )
    verdict = "PASSES" if res.passes else "FAILS"
    print(
        f"{verdict}: worst member element {el} ({m.element_section[el]}, {m.element_group[el]}), "
        f"utilisation {worst:.3f} ({res.stress(kc, el) / 1e6:.1f} MPa), {case.label}, payload "
        f"{case.payload / 1e3:.1f} kN + hook {case.hook / 1e3:.2f} kN"
        + (
            f", combination B, wind towards {res.direction_deg(kc, el):.1f} deg"
            if res.governing(kc, el) == "B"
            else (", combination A" if wind is not None else "")
        )
    )
    return 0 if res.passes else 1


def _jib_height(model) -> float:
    """Height [m] of the trolley track (the in-service limit's reference height)."""
    import numpy as np  # here, not at module level: `cranedyn --help` stays quick

    return float(np.mean(model.nodes[np.unique(model.track.nodes), 2]))


def _in_service_wind(model, args: argparse.Namespace):
    """Combination B's wind: the in-service limit (3-s gust) at jib height with the
    [wind] table's default power profile, hook CdA, rope drag and rope diameter."""
    from ..scenario.schema import IN_SERVICE_WIND, RopeSection, WindSection
    from ..structure.check import InServiceWind
    from ..wind import MeanProfile

    w = WindSection()
    prof = MeanProfile(speed=IN_SERVICE_WIND, z_ref=_jib_height(model), alpha=w.alpha)
    return InServiceWind(
        prof.speed_at,
        hook_CdA=args.hook_cda,
        rope_diameter=2 * RopeSection().radius,
        rope_Cdn=w.rope_Cdn,
        rho=w.rho_air,
        safety_factor=args.safety_factor_b,
    )


def _wind_json(model, wind, res) -> dict | None:
    from ..scenario.schema import IN_SERVICE_WIND, WindSection

    if wind is None:
        return None
    return {
        "speed_at_jib_m_s": IN_SERVICE_WIND,
        "jib_height_m": _jib_height(model),
        "profile": "power",
        "alpha": WindSection().alpha,
        "hook_CdA_m2": wind.hook_CdA,
        "rope_diameter_m": wind.rope_diameter,
        "rope_Cdn": wind.rope_Cdn,
        "rho_air_kg_m3": wind.rho,
        "hoist_drag_N": wind.hoist_drag(_jib_height(model)),
        "direction_step_deg": wind.step_deg,
        "safety_factor_B": wind.safety_factor,
        "allowable_B_Pa": res.wind_allowable,
        "gamma_w": wind.gamma_w,
    }


def balance_cmd(args: argparse.Namespace) -> int:
    from ..constants import G
    from ..structure.balance import balance
    from ..structure.crane import PRESETS as P

    rows = {name: balance(P[name]) for name in ([args.preset] if args.preset else PRESETS)}
    if args.json:
        print(json.dumps({k: b.as_dict() for k, b in rows.items()}, indent=1))
        return 0
    print(
        "moments on the mast [MN m], positive towards the jib (hung load: chart's largest "
        "moment, payload + hook block)"
    )
    print(
        f"  {'preset':<13}{'ballast t':>10}{'x_c m':>8}{'no ballast':>11}{'unloaded':>10}"
        f"{'hung load':>10}{'loaded':>8}{'balanced ballast t':>20}"
    )
    for name, b in rows.items():
        print(
            f"  {name:<13}{b.counterweight / G / 1e3:10.2f}{b.counterweight_x:8.2f}"
            f"{b.without_ballast / 1e6:11.3f}{b.unloaded / 1e6:10.3f}"
            f"{b.max_load_moment / 1e6:10.3f}{b.loaded / 1e6:8.3f}"
            f"{b.balanced_counterweight / G / 1e3:20.2f}"
        )
    return 0


def _static_case(model, load: str, tip_load: float):
    """u (ndof,) and the self-weight factor for the chosen load case."""
    import numpy as np  # here, not at module level: `cranedyn --help` stays quick

    from ..structure.assembly import gravity_load, point_load
    from ..structure.solve import static_solve

    f = np.zeros(model.ndof)
    sw = 0.0
    if "gravity" in load:
        f += gravity_load(model)
        sw = 1.0
    if "tip" in load:
        f = point_load(model, "jib_tip", (0.0, 0.0, -tip_load), f=f)
    return static_solve(model, f).u, sw


def info(args: argparse.Namespace) -> int:
    import numpy as np  # here, not at module level: `cranedyn --help` stays quick

    from ..structure.assembly import assemble, gravity_load, point_load
    from ..structure.describe import describe_modes
    from ..structure.solve import modes, static_solve
    from ..structure.stress import von_mises

    t0 = time.perf_counter()
    m = _model(args.preset)
    K, M = assemble(m)
    w, Phi = modes(m, args.modes, K, M)
    t_modes = time.perf_counter() - t0
    desc = describe_modes(m, Phi, M)
    P = point_load(m, "jib_tip", (0.0, 0.0, -args.tip_load))
    fg = gravity_load(m, M=M)
    uP, ug = static_solve(m, np.column_stack([P, fg + P]), K).u.T
    nodes, wts = m.point("jib_tip")
    tip = float(-np.asarray(wts) @ uP.reshape(-1, 6)[list(nodes), 2])
    s = von_mises(m, ug, self_weight=1.0)
    peak, ipk = s.peak()
    out = {
        "preset": args.preset,
        "nodes": m.n_nodes,
        "elements": m.n_elements,
        "dofs": m.ndof,
        "mass_total_kg": m.total_mass(),
        "mass_steel_kg": m.steel_mass(),
        "mass_by_part_kg": m.group_mass(),
        "point_masses_kg": {
            lab: float(
                sum(mm for (n, mm), l in zip(m.point_masses, m.point_mass_labels) if l == lab)
            )
            for lab in dict.fromkeys(m.point_mass_labels)
        },
        "modes": [
            {"n": k + 1, "f_hz": float(w[k] / (2 * np.pi)), "description": desc[k][0]}
            for k in range(len(w))
        ],
        "tip_load_N": args.tip_load,
        "jib_tip_deflection_m": tip,
        "peak_von_mises_Pa": peak,
        "peak_von_mises_member": {
            "element": ipk,
            "section": m.element_section[ipk],
            "group": m.element_group[ipk],
        },
        "allowable_Pa": m.material.allowable(1.5),
        "named_points": {k: m.point_position(k).tolist() for k in m.named_points},
        "track_x_range_m": [m.track.x_min, m.track.x_max],
        "build_and_modes_s": t_modes,
    }
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    print(f"{args.preset}: {m.n_nodes} nodes, {m.n_elements} elements, {m.ndof} DOFs")
    print(
        f"mass: {m.total_mass() / 1e3:.1f} t total, steel {m.steel_mass() / 1e3:.1f} t ("
        + ", ".join(f"{k} {v / 1e3:.1f} t" for k, v in m.group_mass().items())
        + ")"
    )
    print(
        "point masses: "
        + ", ".join(f"{k} {v / 1e3:.2f} t" for k, v in out["point_masses_kg"].items())
    )
    print(f"lowest {len(w)} modes (build + eigen-solve {t_modes:.1f} s):")
    for md in out["modes"]:
        print(f"  {md['n']:3d}  {md['f_hz']:8.3f} Hz  {md['description']}")
    print(f"jib-tip deflection under {args.tip_load / 1e3:.1f} kN at the tip: {tip:.3f} m")
    print(
        f"peak von Mises, self-weight + {args.tip_load / 1e3:.1f} kN at the tip: {peak / 1e6:.0f} MPa "
        f"({m.element_section[ipk]}, {m.element_group[ipk]}); allowable 345/1.5 = "
        f"{m.material.allowable(1.5) / 1e6:.0f} MPa"
    )
    return 0


def _file_problem(name: str, fmt: str) -> str | None:
    """Why FILE cannot take --format fmt (None if it can); checked before the model is
    built so that a typo costs nothing. Write errors left over (permissions, a full
    disk) are caught when writing."""
    from pathlib import Path

    from ..structure.export import VTK_FORMATS, vtk_format

    path = Path(name)
    if path.is_dir():
        return f"FILE {name!r} is a folder; give a file name"
    if not path.parent.is_dir():
        return f"cannot write FILE {name!r}: {str(path.parent)!r} is not an existing folder"
    if fmt == "vtk":
        try:
            vtk_format(path)
        except ValueError as e:
            return f"FILE {e}"
    elif path.suffix.lower() in VTK_FORMATS:
        return (
            f"FILE {name!r} has a VTK extension but --format json writes JSON; "
            f"name it .json, or give --format vtk"
        )
    return None


def export(args: argparse.Namespace) -> int:
    from ..structure.export import write_json, write_vtk
    from ..structure.stress import von_mises

    why = _file_problem(args.file, args.format)
    if why:
        return _error(why)
    m = _model(args.preset)
    try:
        if args.format == "json":
            write_json(m, args.file)
            print(f"wrote {args.file} (JSON schema, {m.n_nodes} nodes, {m.n_elements} elements)")
        else:
            if args.load == "none":
                write_vtk(m, args.file)
            else:
                u, sw = _static_case(m, args.load, args.tip_load)
                s = von_mises(m, u, self_weight=sw)
                write_vtk(m, args.file, u=u, von_mises=s.sigma_vm)
            kind = "XML .vtu" if args.file.lower().endswith(".vtu") else "legacy .vtk"
            print(f"wrote {args.file} (VTK line cells, {kind}, load case {args.load!r})")
    except OSError as e:
        return _error(f"cannot write FILE {args.file!r}: {e.strerror or e}")
    return 0


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    fmt = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser(
        "structure",
        help="the crane's steel structure (beam FE model)",
        description="The steel structure: 3D Timoshenko-beam lattice of the tower crane (SI units).",
        epilog="example: cranedyn structure info --modes 12",
        formatter_class=fmt,
    )
    ss = p.add_subparsers(dest="structure_command", metavar="SUBCOMMAND")

    def bad(args: argparse.Namespace) -> int:
        p.print_help(sys.stderr)
        return _error("choose a SUBCOMMAND: info, export, check or balance")

    p.set_defaults(func=bad)

    pi = ss.add_parser(
        "info",
        help="model size, mass, lowest modes and sanity figures",
        description="Print the model's size, mass, lowest natural frequencies with a short "
        "description of each mode, the jib-tip deflection under the tip load and "
        "the peak von Mises stress under self-weight + tip load.",
        epilog="example: cranedyn structure info --preset T8063 --modes 12 --json",
        formatter_class=fmt,
    )
    pi.add_argument(
        "--preset", choices=PRESETS, default="T8063", help="crane preset (default T8063)"
    )
    pi.add_argument(
        "--modes",
        type=_positive_int,
        default=10,
        metavar="N",
        help="number of modes to compute, 1..500 (default 10)",
    )
    pi.add_argument(
        "--tip-load",
        type=_float("--tip-load"),
        default=36e3,
        metavar="N",
        help="vertical load at the jib tip [N] for the sanity figures (default 36000)",
    )
    pi.add_argument("--json", action="store_true", help="print JSON instead of text")
    pi.set_defaults(func=info)

    pe = ss.add_parser(
        "export",
        help="write the model as JSON (fixed schema) or VTK",
        description="Write the model: --format json gives the fixed schema of docs/structure.md;\n"
        "--format vtk gives line cells with displacement and von Mises fields of a\n"
        "static load case for ParaView, as XML if FILE ends in .vtu, legacy VTK if\n"
        "it ends in .vtk (any other extension is refused).",
        epilog="example: cranedyn structure export --format vtk crane.vtu --load gravity+tip\n"
        "example: cranedyn structure export --format json crane.json",
        formatter_class=fmt,
    )
    pe.add_argument(
        "file", metavar="FILE", help="output file (.json; .vtu or .vtk for --format vtk)"
    )
    pe.add_argument("--format", choices=FORMATS, required=True, help="json or vtk")
    pe.add_argument(
        "--preset", choices=PRESETS, default="T8063", help="crane preset (default T8063)"
    )
    pe.add_argument(
        "--load",
        choices=LOADS,
        default="gravity+tip",
        help="static load case for the VTK fields (default gravity+tip)",
    )
    pe.add_argument(
        "--tip-load",
        type=_float("--tip-load"),
        default=36e3,
        metavar="N",
        help="vertical load at the jib tip [N] (default 36000)",
    )
    pe.set_defaults(func=export)

    pc = ss.add_parser(
        "check",
        help="strength check over the load chart (EN 13001-2 style dynamic factors)",
        description="Run every load-chart point (radius, rated payload + hook block) and the\n"
        "hook-only cases on the full FE model with the dead-load factor phi1 = 1 +- a\n"
        "and the hoist-load factor phi2, first or second order, and report the\n"
        "utilisation (von Mises stress / allowable) of every member group and the\n"
        "worst member (docs/structure.md, Strength check). Exit 0 if the crane\n"
        "passes, 1 if a member is over its allowable, 2 for bad arguments.",
        epilog="example: cranedyn structure check --preset T8063\n"
        "example: cranedyn structure check --preset T8063-paper --static --json",
        formatter_class=fmt,
    )
    pc.add_argument(
        "--preset", choices=PRESETS, default="T8063", help="crane preset (default T8063)"
    )
    pc.add_argument(
        "--phi1-a",
        type=_factor(0.0, 0.1, "--phi1-a"),
        default=0.1,
        metavar="A",
        help="dead-load factor phi1 = 1 +- A, 0 .. 0.1 (default 0.1, EN 13001-2 4.2.2.1)",
    )
    pc.add_argument(
        "--phi2",
        type=_factor(1.0, 3.0, "--phi2"),
        default=1.27,
        metavar="PHI2",
        help="hoist-load factor, 1 .. 3 (default 1.27: HC2, v_h = 0.5 m/s)",
    )
    pc.add_argument(
        "--safety-factor",
        type=_factor(1.0, 3.0, "--safety-factor"),
        default=1.5,
        metavar="S",
        help="allowable stress fy / S, 1 .. 3 (default 1.5)",
    )
    pc.add_argument(
        "--static", action="store_true", help="all dynamic factors 1 (the plain static loads)"
    )
    pc.add_argument(
        "--p-delta",
        choices=("on", "off"),
        default=None,
        help="second-order statics (default: the preset's: on for T8063, off for T8063-paper)",
    )
    pc.add_argument(
        "--step",
        type=_factor(0.5, 40.0, "--step"),
        default=5.0,
        metavar="M",
        help="spacing of the chart radii checked [m], 0.5 .. 40 (default 5; r_min, the "
        "full-load radius and the tip always)",
    )
    pc.add_argument(
        "--wind",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also check combination B: the in-service wind (20 m/s 3-s gust at jib "
        "height, power profile) in the worst direction (default on)",
    )
    pc.add_argument(
        "--hook-cda",
        type=_factor(0.0, 200.0, "--hook-cda"),
        default=1.0,
        metavar="A",
        help="drag area Cd A of hook + payload [m^2], 0 .. 200 (default 1: the [wind] table's CdA)",
    )
    pc.add_argument(
        "--safety-factor-b",
        type=_factor(1.0, 3.0, "--safety-factor-b"),
        default=1.5 * 1.22 / 1.34,
        metavar="S",
        help="combination B's allowable fy / S, 1 .. 3 (default 1.5 x 1.22/1.34 = 1.366)",
    )
    pc.add_argument("--json", action="store_true", help="print JSON instead of text")
    pc.set_defaults(func=check)

    pb = ss.add_parser(
        "balance",
        help="moments on the mast with and without the rated load; the balanced ballast",
        description="The overturning moment on the mast of everything but the ballast, of\n"
        "the ballast, unloaded and with the load chart's largest hung-load moment, and\n"
        "the ballast that makes the loaded and unloaded moments equal and opposite.",
        epilog="example: cranedyn structure balance --json",
        formatter_class=fmt,
    )
    pb.add_argument("--preset", choices=PRESETS, default=None, help="one preset (default: all)")
    pb.add_argument("--json", action="store_true", help="print JSON instead of text")
    pb.set_defaults(func=balance_cmd)
