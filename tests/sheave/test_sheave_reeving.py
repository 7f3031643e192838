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
    # a trolley law leaving the jib: named with the time when the rope asks for it
    from cranedyn.motion.profiles import ConstantSpeed

    rr = reeved_sheave_rope(2, sec, 30.0, 1e4, ConstantSpeed(20.0, 10.0))
    rr.rope.holds(1.0)
    with pytest.raises(ValueError, match=r"trolley_x\(7.0 s\) = 80"):
        rr.rope.holds(7.0)
    with pytest.raises(ValueError, match=r"trolley_x\(0.0 s\)"):
        reeved_sheave_rope(2, sec, 30.0, 1e4, ConstantSpeed(-5.0, 1.0))


@pytest.mark.slow
def test_hoisting_through_sheave_friction_gives_unequal_fall_tensions():
    """2 falls of 10 m, 3 t, T8063 rope, every sheave of efficiency 0.9 (w_s = 1 mm/s);
    from the static state the drum end is hauled in along the winch line, its speed
    ramped (half a cosine, 2 s) to 1 m/s: the falls shorten at 0.5 m/s. In the dynamics
    every sheave's tension ratio is the capstan law at its own slip speed, N_a/N_b =
    a(w) (docs/sheave.md (3)): 1/0.9 at the root sheave, the trolley's first sheave and
    the block's sheave (w = 1, 1, 0.5 m/s), 1 at the trolley's last sheave (w = 0: the
    out-run stands). The S-rows' inertia terms break the static law by a multiple of
    rhoA w^2 / N (2.47 x 1^2 / 1.4e4 = 1.8e-4 at the fastest sheaves): tolerance 5 rhoA
    V^2 / min N after 1 s (measured: 2.9e-4 at the trolley's first sheave, 2.6e-4 at the
    root sheave, 1.2e-4 at the standing last sheave, 6e-7 at the block's). The falls'
    tensions differ by 11 % (1/eta) while their sum swings about M g with the block's
    bounce (undamped: friction while slipping does not damp it). ~20 s CPU."""
    from cranedyn.cable.sheave import SheaveFriction
    from cranedyn.integrate.scheme import generalized_alpha

    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    eta, V, Tr = 0.9, 1.0, 2.0
    path = RopePath()
    x_d = path.root_sheave_x - path.winch_line

    def drum(t):
        if t < Tr:
            s = np.pi * t / Tr
            d, v, a = (
                V * (t / 2 - Tr / (2 * np.pi) * np.sin(s)),
                V * (1 - np.cos(s)) / 2,
                V * np.pi / Tr * np.sin(s) / 2,
            )
        else:
            d, v, a = V * (Tr / 2 + t - Tr), V, 0.0
        return np.array([x_d - d, 0, 0]), np.array([-v, 0, 0]), np.array([-a, 0, 0])

    fr = SheaveFriction.efficiency(eta, 1e-3)
    rr = reeved_sheave_rope(
        2, sec, 10.0, 3000.0, 20.0, friction=fr, drum=drum, elements=(2, 4, 4, 8)
    )
    rope = rr.rope
    xs, _ = rope.static_equilibrium()
    worst = 0.0
    spread = []
    n_min = np.inf

    def check(_, s):
        nonlocal worst, n_min
        if s.t < 1.0:
            return
        for j in rope.sheave_index:
            Ta, Tb = rope.sheave_tensions(s.q, j)
            n_min = min(n_min, Ta, Tb)
            a = fr.ratio(float(s.v[rope.sheave_index[j]]))[0]
            worst = max(worst, abs(Ta / Tb / a - 1.0))
        ft = rr.fall_tensions_at_block(s.q)
        spread.append(ft[1] / ft[0])

    rope.simulate(
        rope.consistent_state(0.0, xs, 0 * xs),
        2.5,
        0.01,
        scheme=generalized_alpha(0.8),
        on_output=check,
    )
    assert worst < 5 * sec.rhoA * V**2 / n_min
    assert np.allclose(spread, 1 / eta, rtol=5 * sec.rhoA * V**2 / n_min)


@pytest.mark.slow
def test_reeling_in_at_the_drum_lifts_the_block_by_w_over_n():
    """The rope's material leaves the system at the drum (a rope end with a prescribed
    material coordinate, reeled in at W' ramped by half a cosine over 2 s to 1 m/s),
    2 falls of 10 m, 3 t, efficiency 0.9 at every sheave. (i) The rope runs over the root
    sheave at W' (S' there, after the ramp, to 1e-2: the bounce's stretch rate). (ii) The
    fall tensions differ by 1/eta (tolerance 5 rhoA V^2/min N, the S-rows' inertia).
    (iii) The block rises by W/n less the rope that the runs' and falls' stretch and sag
    take up under the friction's tensions (hoisting.md (F4): T_2 = M g/(1 + eta) on the
    winch side, T_1 = eta T_2, T_in = T_2/eta, T_winch = T_2/eta^2, the out-run at T_1),
    shared by the n falls: 2.1 mm computed from the static state with the parabolic sag
    8 f^2/(3 c), f = rhoA g c^2/(8 T); tolerance 1 mm (the block's bounce about it:
    +-0.5 mm measured) at 2.5 s, where W = 1.5 m. ~25 s CPU."""
    import math

    from cranedyn.cable.sheave import SheaveFriction
    from cranedyn.integrate.scheme import generalized_alpha

    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    eta, V, Tr, M, Lf, x_T = 0.9, 1.0, 2.0, 3000.0, 10.0, 20.0

    def reel(t):
        if t < Tr:
            s = math.pi * t / Tr
            return (
                V * (t / 2 - Tr / (2 * math.pi) * math.sin(s)),
                V * (1 - math.cos(s)) / 2,
                V * math.pi / Tr * math.sin(s) / 2,
            )
        return V * (Tr / 2 + t - Tr), V, 0.0

    fr = SheaveFriction.efficiency(eta, 1e-3)
    rr = reeved_sheave_rope(2, sec, Lf, M, x_T, friction=fr, reel_in=reel, elements=(2, 4, 4, 8))
    rope = rr.rope
    xs, _ = rope.static_equilibrium(t=0.0)
    z0 = rr.block_position(xs)[2]
    worst, n_min, out = 0.0, np.inf, []

    def rec(_, s):
        nonlocal worst, n_min
        if s.t >= 1.0:
            ft = rr.fall_tensions_at_block(s.q)
            n_min = min(n_min, *ft)
            worst = max(worst, abs(ft[1] / ft[0] * eta - 1.0))
        out.append((s.t, rr.block_position(s.q)[2] - z0, s.v[rope.sheave_index[1]]))

    rope.simulate(
        rope.consistent_state(0.0, xs, 0 * xs),
        2.5,
        0.01,
        scheme=generalized_alpha(0.8),
        on_output=rec,
    )
    t, rise, w_root = np.array(out).T
    assert np.max(np.abs(w_root[t >= 2.0] - V)) < 1e-2
    assert worst < 5 * sec.rhoA * V**2 / n_min
    # the quasi-static take-up of rope by stretch and sag under (F4), against the static state
    path = RopePath()
    T0 = M * G / 2
    T2 = M * G / (1 + eta)
    T1 = eta * T2
    segs = [  # (length [m], tension static, hoisting, sags?)
        (path.winch_line, T0, T2 / eta**2, False),
        (x_T - path.root_sheave_x, T0, T2 / eta, True),
        (Lf, T0, T2, False),
        (Lf, T0, T1, False),
        (path.jib_head_x - x_T, T0, T1, True),
    ]
    w = sec.rhoA * G

    def sag(c, T):
        return 8 * (w * c * c / (8 * T)) ** 2 / (3 * c)

    take_up = sum(
        c * (Th - Ts) / sec.EA + (sag(c, Th) - sag(c, Ts) if sags else 0.0)
        for c, Ts, Th, sags in segs
    )
    W = reel(t[-1])[0]
    assert abs(rise[-1] - (W - take_up) / 2) < 1e-3


@pytest.mark.parametrize("falls", [2, 4])
def test_slipping_reeving_reproduces_the_bundles_friction_chain(falls):
    """The sheave model's friction against the bundle's own formula (system/reeving.py,
    hoisting.md (F2)-(F3), an independent implementation): a light rope (rhoA = 1e-6
    kg/m: one tension per segment) on the reeving, 15.6 t, every sheave of efficiency
    0.9, in the quasi-static state of steady hoisting at u = 0.5 m/s (the falls
    shortening): the rope's rate over each sheave is (F2)'s w_k (n u at the root and the
    trolley's first sheave, down by u per fall, 0 at the trolley's last one). Every
    segment's tension equals Reeving.segment_tensions(N_b, L_f' = -u) with N_b the falls'
    sum: tolerance 1e-8 relative (static_equilibrium's residual test, 1e-7 of its force
    scale; measured 2.1e-9; the rates' inertia is rhoA w^2 = 4e-6 N)."""
    from cranedyn.cable.sheave import SheaveFriction
    from cranedyn.system.reeving import Reeving

    rope_sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    sec = CableSection(EA=rope_sec.EA, EI=rope_sec.EI, rhoA=1e-6)
    eta, u, ws = 0.9, 0.5, 1e-3
    rr = reeved_sheave_rope(
        falls, sec, 30.0, 15600.0, 20.0, friction=SheaveFriction.efficiency(eta, ws)
    )
    rope = rr.rope
    xd = np.zeros(rope.ndof)
    for (
        j,
        k,
    ) in rope.sheave_index.items():  # stations: 1 root, 2 trolley first, ..., n + 2 trolley last
        xd[k] = falls * u if j <= 2 else (falls + 2 - j) * u
    x, _ = rope.static_equilibrium(xd=xd)

    def span_tension(j):
        return rope.node_tension(x, rope.node0[j] + rope.spans[j].n_elements // 2)

    n = falls
    ours = [span_tension(n + 2)] + [span_tension(n + 2 - k) for k in range(1, n + 1)]
    ours += [span_tension(1), span_tension(0)]  # out-run, falls 1..n, in-run, winch line
    ref = Reeving(falls, rope_sec, efficiency=eta, slip_speed=ws).segment_tensions(
        sum(ours[1 : n + 1]), -u
    )
    np.testing.assert_allclose(ours, ref, rtol=1e-8)
    assert ours[-1] / ours[0] > 1.2  # friction matters: the winch line pulls > 20 % more
