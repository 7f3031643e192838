"""The rope pendulum in cranedyn and in Exudyn, side by side: agreement, accuracy, speed.

The problem (bench/rope_pendulum.py's setup): a 60 m steel rope (radius 10 mm,
E = 50 GPa, rho = 7850 kg/m^3), 60 elements, hanging from a trolley on a rigid track
at 66.5 m, a 3103 kg hook (30440 N) at its lower end, gravity 9.81 m/s^2. The trolley
starts at rest at x = 14 m and runs out at 1 m/s (``ConstantSpeed(14, 1, ramp=2)``:
jerk-limited ramp of 2 s). Constant rope length. Generalized-alpha (Arnold-Bruls),
rho_inf = 0.8, dt = 5e-3 s, from static equilibrium.

Exudyn (optional ``bench`` extra, never a runtime need): the same rope as 60
``ObjectANCFCable`` (the 3D gradient-deficient ANCF cable on ``NodePointSlope1``, 6
coordinates per node, as ours; the 3D element so both codes solve the same 366
coordinates, although the motion stays planar), an ``ObjectMassPoint`` on the bottom
node with its weight, ``LoadMassProportional`` gravity per element, the top node's
three position coordinates held by ``CoordinateConstraint``s (Lagrange multipliers, as
ours), the x one's offset set to the trolley law at the end of each step by a
``preStepUserFunction``; static equilibrium by ``SolveStatic``, then generalized-alpha
with the same spectral radius, fixed step, index-3 constraints, modified Newton (its
default), console output off.

What it measures:
1. agreement: static hook height and top force of both; the hook trajectories of the
   two converged references; the swing's half period;
2. accuracy: a converged reference per code (dt/16 with tight Newton tolerances), and
   each code's hook error at dt [m] (max and RMS over time), against its own reference
   and against the other code's;
3. speed: per-step CPU time of both (``time.process_time``: on a shared machine the
   time other jobs hold the core does not count; the wall time is saved too),
   ``--repeat`` interleaved runs, fastest of each (ours warmed up first, so no
   compilation is timed; Exudyn with its dense default and its sparse solver, the
   faster counts; both on one thread);
4. our Newton tolerance: per-step cost, iterations and the hook error at dt for a
   sweep of (tol_q, tol_r) against the tightest run (the Newton error) and against the
   reference (the total error).

Run: .venv/bin/python bench/vs_exudyn.py [--t-end 20] [--repeat 5] [--skip-sweep]
Writes bench/results/vs_exudyn.json (bench/results/vs_exudyn_quick.json with --quick).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Any

import numpy as np

import _common
import rope_pendulum
from cranedyn.constants import G
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.system import CraneModel, CraneWorkspace, run

try:
    import exudyn as exu
    import exudyn.itemInterface as exi

    HAVE_EXUDYN = True
except ImportError:  # pragma: no cover - optional
    HAVE_EXUDYN = False

DT = 5e-3
RHO_INF = 0.8
N_ELEMENTS = 60
LENGTH = 60.0
SAMPLE = 0.04  # [s] the common output grid of the trajectories (a multiple of every dt)
TROLLEY = ConstantSpeed(14.0, 1.0, ramp=2.0)  # as rope_pendulum.setup
TIGHT = NewtonOptions(tol_q=1e-12, tol_r=1e-11)  # the references' Newton tolerances


# ------------------------------------------------------------------------- cranedyn
def ours(
    t_end: float, dt: float, options: NewtonOptions = NewtonOptions(), record: bool = True
) -> tuple[tuple[float, float], Any, np.ndarray, np.ndarray]:
    """One run of ours from the static start; ((wall, CPU) [s], stats, times, hook (n, 3)).
    record: the hook every SAMPLE s (a callback per output)."""
    p, mesh, st = rope_pendulum.setup(N_ELEMENTS, LENGTH)
    every = max(1, round(SAMPLE / dt)) if record else 10**9
    ts: list[float] = []
    hook: list[np.ndarray] = []

    def out(m: CraneWorkspace, s: Any, _work: dict) -> None:
        ts.append(s.t)
        hook.append(m.rope.positions(s.q)[-1].copy())

    t0, c0 = time.perf_counter(), time.process_time()
    res = run(
        p,
        mesh,
        t_end,
        dt,
        generalized_alpha(RHO_INF),
        output_every=every,
        state=st,
        options=options,
        on_output=out if record else None,
    )
    spent = (time.perf_counter() - t0, time.process_time() - c0)
    return spent, res.stats, np.array(ts), np.array(hook)


def ours_static() -> tuple[np.ndarray, np.ndarray]:
    """Hook position [m] and top-node force [N] (|multipliers|) of our static start."""
    p, mesh, st = rope_pendulum.setup(N_ELEMENTS, LENGTH)
    return CraneModel(p, mesh).rope.positions(st.q)[-1], np.asarray(st.lam)


# -------------------------------------------------------------------------- Exudyn
def exudyn_model(
    dt: float,
    t_end: float,
    *,
    sparse: bool,
    rel_tol: float = 1e-8,
    abs_tol: float = 1e-10,
    record: bool = True,
) -> tuple[Any, Any, Any, Any, Any, Any]:
    """The pendulum in Exudyn, at static equilibrium; (mbs, settings, hook node, sensor,
    x-constraint). Units and axes as ours: x along the track, z up."""
    sec = rope_pendulum.ROPE
    EA, EI, rhoA = float(sec.EA), float(sec.EI), float(sec.rhoA)
    law = TROLLEY
    height = 66.5
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    le = LENGTH / N_ELEMENTS
    x0 = float(law(0.0)[0])
    nodes = [
        mbs.AddNode(exi.NodePointSlope1(referenceCoordinates=[x0, 0, height - k * le, 0, 0, -1]))
        for k in range(N_ELEMENTS + 1)
    ]
    for k in range(N_ELEMENTS):
        o = mbs.AddObject(
            exi.ObjectANCFCable(
                length=le,
                massPerLength=rhoA,
                bendingStiffness=EI,
                axialStiffness=EA,
                nodeNumbers=[nodes[k], nodes[k + 1]],
            )
        )
        mk = mbs.AddMarker(exi.MarkerBodyMass(bodyNumber=o))
        mbs.AddLoad(exi.LoadMassProportional(markerNumber=mk, loadVector=[0, 0, -G]))
    m_hook = rope_pendulum.M_HOOK
    mbs.AddObject(exi.ObjectMassPoint(mass=m_hook, nodeNumber=nodes[-1]))
    mh = mbs.AddMarker(exi.MarkerNodePosition(nodeNumber=nodes[-1]))
    mbs.AddLoad(exi.LoadForceVector(markerNumber=mh, loadVector=[0, 0, -m_hook * G]))
    ng = mbs.AddNode(exi.NodePointGround(referenceCoordinates=[0, 0, 0]))
    mg = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=ng, coordinate=0))
    cons = []
    for i in range(3):
        mi = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=i))
        cons.append(mbs.AddObject(exi.CoordinateConstraint(markerNumbers=[mg, mi])))
    sensor = None
    if record:  # the hook at every step (no sensor in the timed runs)
        sensor = mbs.AddSensor(
            exi.SensorNode(
                nodeNumber=nodes[-1],
                outputVariableType=exu.OutputVariableType.Position,
                storeInternal=True,
                writeToFile=False,
            )
        )
    cx = cons[0]

    # the constraint holds at the step's end; Exudyn calls the pre-step function with
    # that time (t_n + h, measured). Its coordinates are displacements from the
    # reference: the offset is x_T(t) - x0. Tabulated on the steps, so that the Python
    # call per step costs Exudyn as little as it can.
    n_steps = round(t_end / dt)
    x_table = np.array([law(k * dt)[0] for k in range(n_steps + 1)]) - x0

    def pre_step(mbs: Any, t: float) -> bool:
        mbs.SetObjectParameter(cx, "offset", float(x_table[min(round(t / dt), n_steps)]))
        return True

    mbs.Assemble()

    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 0.0  # every step
    ss.show.computationTime = False
    ss.show.statistics = False
    ss.show.globalTimers = False
    ss.timeIntegration.verboseMode = 0
    ss.staticSolver.verboseMode = 0
    ss.linearSolver.solverType = (
        exu.LinearSolverType.EigenSparse if sparse else exu.LinearSolverType.EXUdense
    )
    mbs.SolveStatic(ss)
    u = mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Current)
    mbs.systemData.SetODE2Coordinates(u, configuration=exu.ConfigurationType.Initial)
    lam = mbs.systemData.GetAECoordinates(configuration=exu.ConfigurationType.Current)
    mbs.systemData.SetAECoordinates(lam, configuration=exu.ConfigurationType.Initial)

    mbs.SetPreStepUserFunction(pre_step)  # after the static solve (its load "time" is 0..1)
    ti = ss.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = round(t_end / dt)
    ti.adaptiveStep = False
    ti.automaticStepSize = False
    ti.generalizedAlpha.spectralRadius = RHO_INF
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.relativeTolerance = rel_tol
    ti.newton.absoluteTolerance = abs_tol
    return mbs, ss, nodes[-1], sensor, lam, pre_step


def exudyn_run(
    t_end: float,
    dt: float,
    *,
    sparse: bool = True,
    rel_tol: float = 1e-8,
    abs_tol: float = 1e-10,
    record: bool = True,
) -> tuple[tuple[float, float], int, int, int, np.ndarray, np.ndarray]:
    """One Exudyn run; ((wall, CPU) [s] of the time integration only, steps, Newton
    iterations, Jacobians, times, hook (n, 3))."""
    mbs, ss, _node, sensor, _lam, _pre = exudyn_model(
        dt, t_end, sparse=sparse, rel_tol=rel_tol, abs_tol=abs_tol, record=record
    )
    solver = exu.MainSolverImplicitSecondOrder()
    t0, c0 = time.perf_counter(), time.process_time()
    solver.SolveSystem(mbs, ss)  # type: ignore[call-arg, misc]  # the stub lacks self
    spent = (time.perf_counter() - t0, time.process_time() - c0)
    data = mbs.GetSensorStoredData(sensor) if record else np.zeros((0, 4))
    it = solver.it
    steps = round(t_end / dt)
    if abs(it.currentTime - t_end) > 1e-9 * t_end:  # Exudyn stops quietly when Newton fails
        raise RuntimeError(f"Exudyn stopped at t = {it.currentTime} s of {t_end} s")
    return spent, steps, it.newtonStepsCount, it.newtonJacobiCount, data[:, 0], data[:, 1:4]


def exudyn_static() -> tuple[np.ndarray, np.ndarray]:
    mbs, _ss, node, _s, lam, _pre = exudyn_model(DT, 1.0, sparse=True)
    return mbs.GetNodeOutput(node, exu.OutputVariableType.Position), np.asarray(lam)


def exudyn_prestep_cost(t_end: float) -> float:
    """Wall time [s] per call of the Python pre-step function that drives the trolley
    (part of Exudyn's timed step; an upper bound on what a compiled law would save)."""
    mbs, _ss, _n, _s, _lam, pre = exudyn_model(DT, t_end, sparse=True, record=False)
    n = round(t_end / DT)
    t0 = time.perf_counter()
    for k in range(1, n + 1):
        pre(mbs, k * DT)
    return (time.perf_counter() - t0) / n


# ----------------------------------------------------------------------- analysis
def on_grid(ts: np.ndarray, xs: np.ndarray, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """The samples at k SAMPLE, k = 0..t_end/SAMPLE (nearest recorded time)."""
    grid = np.arange(0.0, t_end + 1e-9, SAMPLE)
    idx = np.searchsorted(ts, grid - 1e-9)
    idx = np.minimum(idx, len(ts) - 1)
    if np.max(np.abs(ts[idx] - grid)) > 1e-9 * max(t_end, 1.0):
        raise RuntimeError("trajectory not sampled on the common grid")
    return grid, xs[idx]


def errors(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Max and RMS over time of |a - b| (the hook's distance) [m]."""
    d = np.linalg.norm(a - b, axis=1)
    return float(d.max()), float(np.sqrt(np.mean(d**2)))


def half_period(grid: np.ndarray, hook: np.ndarray) -> tuple[float, list[float]]:
    """Mean spacing [s] of the zero crossings of the swing (hook x - trolley x) after the
    ramp, relative to its mean (the trolley runs at constant speed: no offset)."""
    law = TROLLEY
    swing = hook[:, 0] - np.array([law(t)[0] for t in grid])
    sel = grid > 2.0
    s, t = swing[sel], grid[sel]
    k = np.nonzero(np.sign(s[1:]) != np.sign(s[:-1]))[0]
    tc = t[k] - s[k] * (t[k + 1] - t[k]) / (s[k + 1] - s[k])
    return float(np.mean(np.diff(tc))) if tc.size >= 2 else math.nan, tc.tolist()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--refine", type=int, default=16, help="reference step dt/refine")
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--quick", action="store_true", help="write vs_exudyn_quick.json")
    a = ap.parse_args()
    if not HAVE_EXUDYN:
        sys.exit("exudyn is not installed (pip install cranedyn[bench])")
    T = a.t_end
    out: dict = {
        "problem": {
            "n_elements": N_ELEMENTS,
            "length_m": LENGTH,
            "dt_s": DT,
            "t_end_s": T,
            "rho_inf": RHO_INF,
            "exudyn": exu.config.Version(),
        }
    }

    # 1. statics
    h_o, lam_o = ours_static()
    h_e, lam_e = exudyn_static()
    out["static"] = {
        "hook_ours_m": h_o.tolist(),
        "hook_exudyn_m": list(map(float, h_e)),
        "top_force_ours_N": float(np.linalg.norm(lam_o)) if lam_o is not None else None,
        "top_force_exudyn_N": float(np.linalg.norm(lam_e)),
        "top_force_exact_N": float((rope_pendulum.M_HOOK + rope_pendulum.ROPE.rhoA * LENGTH) * G),
    }
    print("static:", out["static"])

    # 2. references and accuracy
    dt_ref = DT / a.refine
    _, _, t, x = ours(T, dt_ref, TIGHT)
    grid, ref_o = on_grid(t, x, T)
    _, _, _, _, t, x = exudyn_run(T, dt_ref, rel_tol=1e-10, abs_tol=1e-12)  # 1e-11 fails: round-off
    _, ref_e = on_grid(t, x, T)
    acc = {"reference_dt_s": dt_ref, "references_apart_m": errors(ref_o, ref_e)}
    _, _, t, x = ours(T, DT)
    _, hook_o = on_grid(t, x, T)
    _, _, _, _, t, x = exudyn_run(T, DT)
    _, hook_e = on_grid(t, x, T)
    acc["ours_vs_own_reference_m"] = errors(hook_o, ref_o)
    _, _, t, x = ours(T, DT / 2)  # the order: second, so the reference is converged
    acc["ours_half_dt_vs_own_reference_m"] = errors(on_grid(t, x, T)[1], ref_o)
    acc["exudyn_vs_own_reference_m"] = errors(hook_e, ref_e)
    acc["ours_vs_exudyn_reference_m"] = errors(hook_o, ref_e)
    acc["exudyn_vs_ours_reference_m"] = errors(hook_e, ref_o)
    hp_o, _ = half_period(grid, ref_o)
    hp_e, _ = half_period(grid, ref_e)
    acc["half_period_ours_s"], acc["half_period_exudyn_s"] = hp_o, hp_e
    out["accuracy"] = acc
    print("accuracy (max, rms) [m]:", acc)

    # 3. speed: interleaved, fastest of each; ours warmed up (compiled) by the runs above
    best: dict = {}
    for _ in range(a.repeat):
        for name in ("ours", "exudyn_sparse", "exudyn_dense"):
            if name == "ours":
                wall, stats, *_ = ours(T, DT, record=False)
                steps, its, jacs = stats.steps, stats.newton_iterations, stats.jacobians
            else:
                wall, steps, its, jacs, *_ = exudyn_run(
                    T, DT, sparse=name == "exudyn_sparse", record=False
                )
            if name not in best or wall[1] < best[name]["cpu_s"]:
                best[name] = {
                    "cpu_s": wall[1],
                    "wall_s": wall[0],
                    "steps": int(steps),
                    "ms_per_step": 1e3 * wall[1] / steps,
                    "wall_ms_per_step": 1e3 * wall[0] / steps,
                    "newton_iterations_per_step": its / steps,
                    "jacobians_per_step": jacs / steps,
                }
    pre_us = 1e6 * exudyn_prestep_cost(T)
    ex = min(best["exudyn_sparse"]["ms_per_step"], best["exudyn_dense"]["ms_per_step"])
    out["speed"] = {
        "runs": best,
        "ratio_ours_over_exudyn": best["ours"]["ms_per_step"] / ex,
        "ratio_ours_over_exudyn_wall": best["ours"]["wall_ms_per_step"]
        / min(best["exudyn_sparse"]["wall_ms_per_step"], best["exudyn_dense"]["wall_ms_per_step"]),
        "repeat": a.repeat,
        "target_ratio": 0.8,
        "exudyn_python_prestep_us_per_step": pre_us,
    }
    print(
        _common.table(
            [{"code": k, **{c: f"{v:.4g}" for c, v in r.items()}} for k, r in best.items()],
            [
                "code",
                "ms_per_step",
                "wall_ms_per_step",
                "newton_iterations_per_step",
                "jacobians_per_step",
                "steps",
            ],
        )
    )
    print(
        f"ours / Exudyn per step: {out['speed']['ratio_ours_over_exudyn']:.3f} "
        f"(fastest of {a.repeat} interleaved runs each; Exudyn's Python pre-step: {pre_us:.1f} us/step)"
    )

    # 4. our Newton tolerance
    if not a.skip_sweep:
        err_t = acc["ours_vs_own_reference_m"]
        _, _, t, x = ours(T, DT, TIGHT)
        _, tight = on_grid(t, x, T)
        settings = [
            (1e-12, 1e-11),
            (1e-10, 1e-8),  # the default
            (1e-8, 1e-6),
            (1e-7, 1e-5),
            (1e-6, 1e-4),
            (1e-5, 1e-3),
            (1e-4, 1e-2),
            (1e-10, 1e-4),
            (1e-6, 1e-8),
        ]
        rows = []
        for tq, tr in settings:  # the trajectories (a callback every SAMPLE s)
            _, stats, t, x = ours(T, DT, NewtonOptions(tol_q=tq, tol_r=tr))
            _, h = on_grid(t, x, T)
            rows.append(
                {
                    "tol_q_m": tq,
                    "tol_r": tr,
                    "ms_per_step": math.inf,
                    "newton_iterations_per_step": stats.newton_iterations / stats.steps,
                    "jacobians_per_step": stats.jacobians / stats.steps,
                    "newton_error_max_m": errors(h, tight)[0],
                    "total_error_max_m": errors(h, ref_o)[0],
                    "newton_over_time_error": errors(h, tight)[0] / err_t[0],
                }
            )
        # the timings: no recording, interleaved with each other and with Exudyn (sparse)
        ex_best = math.inf
        for _ in range(a.repeat):
            for row in rows:
                opts = NewtonOptions(tol_q=row["tol_q_m"], tol_r=row["tol_r"])
                wall, stats, *_ = ours(T, DT, opts, record=False)
                row["ms_per_step"] = min(row["ms_per_step"], 1e3 * wall[1] / stats.steps)
            wall, steps, *_ = exudyn_run(T, DT, sparse=True, record=False)
            ex_best = min(ex_best, 1e3 * wall[1] / steps)
        for row in rows:
            row["ratio_ours_over_exudyn"] = row["ms_per_step"] / ex_best
        out["tolerance_sweep_exudyn_ms_per_step"] = ex_best
        out["tolerance_sweep"] = rows
        print(_common.table([{k: f"{v:.3g}" for k, v in r.items()} for r in rows], list(rows[0])))
    print("->", _common.write("vs_exudyn_quick" if a.quick else "vs_exudyn", out))


if __name__ == "__main__":
    main()
