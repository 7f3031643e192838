"""Every way a run ends leaves readable results and a summary that says how.

Driven as a user drives it where a signal or a second process is involved (``cranedyn``
in a subprocess), in-process where a failure has to be injected. The vehicle is a
rigid-track scenario (no structure to build, ~5 s to start a process) with a small step,
so a run lasts long enough for a signal to land mid-run.
"""

import errno
import json
import os
import random
import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest
import xarray as xr

from cranedyn.scenario import load_scenario_text

CMD = [sys.executable, "-m", "cranedyn.cli"]

# 300 s at dt = 0.005 s: ~60 000 steps, minutes of wall time: only ever cut short here
SLOW = textwrap.dedent("""\
    [scenario]
    name = "rigid-slow"
    t_end = 300.0
    [structure]
    model = "rigid"
    track_height = 68.0
    [hook]
    payload_mass = 0.0
    [motion.trolley]
    type = "jerk_limited"
    start = 10.0
    end = 30.0
    v_max = 1.0
    a_max = 0.5
    j_max = 0.5
    t_start = 0.5
    [motion.hoist]
    type = "constant"
    value = 20.0
    [solver]
    dt = 0.005
    [output]
    every = 0.05
    """)

# rope.element_length = 0.05 m, hoisting 12 m -> 5 m at up to 1 m/s, dt = 0.05 s: the
# issue's case. The top element shrinks by |L'| dt per step, and once that exceeds
# merge_factor * Ls = 0.025 m (|L'| > 0.5 m/s, t ~ 1.5 s into the 0.5 m/s^2 ramp) it can
# pass through zero length within one step, before the remesher (which runs after each
# step) merges it: the rope model raised ValueError("element 0 has non-positive
# length"). The scenario rules now refuse it (|L'| dt <= merge_factor Ls / 2).
HOIST_SHORT_ELEMENTS = textwrap.dedent("""\
    [scenario]
    name = "hoist-short-elements"
    t_end = 10.0
    [structure]
    model = "rigid"
    track_height = 68.0
    [rope]
    element_length = 0.05
    [hook]
    payload_mass = 0.0
    [motion.trolley]
    type = "constant"
    value = 20.0
    [motion.hoist]
    type = "trapezoidal"
    start = 12.0
    end = 5.0
    v_max = 1.0
    a_max = 0.5
    t_start = 0.5
    [solver]
    dt = 0.05
    """)


def write(tmp_path, text, name="case.toml"):
    f = tmp_path / name
    f.write_text(text)
    return f


def start(scenario_file, out, *extra):
    p = subprocess.Popen(
        [*CMD, "run", str(scenario_file), "--out", str(out), "--no-plots", *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    os.set_blocking(p.stderr.fileno(), False)
    return p


def wait_for_steps(p, timeout=120):
    """Wait until the progress bar shows at least one time step taken (the bar's first
    report, at t = 0, says "steps 0": a signal sent then, on a loaded machine, could
    arrive before the first step, which these tests do not mean to check)."""
    seen, t0 = b"", time.monotonic()
    while re.search(rb"steps [1-9]", seen) is None:
        assert p.poll() is None and time.monotonic() - t0 < timeout, seen.decode(errors="replace")
        seen += p.stderr.read() or b""
        time.sleep(0.05)
    return seen


def finish(p, timeout=120):
    os.set_blocking(p.stderr.fileno(), True)
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out.decode(errors="replace"), err.decode(errors="replace")


def readable(folder):
    """summary.json (strict JSON), results.nc and timeseries.csv agree on how far it got."""
    text = (folder / "summary.json").read_text()
    summary = json.loads(
        text, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}")
    )
    t = summary["t_end_reached_s"]
    with xr.open_dataset(folder / "results.nc") as ds:
        n = ds.sizes["time"]
        assert n == summary["comparison_points"]
        if n:
            assert float(ds["time"][-1]) == pytest.approx(t, abs=1e-9)
        assert ds.attrs.get("status", summary["status"]) == summary["status"]
    rows = (folder / "timeseries.csv").read_text().strip().splitlines()
    assert len(rows) == n + 1  # header + one row per output
    assert not (folder / "results.nc.part").exists() and not (folder / "cranedyn.lock").exists()
    return summary


# ---------------------------------------------------------------- signals


@pytest.mark.parametrize(
    "sig,code",
    [(signal.SIGTERM, 143), (signal.SIGHUP, 129), (signal.SIGINT, 130)],
    ids=["SIGTERM", "SIGHUP", "SIGINT"],
)
def test_signal_mid_run_writes_results_and_exit_status(sig, code, tmp_path):
    out = tmp_path / "res"
    p = start(write(tmp_path, SLOW), out)
    wait_for_steps(p)
    time.sleep(0.3)
    p.send_signal(sig)
    rc, stdout, stderr = finish(p)
    assert rc == code, stdout + stderr
    assert "Traceback" not in stderr and "SystemError" not in stderr
    s = readable(out)
    assert s["status"] == "interrupted" and s["signal"] == sig.name and s["exit_code"] == code
    assert 0 < s["t_end_reached_s"] < 300 and s["cranedyn_steps"] >= 1
    assert f"interrupted by {sig.name}" in stdout and "readable" in stderr


SIGINT_LOOP = textwrap.dedent("""\
    import pathlib, sys
    from cranedyn.runner import run_scenario
    from cranedyn.scenario import load_scenario
    sc = load_scenario(sys.argv[1])
    for i in range(int(sys.argv[3])):
        out = pathlib.Path(sys.argv[2]) / f"run{i}"
        print(f"start {i}", flush=True)
        try:
            res = run_scenario(sc, out, warn=lambda m: None)
            print(f"end {i} {res.status}", flush=True)
        except BaseException as err:  # what the test must never see
            print(f"end {i} EXCEPTION {type(err).__name__}: {err}", flush=True)
    """)


def test_sigint_at_random_moments_never_raises_inside_compiled_code(tmp_path):
    """10 runs, each stopped by SIGINT at a random moment (0 - 1.5 s after it starts:
    the build, the static start, the Numba kernels of the steps): every one ends
    "interrupted" with readable results, never a SystemError from a compiled kernel
    nor a KeyboardInterrupt."""
    n = 10
    script = write(tmp_path, SIGINT_LOOP, "loop.py")
    p = subprocess.Popen(
        [sys.executable, str(script), str(write(tmp_path, SLOW)), str(tmp_path), str(n)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    rng = random.Random(7)
    ends = []
    t0 = time.monotonic()
    for i in range(n):
        line = p.stdout.readline()
        assert line.startswith(f"start {i}"), line + p.stderr.read()
        time.sleep(rng.uniform(0.0, 1.5))
        p.send_signal(signal.SIGINT)
        ends.append(p.stdout.readline().strip())
        assert time.monotonic() - t0 < 300
    _, stderr = p.communicate(timeout=60)
    assert p.returncode == 0, stderr
    assert "SystemError" not in stderr and "Traceback" not in stderr, stderr
    assert ends == [f"end {i} interrupted" for i in range(n)], ends
    for i in range(n):
        s = readable(tmp_path / f"run{i}")
        assert s["status"] == "interrupted" and s["signal"] == "SIGINT"


SIGINT_AT_FOLDER_CHECK = textwrap.dedent("""\
    import os, signal, sys
    from cranedyn import runner
    from cranedyn.scenario import load_scenario
    real = runner.check_writable
    def check_then_signal(*a, **k):  # the signal lands while the folder is checked
        os.kill(os.getpid(), signal.SIGINT)
        return real(*a, **k)
    runner.check_writable = check_then_signal
    try:
        res = runner.run_scenario(load_scenario(sys.argv[1]), sys.argv[2], warn=lambda m: None)
        print(res.status, res.signal)
    except BaseException as err:  # what the test must never see
        print("EXCEPTION", type(err).__name__)
    """)


def test_sigint_while_the_folder_is_checked_ends_interrupted(tmp_path):
    """The CI failure of stop 23: a SIGINT 56 ms after a run was called, on a loaded
    machine, landed before the handlers were in (while the output folder was checked and
    locked) and escaped as a KeyboardInterrupt. The handlers now cover the whole call:
    the same signal, sent from inside the folder check, ends the run "interrupted" with
    readable results."""
    script = write(tmp_path, SIGINT_AT_FOLDER_CHECK, "early.py")
    out = tmp_path / "res"
    r = subprocess.run(
        [sys.executable, str(script), str(write(tmp_path, SLOW)), str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.stdout.split() == ["interrupted", str(int(signal.SIGINT))], r.stdout + r.stderr
    s = readable(out)
    assert s["status"] == "interrupted" and s["signal"] == "SIGINT"


# ---------------------------------------------------------------- failures


def test_rope_flow_per_step_is_refused_before_the_run(tmp_path):
    """The issue's case passed `scenarios check` and died at t = 1.85 s with an empty
    folder; it is now refused up front, naming solver.dt and the allowed step."""
    f = write(tmp_path, HOIST_SHORT_ELEMENTS)
    for args in (
        ["scenarios", "check", str(f)],
        ["run", str(f), "--out", str(tmp_path / "o"), "--quiet", "--no-plots"],
    ):
        r = subprocess.run([*CMD, *args], capture_output=True, text=True, timeout=300)
        assert r.returncode == 2, r.stderr
        assert "Traceback" not in r.stderr
        assert (
            "solver.dt" in r.stderr and "merge length" in r.stderr and "dt <= 0.0125 s" in r.stderr
        )


def test_rope_flow_at_the_allowed_step_runs_through_the_merges(tmp_path):
    """The same hoist at the largest allowed step (|L'| dt = 0.0125 m = half the merge
    length) merges element after element without reaching a zero length."""
    from cranedyn.runner import run_scenario

    text = HOIST_SHORT_ELEMENTS.replace("dt = 0.05", "dt = 0.0125")
    res = run_scenario(load_scenario_text(text), tmp_path, t_stop=3.0)
    assert res.status == "completed", res.message
    assert res.summary["remeshes"] > 20  # the hoist reels in ~1 m by t = 3 s: ~40 merges


def test_injected_exception_inside_a_step(tmp_path, monkeypatch):
    """Any exception type from inside a step (here a FloatingPointError from the crane's
    step operator at t > 0.5 s) ends the run "solver-failure" with the outputs so far."""
    from cranedyn.runner import run_scenario
    from cranedyn.system.crane import CraneWorkspace

    real = CraneWorkspace.step_operator

    def failing(self, t):
        if t > 0.5 + 1e-9:
            raise FloatingPointError("injected overflow")
        return real(self, t)

    monkeypatch.setattr(CraneWorkspace, "step_operator", failing)
    res = run_scenario(load_scenario_text(SLOW), tmp_path, t_stop=2.0)
    assert res.status == "solver-failure" and res.exit_code == 1
    s = readable(tmp_path)
    assert s["error"]["type"] == "FloatingPointError" and s["t_end_reached_s"] == pytest.approx(0.5)


def test_out_of_disk_mid_run_keeps_what_was_written(tmp_path, monkeypatch):
    """The second append to results.nc.part fails with ENOSPC: the file is closed at the
    first (the t = 0 row, written at once), the summary says "out-of-disk", exit 4."""
    from cranedyn.io import results as crane_results
    from cranedyn.runner import run_scenario

    real = crane_results._Store.append
    calls = []

    def append(self, *a, **kw):
        calls.append(1)
        if len(calls) >= 2:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(self, *a, **kw)

    monkeypatch.setattr(crane_results._Store, "append", append)
    sc = load_scenario_text(SLOW.replace("dt = 0.005", "dt = 0.05"))
    res = run_scenario(sc, tmp_path, t_stop=30.0)  # 600 outputs: the 2nd append at 256 rows
    assert res.status == "out-of-disk" and res.exit_code == 4
    s = readable(tmp_path)
    assert s["comparison_points"] == 1 and s["rows_lost"] == 256
    assert "disk is full" in s["message"]


def _tmpfs(path, size):
    path.mkdir()
    r = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({r.stderr.strip()})")


def test_real_full_disk(tmp_path):
    """A real small file system: too small for the run -> refused before it starts
    (exit 2); filled up mid-run (by another writer) -> "out-of-disk", exit 4, results up
    to the last complete append, no crash (before: a RuntimeError, then SIGSEGV)."""
    mnt = tmp_path / "mnt"
    _tmpfs(mnt, "2m")
    try:
        case = write(tmp_path, SLOW)
        r = subprocess.run(
            [*CMD, "run", str(case), "--out", str(mnt / "a"), "--quiet"],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert (
            r.returncode == 2
            and "not enough free space" in r.stderr
            and "Traceback" not in r.stderr
        )
        assert not any((mnt / "a").iterdir())  # nothing ran
        subprocess.run(["umount", str(mnt)], check=True)
        _tmpfs(tmp_path / "mnt2", "32m")
        mnt = tmp_path / "mnt2"
        p = start(case, mnt / "b")
        wait_for_steps(p)
        with open(mnt / "filler", "wb") as f:  # fill the file system
            try:
                while True:
                    f.write(b"\0" * 2**16)
            except OSError as err:
                assert err.errno == errno.ENOSPC
        rc, stdout, stderr = finish(p, timeout=300)
        assert rc == 4, stdout + stderr
        assert "Segmentation" not in stderr and "Traceback" not in stderr
        # the run's reserve file gave HDF5 the room to close results.nc at its last
        # complete append and the CSV of those rows its room: a full, readable folder
        s = readable(mnt / "b")
        assert s["status"] == "out-of-disk" and s["comparison_points"] >= 1 and s["rows_lost"] > 0
        assert "files_not_written" not in s
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True)


@pytest.mark.parametrize("where", ["proc", "under-a-file"])
def test_unwritable_folder_is_refused_before_the_run(where, tmp_path):
    # tests run as root, which ignores permission bits: /proc/self exists and takes no
    # new files; a path under a regular file cannot be made at all
    if where == "proc":
        out, words = "/proc/self", "cannot write into the output folder"
    else:
        (tmp_path / "f").write_text("")
        out, words = str(tmp_path / "f" / "sub"), "cannot make the output folder"
    t0 = time.monotonic()
    r = subprocess.run(
        [*CMD, "run", str(write(tmp_path, SLOW)), "--out", out, "--quiet"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and words in r.stderr and "--out" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""  # no summary: nothing ran
    assert time.monotonic() - t0 < 60


def test_unwritable_folder_in_process(tmp_path, monkeypatch):
    from cranedyn.io import folders
    from cranedyn.runner import RunRefused, run_scenario

    real_open = os.open

    def refuse(path, flags, *a):
        if ".cranedyn-write-test" in str(path):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real_open(path, flags, *a)

    monkeypatch.setattr(folders.os, "open", refuse)
    with pytest.raises(RunRefused, match="cannot write into the output folder"):
        run_scenario(load_scenario_text(SLOW), tmp_path / "o", t_stop=0.1)
    assert not any((tmp_path / "o").iterdir())


# ---------------------------------------------------------------- the lock


def test_two_runs_into_one_folder(tmp_path):
    out = tmp_path / "res"
    case = write(tmp_path, SLOW)
    first = start(case, out)
    wait_for_steps(first)
    r = subprocess.run(
        [*CMD, "run", str(case), "--out", str(out), "--quiet", "--no-plots"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2, r.stdout + r.stderr
    assert f"pid {first.pid}" in r.stderr and "another cranedyn run" in r.stderr
    lock = json.loads((out / "cranedyn.lock").read_text())
    assert lock["pid"] == first.pid and lock["host"] and lock["started"]
    first.send_signal(signal.SIGTERM)
    rc, _stdout, stderr = finish(first)
    assert rc == 143, stderr
    s = readable(out)  # the first run's results, untouched by the second
    assert s["pid"] == first.pid and s["status"] == "interrupted"


def test_stale_lock_is_taken_over_with_a_warning(tmp_path):
    from cranedyn.runner import run_scenario

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (tmp_path / "cranedyn.lock").write_text(
        json.dumps({"pid": dead.pid, "host": "elsewhere", "started": "2020-01-01T00:00:00"})
    )
    warnings = []
    res = run_scenario(load_scenario_text(SLOW), tmp_path, t_stop=0.1, warn=warnings.append)
    assert res.status == "completed"
    assert len(warnings) == 1 and "stale lock" in warnings[0] and str(dead.pid) in warnings[0]
    s = readable(tmp_path)
    assert [w["kind"] for w in s["warnings"]] == ["stale-lock"]


def test_lock_held_by_a_live_process_is_refused(tmp_path):
    """The flock is what counts: a live holder refuses the folder with its pid."""
    from cranedyn.io.lock import FolderLocked, RunLock

    holder = RunLock(tmp_path).acquire()
    try:
        with pytest.raises(FolderLocked, match=f"pid {os.getpid()}"):
            RunLock(tmp_path).acquire()
    finally:
        holder.release()
    assert not (tmp_path / "cranedyn.lock").exists()
    RunLock(tmp_path).acquire().release()  # free again


# ---------------------------------------------------------------- SIGKILL and recover


def test_recover_after_sigkill(tmp_path):
    out = tmp_path / "res"
    p = start(write(tmp_path, SLOW), out)
    wait_for_steps(p)
    time.sleep(0.5)
    p.kill()
    p.wait()
    assert (out / "results.nc.part").exists() and (out / "scenario.toml").exists()
    assert json.loads((out / "summary.json").read_text())["status"] == "running"
    r = subprocess.run([*CMD, "recover", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    s = readable(out)
    assert s["status"] == "killed" and s["scenario"] == "rigid-slow" and s["comparison_points"] >= 1
    assert s["cranedyn_steps"] is None  # unknown: the run could not say
    with xr.open_dataset(out / "results.nc") as ds:
        assert ds.attrs["status"] == "killed"
    # nothing left to recover
    again = subprocess.run([*CMD, "recover", str(out)], capture_output=True, text=True, timeout=120)
    assert again.returncode == 2 and "nothing to recover" in again.stderr
    assert (
        "examples"
        in subprocess.run([*CMD, "recover", "--help"], capture_output=True, text=True).stdout
    )


# ---------------------------------------------------------------- summaries and printout


def test_rigid_run_summary_is_strict_json_and_says_no_structure(tmp_path):
    from cranedyn.runner import describe, run_scenario

    sc = load_scenario_text(SLOW)
    res = run_scenario(sc, tmp_path, t_stop=0.2)
    text = (tmp_path / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    s = readable(tmp_path)
    assert s["peak_von_mises_Pa"] is None and s["limits_reached"] == [] and s["exit_code"] == 0
    lines = "\n".join(describe(res, sc, tmp_path))
    assert "no structure (rigid track)" in lines
    assert "von Mises" not in lines and "jib-tip" not in lines and "paper" not in lines


def test_paper_figure_only_for_the_paper_builtins(tmp_path):
    from cranedyn.runner import RunOutcome, describe
    from cranedyn.scenario import builtin_scenario

    summary = {
        "rmse_m": 0.1,
        "peak_jib_tip_dz_m": -0.1,
        "peak_von_mises_Pa": 1.8e8,
        "allowable_stress_Pa": 2.3e8,
        "structure_modes": 110,
        "wall_time_s": 1.0,
        "real_time_factor": 2.0,
        "remeshes": 0,
    }
    out = RunOutcome("completed", summary, {})
    straight = builtin_scenario("paper-straight")
    assert "0.4255" in "\n".join(describe(out, straight, tmp_path))
    assert "0.4765" in "\n".join(describe(out, builtin_scenario("paper-curve"), tmp_path))
    changed = straight.model_copy(
        update={"hook": straight.hook.model_copy(update={"payload_mass": 500.0})}
    )
    text = "\n".join(describe(out, changed, tmp_path))  # same name, not the paper's case
    assert "0.4255" not in text and "Yu & Li" not in text


def test_a_new_run_replaces_an_earlier_runs_outputs(tmp_path):
    """--no-plots after a plotted run: the earlier figures and ParaView files go (a
    folder never mixes two runs); files cranedyn did not write stay."""
    out = tmp_path / "res"
    (out / "figures").mkdir(parents=True)
    (out / "figures" / "payload_path_xz.png").write_bytes(b"old")
    (out / "paraview").mkdir()
    (out / "paraview" / "crane.pvd").write_text("old")
    (out / "notes.txt").write_text("mine")
    r = subprocess.run(
        [
            *CMD,
            "run",
            str(write(tmp_path, SLOW)),
            "--out",
            str(out),
            "--t-end",
            "0.1",
            "--quiet",
            "--no-plots",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert not (out / "figures").exists() and not (out / "paraview").exists()
    assert (out / "notes.txt").read_text() == "mine"
    readable(out)
