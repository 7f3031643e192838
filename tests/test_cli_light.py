"""The CLI answers refusals, `scenarios show` and `--help` without the physics' imports.

Issue 12 (the suite runs ~90 `cranedyn` subprocesses): numba, scipy, h5py, xarray and
the runner cost ≈ 1.2 s of CPU per process; a file the schema refuses, a missing file,
a bad --out folder's message and the help texts need none of them. Each case runs
``cranedyn.cli.main`` in a fresh interpreter (this process has imported them already)
and lists which heavy modules it loaded: the answer must be the same as before (exit
status 2 / 0) and the list empty.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

HEAVY = ("numba", "scipy", "h5py", "xarray", "pandas", "matplotlib", "cranedyn.runner")

_PROBE = """
import contextlib, io, json, sys
from cranedyn.cli import main
out = io.StringIO()
with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
    try:
        rc = main(sys.argv[1:])
    except SystemExit as e:
        rc = e.code
print(json.dumps({"rc": rc, "heavy": [m for m in HEAVY_NAMES if m in sys.modules]}))
""".replace("HEAVY_NAMES", repr(HEAVY))


def _probe(argv: list[str], cwd: Path) -> dict:
    src = Path(__file__).resolve().parents[1] / "src"
    env = dict(os.environ, PYTHONPATH=str(src))
    res = subprocess.run(
        [sys.executable, "-c", _PROBE, *argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(res.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    ("argv", "rc"),
    [
        (["run", "bad.toml", "--out", "out"], 2),
        (["scenarios", "check", "missing.toml"], 2),
        (["scenarios", "check", "bad.toml"], 2),
        (["scenarios", "show", "paper-straight"], 0),
        (["run", "paper-straight", "--help"], 0),
        (["export", "out"], 2),
    ],
)
def test_refusals_and_help_import_no_physics(tmp_path: Path, argv: list[str], rc: int) -> None:
    (tmp_path / "bad.toml").write_text("foo = 1\n")
    got = _probe(argv, tmp_path)
    assert got["rc"] == rc
    assert got["heavy"] == []
    assert not (tmp_path / "out").exists()  # refused before any folder was made
