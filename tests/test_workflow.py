"""The user's workflow, driven as a user drives it: ``cranedyn`` in a subprocess.

Runs are cut short with ``--t-end`` (the physics is checked elsewhere); what is checked
here is that each command does what its help says, writes readable files, and that bad
input and interruptions end with a clear message and the documented exit status.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import meshio
import pytest
import xarray as xr

from cranedyn.scenario import builtin_names

from ._shared import shared_value

CMD = [sys.executable, "-m", "cranedyn.cli"]


def cranedyn(*args, cwd=None, timeout=600):
    return subprocess.run([*CMD, *args], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def _show_paper_straight():
    r = cranedyn("scenarios", "show", "paper-straight")
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.fixture(scope="module")
def paper_straight_toml():
    """`cranedyn scenarios show paper-straight`, run once per test run (tests/_shared.py:
    the other xdist worker reads it back): the text the tests below edit (2-2.5 s of CPU
    per call, and the output is the same every time)."""
    return shared_value("cli-scenarios-show-paper-straight", _show_paper_straight)


def _readable(folder, t_reached):
    """results.nc, timeseries.csv and summary.json agree on how far the run got."""
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["t_end_reached_s"] == pytest.approx(t_reached, abs=1e-9)
    with xr.open_dataset(folder / "results.nc") as ds:
        assert float(ds["time"][-1]) == pytest.approx(t_reached, abs=1e-9)
        assert ds["time"].attrs["units"] == "s"
    rows = (folder / "timeseries.csv").read_text().strip().splitlines()
    assert float(rows[-1].split(",")[0]) == pytest.approx(t_reached, abs=1e-6)
    return summary


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """`cranedyn run --t-end 0.5 --out res --quiet`: the built-in paper-straight case with
    its figures, run once for the two tests that read it (each run is 5-9 s of CPU)."""
    cwd = tmp_path_factory.mktemp("default-run")
    r = cranedyn("run", "--t-end", "0.5", "--out", str(cwd / "res"), "--quiet", cwd=cwd)
    return r, cwd / "res"


def test_default_run_writes_results_and_figures(default_run):
    """`cranedyn run` with no scenario is the built-in paper-straight case."""
    r, out = default_run
    assert r.returncode == 0, r.stderr
    s = _readable(out, 0.5)
    assert s["scenario"] == "paper-straight" and s["status"] == "completed"
    for line in (
        "payload path RMSE",
        "peak jib-tip dz",
        "peak von Mises",
        "wall time",
        "results in",
    ):
        assert line in r.stdout
    assert "paper-straight" in (out / "scenario.toml").read_text()
    pngs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert {"payload_path_xz.png", "jib_tip_dz.png", "snapshots.png", "von_mises_field.png"} <= set(
        pngs
    )


@pytest.mark.parametrize(
    "name",
    [
        # paper-straight, the default scenario: run through the command line by
        # test_default_run_writes_results_and_figures with the same checks (and its
        # figures); --no-plots by the other built-ins. `make test-all` runs it here too.
        pytest.param(n, marks=pytest.mark.slow) if n == "paper-straight" else n
        for n in builtin_names()
    ],
)
def test_each_builtin_runs(name, tmp_path):
    r = cranedyn("run", name, "--t-end", "0.3", "--out", str(tmp_path), "--quiet", "--no-plots")
    assert r.returncode == 0, r.stderr
    assert _readable(tmp_path, 0.3)["scenario"] == name
    assert not (tmp_path / "figures").exists()


# slow (20-45 s): the default suite must stay under 5 min on 2 cores; `make test-all` runs it
@pytest.mark.slow
def test_show_output_is_a_scenario_that_runs(tmp_path):
    show = cranedyn("scenarios", "show", "paper-curve")
    assert show.returncode == 0
    f = tmp_path / "mine.toml"
    f.write_text(
        show.stdout.replace('name = "paper-curve"', 'name = "mine"').replace(
            "paraview = false", "paraview = true\nparaview_every = 0.1"
        )
    )
    assert cranedyn("scenarios", "check", str(f)).returncode == 0
    r = cranedyn(
        "run", str(f), "--t-end", "0.2", "--out", str(tmp_path / "o"), "--quiet", "--no-plots"
    )
    assert r.returncode == 0, r.stderr
    assert _readable(tmp_path / "o", 0.2)["scenario"] == "mine"
    # the scenario written next to the results is itself a valid scenario
    assert cranedyn("scenarios", "check", str(tmp_path / "o" / "scenario.toml")).returncode == 0
    # paraview = true: every 0.1 s of the 0.05 s outputs -> t = 0, 0.1, 0.2
    pvd = tmp_path / "o" / "paraview" / "crane.pvd"
    assert pvd.exists()
    vtus = sorted((tmp_path / "o" / "paraview").glob("structure_*.vtu"))
    assert len(vtus) == 3
    assert "von_mises" in meshio.read(vtus[-1]).cell_data


BAD = [  # (edit of the built-in paper-straight TOML, field named, words of the message)
    (
        ("hook_mass = 3102.9561671763504", 'hook_mass = 3102.9\ncolour = "red"'),
        "hook.colour",
        "unknown key",
    ),
    (("t_end = 45.0 ", 't_end = "long" '), "scenario.t_end", "valid number"),
    (("element_length = 1.0 ", "element_length = -1.0 "), "rope.element_length", "0.05 .. 10"),
    (("payload_mass = 0.0 ", "payload_mass = 1e5 "), "hook.payload_mass", "load chart"),
    (("end = [44.0", "end = [95.0"), "motion.path", "leaves the jib"),
    (("dt = 0.05 ", "dt = 2.0 "), "solver.dt", "dt <= 0.1"),
    (("[solver]", "[solver\n"), "line", "TOML"),
]


@pytest.mark.parametrize("edit,field,words", BAD, ids=[b[1] for b in BAD])
def test_bad_scenario_is_a_clear_error(edit, field, words, tmp_path, paper_straight_toml):
    text = paper_straight_toml
    assert edit[0] in text
    f = tmp_path / "bad.toml"
    f.write_text(text.replace(edit[0], edit[1], 1))
    r = cranedyn("run", str(f), "--out", str(tmp_path / "out"), "--quiet")
    assert r.returncode == 2
    assert field in r.stderr and words in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out").exists()  # nothing ran


def test_interrupted_run_leaves_readable_partial_results(tmp_path, paper_straight_toml):
    """Ctrl-C (SIGINT) mid-run: exit status 130, results up to the last output, readable."""
    out = tmp_path / "res"
    # dt = 0.01 s: slow enough (~10 s of wall time) that the signal lands mid-run
    slow = tmp_path / "slow.toml"
    slow.write_text(paper_straight_toml.replace("dt = 0.05 ", "dt = 0.01 "))
    p = subprocess.Popen(
        [*CMD, "run", str(slow), "--t-end", "40", "--out", str(out), "--no-plots"],
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
    )
    os.set_blocking(p.stderr.fileno(), False)
    seen, t0 = b"", time.monotonic()
    while b"steps 1" not in seen:  # the progress bar says the integration has started
        assert p.poll() is None and time.monotonic() - t0 < 300, seen.decode(errors="replace")
        seen += p.stderr.read() or b""
        time.sleep(0.05)
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, (stdout + stderr).decode(errors="replace")
    assert b"interrupted" in stdout and b"readable" in stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0 < summary["t_end_reached_s"] < 40
    _readable(out, summary["t_end_reached_s"])
    assert summary["cranedyn_steps"] >= 1 and isinstance(summary["remeshes"], int)


def test_plot_and_export_reread(default_run, tmp_path):
    run, done = default_run
    assert run.returncode == 0, run.stderr
    # the run's results without its figures: what `cranedyn run --no-plots` leaves
    out = shutil.copytree(done, tmp_path / "res", ignore=shutil.ignore_patterns("figures"))
    assert not (out / "figures").exists() and not (out / "paraview").exists()
    r = cranedyn("plot", str(out))
    assert r.returncode == 0, r.stderr
    import matplotlib.image as mpimg

    img = mpimg.imread(out / "figures" / "payload_path_xz.png")
    assert img.ndim == 3 and img.shape[0] > 200 and img.std() > 0  # a picture, not a blank
    r = cranedyn("export", str(out), "--vtk")
    assert r.returncode == 0, r.stderr
    rope = meshio.read(out / "paraview" / "rope_00004.vtu")  # outputs at 0, .05, .., 0.5 s
    assert rope.points.shape == (61, 3)  # 60 elements
    assert {"displacement", "velocity"} <= set(rope.point_data)
    assert cranedyn("plot", str(tmp_path / "missing")).returncode == 2


def test_no_static_equilibrium_is_a_clear_error(tmp_path, paper_straight_toml):
    """max_iter = 1 cannot reach the static start: exit 1 with the fields to change."""
    text = paper_straight_toml
    f = tmp_path / "tight.toml"
    f.write_text(
        text.replace("max_iter = 25", "max_iter = 1").replace(
            "max_step_halvings = 6", "max_step_halvings = 0"
        )
    )
    r = cranedyn("run", str(f), "--out", str(tmp_path / "out"), "--quiet")
    assert r.returncode == 1
    assert "static equilibrium" in r.stderr and "solver.max_iter" in r.stderr
    assert "Traceback" not in r.stderr


def test_solver_failure_mid_run_leaves_readable_results(tmp_path, monkeypatch):
    """A Newton failure after some outputs (injected at t >= 0.5 s: the runner's handling
    is under test, not the solver) ends the run with everything up to it written."""
    from cranedyn import runner
    from cranedyn.integrate.system import ConvergenceError
    from cranedyn.scenario import builtin_scenario

    real_run = runner.run

    def failing_run(*args, on_output, **kw):
        def out(m, s, work):
            if s.t >= 0.5 - 1e-9:
                raise ConvergenceError("injected failure", t=s.t)
            on_output(m, s, work)

        return real_run(*args, on_output=out, **kw)

    monkeypatch.setattr(runner, "run", failing_run)
    res = runner.run_scenario(builtin_scenario("paper-straight"), tmp_path, t_stop=2.0)
    assert res.status == "solver-failure" and "injected" in res.message
    s = _readable(tmp_path, 0.45)
    assert s["status"] == "solver-failure" and s["cranedyn_steps"] == 10  # 0.5 s / 0.05 s
    assert not (tmp_path / "results.nc.part").exists()


@pytest.mark.parametrize("command", [["run", "--t-end", "0.1"], ["compare", "paper-straight"]])
def test_output_folder_that_cannot_be_made(command, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    r = cranedyn(
        *command, "--out", str(blocker / "sub"), "--quiet" if command[0] == "run" else "--no-plots"
    )
    assert r.returncode == 2
    assert "--out" in r.stderr and "cannot make the output folder" in r.stderr
    assert "Traceback" not in r.stderr
