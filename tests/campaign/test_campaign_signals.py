"""A real Ctrl-C (SIGINT) to `cranedyn campaign`: it stops, exit status 130, the tables
hold what finished, and the same command resumes."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from ._files import QUICK


@pytest.mark.slow  # a subprocess that imports cranedyn and runs cases: 20-40 s here
def test_sigint_stops_the_campaign_and_keeps_what_finished(tmp_path):
    f = tmp_path / "q.toml"
    # 16 cases: far more than finish before the signal
    f.write_text(QUICK.replace("samples = 2", "samples = 4").replace("t_end = 3.0", "t_end = 6.0"))
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "cranedyn.cli",
        "campaign",
        str(f),
        "--out",
        str(out),
        "--serial",
        "--quiet",
    ]
    p = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy()
    )
    deadline = time.time() + 240
    while time.time() < deadline and len(list(out.glob("cases/*/case.json"))) < 2:
        time.sleep(0.2)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    info = json.loads((out / "campaign.json").read_text())
    assert info["status"] == "interrupted"
    done = info["counts"].get("completed", 0)
    assert 2 <= done < 16 and info["counts"]["pending"] == 16 - done
    assert not (out / "cranedyn.lock").exists()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    info = json.loads((out / "campaign.json").read_text())
    assert info["counts"]["skipped"] == done and info["counts"]["completed"] == 16


@pytest.mark.slow  # starts a 2-process LocalCluster in a subprocess: 30-60 s here
def test_sigint_stops_a_local_cluster_campaign(tmp_path):
    f = tmp_path / "q.toml"
    f.write_text(QUICK.replace("samples = 2", "samples = 10").replace("t_end = 3.0", "t_end = 6.0"))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "cranedyn.cli", "campaign", str(f), "--out", str(out)]
    p = subprocess.Popen(
        [*cmd, "--workers", "2", "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.time() + 240
    while time.time() < deadline and len(list(out.glob("cases/*/case.json"))) < 3:
        time.sleep(0.2)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "Traceback" not in err, err
    info = json.loads((out / "campaign.json").read_text())
    assert info["status"] == "interrupted" and info["counts"]["completed"] >= 3, (info, err)
    assert info["counts"]["pending"] > 0
    # every record left is complete (written last, atomically): it reads back
    for rec in out.glob("cases/*/case.json"):
        assert json.loads(rec.read_text())["status"] == "completed"
