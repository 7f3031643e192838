"""Scenario in, results out: the application layer between the CLI and the physics.

``run_scenario`` builds the crane from a validated scenario, starts from static
equilibrium, integrates with remeshing, records the outputs, and writes results.nc,
timeseries.csv, summary.json and scenario.toml. Whatever happens (a solver failure,
Ctrl-C), the outputs recorded so far are written, valid and readable, and the summary
says how the run ended.
"""

from __future__ import annotations

import math
import pathlib
import time
from dataclasses import dataclass

from .integrate.dynamics import StepStats
from .integrate.system import ConvergenceError
from .io.crane_results import Recorder, write_results
from .scenario import Scenario, scenario_to_toml
from .scenario.build import build
from .system.crane import CraneModel
from .system.simulation import run, static_start


@dataclass(frozen=True)
class Progress:
    """Where a run stands, passed to the progress callback at every output."""

    t: float  # simulated time reached [s]
    t_end: float  # end time of the run [s]
    steps: int  # time steps taken (a halved step counts once)
    newton_iterations: int  # Newton iterations so far
    rope_elements: int  # current number of rope elements
    wall: float  # wall time since the start of integration [s]

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.t / self.wall if self.wall > 0 else math.inf


class StartError(RuntimeError):
    """The run could not start: no static equilibrium at t = 0 (nothing to write)."""


@dataclass
class RunOutcome:
    status: str  # "completed", "solver-failure" or "interrupted"
    summary: dict
    files: dict
    message: str = ""


def _motion_end(setup) -> float:
    ends = [getattr(law, "t_end", math.inf) for law in (setup.parts.trolley_law, setup.parts.rope_length)]
    finite = [e for e in ends if math.isfinite(e)]
    return max(finite) if finite else setup.scenario.scenario.t_end


def run_scenario(scenario: Scenario, out_dir, progress=None, use_cache: bool = True,
                 t_stop: float | None = None) -> RunOutcome:
    """Run a scenario to its end time (or t_stop [s], earlier); progress(Progress) is
    called at every output. StartError if there is no static equilibrium to start from;
    any later failure or Ctrl-C ends the run with the results so far written."""
    t_setup = time.perf_counter()
    setup = build(scenario, use_cache=use_cache)
    model = CraneModel(setup.parts, setup.mesh)
    try:
        state0 = static_start(model, 0.0, options=setup.options)
    except ConvergenceError as err:
        raise StartError(f"no static equilibrium to start from: {err}; allowed: raise "
                         f"solver.max_iter (now {scenario.solver.max_iter}) or relax "
                         f"solver.newton_tol (now {scenario.solver.newton_tol:g})") from None
    setup_time = time.perf_counter() - t_setup
    sv = scenario.solver
    t_end = scenario.scenario.t_end if t_stop is None else min(t_stop, scenario.scenario.t_end)
    every = max(1, int(round(scenario.output.every / sv.dt)))
    # streamed to out_dir/results.nc.part as it goes: a hard-killed run leaves that file
    recorder = Recorder(setup.path, out_dir=out_dir)
    stats, events = StepStats(), []  # filled as the run goes: valid however it ends
    t_run = time.perf_counter()

    def on_output(m, s, work):
        recorder(m, s, work)
        if progress:
            progress(Progress(s.t, t_end, stats.steps, stats.newton_iterations, m.mesh.n_elements,
                              time.perf_counter() - t_run))

    status, message = "completed", ""
    try:
        run(setup.parts, setup.mesh, t_end, sv.dt, setup.scheme, every, setup.options,
                     sv.max_step_halvings, state=state0, on_output=on_output, stats=stats,
                     events=events)
    except ConvergenceError as err:
        status, message = "solver-failure", str(err)
    except KeyboardInterrupt:
        status, message = "interrupted", "interrupted by the user (Ctrl-C)"
    wall = time.perf_counter() - t_run
    t_reached = recorder.rows[-1]["time"] if recorder.rows else 0.0
    extra = {
        "status": status,
        "message": message,
        "scenario": scenario.scenario.name,
        "cranedyn_steps": stats.steps,
        "newton_iterations": stats.newton_iterations,
        "jacobians": stats.jacobians,
        "step_halvings": stats.step_halvings,
        "remeshes": len(events),
        "max_remesh_energy_jump_J": max((abs(e.energy_jump) for e in events), default=0.0),
        "wall_time_s": wall,
        "setup_time_s": setup_time,
        "real_time_factor": t_reached / wall if wall > 0 else math.inf,
        "dt_s": sv.dt,
        "structure_modes": int(setup.parts.structure.n),
        "track_height_m": setup.track_height,
        "allowable_stress_Pa": 345e6 / 1.5,
    }
    summary = recorder.summary(_motion_end(setup), extra)
    files = write_results(pathlib.Path(out_dir), recorder, summary, scenario_to_toml(scenario, inline_tables=True),
                          attrs={"scenario": scenario.scenario.name, "status": status})
    if scenario.output.paraview and recorder.rows:
        from .io.vtk import export_vtk

        o = scenario.output
        every = 1 if o.paraview_every is None else max(1, int(round(o.paraview_every / o.every)))
        files["paraview"] = export_vtk(out_dir, every=every)
    return RunOutcome(status, summary, files, message)
