"""The reeved crane's energy balance (the runs' strain energy included), the single-fall
preset being today's model, and the [hoist] keys' validation."""

import numpy as np
import pytest

from cranedyn.integrate import newmark
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario_text
from cranedyn.scenario.build import build
from cranedyn.system import run

from .test_reeved_statics_and_bounce import reeved


@pytest.mark.parametrize("speed", [0.5, -0.5])
def test_reeved_energy_balance_equals_work_of_drives(speed):
    # kinetic + gravity + rope strain + runs' strain |r_Q - r_P|^2 / (2 c) change = trolley
    # + hoist work (docs/hoisting.md §2): the compliant constraint is a conservative
    # spring, so the balance of the unreeved crane (tests/system/test_rigid_crane.py,
    # ~1e-6 of the work, bound 1e-4) must hold with the same bound
    trolley = ConstantSpeed(20.0, 1.0, ramp=2.0)
    hoist = ConstantSpeed(30.0, speed, ramp=1.0)
    _, p, model = reeved(4, 30.0, trolley=trolley, hoist=hoist)
    r = run(p, model.mesh, 5.0, 0.01, newmark(), output_every=50)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    runs = np.array([m.energies(s.t, s.q, s.v)["runs_strain"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    err = np.abs((E - E[0]) - W - jumps).max() / np.abs(W).max()
    assert err < 1e-4  # measured 2.8e-6 (paying out), 4.4e-6 (reeling in)
    assert np.abs(W).max() > 1e4 and runs.min() > 1e3  # work done; the runs hold ~5 kJ


def _rigid(extra=""):
    # the built-in on the rigid track: the reeving's build does not depend on the structure
    text = builtin_toml("paper-straight").replace('model = "T8063" ', 'model = "rigid"  ', 1)
    return load_scenario_text(text + extra)


def test_single_preset_is_todays_model():
    # [hoist] reeving = "single" builds exactly the crane of a scenario without [hoist]
    # (the run of the built-in is checked against main's RMSE in docs/hoisting.md §6)
    a = build(_rigid())
    b = build(_rigid('\n[hoist]\nreeving = "single"\n'))
    assert a.parts.reeving is None and b.parts.reeving is None
    assert a.parts.section == b.parts.section and a.mesh == b.mesh
    assert a.parts.aero is None and b.parts.aero is None


def test_four_fall_preset_builds_the_bundle():
    s = build(_rigid('\n[hoist]\nreeving = "4-fall"\n'))
    one = build(_rigid()).parts.section
    rv = s.parts.reeving
    assert rv is not None and rv.falls == 4 and rv.rope == one
    assert (s.parts.section.EA, s.parts.section.EI, s.parts.section.rhoA) == (
        4 * one.EA,
        4 * one.EI,
        4 * one.rhoA,
    )


@pytest.mark.parametrize(
    "table, needle",
    [
        ('reeving = "3-fall"', "hoist.reeving"),
        ('reeving = "4-fall"\nsheave_efficiency = 1.2', "hoist.sheave_efficiency"),
        ("sheave_efficiency = 0.97", "hoist.sheave_efficiency"),
        ('reeving = "2-fall"\njib_head_x = 30.0', "hoist"),  # the trolley runs to 44 m
        ('reeving = "2-fall"\nwinch_line = -1.0', "hoist.winch_line"),
        ('reeving = "2-fall"\nfalls = 2', "hoist.falls"),
    ],
)
def test_bad_hoist_keys_are_named(table, needle):
    text = builtin_toml("paper-straight") + f"\n[hoist]\n{table}\n"
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text)
    assert needle in str(err.value)


def test_composed_step_path_solves_the_same_compliant_constraint():
    # a rope with (zero) drag takes the composed residual (CraneStepOperator's
    # _compliant_composed) instead of the fused kernel: the same equations, so the same
    # trajectory to Newton's tolerance (tol_q 1e-10 m per step, 300 steps)
    import dataclasses

    from cranedyn.cable.drag import RopeAero
    from cranedyn.system import CraneModel

    trolley = ConstantSpeed(20.0, 1.0, ramp=2.0)
    hoist = ConstantSpeed(30.0, -0.5, ramp=1.0)
    _, p, model = reeved(4, 30.0, trolley=trolley, hoist=hoist)
    still = dataclasses.replace(p, aero=RopeAero(d=0.0, Cdn=0.0, Cdt=0.0, hook_CdA=0.0))
    # the fused kernel does not take drag: the composed path runs
    assert CraneModel(still, model.mesh).workspace().step_operator(0.1)._rope_forces.data is None
    a = run(p, model.mesh, 3.0, 0.01, newmark(), output_every=100)
    b = run(still, model.mesh, 3.0, 0.01, newmark(), output_every=100)
    for (ma, sa), (mb, sb) in zip(a.states, b.states):
        np.testing.assert_allclose(mb.rope.positions(sb.q), ma.rope.positions(sa.q), atol=1e-8)
        np.testing.assert_allclose(sb.lam, sa.lam, rtol=1e-8)


def test_reeved_run_records_fall_and_run_tensions(tmp_path):
    # cranedyn run's path (runner, recorder, summary) with 4 falls on the rigid track;
    # sheave efficiency 0.98 while the rope is reeled in (the path rises from t = 1 s)
    import csv
    import json

    from cranedyn.runner import run_scenario

    sc = _rigid('\n[hoist]\nreeving = "4-fall"\nsheave_efficiency = 0.98\n')
    out = run_scenario(sc, tmp_path, t_stop=4.0)
    assert out.status == "completed"
    s = json.loads((tmp_path / "summary.json").read_text())
    with open(tmp_path / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    falls = [f"fall_tension_{k} [N]" for k in range(1, 5)]
    first, last = rows[0], rows[-1]
    N0 = float(first["rope_tension [N]"])
    # at rest: equal falls, each a quarter of the bundle's pull (the CSV's 9 significant
    # digits: 1e-8 relative)
    for c in falls:
        assert float(first[c]) == pytest.approx(N0 / 4, rel=1e-8)
    # hoisting: the geometric series towards the winch, summing to the bundle's pull
    T = [float(last[c]) for c in falls]
    assert sum(T) == pytest.approx(float(last["rope_tension [N]"]), rel=1e-8)
    np.testing.assert_allclose(np.array(T[1:]) / T[:-1], 1 / 0.98, rtol=1e-8)
    assert s["falls"] == 4
    assert s["peak_fall_tension_N"] == pytest.approx(
        max(max(float(r[c]) for c in falls) for r in rows), rel=1e-6
    )
    assert s["peak_winch_line_tension_N"] > s["peak_fall_tension_N"]
    from cranedyn.viz import plot_results

    written = plot_results(tmp_path, snapshots=1)
    assert tmp_path / "figures" / "fall_tensions.png" in written
