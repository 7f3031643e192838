"""The code a user copies from the README and docs/control.md runs as printed."""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def python_blocks(path):
    return re.findall(r"```python\n(.*?)```", (ROOT / path).read_text(), re.S)


@pytest.mark.parametrize("i", range(len(python_blocks("README.md"))))
def test_readme_example_runs(i, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(python_blocks("README.md")[i], f"README.md block {i}", "exec"), {})


def test_control_doc_complete_example_runs(tmp_path, monkeypatch, capsys):
    block = next(b for b in python_blocks("docs/control.md") if "class SwayDampingPD" in b)
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "docs/control.md example", "exec"), {})
    assert (tmp_path / "my-pd-run" / "summary.json").exists()
    printed = capsys.readouterr().out
    sway = float(re.search(r"residual sway ([0-9.]+) deg", printed).group(1))
    assert sway < 0.23  # a tenth of the open loop's 2.3 deg, as the doc says it damps
