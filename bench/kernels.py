"""Rope element kernels: run time per call and cold-compile time, optionally against a git ref.

Run time (best of 7 repeats, per call) of, for n = 60, 240, 960 elements in a hanging-rope-like
state (axial rule 5 points + bending rule 4 points):

- ``step_path``: ``LengthTables.elastic`` (cached shape tables, forces + upper-triangle tangent),
- ``forces_only``: ``LengthTables.elastic_forces_only`` (Newton's residual check),
- ``strain_energy``: ``LengthTables.strain_energy``,
- ``elastic_forces``: the stand-alone API (rebuilds the tables; forces, full tangent, energy),
- ``chain``: the per-step rope kernel ``chain_forces_kernel`` of a hoisting rope (top element
  moving: ALE terms on), with and without the tangent (what the crane's Newton calls),
- ``energies``: ``CableModel``/``CableWorkspace.energies`` (kinetic with ALE, gravity, strain).

Cold compile: the wall time of the first call of each kernel in a fresh subprocess with an
empty numba cache (``NUMBA_CACHE_DIR`` a new temporary folder), in a fixed order (a kernel
compiled by an earlier one's call costs nothing later), and their total.

``--against REF`` also measures the source tree of git ref REF (``git archive`` into a
temporary folder): both trees run in alternating subprocesses, ``--rounds`` times each, and the
fastest of each is kept (the machine is shared and noisy: compare only within one run).

    PYTHONPATH=src .venv/bin/python bench/kernels.py [--against REF] [--rounds 3]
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


def _chain_call(model, t: float):
    """(call(q, v, tangent), data) of the chain kernel at t: preallocated outputs, one
    compiled call per evaluation (the crane's per-iterate path)."""
    from cranedyn.cable.element import chain_forces_kernel

    ws = _workspace(model)
    data = ws.forces_at(t).data
    ne = model.n_elements
    F = np.empty(model.ndof)
    K = np.zeros((ne, 12, 12))
    C = np.zeros((ne, 12, 12))
    none = np.zeros((0, 12, 12))

    def call(q, v, tangent=True):
        if tangent:
            K[:] = 0.0
            C[:] = 0.0
            chain_forces_kernel(q, v, data, F, K, C)
        else:
            chain_forces_kernel(q, v, data, F, none, none)
        return F

    return call


def _kernels(ne: int):
    """name -> zero-argument call of each measured kernel at ne elements."""
    from cranedyn.cable.element import LengthTables, Quadrature, damping_forces, elastic_forces
    from cranedyn.cable.section import CableSection

    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    qe, l, q = _state(ne)
    tab = LengthTables(Quadrature()).update(l)
    model = _hoisting_rope(ne)
    rng = np.random.default_rng(1)
    v = 1e-2 * rng.standard_normal(q.shape)
    chain = _chain_call(model, 0.1)
    ws = _workspace(model)
    ve = 1e-2 * rng.standard_normal(qe.shape)
    sd = np.zeros(ne)
    return {
        "step_path": lambda: tab.elastic(qe, sec.EA, sec.EI),
        "forces_only": lambda: tab.elastic_forces_only(qe, sec.EA, sec.EI),
        "strain_energy": lambda: tab.strain_energy(qe, sec.EA, sec.EI),
        "elastic_forces": lambda: elastic_forces(qe, l, sec.EA, sec.EI),
        "chain": lambda: chain(q, v, True),
        "chain_forces_only": lambda: chain(q, v, False),
        "energies": lambda: ws.energies(0.1, q, v),
        "damping": lambda: damping_forces(qe, ve, l, 1e5, sd, sd),
    }


def worker_run() -> dict:
    """Run time [us per call] of every kernel and size, in this process (warm caches)."""
    out: dict = {}
    for ne in SIZES:
        n = max(1, 12000 // ne)
        for name, fn in _kernels(ne).items():
            fn()
            out[f"{name}_{ne}"] = 1e6 * _common.best_of(fn, repeat=7, number=n)
    return out


def worker_compile() -> dict:
    """Wall time [s] of the first call of each kernel (run with an empty numba cache)."""
    t0 = time.perf_counter()
    import cranedyn.cable.element
    import cranedyn.cable.model  # noqa: F401

    out = {"import": time.perf_counter() - t0}
    t1 = time.perf_counter()
    calls = _kernels(60)
    out["setup (tables, chain data)"] = time.perf_counter() - t1
    for name, fn in calls.items():
        t1 = time.perf_counter()
        fn()
        out[name] = time.perf_counter() - t1
    # a step of the hoisting rope: one changed element (the compiled table update)
    model = _hoisting_rope(60)
    ws = _workspace(model)
    ws.length_tables(0.0)
    t1 = time.perf_counter()
    ws.length_tables(0.01)
    out["tables update (1 element)"] = time.perf_counter() - t1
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


def measure(trees: dict[str, pathlib.Path], rounds: int) -> tuple[dict, dict]:
    """(run, compile): per tree, the fastest of ``rounds`` alternating subprocess runs."""
    run: dict[str, dict] = {k: {} for k in trees}
    comp: dict[str, dict] = {k: {} for k in trees}
    for _ in range(rounds):
        for name, src in trees.items():
            with tempfile.TemporaryDirectory() as cache:
                c = _subprocess(src, "compile", cache)
                r = _subprocess(src, "run", cache)  # warm: loads what "compile" cached
            for k, x in c.items():
                comp[name][k] = min(x, comp[name].get(k, np.inf))
            for k, x in r.items():
                run[name][k] = min(x, run[name].get(k, np.inf))
    return run, comp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", help="git ref to compare with (its src/ tree)")
    ap.add_argument(
        "--tree", action="append", default=[], help="NAME=PATH: also measure the src/ folder PATH"
    )
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--worker", choices=("run", "compile"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        res = worker_run() if args.worker == "run" else worker_compile()
        print(json.dumps(res))
        return
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this": ROOT / "src"}
        if args.against:
            trees = {args.against: _export(args.against, pathlib.Path(tmp)), **trees}
        for spec in args.tree:
            name, _, path = spec.partition("=")
            trees[name] = pathlib.Path(path).resolve()
        run, comp = measure(trees, args.rounds)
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
            {"trees": names, "rounds": args.rounds, "run_us": run, "cold_compile_s": comp},
        ),
    )


if __name__ == "__main__":
    main()
