"""The command line as a user drives it (subprocess)."""

import json
import subprocess
import sys

import pytest


def cranedyn(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "cranedyn.cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=600)


COMMANDS = ["run", "demo", "scenarios", "structure", "verify", "plot", "export", "compare"]


def test_help_lists_every_command():
    r = cranedyn("--help")
    assert r.returncode == 0, r.stderr
    for c in COMMANDS:
        assert f"    {c}" in r.stdout, c


@pytest.mark.parametrize("command", COMMANDS)
def test_help_with_examples(command):
    r = cranedyn(command, "--help")
    assert r.returncode == 0, r.stderr
    assert "usage:" in r.stdout and "example" in r.stdout.lower()


def test_demo_writes_results(tmp_path):
    r = cranedyn("demo", "--out", str(tmp_path / "out"), "--t-end", "20", "--elements", "4")
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    # 4 elements, one full period: still well inside the 0.5 %
    assert abs(summary["period_relative_error"]) < 5e-3
    import xarray as xr

    with xr.open_dataset(tmp_path / "out" / "results.nc") as ds:
        assert ds["position"].attrs["units"] == "m"
        assert ds.sizes["node"] == 5


@pytest.mark.parametrize("args,field", [(["--elements", "0"], "elements"),
                                        (["--amplitude", "2"], "amplitude"),
                                        (["--dt", "-1"], "dt")])
def test_bad_input_is_a_clear_error(tmp_path, args, field):
    r = cranedyn("demo", "--out", str(tmp_path), *args)
    assert r.returncode == 2
    assert field in r.stderr and "Traceback" not in r.stderr


def test_verify_prints_the_table_and_passes(tmp_path):
    r = cranedyn("verify", "--quick", "--json", str(tmp_path / "v.json"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "reference" in r.stdout and "passed, 0 failed" in r.stdout
    rows = json.loads((tmp_path / "v.json").read_text())
    assert len(rows) >= 6 and all(row["passed"] for row in rows)
