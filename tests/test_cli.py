"""The command line as a user drives it (subprocess)."""

import functools
import json
import subprocess
import sys

import pytest


def cranedyn(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "cranedyn.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
    )


COMMANDS = ["run", "demo", "scenarios", "structure", "verify", "plot", "export", "compare"]


def test_help_lists_every_command():
    r = cranedyn("--help")
    assert r.returncode == 0, r.stderr
    for c in COMMANDS:
        assert f"    {c}" in r.stdout, c


@functools.cache
def help_of(command):
    """``cranedyn COMMAND --help``, run once per process: two tests read ``verify``'s
    (a 2-3.5 s subprocess: the help counts the verification cases)."""
    return cranedyn(command, "--help")


@pytest.mark.parametrize("command", COMMANDS)
def test_help_with_examples(command):
    r = help_of(command)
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


@pytest.mark.parametrize(
    "args,field",
    [
        (["--elements", "0"], "elements"),
        (["--amplitude", "2"], "amplitude"),
        (["--dt", "-1"], "dt"),
    ],
)
def test_bad_input_is_a_clear_error(tmp_path, args, field):
    r = cranedyn("demo", "--out", str(tmp_path), *args)
    assert r.returncode == 2
    assert field in r.stderr and "Traceback" not in r.stderr


# slow (~30 s): every case of the table is also a test of its own in tests/verify;
# the default suite must stay under 5 min on 2 cores; `make test-all` runs it
@pytest.mark.slow
def test_verify_prints_the_table_and_passes(tmp_path):
    r = cranedyn("verify", "--quick", "--json", str(tmp_path / "v.json"))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "reference" in r.stdout and "passed, 0 failed" in r.stdout
    rows = json.loads((tmp_path / "v.json").read_text())
    assert len(rows) >= 6 and all(row["passed"] for row in rows)


# --- issue 11: defects a user found -------------------------------------------------


# (--help is left out: argparse itself swallows the OSError of its own prints)
@pytest.mark.parametrize(
    "argv",
    [["structure", "info", "--json"], ["scenarios"], ["scenarios", "show", "paper-straight"]],
)
def test_broken_pipe_is_quiet(argv):
    """`cranedyn ... | head`: the reader goes away before cranedyn writes. Our end of
    the pipe is closed at once, so every write of the command meets a closed pipe
    whatever its size (deterministic, unlike a real `head` racing the writer)."""
    p = subprocess.Popen(
        [sys.executable, "-m", "cranedyn.cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    p.stdout.close()
    err = p.stderr.read().decode()
    rc = p.wait(timeout=600)
    assert "Traceback" not in err and "BrokenPipe" not in err and "Exception ignored" not in err, (
        err
    )
    assert rc == 141  # 128 + SIGPIPE, as a shell reports for `cat` in the same place


def test_verify_help_states_the_case_counts():
    """No hard-coded run time ("about a minute" for what takes seconds): the help gives
    the case counts, read from the case list."""
    from cranedyn.verify.cases import CASES

    r = help_of("verify")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    assert f"only the {sum(c.quick for c in CASES)} fast cases of the {len(CASES)}" in text
    assert "about a minute" not in text.split("--quick")[-1]


@pytest.mark.parametrize("target", ["dir", "missing/v.json"])
def test_verify_json_bad_target_fails_before_running(tmp_path, target):
    (tmp_path / "dir").mkdir()
    r = cranedyn("verify", "--quick", "--json", str(tmp_path / target))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "--json" in r.stderr
    assert "passed" not in r.stdout  # refused up front, not after the cases ran


def test_bench_paper_rtf_names_the_real_newton_default():
    """bench/paper_rtf.py's docstring said full Newton is the default; the schema's is
    modified Newton. Read both, so the text cannot drift from the code again."""
    import pathlib
    import re

    from cranedyn.scenario.schema import SolverSection

    default = SolverSection.model_fields["newton"].default
    text = (pathlib.Path(__file__).parents[1] / "bench" / "paper_rtf.py").read_text()
    doc = text.split('"""')[1]
    named = re.findall(r'"(\w+)", the default', doc)
    assert named == [default], (named, default)
