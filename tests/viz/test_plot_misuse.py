"""``cranedyn plot`` on folders it cannot use: a clear one-line error, exit 2, no traceback."""

import shutil
import subprocess
import sys

import pytest


def cranedyn(*args):
    return subprocess.run(
        [sys.executable, "-m", "cranedyn.cli", *args], capture_output=True, text=True, timeout=600
    )


def _copy(src, dst):
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("figures", "paraview"))
    return dst


@pytest.mark.parametrize("animate", [[], ["--animate"]])
def test_figures_path_is_a_file(rigid_dir, tmp_path, animate):
    """A results folder whose figures/ is a file (a user's stray file): found before any
    figure is drawn, named, exit 2 (it used to be a FileExistsError traceback)."""
    run = _copy(rigid_dir, tmp_path / "run")
    (run / "figures").write_text("not a folder")
    r = cranedyn("plot", str(run), *animate)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "figures" in r.stderr and "Traceback" not in r.stderr
    assert (run / "figures").read_text() == "not a folder"


def test_a_figure_path_is_a_folder(rigid_dir, tmp_path):
    """One figure's file name taken by a folder: the write error names it, exit 2."""
    run = _copy(rigid_dir, tmp_path / "run")
    (run / "figures" / "payload_path_xz.png").mkdir(parents=True)
    r = cranedyn("plot", str(run))
    assert r.returncode == 2, r.stdout + r.stderr
    assert "payload_path_xz.png" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("make", ["empty", "demo"])
def test_not_a_run_folder(tmp_path, make):
    """An empty folder and a `cranedyn demo` folder (a cable result, not a crane run)."""
    folder = tmp_path / "f"
    if make == "empty":
        folder.mkdir()
    else:
        d = subprocess.run(
            [
                sys.executable,
                "-m",
                "cranedyn.cli",
                "demo",
                "--out",
                str(folder),
                "--t-end",
                "0.2",
                "--dt",
                "0.1",
                "--elements",
                "1",
            ],
            capture_output=True,
        )
        assert d.returncode == 0
    for cmd in (["plot", str(folder)], ["export", str(folder), "--vtk"]):
        r = cranedyn(*cmd)
        assert r.returncode == 2 and "results.nc" in r.stderr and "Traceback" not in r.stderr


def test_export_paraview_path_is_a_file(rigid_dir, tmp_path):
    """``export --vtk`` into a results folder whose paraview/ is a file: named, exit 2
    (it was a FileExistsError traceback from io/vtk.py)."""
    run = _copy(rigid_dir, tmp_path / "run")
    (run / "paraview").write_text("not a folder")
    r = cranedyn("export", str(run), "--vtk")
    assert r.returncode == 2, r.stdout + r.stderr
    assert "paraview" in r.stderr and "Traceback" not in r.stderr
