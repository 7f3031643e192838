"""Strength check over the load chart, presets, balance and the load chart (check.py,
balance.py, chart.py, crane.py presets, ``cranedyn structure check / balance``)."""

import json
from dataclasses import replace

import numpy as np
import pytest

from cranedyn.cli import main
from cranedyn.constants import G
from cranedyn.scenario import loadchart as lc
from cranedyn.structure import assemble, build_tower_crane, gravity_load, static_solve, von_mises
from cranedyn.structure.balance import balance, overturning_moment
from cranedyn.structure.chart import T8063_CHART
from cranedyn.structure.check import (
    CheckFactors,
    LoadCase,
    solve_case,
    strength_check,
    trolley_load,
)
from cranedyn.structure.crane import PRESETS, T8063_BALANCED, T8063_PAPER
from cranedyn.structure.second_order import GeometricStiffness, second_order_static
from cranedyn.structure.stress import StressRecovery


def test_chart_is_the_scenario_chart():
    """The structure's chart model and the scenario's load-chart check agree exactly."""
    r = np.linspace(0.0, 85.0, 1701)
    assert np.array_equal(T8063_CHART.capacity(r), lc.capacity(r))
    pts = T8063_CHART.points(5.0)
    assert pts[0] == 2.5 and pts[-1] == 80.0 and lc.R_FULL_LOAD in pts


@pytest.mark.parametrize("p_delta", [False, True])
def test_check_stresses_are_the_full_fe_static_solution(crane, p_delta):
    """One load case (r = 44 m, rated payload + hook, phi1 = 1.1, phi2 = 1.27) against
    the full model solved independently: first order static_solve + von_mises (to
    round-off, 1e-9); second order against second_order_static solved to 1e-12
    (the check stops at 1e-6: displacements and stresses to 1e-5), its stresses from
    the end forces (k + k_G(N)) T u_e of that solution."""
    m, K, M = crane
    fg = gravity_load(m, M=M)
    rec = StressRecovery.of(m)
    case = LoadCase(44.0, float(T8063_CHART.capacity(44.0)), T8063_CHART.hook_weight, 1.1, 1.27)
    f = 1.1 * fg + trolley_load(m, 44.0, 1.27 * (case.payload + case.hook))
    gs = GeometricStiffness(m) if p_delta else None
    u, sig = solve_case(m, case, K=K, fg=fg, rec=rec, geometric=gs)
    if not p_delta:
        ref = von_mises(m, static_solve(m, f, K).u, self_weight=1.1).sigma_vm
        assert np.allclose(sig, ref, rtol=1e-9, atol=1e-9 * ref.max())
        return
    full = second_order_static(m, f, self_weight=1.1, K=K, tol=1e-12)
    assert np.max(np.abs(u - full.u)) <= 1e-5 * np.max(np.abs(full.u))
    rec2 = replace(rec, kT=rec.kT + full.N[:, None, None] * gs.unit_local_T)
    ref = rec2.peak_von_mises(full.u[:, None], 1.1)[0]
    assert np.max(np.abs(sig - ref)) <= 1e-5 * ref.max()


def test_paper_preset_fails_its_strength_check_within_the_chart():
    """The paper's crane, static loads, first order (issue 15): inside the load chart
    the peak von Mises stress exceeds the 230 MPa allowable: 258.0 MPa in the jib's
    root bottom chord with the full 125 kN at 32.8 m, 251.3 MPa with 3.5 t + the hook
    at the tip (the issue's OpenSees figure: 257.7 MPa with 3.5 t; docs/structure.md)."""
    m = build_tower_crane(T8063_PAPER)
    res = strength_check(m, T8063_CHART, CheckFactors.static(), step=40.0)
    _, el, k = res.worst()
    assert not res.passes
    assert res.cases[k].radius == pytest.approx(32.8)
    assert m.element_section[el] == "jib_bottom_1"
    assert res.sigma[k, el] == pytest.approx(258.0e6, rel=1e-3)
    K, M = assemble(m)
    f = gravity_load(m, M=M) + trolley_load(m, 80.0, 3500 * G + T8063_CHART.hook_weight)
    assert von_mises(m, static_solve(m, f, K).u, 1.0).peak()[0] > 230e6


@pytest.mark.slow  # 26 second-order load cases on the full model: ~10 s on one core
def test_balanced_preset_passes_its_strength_check():
    """The T8063 preset with the EN 13001-2 style factors and P-Delta, chart radii
    every 10 m plus r_min, the full-load radius and the tip (where the worst cases
    are; the 5 m grid of the CLI gives the same worst member): utilisation <= 1."""
    m = build_tower_crane(T8063_BALANCED)
    res = strength_check(m, T8063_BALANCED.load_chart, CheckFactors(), step=10.0)
    worst, _, _ = res.worst()
    assert res.passes and 0.8 < worst <= 1.0
    assert res.factors.p_delta


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_overturning_moment_is_the_base_reaction(name):
    """The balance's moment of the loads (self-weight, ballast, hook at 80 m) equals
    minus the moment of the FE support reactions about the mast base (equilibrium;
    to the solve's round-off, 1e-9 of the moment)."""
    m = build_tower_crane(PRESETS[name])
    K, M = assemble(m)
    f = gravity_load(m, M=M) + trolley_load(m, 80.0, 66.44e3)
    r = static_solve(m, f, K).reactions
    Mf, Mr = overturning_moment(m, f), overturning_moment(m, r)
    assert Mr == pytest.approx(-Mf, rel=1e-9)


def test_balance_of_the_presets():
    """Paper crane: 7.0 MN m towards the jib unloaded and 12.3 MN m with the hook at
    the tip (issue 15's OpenSees check, quoted to 0.1 MN m); its balanced ballast
    would be 56.9 t (the issue's 50-57 t). The T8063 preset's 8 x 6.5 t lies within
    half a block of its own balance rule, so loaded and unloaded are equal and
    opposite to within the moment of that rounding."""
    bp = balance(T8063_PAPER)
    assert bp.unloaded == pytest.approx(7.0e6, abs=0.05e6)
    assert bp.loaded == pytest.approx(12.3e6, abs=0.05e6)
    assert 50e3 * G < bp.balanced_counterweight < 57e3 * G
    bb = balance(T8063_BALANCED)
    half_block = 0.5 * T8063_BALANCED.counterweight / T8063_BALANCED.counterweight_blocks
    assert abs(bb.counterweight - bb.balanced_counterweight) <= half_block
    rounding = 2 * abs(bb.counterweight - bb.balanced_counterweight) * abs(bb.counterweight_x)
    assert abs(bb.loaded + bb.unloaded) <= rounding * (1 + 1e-9)


def test_cli_check_and_balance(capsys):
    """Exit 1 for a failing crane (JSON says why), 2 for a bad factor, 0 for balance."""
    assert (
        main(
            # the windless check (combination A): the wind's CLI is test_check_wind.py's
            [
                "structure",
                "check",
                "--preset",
                "T8063-paper",
                "--static",
                "--step",
                "40",
                "--no-wind",
                "--json",
            ]
        )
        == 1
    )
    out = json.loads(capsys.readouterr().out)
    assert out["passes"] is False and out["worst"]["section"] == "jib_bottom_1"
    assert out["member_groups"]["jib_bottom_1"]["utilisation"] > 1
    with pytest.raises(SystemExit) as e:
        main(["structure", "check", "--phi2", "5"])
    assert e.value.code == 2
    assert "--phi2 must be in 1.0 .. 3.0" in capsys.readouterr().err
    assert main(["structure", "balance", "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert set(b) == {"T8063", "T8063-paper"}
