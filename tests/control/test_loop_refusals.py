"""The closed loop (and so `cranedyn compare`, the Gymnasium env, campaigns and the FMU)
refuses the scenario tables its plants do not carry, instead of ignoring them: a
[winch], a reeved [hoist], a [trolley_drive] and a [payload] each give a ScenarioError naming the key,
and the CLI exits 2 before building anything. Since issue 14 [payload] runs on the
flexible plant (its bodies: tests/control/test_*_payload.py), so it is the rigid
reference pendulum, which has none, that refuses it here."""

from __future__ import annotations

import pathlib

import pytest

from cranedyn.cli import main
from cranedyn.control.loop import ClosedLoop, closed_loop_refusals
from cranedyn.scenario import (
    ScenarioError,
    builtin_scenario,
    builtin_toml,
    load_scenario,
    load_scenario_text,
)

ROOT = pathlib.Path(__file__).resolve().parents[2]
WINCH = ROOT / "examples" / "winch" / "paper-straight-winch.toml"
PAYLOAD = ROOT / "examples" / "payload" / "beam-lift.toml"
TROLLEY = ROOT / "examples" / "trolley" / "rigid-trolley-drive.toml"


def test_the_built_ins_are_accepted() -> None:
    for name in ("paper-straight", "slew-90", "pick-and-place"):
        assert closed_loop_refusals(builtin_scenario(name)) == []


@pytest.mark.parametrize(
    ("path", "key"),
    [(WINCH, "winch:"), (PAYLOAD, "payload:"), (TROLLEY, "trolley_drive:")],
    ids=["winch", "payload", "trolley-drive"],
)
def test_winch_and_payload_are_refused_by_name(path: pathlib.Path, key: str) -> None:
    sc = load_scenario(path)
    with pytest.raises(ScenarioError) as err:
        ClosedLoop.from_scenario(sc, model="rigid")
    assert [e for e in err.value.errors if e.startswith(key)]


def test_reeving_is_refused_and_single_fall_accepted() -> None:
    base = builtin_toml("paper-straight")
    two = load_scenario_text(base + '\n[hoist]\nreeving = "2-fall"\n')
    assert [e for e in closed_loop_refusals(two) if e.startswith("hoist.reeving:")]
    one = load_scenario_text(base + '\n[hoist]\nreeving = "single"\n')
    assert closed_loop_refusals(one) == []


@pytest.mark.parametrize(
    "argv",
    [
        ["compare", str(PAYLOAD), "--models", "rigid", "--out", "{tmp}/cmp"],
        ["fmu", "export", str(WINCH), "--out", "{tmp}/x.fmu"],
        ["fmu", "export", str(TROLLEY), "--out", "{tmp}/t.fmu"],
    ],
    ids=["compare-payload", "fmu-winch", "fmu-trolley-drive"],
)
def test_cli_exits_2_naming_the_key(argv: list[str], tmp_path: pathlib.Path, capsys) -> None:
    code = main([a.format(tmp=tmp_path) for a in argv])
    assert code == 2
    err = capsys.readouterr().err
    assert "allowed: no [" in err and "Traceback" not in err
    assert not (tmp_path / "x.fmu").exists()
