"""``cranedyn structure`` sub-commands: ``info`` and ``export`` (thin: parse, call, print)."""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

PRESETS = ("T8063",)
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


def _error(msg: str) -> int:
    print(f"cranedyn structure: error: {msg}", file=sys.stderr)
    return 2


def _model(preset: str):
    from ..structure.crane import PRESETS as P
    from ..structure.crane import build_tower_crane

    return build_tower_crane(P[preset])


def _static_case(model, load: str, tip_load: float):
    """u (ndof,) and the self-weight factor for the chosen load case."""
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
        return _error("choose a SUBCOMMAND: info or export")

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
