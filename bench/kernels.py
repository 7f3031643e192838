"""Rope element kernels: run time per call and cold-compile time, optionally against a git ref.

Run time (per call, fastest of the alternating blocks) of, for n = 60, 240, 960 elements in
a hanging-rope-like state (axial rule 5 points + bending rule 4 points):

- ``step_path``: ``LengthTables.elastic`` (cached shape tables, forces + upper-triangle tangent),
- ``forces_only``: ``LengthTables.elastic_forces_only`` (Newton's residual check),
- ``strain_energy``: ``LengthTables.strain_energy``,
- ``elastic_forces``: the stand-alone API (rebuilds the tables; forces, full tangent, energy),
- ``chain`` / ``chain_forces_only``: the per-step rope kernel ``chain_forces_kernel`` with the
  top element moving (ALE terms on), with and without the tangent (the crane's Newton),
- ``damping``: ``damping_forces`` (axial Kelvin-Voigt; rebuilds its tables).

The trees compared run side by side in one process (each tree's cable/ kernels are loaded
as a package of their own) and their calls alternate, so that the load of a shared
machine falls on all of them alike.

Cold compile: the wall time of the first call of each kernel in a fresh subprocess with an
empty numba cache (``NUMBA_CACHE_DIR`` a new temporary folder), in a fixed order (a kernel
compiled by an earlier one's call costs nothing later), and their total; the fastest of
``--rounds`` alternating subprocesses per tree.

``--against REF`` also measures the source tree of git ref REF (``git archive`` into a
temporary folder); ``--tree NAME=PATH`` any src/ folder.

    PYTHONPATH=src .venv/bin/python bench/kernels.py [--against REF] [--rounds 2] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tarfile
import tempfile
import time

import numpy as np

import _common

ROOT = pathlib.Path(__file__).resolve().parent.parent
SIZES = (60, 240, 960)


def _state(ne: int, L: float = 60.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Element vectors qe (ne, 4, 3), lengths l (ne,) and the global q of a hanging rope
    stretched by 1e-3, perturbed by 1e-3 m."""
    rng = np.random.default_rng(0)
    l = np.full(ne, L / ne)
    s = np.concatenate([[0.0], np.cumsum(l)])
    nodes = np.zeros((ne + 1, 6))
    nodes[:, 2] = -s * 1.001
    nodes[:, 5] = -1.001
    nodes += 1e-3 * rng.standard_normal(nodes.shape)
    qe = np.concatenate([nodes[:-1], nodes[1:]], axis=1).reshape(ne, 4, 3)
    return np.ascontiguousarray(qe), l, nodes.ravel().copy()


def _hoisting_rope(ne: int):
    """A 60 m rope of ne elements whose top node is reeled in at 0.5 m/s (ALE on the top
    element), with a 3 t hook and gravity; returns the model."""
    from cranedyn.cable import Cable, CableSection

    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    cab = Cable.straight((0, 0, 0), (0, 0, -60), n_elements=ne, section=sec)
    s0 = np.linspace(0.0, 60.0, ne + 1)
    rate = np.zeros(ne + 1)
    rate[0] = 0.5
    zero = np.zeros(ne + 1)
    cab.set_material_motion(lambda t: (s0 + rate * t, rate, zero))
    cab.add_point_mass(-1, 3000.0)
    cab.set_gravity()
    return cab.build()


def _workspace(model):
    """The per-step object of the tree measured: a CableWorkspace, or the model itself in
    trees from before it (which kept its caches inside)."""
    return model.workspace() if hasattr(model, "workspace") else model


def _element_calls(el, ne: int) -> dict:
    """name -> zero-argument call of each kernel of the element module ``el`` (of any
    tree) at ne elements; the chain kernel of a rope whose top element moves (ALE on)."""
    from cranedyn.cable.section import CableSection

    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    qe, l, q = _state(ne)
    tab = el.LengthTables(el.Quadrature()).update(l)
    rng = np.random.default_rng(1)
    v = 1e-2 * rng.standard_normal(q.shape)
    act = np.array([0], dtype=np.int64)
    sd = np.zeros(ne + 1)
    sd[0] = -0.5
    sdd = np.zeros(ne + 1)
    fext = np.ones(q.size)
    fext.flags.writeable = False  # as CableWorkspace.external_forces hands it out
    try:
        data = tab.chain_data(sec, "paper", act=act, sd=sd, sdd=sdd, fext=fext, load_factor=1.0)
    except TypeError:  # the trees before the grouped ChainForceData
        data = tab.chain_data(sec.EA, sec.EI, "paper", act, sec.rhoA, sd, sdd, fext, 1.0, 0.0)
    # the kernel's argument: the plain tuple where the tree has one (``kernel_tuple``)
    data = getattr(el, "kernel_tuple", lambda d: d)(data)
    F = np.empty(q.size)
    K = np.zeros((ne, 12, 12))
    C = np.zeros((ne, 12, 12))
    none = np.zeros((0, 12, 12))
    ve = 1e-2 * rng.standard_normal(qe.shape)
    sde = np.zeros(ne)

    def chain():
        K[:] = 0.0
        C[:] = 0.0
        el.chain_forces_kernel(q, v, data, F, K, C)

    return {
        "step_path": lambda: tab.elastic(qe, sec.EA, sec.EI),
        "forces_only": lambda: tab.elastic_forces_only(qe, sec.EA, sec.EI),
        "strain_energy": lambda: tab.strain_energy(qe, sec.EA, sec.EI),
        "elastic_forces": lambda: el.elastic_forces(qe, l, sec.EA, sec.EI),
        "chain": chain,
        "chain_forces_only": lambda: el.chain_forces_kernel(q, v, data, F, none, none),
        "damping": lambda: el.damping_forces(qe, ve, l, 1e5, sde, sde),
    }


def _load_element(src: pathlib.Path, name: str, into: pathlib.Path):
    """The element module of the tree ``src`` as package ``name`` under ``into`` (its
    cable/ kernels only: element, assembly, _generated, section), so that two trees'
    kernels run side by side in one process."""
    import importlib
    import shutil

    pkg = into / name
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for f in ("element.py", "assembly.py", "_generated.py", "section.py"):
        shutil.copy(src / "cranedyn" / "cable" / f, pkg / f)
    if str(into) not in sys.path:
        sys.path.insert(0, str(into))
    return importlib.import_module(name + ".element")


def run_side_by_side(trees: dict[str, pathlib.Path], repeats: int) -> dict[str, dict]:
    """Run time [us per call] of every kernel and size for each tree, in this process:
    the trees' blocks of single calls alternate ``repeats`` times; the fastest call kept."""
    out: dict[str, dict] = {k: {} for k in trees}
    with tempfile.TemporaryDirectory() as tmp:
        mods = {
            k: _load_element(src, f"_cable_{i}", pathlib.Path(tmp))
            for i, (k, src) in enumerate(trees.items())
        }
        calls = {(k, ne): _element_calls(m, ne) for k, m in mods.items() for ne in SIZES}
        for fns in calls.values():
            for fn in fns.values():
                fn()  # compile (a fresh cache: the copies are new files)
        for _ in range(repeats):
            for ne in SIZES:
                n = max(10, 3000 // ne)
                for kernel in calls[(next(iter(trees)), ne)]:
                    for k in trees:
                        # single calls, the fastest: a call preempted by the machine's
                        # other load does not count
                        t = 1e6 * _common.best_of(calls[(k, ne)][kernel], repeat=n, number=1)
                        key = f"{kernel}_{ne}"
                        out[k][key] = min(t, out[k].get(key, np.inf))
    return out


def worker_compile() -> dict:
    """Wall time [s] of the first call of each kernel (run with an empty numba cache)."""
    t0 = time.perf_counter()
    import cranedyn.cable.element
    import cranedyn.cable.model

    out = {"import": time.perf_counter() - t0}
    t1 = time.perf_counter()
    calls = _element_calls(cranedyn.cable.element, 60)
    out["setup (tables, chain data)"] = time.perf_counter() - t1
    for name, fn in calls.items():
        t1 = time.perf_counter()
        fn()
        out[name] = time.perf_counter() - t1
    # the model's per-step paths of a hoisting rope: the forces at t (the chain kernel with
    # the workspace's data), one changed element (the compiled table update), energies
    model = _hoisting_rope(60)
    ws = _workspace(model)
    q = model.q0.copy()
    v = np.zeros_like(q)
    for name, fn in (
        ("forces_at", lambda: ws.forces_at(0.0)(q, v)),
        ("tables update (1 element)", lambda: ws.length_tables(0.01)),
        ("energies", lambda: ws.energies(0.01, q, v)),
    ):
        t1 = time.perf_counter()
        fn()
        out[name] = time.perf_counter() - t1
    out["total"] = time.perf_counter() - t0
    return out


def _subprocess(src: pathlib.Path, mode: str, cache: str | None = None) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    if cache is not None:
        env["NUMBA_CACHE_DIR"] = cache
    r = subprocess.run(
        [sys.executable, __file__, "--worker", mode],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if r.returncode != 0:
        raise RuntimeError(f"worker {mode} on {src} failed:\n{r.stderr}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def _export(ref: str, into: pathlib.Path) -> pathlib.Path:
    """The src/ folder of git ref ``ref`` extracted under ``into``."""
    tar = into / "src.tar"
    subprocess.run(
        ["git", "archive", "-o", str(tar), ref, "src"], cwd=ROOT, check=True, capture_output=True
    )
    with tarfile.open(tar) as tf:
        tf.extractall(into, filter="data")
    return into / "src"


def cold_compile(trees: dict[str, pathlib.Path], rounds: int) -> dict[str, dict]:
    """First-call times [s] per tree: the fastest of ``rounds`` alternating fresh
    subprocesses, each with an empty numba cache."""
    comp: dict[str, dict] = {k: {} for k in trees}
    for _ in range(rounds):
        for name, src in trees.items():
            with tempfile.TemporaryDirectory() as cache:
                c = _subprocess(src, "compile", cache)
            for k, x in c.items():
                comp[name][k] = min(x, comp[name].get(k, np.inf))
    return comp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", help="git ref to compare with (its src/ tree)")
    ap.add_argument(
        "--tree", action="append", default=[], help="NAME=PATH: also measure the src/ folder PATH"
    )
    ap.add_argument("--rounds", type=int, default=3, help="cold-compile subprocesses per tree")
    ap.add_argument("--repeats", type=int, default=5, help="alternations of the run-time blocks")
    ap.add_argument("--worker", choices=("compile",), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker_compile()))
        return
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this": ROOT / "src"}
        if args.against:
            trees = {args.against: _export(args.against, pathlib.Path(tmp)), **trees}
        for spec in args.tree:
            name, _, path = spec.partition("=")
            trees[name] = pathlib.Path(path).resolve()
        comp = cold_compile(trees, args.rounds)
        run = run_side_by_side(trees, args.repeats)
    names = list(trees)
    rows = []
    for k in run[names[-1]]:
        row = {"kernel": k, **{f"{n}_us": round(run[n].get(k, np.nan), 2) for n in names}}
        for n in names[1:]:
            row[f"{n}/{names[0]}"] = round(run[n].get(k, np.nan) / run[names[0]].get(k, np.nan), 3)
        rows.append(row)
    print(_common.table(rows, list(rows[0])))
    crow = []
    for k in comp[names[-1]]:
        row = {"first call": k, **{f"{n}_s": round(comp[n].get(k, np.nan), 3) for n in names}}
        crow.append(row)
    print()
    print(_common.table(crow, list(crow[0])))
    print(
        "->",
        _common.write(
            "kernels",
            {
                "trees": names,
                "rounds": args.rounds,
                "repeats": args.repeats,
                "run_us": run,
                "cold_compile_s": comp,
            },
        ),
    )


if __name__ == "__main__":
    main()
