"""The reeving of docs/hoisting.md §1 built from ALE sheaves (system/sheave_reeving.py)
against the bundle model's closed forms (docs/hoisting.md §4), with the runs' sag that
the bundle leaves out (docs/sheave.md §9)."""

from __future__ import annotations

import numpy as np
import pytest

from cranedyn.cable.section import CableSection
from cranedyn.system.reeving import RopePath
from cranedyn.system.sheave_reeving import reeved_sheave_rope

G = 9.81


@pytest.mark.parametrize("falls", [2, 4])
def test_reeved_statics_equal_the_bundles_closed_form_plus_the_runs_sag(falls):
    """T8063 rope (r = 1 cm, E = 50 GPa), 15.6 t block, falls of 30 m, trolley at 20 m,
    the path's runs (winch line 6 m, in-run 19 m, out-run 60 m) as spans with their
    weight. (i) Every fall carries M g / n at the block: the frictionless sheaves pass the
    tension through (docs/sheave.md §3); the exact solution is in the elements' space for
    the vertical falls, tolerance 1e-9 (Newton). (ii) The block's depth below the trolley
    equals the bundle's L_f + (M g L_f/n + rhoA g L_f^2/2)/EA + N_b L_runs/(n^2 EA)
    (docs/hoisting.md §4, L_f = (W - L_runs)/n with W the rope's material) less the rope
    that the runs' sag holds, 8 f^2/(3 c) per run (f = rhoA g c^2/(8 T), T = N_b/n),
    shared by the n falls. The bundle's linearised runs' stretch is exact to O(L_runs
    eps^3) (its eps^2 terms cancel: the runs' stretch moves into the falls and is
    stretched there); tolerance 5 L_runs eps^3 (5.3e-5 m, 6.6e-6 m; measured 1.3e-5 m,
    6.6e-7 m), and the sag (0.46 mm, 0.89 mm of the hook's height) must be resolved: the
    difference without it exceeds 5 times the tolerance."""
    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    M, L, x_T = 15600.0, 30.0, 20.0
    rr = reeved_sheave_rope(falls, sec, L, M, x_T)
    x, _ = rr.rope.static_equilibrium()
    assert np.max(np.abs(rr.fall_tensions_at_block(x) / (M * G / falls) - 1.0)) < 1e-9
    path = RopePath()
    L_runs = path.runs_length(x_T)
    L_f = (rr.rope.sigma0[-1] - L_runs) / falls
    N_b = (M + falls * sec.rhoA * L_f) * G
    bundle = L_f + (M * G * L_f / falls + sec.rhoA * G * L_f**2 / 2) / sec.EA
    bundle += N_b * L_runs / (falls**2 * sec.EA)
    T = N_b / falls
    runs = (x_T - path.root_sheave_x, path.jib_head_x - x_T)
    sag_rope = sum(8 * (sec.rhoA * G * c * c / (8 * T)) ** 2 / (3 * c) for c in runs)
    depth = -rr.block_position(x)[2]
    tol = 5 * L_runs * (T / sec.EA) ** 3
    assert abs(depth - (bundle - sag_rope / falls)) < tol
    assert abs(depth - bundle) > 5 * tol


def test_bad_reeving_input_is_named():
    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    with pytest.raises(ValueError, match="trolley_x"):
        reeved_sheave_rope(2, sec, 30.0, 1e4, 90.0)
    with pytest.raises(ValueError, match="falls = 3"):
        reeved_sheave_rope(3, sec, 30.0, 1e4, 20.0)
    with pytest.raises(ValueError, match="falls = 0"):
        reeved_sheave_rope(0, sec, 30.0, 1e4, 20.0)
