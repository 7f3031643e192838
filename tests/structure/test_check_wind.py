"""The strength check's in-service wind (combination B, check.py ``InServiceWind``,
``wind_case``, ``worst_direction``) and ``cranedyn structure check --wind/--no-wind``."""

import json
from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from cranedyn.cli import main
from cranedyn.structure import gravity_load, static_solve, von_mises
from cranedyn.structure.chart import T8063_CHART
from cranedyn.structure.check import (
    CheckFactors,
    InServiceWind,
    LoadCase,
    solve_case,
    strength_check,
    trolley_horizontal,
    trolley_load,
    wind_case,
    worst_direction,
)
from cranedyn.structure.second_order import GeometricStiffness, second_order_static
from cranedyn.structure.stress import StressRecovery
from cranedyn.structure.wind import member_wind_load
from cranedyn.wind import MeanProfile

Z_JIB = 68.0  # the T8063's track height [m]
WIND = InServiceWind(MeanProfile(speed=20.0, z_ref=Z_JIB).speed_at)
CASE = LoadCase(44.0, float(T8063_CHART.capacity(44.0)), T8063_CHART.hook_weight, 1.1, 1.27)


def _prepared(crane):
    m, K, M = crane
    free = m.free_dofs()
    return m, K, gravity_load(m, M=M), StressRecovery.of(m), spla.splu(K[free][:, free].tocsc())


def _case_load(m, fg, b):
    """The combination-B load of CASE at direction b, built here from its parts."""
    return (
        CASE.phi1 * fg
        + trolley_load(m, CASE.radius, CASE.phi2 * (CASE.payload + CASE.hook))
        + member_wind_load(m, WIND.speed, b)
        + trolley_horizontal(m, CASE.radius, WIND.hoist_drag(Z_JIB), b)
    )


def test_hoist_drag_closed_form():
    """Constant speed U: the largest drag is the hook at the ground under the whole rope,
    q (CdA + Cdn d H), q = rho U^2/2 (the trapezoid rule is exact for a constant)."""
    w = InServiceWind(lambda z: np.full_like(z, 20.0), hook_CdA=2.0, rope_diameter=0.03)
    q = 0.5 * 1.25 * 20.0**2
    assert w.hoist_drag(68.0) == pytest.approx(q * (2.0 + 1.2 * 0.03 * 68.0), rel=1e-12)


def test_worst_direction_of_a_known_function():
    """peak(b) = cos(b - b0) + 0.3 cos(2 (b - b1)): the grid + refinement finds the
    maximum of a 0.01 deg brute-force set to within the refinement's last half-step
    (15/16 deg: a quadratic peak loses < (h/2)^2 x curvature ~ 1e-4)."""

    def peak(bs):
        return np.cos(bs - 1.234) + 0.3 * np.cos(2 * (bs - 4.0))

    b, v = worst_direction(peak, np.deg2rad(15.0))
    fine = peak(np.deg2rad(np.arange(0.0, 360.0, 0.01)))
    assert v <= fine.max() + 1e-12 and v >= fine.max() - 1e-4
    assert v == pytest.approx(float(peak(np.array([b]))[0]), rel=1e-15)


@pytest.mark.parametrize("p_delta", [False, True])
def test_wind_case_stresses_are_the_full_fe_static_solution(crane, p_delta):
    """Combination B at r = 44 m: at each direction the search settled on, the stresses
    it reports equal the full model solved independently under the same loads (self-
    weight x phi1, hoist load x phi2, member wind, hook + rope drag at the trolley):
    first order static_solve + von_mises to round-off (1e-9); second order against
    second_order_static to 1e-12 (the check's own solve stops at 1e-6: 1e-5)."""
    m, K, fg, rec, lu = _prepared(crane)
    gs = GeometricStiffness(m) if p_delta else None
    b, sig, b_e = wind_case(m, CASE, WIND, K=K, fg=fg, rec=rec, geometric=gs, lu=lu)
    assert b in b_e
    for d in np.unique(b_e):
        f = _case_load(m, fg, d)
        sel = b_e == d
        if not p_delta:
            ref = von_mises(m, static_solve(m, f, K).u, self_weight=1.1).sigma_vm
            assert np.allclose(sig[sel], ref[sel], rtol=1e-9, atol=1e-9 * ref.max())
            continue
        full = second_order_static(m, f, self_weight=1.1, K=K, tol=1e-12)
        rec2 = replace(rec, kT=rec.kT + full.N[:, None, None] * gs.unit_local_T)
        ref = rec2.peak_von_mises(full.u[:, None], 1.1)[0]
        assert np.max(np.abs(sig[sel] - ref[sel])) <= 1e-5 * ref.max()


def test_direction_search_finds_the_worst_of_a_finer_brute_force_set(crane):
    """First order (exact superposition): the whole structure's peak stress and each
    part's peak from the search (15 deg grid, refined to 15/32 deg) are at least those of
    every direction of a 2.5 deg brute-force set, each solved exactly, less the
    refinement's resolution: a peak at a kink of max-over-members loses at most
    slope x half-step <= (amplitude of the peak over the directions) x 0.47 deg in rad
    (0.0082; a smooth peak ~3e-5); tolerance 0.01 of that amplitude + 1e-9 (round-off)."""
    m, K, fg, rec, lu = _prepared(crane)
    _, sig, _ = wind_case(m, CASE, WIND, K=K, fg=fg, rec=rec, geometric=None, lu=lu)
    free = m.free_dofs()
    bs = np.deg2rad(np.arange(0.0, 360.0, 2.5))
    F = np.column_stack([_case_load(m, fg, b) for b in bs])
    U = np.zeros_like(F)
    U[free] = lu.solve(np.ascontiguousarray(F[free]))
    brute = rec.peak_von_mises(U, CASE.phi1)  # (directions, e)
    groups = np.asarray(m.element_group)
    for sel in [np.ones(m.n_elements, bool)] + [groups == p for p in dict.fromkeys(groups)]:
        peak = brute[:, sel].max(axis=1)
        amplitude = peak.max() - peak.min()
        assert sig[sel].max() >= peak.max() - 0.01 * amplitude - 1e-9 * peak.max()


def test_no_wind_reproduces_the_windless_check(crane):
    """wind=None: the check is today's (every case's stresses exactly solve_case's without
    any extra load, bit for bit); with wind, combination A is the same array and the
    utilisation is the larger of A and B."""
    m, K, M = crane
    f = CheckFactors.static()
    a = strength_check(m, T8063_CHART, f, step=40.0)
    fg, rec = gravity_load(m, M=M), StressRecovery.of(m)
    free = m.free_dofs()
    lu = spla.splu(K[free][:, free].tocsc())
    ref = np.array(
        [solve_case(m, c, K=K, fg=fg, rec=rec, geometric=None, lu=lu)[1] for c in a.cases]
    )
    assert np.array_equal(a.sigma, ref)
    assert a.wind_sigma is None and a.utilisation_b is None
    b = strength_check(m, T8063_CHART, f, step=40.0, wind=WIND)
    assert np.array_equal(b.sigma, a.sigma)
    assert np.array_equal(b.utilisation, np.maximum(a.utilisation, b.utilisation_b))
    assert b.wind_allowable == pytest.approx(m.material.allowable(1.5 * 1.22 / 1.34))


def test_cli_check_wind_flag(capsys):
    """--no-wind: JSON "wind" null and no combination-B fields; default (--wind): the wind
    settings listed, every case with its combination-B peak and direction, and the same
    combination-A numbers as --no-wind."""
    args = ["structure", "check", "--preset", "T8063-paper", "--static", "--step", "40", "--json"]
    main([*args, "--no-wind"])
    off = json.loads(capsys.readouterr().out)
    main(args)
    on = json.loads(capsys.readouterr().out)
    assert off["wind"] is None and "peak_utilisation_B" not in off["cases"][0]
    assert on["wind"]["speed_at_jib_m_s"] == 20.0 and on["wind"]["jib_height_m"] == Z_JIB
    for c_on, c_off in zip(on["cases"], off["cases"]):
        assert c_on["peak_utilisation_A"] == c_off["peak_utilisation"]
        assert c_on["governing"] in ("A", "B") and 0 <= c_on["wind_direction_deg"] < 360
    with pytest.raises(SystemExit) as e:
        main(["structure", "check", "--hook-cda", "-1"])
    assert e.value.code == 2
