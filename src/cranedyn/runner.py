"""Scenario in, results out: the application layer between the CLI and the physics.

``run_scenario`` checks the output folder (writable, free space, not locked by another
run), builds the crane from a validated scenario, starts from static equilibrium,
integrates with remeshing, records the outputs, and writes results.nc, timeseries.csv,
summary.json and scenario.toml. Every way a run can end leaves valid, readable results
and a summary whose ``status`` says how (docs/outputs.md):

    completed | solver-failure | interrupted | out-of-disk | write-failure |
    structure-overloaded | rope-overloaded | sling-overloaded | hook-on-ground |
    payload-on-ground | hook-at-sheave

(and "killed", written by ``cranedyn recover`` for a run that could not say it itself).
SIGINT, SIGTERM and SIGHUP are caught by handlers that only set a flag; the time loop
looks at it between steps (``system.simulation.run``'s ``should_stop``), so nothing is
ever raised inside compiled code, and the run ends "interrupted" with its results.
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import functools
import gc
import math
import os
import pathlib
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from .integrate.dynamics import StepStats
from .integrate.system import ConvergenceError
from .io.folders import check_free_space, check_writable, clear_run_outputs, make_output_folder
from .io.lock import FolderLocked, RunLock
from .io.obstacle_summary import obstacle_summary
from .io.payload_summary import payload_summary
from .io.results import (
    SUMMARY_RESERVE,
    Ballast,
    Recorder,
    estimate_bytes,
    reeving_summary,
    reserve_summary,
    scenario_file_text,
    slew_summary,
    write_csv,
    write_summary,
)
from .io.trolley_summary import has_trolley_rope_columns, trolley_rope_summary, trolley_summary
from .io.vtk import export_vtk
from .io.winch_summary import winch_summary
from .motion import motion_end
from .scenario import Scenario, builtin_names, builtin_scenario, scenario_to_toml
from .scenario.build import Setup, build
from .scenario.site import site_obstacles
from .scenario.trolley_drive import trolley_drive
from .scenario.winch import winch_drive
from .system.crane import CraneModel
from .system.hoist_observables import ReevingTensions
from .system.limits import STATUSES as LIMIT_STATUSES
from .system.limits import LimitChecker, LimitReached, SlingWatch
from .system.observables import Observable, observables, slewing_observables
from .system.payload_loop import payload_static_start, run_with_payload
from .system.payload_observables import lowered_path, payload_observables
from .system.simulation import RemeshEvent, RunStopped, run, static_start
from .system.trolley_run import TrolleyOutputs, TrolleyRopeOutputs, run_trolley
from .system.winch_run import WinchOutputs, run_winch
from .wind.observables import wind_observables

# exit status of `cranedyn run` for each way a run ends ("interrupted": 128 + the signal)
EXIT_CODES = {
    "completed": 0,
    "solver-failure": 1,
    "out-of-disk": 4,
    "write-failure": 4,
    **{s: 3 for s in LIMIT_STATUSES},
}
REFUSED_EXIT = 2  # the run was refused before it started (bad input, folder, lock, space)
STOP_SIGNALS = tuple(
    getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n)
)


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


class RunRefused(ValueError):
    """The run was refused before anything ran: the output folder cannot be written,
    has too little free space, or another run is writing it (exit status 2)."""


class StartError(RuntimeError):
    """The run could not start: no static equilibrium at t = 0. The folder holds the
    (empty) results and a summary saying so; ``outcome`` is the RunOutcome."""

    outcome: RunOutcome | None = None


@dataclass
class RunOutcome:
    status: str  # see the module docstring
    summary: dict
    files: dict
    message: str = ""
    exit_code: int = 0  # of `cranedyn run` (EXIT_CODES; 128 + signal when interrupted)
    signal: int | None = None  # the signal that interrupted the run
    warnings: list = field(default_factory=list)  # lines for a human (also in the summary)


class StopSignals:
    """SIGINT, SIGTERM, SIGHUP handlers that only record the first signal (a context
    manager; the previous handlers come back on exit). Calling the object is the
    time loop's ``should_stop``: the signal's name once one has arrived, else None.
    Outside the main thread (where Python cannot install handlers) it does nothing."""

    def __init__(self, signals: Iterable[int] = STOP_SIGNALS):
        self.signals = tuple(signals)
        self.received = None  # the first signal number received
        self._previous: dict[int, Any] = {}

    def _handler(self, signum, frame):  # only sets the flag: never raises
        if self.received is None:
            self.received = signum

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in self.signals:
                with contextlib.suppress(ValueError, OSError):
                    self._previous[s] = signal.signal(s, self._handler)
        return self

    def __exit__(self, *exc):
        for s, h in self._previous.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)
        self._previous.clear()
        return False

    @property
    def name(self) -> str | None:
        return signal.Signals(self.received).name if self.received is not None else None

    def __call__(self):
        return self.name


class _WriteFailed(Exception):
    """The recorder could not write (wraps the OSError or h5py error)."""

    def __init__(self, err: BaseException):
        super().__init__(str(err))
        self.err = err


def _write_message(err: BaseException) -> str:
    """One line for a human about a failed write (HDF5's messages span lines)."""
    status = _write_status(err)
    head = str(err).splitlines()[0] if str(err) else type(err).__name__
    head = head if len(head) <= 160 else head[:157] + "..."
    why = "the disk is full" if status == "out-of-disk" else "a write failed"
    return f"cannot write the results: {why} ({type(err).__name__}: {head})"


def _write_status(err: BaseException) -> str:
    """ "out-of-disk" for a full disk or quota, else "write-failure"."""
    e: BaseException | None = err
    while e is not None:
        if (
            getattr(e, "errno", None) in (errno.ENOSPC, errno.EDQUOT)
            or "No space left" in str(e)
            or "errno = 28" in str(e)
        ):
            return "out-of-disk"
        e = e.__cause__ or e.__context__
    return "write-failure"


def _motion_end(setup) -> float:
    laws: tuple = (setup.parts.trolley_law, setup.parts.rope_length)
    if setup.parts.slew_law is not None:  # the slew is a motion as well
        laws = (*laws, setup.parts.slew_law)
    return motion_end(laws, setup.scenario.scenario.t_end)


def _needed_bytes(setup, t_end: float, every: int, dt: float) -> tuple[float, int]:
    """What the run will write [B], with room to spare (x1.25, + 1 MiB, + the summary),
    and the size of its reserve file [B] (the CSV's share + 1 MiB for HDF5's metadata,
    at most 64 MiB; part of the total)."""
    n_rows = math.floor(t_end / (every * dt) + 1e-9) + 2
    ts = np.linspace(0.0, t_end, 201)
    L_max = max(float(setup.parts.rope_length(float(t))[0]) for t in ts)
    rule = setup.parts.rule
    n_nodes = math.ceil(L_max / (rule.merge * rule.Ls)) + 2
    total = (
        1.25 * estimate_bytes(n_rows, n_nodes, int(setup.parts.structure.n))
        + 2**20
        + SUMMARY_RESERVE
    )
    csv = estimate_bytes(n_rows, 0, 0) - estimate_bytes(0, 0, 0)
    return total, int(min(csv + 2**20, 64 * 2**20))


def _is_paper_builtin(scenario) -> str | None:
    """The built-in's name if ``scenario`` is one of the paper's built-ins unchanged."""
    name = scenario.scenario.name
    if name in builtin_names():
        try:
            return name if builtin_scenario(name) == scenario else None
        except Exception:
            return None
    return None


def _stderr_warning(msg: str) -> None:
    print(f"cranedyn: warning: {msg}", file=sys.stderr)


# ------------------------------------------------- [payload] runs (docs/payload.md)
def _start_state(setup: Setup, model: CraneModel) -> Any:
    """The static start: the crane's, or with [payload] the crane with its bodies (the
    full state of ``system.payload_loop``)."""
    if setup.payload is None:
        return static_start(model, 0.0, options=setup.options)
    return payload_static_start(model, setup.payload, options=setup.options)


def _time_loop(
    setup: Setup, watch: SlingWatch | None = None, breaks: list | None = None
) -> Callable[..., object]:
    """The run loop: ``system.simulation.run``, with [payload] its payload twin
    (``run_with_payload``: the same arguments, the bodies stepped along, the slings'
    tensions seen by ``watch`` at every step, the slings that break appended to
    ``breaks``), with [winch] the winch's (``_winch_or_crane_run``; validation refuses
    both tables together)."""
    if setup.payload is None:
        return _winch_or_crane_run(setup.scenario)
    return functools.partial(run_with_payload, spec=setup.payload, watch=watch, breaks=breaks)


def _sling_watch(setup: Setup) -> SlingWatch | None:
    """The slings' working-load watch of a [payload] run (None without one)."""
    if setup.payload is None:
        return None
    return SlingWatch(tuple(s.working_load_limit for s in setup.payload.slings))


def _recorded_path(setup: Setup) -> Any:
    """The ideal path the run's payload point is recorded against: the scenario's, with
    [payload] lowered by the rigging to the payload's centre (docs/payload.md §5)."""
    if setup.payload is None:
        return setup.path
    return lowered_path(setup.path, setup.payload)


def _payload_summary(recorder: Recorder, setup: Setup) -> dict:
    spec = setup.payload
    assert spec is not None
    return payload_summary(recorder, _motion_end(setup), len(spec.slings), spec.hook is not None)


def _payload_lines(s: dict, num: Callable[..., str]) -> list[str]:
    """The printout lines of a [payload] run."""
    return [
        f"  peak sling tension    {num('peak_sling_tension_N', 1e3, '.2f', 'kN')} (min "
        f"{num('min_sling_tension_N', 1e3, '.2f', 'kN')})",
        f"  peak payload angles   pitch {num('peak_payload_pitch_deg', fmt='.2f', unit='deg')}"
        f", roll {num('peak_payload_roll_deg', fmt='.2f', unit='deg')}, yaw change "
        f"{num('payload_yaw_change_deg', fmt='.2f', unit='deg')}",
        f"  residual payload sway {num('residual_payload_sway_m', fmt='.3f', unit='m')}",
    ]


def run_scenario(
    scenario: Scenario,
    out_dir: str | os.PathLike[str],
    progress: Callable[[Progress], object] | None = None,
    *,
    use_cache: bool = True,
    t_stop: float | None = None,
    should_stop: Callable[[], object] | None = None,
    handle_signals: bool = True,
    warn: Callable[[str], object] | None = None,
    option: str = "--out",
) -> RunOutcome:
    """Run a scenario to its end time (or t_stop [s], earlier) into out_dir.

    progress(Progress) is called at every output. should_stop: an extra zero-argument
    callable asked between steps (a truthy reason stops the run, "interrupted").
    handle_signals: catch SIGINT/SIGTERM/SIGHUP for the duration (main thread only) and
    end the run "interrupted" with its results (``outcome.signal``; from Python, check
    ``outcome.status``: no KeyboardInterrupt is raised). warn(str) receives warnings
    (default: printed to stderr).

    RunRefused (nothing was run, nothing in the folder touched) if the folder cannot be
    made or written, lacks free space for the estimated outputs, or another run holds
    its lock. StartError if there is no static equilibrium (the folder says so). Any
    other ending returns a RunOutcome with the results written.
    """
    warn = warn or _stderr_warning
    out = pathlib.Path(out_dir)
    # the handlers go in first: a signal that lands while the folder is checked and
    # locked (tens of ms on a loaded machine) is then recorded like one mid-run, and the
    # run ends "interrupted" at its first check, instead of a KeyboardInterrupt
    # escaping from the folder code
    signals = StopSignals() if handle_signals else StopSignals(())
    with signals:
        try:
            make_output_folder(out, option)
            check_writable(out, option)
        except ValueError as err:
            raise RunRefused(str(err)) from None
        lock = RunLock(out)
        try:
            lock.acquire()
        except FolderLocked as err:
            raise RunRefused(f"{option} = {str(out)!r}: {err.reason}") from None
        except OSError as err:
            raise RunRefused(
                f"{option} = {str(out)!r}: cannot make the run lock ({err.strerror or err})"
            ) from None
        notes: list[str] = []
        if lock.stale:
            notes.append(lock.stale_message())
            warn(notes[-1])

        def stop() -> str | None:
            reason = signals() or (should_stop() if should_stop is not None else None)
            return str(reason) if reason else None

        try:
            return _run_locked(
                scenario,
                out,
                progress=progress,
                use_cache=use_cache,
                t_stop=t_stop,
                stop=stop,
                signals=signals,
                warn=warn,
                notes=notes,
                option=option,
            )
        finally:
            lock.release()


def _run_locked(
    scenario: Scenario,
    out: pathlib.Path,
    *,
    progress: Callable[[Progress], object] | None,
    use_cache: bool,
    t_stop: float | None,
    stop: Callable[[], str | None],
    signals: StopSignals,
    warn: Callable[[str], object],
    notes: list[str],
    option: str,
) -> RunOutcome:
    t_setup = time.perf_counter()
    try:
        setup = build(scenario, use_cache=use_cache)
        # the scenario's extra observables, resolved on the structure (node names, the
        # node nearest to given coordinates) before anything is written
        outputs = observables(scenario.output.points, setup.parts.structure)
        if setup.parts.slew_law is not None:  # the slewing outputs (docs/outputs.md)
            outputs = (*outputs, *slewing_observables(_recorded_path(setup)))
        if setup.parts.aero is not None:  # [wind]: wind and drag series (docs/wind.md)
            outputs = (
                *outputs,
                *wind_observables(structure=setup.parts.structure_wind is not None),
            )
        if setup.parts.reeving is not None:  # [hoist]: fall and run tensions (docs/hoisting.md)
            # with a [winch] the drum's winch_line_tension (WinchOutputs) is the line pull
            outputs = (*outputs, ReevingTensions(setup.parts.reeving, scenario.winch is None))
        if setup.payload is not None:  # [payload]: the bodies' outputs (docs/payload.md)
            outputs = (
                *outputs,
                *payload_observables(setup.payload, _recorded_path(setup), setup.path),
            )
        if scenario.winch is not None:  # [winch]: the drive's series (docs/winch.md)
            outputs = (*outputs, WinchOutputs())
        if scenario.trolley_drive is not None:  # the drive's series (docs/trolley.md)
            outputs = (*outputs, TrolleyOutputs())
            if scenario.trolley_drive.transmission == "rope":  # the trolley rope's runs
                outputs = (*outputs, TrolleyRopeOutputs())
    except ValueError as err:  # a scenario the crane cannot be built from: bad input
        raise RunRefused(
            f"cannot build the crane of scenario {scenario.scenario.name!r}: {err}"
        ) from None
    sv = scenario.solver
    t_end = scenario.scenario.t_end if t_stop is None else min(t_stop, scenario.scenario.t_end)
    every = max(1, round(scenario.output.every / sv.dt))
    need, reserve = _needed_bytes(setup, t_end, every, sv.dt)
    try:
        check_free_space(out, need, option)
    except ValueError as err:
        raise RunRefused(str(err)) from None
    # the folder is this run's from here on: an earlier run's outputs go, the scenario
    # and a "running" summary are written first (they survive a kill; the summary's
    # room is reserved for the final one)
    clear_run_outputs(out)
    started = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    toml = scenario_to_toml(scenario, inline_tables=True)
    try:
        (out / "scenario.toml").write_text(scenario_file_text(toml))
        reserve_summary(
            out,
            {
                "status": "running",
                "scenario": scenario.scenario.name,
                "pid": os.getpid(),
                "host": socket.gethostname(),
                "started": started,
                "message": "the run is in progress (or was killed: `cranedyn recover DIR`)",
            },
        )
    except OSError as err:
        clear_run_outputs(out)
        raise RunRefused(
            f"{option} = {str(out)!r}: cannot write the run's first files ({err.strerror or err})"
        ) from None
    ballast = Ballast(out, reserve)
    try:
        with _frozen_heap():
            return _run_started(
                scenario,
                out,
                progress=progress,
                setup=setup,
                outputs=outputs,
                t_setup=t_setup,
                t_end=t_end,
                every=every,
                stop=stop,
                signals=signals,
                warn=warn,
                notes=notes,
                started=started,
                ballast=ballast,
            )
    finally:
        ballast.release()


@contextlib.contextmanager
def _frozen_heap() -> Iterator[None]:
    """The cyclic garbage collector's generations moved to its permanent one for the
    run (``gc.freeze``) and back at its end (``gc.unfreeze``): its passes over the
    oldest generation walk every tracked object of the process (the modules, numba's
    and scipy's, the set-up: ~70 ms of CPU time in a pick-and-place run, most of it one
    full collection), while what the run makes and drops is young. Frozen objects that
    become garbage meanwhile are collected after the run. A heap the caller froze
    (``gc.get_freeze_count() > 0``, e.g. before forking workers) is left as it is."""
    if gc.get_freeze_count() or not gc.isenabled():
        yield
        return
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def _run_started(
    scenario: Scenario,
    out: pathlib.Path,
    *,
    progress: Callable[[Progress], object] | None,
    setup: Setup,
    outputs: Sequence[Observable],
    t_setup: float,
    t_end: float,
    every: int,
    stop: Callable[[], str | None],
    signals: StopSignals,
    warn: Callable[[str], object],
    notes: list[str],
    started: str,
    ballast: Ballast,
) -> RunOutcome:
    sv = scenario.solver

    model = CraneModel(setup.parts, setup.mesh)
    # streamed to out/results.nc.part as it goes: a hard-killed run leaves that file
    recorder = Recorder(_recorded_path(setup), out_dir=out, observables=outputs)
    recorder._store.on_error = ballast.release  # a failed append gets the reserve's room
    # filled as the run goes: valid however it ends
    stats, events = StepStats(), cast("list[RemeshEvent]", [])
    status, message, reached, error = "completed", "", [], None
    watch = _sling_watch(setup)
    breaks: list = []  # the slings that broke (payload.sling_break = "drop")
    state0 = None
    try:
        state0 = _start_state(setup, model)
    except Exception as err:
        status = "solver-failure"
        hint = ""
        if isinstance(err, ConvergenceError):
            hint = (
                f"; allowed: raise solver.max_iter (now {sv.max_iter}) or relax "
                f"solver.newton_tol (now {sv.newton_tol:g})"
            )
        message = f"no static equilibrium to start from: {err}{hint}"
        error = {"type": type(err).__name__, "message": str(err), "phase": "static start"}
    if state0 is not None:  # the limits' one-time set-up (stress map): set-up, not run
        LimitChecker(setup.limits, setup.parts.structure).prepare()
    setup_time = time.perf_counter() - t_setup
    t_run = time.perf_counter()
    bar = [progress]

    def on_output(m, s, work):
        try:
            recorder(m, s, work)
        except Exception as err:
            raise _WriteFailed(err) from err
        if bar[0]:
            try:
                bar[0](
                    Progress(
                        s.t,
                        t_end,
                        stats.steps,
                        stats.newton_iterations,
                        m.mesh.n_elements,
                        time.perf_counter() - t_run,
                    )
                )
            except OSError:  # a terminal that went away (SIGHUP) is no reason to stop
                bar[0] = None

    sig = None
    if state0 is not None:
        try:
            _time_loop(setup, watch, breaks)(
                setup.parts,
                setup.mesh,
                t_end,
                sv.dt,
                setup.scheme,
                every,
                setup.options,
                sv.max_step_halvings,
                state=state0,
                on_output=on_output,
                stats=stats,
                events=events,
                limits=setup.limits,
                should_stop=stop,
            )
        except LimitReached as err:
            status, message, reached = err.status, err.message, err.reached
        except RunStopped as err:
            status, sig = "interrupted", signals.received
            message = f"interrupted by {err.reason}" + (
                " (Ctrl-C)" if err.reason == "SIGINT" else ""
            )
        except _WriteFailed as err:
            status, message = _write_status(err.err), _write_message(err.err)
            error = {"type": type(err.err).__name__, "message": str(err.err), "phase": "recording"}
        except ConvergenceError as err:
            status, message = "solver-failure", str(err)
            error = {"type": type(err).__name__, "message": str(err), "phase": "time loop"}
        except KeyboardInterrupt:  # no handlers (not the main thread)
            status, message, sig = "interrupted", "interrupted by the user (Ctrl-C)", signal.SIGINT
        except Exception as err:
            status = "solver-failure"
            message = f"{type(err).__name__}: {err}"
            error = {"type": type(err).__name__, "message": str(err), "phase": "time loop"}
    wall = time.perf_counter() - t_run

    # ------------------------------------------------------------- writing
    write_failed = status in ("out-of-disk", "write-failure")
    ballast.release()  # its room is for the final writes (and for closing the file)
    if not write_failed:
        try:
            recorder.flush()
        except Exception as err:
            status, message = _write_status(err), _write_message(err)
            error = {"type": type(err).__name__, "message": str(err), "phase": "writing"}
            write_failed, reached = True, []
    rows_lost = recorder.abort() if write_failed else 0

    structure = setup.parts.structure
    fy = setup.limits.yield_stress
    allowable = (fy if fy is not None else 345e6) / 1.5
    extra = {
        "status": status,
        "message": message,
        "exit_code": EXIT_CODES.get(status, 128 + int(sig) if sig is not None else 1),
        "signal": signal.Signals(sig).name if sig is not None else None,
        "error": error,
        "scenario": scenario.scenario.name,
        "cranedyn_steps": stats.steps,
        "newton_iterations": stats.newton_iterations,
        "jacobians": stats.jacobians,
        "step_halvings": stats.step_halvings,
        "remeshes": len(events),
        "max_remesh_energy_jump_J": max((abs(e.energy_jump) for e in events), default=0.0),
        "wall_time_s": wall,
        "setup_time_s": setup_time,
        "dt_s": sv.dt,
        "structure_modes": int(structure.n),
        "track_height_m": setup.track_height,
        "allowable_stress_Pa": allowable,
        "limits": setup.limits.as_dict(),
        "limits_reached": [r.as_dict() for r in reached],
        "warnings": [],
        "rows_lost": rows_lost,
        "started": started,
        "pid": os.getpid(),
    }
    if status == "interrupted" and extra["exit_code"] == 1:
        extra["exit_code"] = 130
    try:
        summary = recorder.summary(
            _motion_end(setup), extra, allowable_stress=allowable if structure.n else None
        )
        if setup.parts.slew_law is not None:
            summary.update(slew_summary(recorder, _motion_end(setup)))
        if scenario.site is not None and scenario.site.obstacles:  # [site] (issue 13)
            summary.update(
                obstacle_summary(
                    recorder,
                    site_obstacles(scenario.site),
                    scenario.site.payload_radius,
                    setup.path,
                    rope_radius=scenario.rope.radius,
                )
            )
            d_rope = summary["obstacle_clearance_rope_min_m"]
            if d_rope < scenario.site.clearance:  # NaN (no rows): no warning
                summary["warnings"].append(
                    {
                        "kind": "obstacle-clearance-rope",
                        "t_s": summary["obstacle_clearance_rope_min_t_s"],
                        "message": f"the rope came within {d_rope:.3f} m of obstacle "
                        f"{summary['obstacle_clearance_rope_min_obstacle']!r} at t = "
                        f"{summary['obstacle_clearance_rope_min_t_s']:.2f} s, less than "
                        f"site.clearance = {scenario.site.clearance:g} m",
                    }
                )
            d_min = summary["obstacle_clearance_min_m"]
            if d_min < scenario.site.clearance:  # NaN (no rows): no warning
                summary["warnings"].append(
                    {
                        "kind": "obstacle-clearance",
                        "t_s": summary["obstacle_clearance_min_t_s"],
                        "message": f"the payload's envelope came within {d_min:.3f} m of "
                        f"obstacle {summary['obstacle_clearance_min_obstacle']!r} at t = "
                        f"{summary['obstacle_clearance_min_t_s']:.2f} s, less than "
                        f"site.clearance = {scenario.site.clearance:g} m (planned: "
                        f"{summary['obstacle_clearance_planned_min_m']:.3f} m)",
                    }
                )
        if setup.parts.reeving is not None:
            summary.update(reeving_summary(recorder, setup.parts.reeving.falls))
        if setup.payload is not None:
            summary.update(_payload_summary(recorder, setup))
        if watch is not None:
            summary["sling_working_load_limits_N"] = list(watch.wll)
            # NaN for a sling never seen (no step checked)
            summary["peak_sling_tensions_every_step_N"] = [
                float(v) if v > -math.inf else math.nan for v in watch.peak
            ]
            summary["sling_breaks"] = [b.as_dict() for b in breaks]
        if scenario.winch is not None:
            summary.update(winch_summary(recorder))
        if scenario.trolley_drive is not None:
            summary.update(trolley_summary(recorder))
            if has_trolley_rope_columns(recorder):
                summary.update(trolley_rope_summary(recorder))
    except Exception as err:
        summary = {
            "t_end_reached_s": 0.0,
            "comparison_points": 0,
            **extra,
            "message": f"{message}; the recorded outputs could not be read back ({err})",
        }
    t_reached = summary.get("t_end_reached_s") or 0.0
    summary["real_time_factor"] = t_reached / wall if wall > 0 else math.inf
    first_over = summary.pop("first_above_allowable_s", None)
    if first_over is not None and status not in ("structure-overloaded",):
        summary["warnings"].append(
            {
                "kind": "stress-above-allowable",
                "t_s": first_over,
                "message": f"a member stress exceeds the allowable {allowable / 1e6:.0f} MPa (fy / 1.5) "
                f"from t = {first_over:.3f} s (peak {summary['peak_von_mises_Pa'] / 1e6:.1f} MPa, "
                f"below yield): the run went on",
            }
        )
    if watch is not None:
        summary["warnings"] += watch.warnings()
    summary["warnings"] += [
        {
            "kind": "sling-broke",
            "t_s": b.t,
            "message": f"sling {b.sling} broke at t = {b.t:.3f} s (tension {b.tension / 1e3:.3f} "
            f"kN > its breaking load {b.breaking_load / 1e3:.3f} kN): the run went on without it",
        }
        for b in breaks
    ]
    summary["warnings"] += [{"kind": "stale-lock", "message": n} for n in notes]
    # the crane data's warnings (issue 15: the static load over the members' allowable);
    # when the run itself saw a stress over the allowable, its warning carries the cause
    over = [w for w in summary["warnings"] if w.get("kind") == "stress-above-allowable"]
    if over and setup.warnings:
        over[0]["message"] += "; before the run: " + " ".join(setup.warnings)
    else:
        summary["warnings"] += [{"kind": "crane-strength", "message": w} for w in setup.warnings]

    files, not_written = {}, {}
    try:
        files["csv"] = write_csv(out, recorder)
    except Exception as err:
        not_written["timeseries.csv"] = str(err)
    nc = out / "results.nc"
    if write_failed and not recorder.file_readable():
        not_written["results.nc"] = (
            f"{recorder.file.name} could not be completed and is not "
            f"readable after the failed write"
        )
    else:
        try:
            recorder._store.finish(
                nc,
                {"software": "cranedyn", "scenario": scenario.scenario.name, "status": status},
                update_closed=not write_failed,
            )
            files["netcdf"] = nc
        except Exception as err:
            not_written["results.nc"] = str(err)
    files["scenario"] = out / "scenario.toml"
    if not_written:
        summary["files_not_written"] = not_written
    try:
        files["summary"] = write_summary(out, summary)
    except Exception as err:
        not_written["summary.json"] = str(err)
        warn(f"summary.json could not be written ({err})")
    if (
        scenario.output.paraview
        and not write_failed
        and "netcdf" in files
        and summary.get("comparison_points")
    ):
        o = scenario.output
        pv_every = 1 if o.paraview_every is None else max(1, round(o.paraview_every / o.every))
        try:
            files["paraview"] = export_vtk(out, every=pv_every)
        except OSError as err:
            warn(f"no ParaView series ({err}); the results are unaffected")
    lines = [w["message"] for w in summary["warnings"] if w["kind"] != "stale-lock"]
    outcome = RunOutcome(status, summary, files, message, summary["exit_code"], sig, lines)
    if state0 is None:
        e = StartError(message)
        e.outcome = outcome
        raise e
    return outcome


# --- [winch] (issue 14, docs/winch.md) ----------------------------------------------------
def _winch_or_crane_run(scenario: Scenario) -> Callable[..., object]:
    """The time loop of the scenario: ``simulation.run`` (the prescribed hoist), or with
    a [winch] table ``winch_run.run_winch`` with its drive bound (the same arguments,
    callbacks and exceptions; the crane's static start is the winch's, drum held)."""
    if scenario.trolley_drive is not None:  # [trolley_drive] (docs/trolley.md)
        return _trolley_run(scenario)
    if scenario.winch is None:
        return run
    drive = winch_drive(scenario.winch)

    def winch_loop(parts: Any, mesh: Any, *args: Any, **kwargs: Any) -> object:
        return run_winch(parts, mesh, drive, *args, **kwargs)

    return winch_loop


# --- [trolley_drive] (issue 14, docs/trolley.md) --------------------------------------
def _trolley_run(scenario: Scenario) -> Callable[..., object]:
    """``trolley_run.run_trolley`` with the scenario's drive bound (``simulation.run``'s
    arguments, callbacks and exceptions; validation refuses it with a [winch] table)."""
    assert scenario.trolley_drive is not None
    drive = trolley_drive(scenario.trolley_drive)

    def trolley_loop(parts: Any, mesh: Any, *args: Any, **kwargs: Any) -> object:
        return run_trolley(parts, mesh, drive, *args, **kwargs)

    return trolley_loop


def describe(outcome: RunOutcome, scenario: Scenario, out_dir: str | os.PathLike[str]) -> list:
    """The summary printout of a run (lines), as `cranedyn run` prints it."""
    s = outcome.summary

    def num(key, scale=1.0, fmt=".4f", unit=""):
        v = s.get(key)
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            return "n/a"
        return f"{v / scale:{fmt}}" + (f" {unit}" if unit else "")

    lines = [
        f"cranedyn run {scenario.scenario.name}: {outcome.status}"
        + (f" ({outcome.message})" if outcome.message else "")
    ]
    paper = {"paper-straight": "0.4255", "paper-curve": "0.4765"}.get(
        _is_paper_builtin(scenario) or ""
    )
    lines.append(
        f"  payload path RMSE     {num('rmse_m', unit='m')}"
        + (f"   (Yu & Li 2025 report {paper} m for this path)" if paper else "")
    )
    if s.get("structure_modes"):
        lines.append(f"  peak jib-tip dz       {num('peak_jib_tip_dz_m', unit='m')}")
        lines.append(
            f"  peak von Mises        {num('peak_von_mises_Pa', 1e6, '.1f', 'MPa')} (allowable "
            f"{s['allowable_stress_Pa'] / 1e6:.0f} MPa = fy/1.5)"
        )
    else:
        lines.append("  structure             no structure (rigid track)")
    for r in s.get("limits_reached", []):
        lines.append(f"  limit reached         {r['message']}")
    for w in outcome.warnings:
        lines.append(f"  warning               {w}")
    if "peak_sling_tension_N" in s:  # a [payload] run (docs/payload.md)
        lines += _payload_lines(s, num)
    if "peak_sway_tangential_deg" in s:  # a slewing run (docs/outputs.md)
        lines.append(
            f"  peak sway             radial {num('peak_sway_radial_deg', fmt='.2f', unit='deg')}"
            f", tangential {num('peak_sway_tangential_deg', fmt='.2f', unit='deg')}"
        )
    if "winch_peak_motor_torque_Nm" in s:  # a winch run (docs/winch.md)
        lines.append(
            f"  winch                 peak motor torque "
            f"{num('winch_peak_motor_torque_Nm', fmt='.1f', unit='N m')}, power "
            f"{num('winch_peak_motor_power_W', 1e3, '.1f', 'kW')}, line tension "
            f"{num('winch_peak_line_tension_N', 1e3, '.1f', 'kN')}"
        )
    if "trolley_peak_motor_torque_Nm" in s:  # a driven-trolley run (docs/trolley.md)
        lines.append(
            f"  trolley drive         peak motor torque "
            f"{num('trolley_peak_motor_torque_Nm', fmt='.1f', unit='N m')}, power "
            f"{num('trolley_peak_motor_power_W', 1e3, '.2f', 'kW')}, drive force "
            f"{num('trolley_peak_drive_force_N', 1e3, '.2f', 'kN')}, speed "
            f"{num('trolley_peak_speed_m_s', fmt='.3f', unit='m/s')}"
        )
    lines.append(
        f"  wall time             {s['wall_time_s']:.1f} s, real-time factor "
        f"{num('real_time_factor', fmt='.2f')}, remeshes {s['remeshes']}"
    )
    lines.append(f"  results in            {pathlib.Path(out_dir).resolve()}")
    if "paraview" in outcome.files:
        lines.append(f"  ParaView series       {outcome.files['paraview'].resolve()}")
    return lines
