"""``cranedyn fmu export`` and how the exported FMU finds cranedyn at run time."""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile

import fmpy
import pytest

from cranedyn.cli import main

from .helpers import HostedFMU


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["fmu"], "choose a SUBCOMMAND"),
        (["fmu", "export", "--out", "x.zip"], "--out 'x.zip'"),
        (["fmu", "export", "nosuch", "--out", "a.fmu"], "scenario 'nosuch'"),
        (["fmu", "export", "--dt", "-1", "--out", "a.fmu"], "--dt = -1.0"),
        (["fmu", "export", "--step-size", "0", "--out", "a.fmu"], "--step-size = 0.0"),
    ],
)
def test_bad_input_exits_2_naming_the_field(argv, needle, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert needle in capsys.readouterr().err
    assert not list(tmp_path.iterdir())  # nothing written


def test_bad_model_exits_2(capsys):
    with pytest.raises(SystemExit) as err:
        main(["fmu", "export", "--model", "elastic"])
    assert err.value.code == 2
    assert "--model" in capsys.readouterr().err


def test_export_writes_the_scenario_and_the_runtime_record(tmp_path, capsys):
    out = tmp_path / "sub" / "crane.fmu"
    rc = main(
        ["fmu", "export", "paper-curve", "--model", "rigid", "--rigid-structure", "--out", str(out)]
    )
    assert rc == 0 and out.is_file()
    assert "wrote" in capsys.readouterr().out
    with zipfile.ZipFile(out) as z:
        names = set(z.namelist())
        cfg = json.loads(z.read("resources/cranedyn_fmu.json"))
        toml = z.read("resources/scenario.toml").decode()
    assert {
        "modelDescription.xml",
        "binaries/linux64/TowerCrane.so",
        "resources/cranedyn_towercrane.py",
    } <= names
    assert cfg["model"] == "rigid" and cfg["scenario"] == "paper-curve"
    assert cfg["runtime"]["python"] == f"{sys.version_info.major}.{sys.version_info.minor}"
    assert 'model = "rigid"' in toml


def test_the_fmu_script_finds_cranedyn_from_the_export_record(tmp_path):
    """A Python started without site-packages or PYTHONPATH (``-S``, as an embedded
    interpreter in a C host may be) imports the FMU's script from its resources and
    finds cranedyn and numpy through the folders recorded at export."""
    out = tmp_path / "crane.fmu"
    assert main(["fmu", "export", "--model", "rigid", "--rigid-structure", "--out", str(out)]) == 0
    res = tmp_path / "x" / "resources"
    with zipfile.ZipFile(out) as z:
        z.extractall(tmp_path / "x")
    code = (
        "import sys; sys.path.insert(0, sys.argv[1]); import cranedyn_towercrane as m; "
        "import cranedyn, numpy; print(cranedyn.__file__); print(m.TowerCrane.__name__)"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    r = subprocess.run(
        [sys.executable, "-S", "-c", code, str(res)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    import cranedyn

    assert r.stdout.split()[0] == cranedyn.__file__
    # without the record, the same interpreter cannot find it, and says so
    (res / "cranedyn_fmu.json").write_text(json.dumps({"runtime": {"paths": []}}))
    r = subprocess.run(
        [sys.executable, "-S", "-c", code, str(res)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode != 0 and "cannot import cranedyn" in r.stderr


def _libpython() -> str | None:
    import sysconfig

    if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        return None
    lib = pathlib.Path(sysconfig.get_config_var("LIBDIR")) / str(
        sysconfig.get_config_var("INSTSONAME")
    )
    return str(lib) if lib.exists() else None


@pytest.mark.slow  # compiles a C program and starts a fresh embedded Python (~20 s)
@pytest.mark.skipif(
    shutil.which("cc") is None or _libpython() is None or sys.platform != "linux",
    reason="needs a C compiler and a shared libpython (Linux)",
)
def test_a_c_host_runs_the_fmu_with_libpython_preloaded(tmp_path):
    """A master written in C (tests/fmu/c_host/host.c: dlopen, fmi2Instantiate, ...,
    fmi2DoStep) runs the FMU when libpython is preloaded, finding cranedyn through the
    export record (no PYTHONPATH); its out-of-range input gets fmi2Discard (2) with the
    message in the C logger; without libpython the binary does not load."""
    out = tmp_path / "crane.fmu"
    assert main(["fmu", "export", "--model", "rigid", "--rigid-structure", "--out", str(out)]) == 0
    x = tmp_path / "x"
    with zipfile.ZipFile(out) as z:
        z.extractall(x)
    from fmpy import read_model_description

    md = read_model_description(str(out))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    host = tmp_path / "host"
    inc = pathlib.Path(fmpy.__file__).parent / "c-code"
    src = pathlib.Path(__file__).parent / "c_host" / "host.c"
    subprocess.run(["cc", "-O1", f"-I{inc}", str(src), "-o", str(host), "-ldl"], check=True)
    so = x / "binaries" / "linux64" / "TowerCrane.so"
    argv = [
        str(host),
        str(so),
        (x / "resources").as_uri(),
        md.guid,
        str(vr["trolley_speed_cmd"]),
        str(vr["payload_x"]),
        "30",
    ]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "undefined symbol" in r.stderr  # no Python in the host
    env["LD_PRELOAD"] = str(_libpython())
    r = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    # the same 3 s at 0.5 m/s in fmpy, in this process
    f = HostedFMU(out)
    try:
        f.init()
        f.set(trolley_speed_cmd=0.5)
        for k in range(30):
            f.step(0.1 * k, 0.1)
        x_fmpy = f.get("payload_x")[0]
    finally:
        f.close()
    lines = dict(line.rsplit(" ", 1) for line in r.stdout.splitlines())
    assert abs(float(lines["payload_x"]) - x_fmpy) <= 1e-9
    assert lines["out-of-range doStep status"] == "2"
    assert "trolley_speed_cmd = 99.0" in r.stderr


def test_docs_list_every_variable():
    """docs/fmu.md's tables name every input, output and parameter of variables.py."""
    from cranedyn.fmu import INPUTS, OUTPUTS, PARAMETERS

    doc = (pathlib.Path(__file__).parents[2] / "docs" / "fmu.md").read_text()
    missing = [v.name for v in (*INPUTS, *OUTPUTS, *PARAMETERS) if f"| `{v.name}` |" not in doc]
    assert not missing
