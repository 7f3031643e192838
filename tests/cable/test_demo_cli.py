"""``cranedyn demo`` writes into its own folder and never overwrites a ``cranedyn run``.

Regression (issue 11): the demo's default --out was ``results``, the default folder
of ``cranedyn run``, so ``cranedyn demo`` replaced a run's results.nc and summary.json.
"""

import json
import shutil
import subprocess
import sys

import pytest

DEMO = ["demo", "--t-end", "2", "--elements", "2", "--dt", "0.05"]  # seconds of work, not minutes


def cranedyn(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "cranedyn.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
    )


def _fake_run_folder(folder):
    """What `cranedyn run` leaves: results.nc, summary.json (with "scenario"), scenario.toml."""
    folder.mkdir()
    (folder / "results.nc").write_bytes(b"run results: must survive")
    (folder / "summary.json").write_text(json.dumps({"scenario": "paper-straight", "rmse_m": 0.43}))
    (folder / "scenario.toml").write_text("[scenario]\nname = 'paper-straight'\n")
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_default_folder_is_not_the_run_folder(tmp_path):
    before = _fake_run_folder(tmp_path / "results")  # a `cranedyn run` with its default --out
    r = cranedyn(*DEMO, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (
        json.loads((tmp_path / "demo-results" / "summary.json").read_text())["case"]
        == "rope-pendulum"
    )
    assert (tmp_path / "demo-results" / "results.nc").is_file()
    assert {p.name: p.read_bytes() for p in (tmp_path / "results").iterdir()} == before


@pytest.mark.parametrize("keep", ["results.nc", "summary.json"])
def test_refuses_a_run_folder(tmp_path, keep):
    run = tmp_path / "run"
    before = _fake_run_folder(run)
    for p in run.iterdir():  # either file alone marks a run's folder
        if p.name != keep:
            p.unlink()
            before.pop(p.name)
    r = cranedyn(*DEMO, "--out", str(run))
    assert r.returncode == 2
    assert "--out" in r.stderr and keep in r.stderr and "Traceback" not in r.stderr
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    """``cranedyn demo ... --out d``: (the finished process, d), run once for the two
    tests that start from it (a demo subprocess is 3-5 s of CPU)."""
    out = tmp_path_factory.mktemp("demo") / "d"
    return cranedyn(*DEMO, "--out", str(out)), out


def test_rerun_into_its_own_folder_is_allowed(demo_run, tmp_path):
    first, done = demo_run
    assert first.returncode == 0, first.stderr
    out = shutil.copytree(done, tmp_path / "d")  # a demo's folder, as the first run left it
    r = cranedyn(*DEMO, "--out", str(out))  # a demo's own folder: refreshed, not refused
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("sub", ["", "sub"])
def test_out_is_a_file_or_under_one(tmp_path, sub):
    f = tmp_path / "f"
    f.write_text("x")
    r = cranedyn(*DEMO, "--out", str(f / sub) if sub else str(f))
    assert r.returncode == 2 and "--out" in r.stderr and "Traceback" not in r.stderr
    assert f.read_text() == "x"


def test_short_run_has_no_nan_period(demo_run):
    """--t-end shorter than the two upward zero crossings (~1.25 periods, ~19 s) cannot
    measure a period: the summary says null (strict JSON, not NaN) and the output says
    why, instead of printing 'nan s' and '+nan %'."""
    r, out = demo_run
    assert r.returncode == 0, r.stderr
    printed = r.stdout.replace(str(out), "OUT")  # a path may hold "nan"
    assert "nan" not in printed.lower() and "not measured" in printed

    def no_nan(c):
        raise AssertionError(f"{c} in summary.json")

    s = json.loads((out / "summary.json").read_text(), parse_constant=no_nan)
    assert s["period_s"] is None and s["period_relative_error"] is None
    assert s["period_reference_s"] > 15  # the reference is known whatever the run length
