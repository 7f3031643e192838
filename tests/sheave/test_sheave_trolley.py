"""Trolley travel on the reeving as ALE sheaves (docs/sheave.md §10): the trolley's
sheaves move along the rigid jib with a prescribed law, the material flows over them and
through the falls, and the hook's height follows the rope path (docs/hoisting.md §1:
unchanged on the standard path, down by 2 dx/n with both runs to the jib head)."""

from __future__ import annotations

import numpy as np
import pytest

from cranedyn.cable.section import CableSection
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.system.reeving import RopePath
from cranedyn.system.sheave_reeving import reeved_sheave_rope

G = 9.81
SEC = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)  # the T8063 rope


def _sag_rope(c, T):
    """Rope [m] a shallow run of chord c [m] holds beyond c under the tension T [N]:
    8 f^2/(3 c), f = rhoA g c^2/(8 T)."""
    w = SEC.rhoA * G
    return (w * c * c / (8 * T)) ** 2 * 8 / (3 * c)


def _sagging_runs(path, x_T):
    """The chords [m] of the runs along the jib (they sag; the winch line's sag, 1e-9 m,
    is left out)."""
    x_r, x_h = path.root_sheave_x, path.jib_head_x
    if path.both_runs_to_head:
        return (x_h - x_r, x_h - x_T, x_h - x_T)
    return (x_T - x_r, x_h - x_T)


def _closed_form_depth(path, falls, M, L_total, x_T):
    """The block's depth below the jib [m]: the bundle's closed form (docs/hoisting.md §4,
    L_f = (L - L_runs(x_T))/n) less the rope the runs' sag holds, shared by the n falls
    (as in test_sheave_reeving's statics test, which checks it to 1.3e-5 m)."""
    L_runs = path.runs_length(x_T)
    L_f = (L_total - L_runs) / falls
    N_b = (M + falls * SEC.rhoA * L_f) * G
    depth = L_f + (M * G * L_f / falls + SEC.rhoA * G * L_f**2 / 2) / SEC.EA
    depth += N_b * L_runs / (falls**2 * SEC.EA)
    return depth - sum(_sag_rope(c, N_b / falls) for c in _sagging_runs(path, x_T)) / falls


def _travel(falls, path, t_end, h=0.1, v=0.5, x0=20.0, L=30.0, M=15600.0):
    """The trolley at constant speed v [m/s] through x0 [m] at t = 0 (a ConstantSpeed law
    started earlier), from the quasi-static moving state; (t, x_T, block z, S at every
    trolley sheave - S(0)) and the set-up."""
    law = ConstantSpeed(x0 - v * 1.0, v, t_start=-2.0, ramp=2.0)  # x_T(0) = x0, x_T' = v
    rr = reeved_sheave_rope(falls, SEC, L, M, law, path=path)
    rope = rr.rope
    st = rr.quasi_static_state(0.0)
    ks = [rope.sheave_index[j] for j in rr.trolley_stations]
    S0 = st.q[ks].copy()
    out = []

    def rec(_, s):
        out.append((s.t, rr.trolley_position(s.t), rr.block_position(s.q)[2], *(s.q[ks] - S0)))

    rope.simulate(st, t_end, h, on_output=rec)
    return np.array(out).T, rr


def _flux_offset(falls, path, x_T, v=0.5, L=30.0):
    """The block's offset [m] from its quasi-static height in steady travel: the rope
    flowing at v through the falls turns over the block's sheaves, whose balance then
    needs rhoA v^2 more in every fall (an axially moving string over a pulley); the whole
    rope carries it, its stretch puts rhoA v^2 (L_f + L_runs/n)/EA more rope into each
    fall. From the quasi-static start the block bounces about it: |dz| <= 2 x this."""
    return SEC.rhoA * v * v * (L + path.runs_length(x_T) / falls) / SEC.EA


@pytest.mark.parametrize("falls", [2, pytest.param(4, marks=pytest.mark.slow)])
def test_constant_speed_trolley_leaves_the_hook_at_its_height_less_the_runs_sag(falls):
    """The standard path: 15.6 t on falls of 30 m, the trolley at 0.5 m/s from 20 m, 2 m
    of travel from the quasi-static moving state (h = 0.1 s, trapezoidal). The bundle
    model predicts no change of the hook's height (L_runs does not depend on x_T). The
    sheave model moves it by the change of the runs' sag only: the in-run lengthens (sags
    more), the out-run shortens (sags less), the rope they release goes into the falls:
    -3.8e-5 m (2 falls), -7.4e-5 m (4 falls: half the tension, four times the sag rope)
    for these 2 m (closed form, the parabolic sag). Tolerance: twice the rope's flux
    offset rhoA v^2 (L_f + L_runs/n)/EA (``_flux_offset``: 2.8e-6 m, 2.0e-6 m) plus
    1e-6 m (the integrator's and the sag formula's share); measured 5.7e-6 m, 4.1e-6 m
    (the bounce about the flux offset: the mean deviation over the run is -2.7e-6 m for
    2 falls); the sag change must be resolved (> 3 x the tolerance). Material
    flow: S at each trolley sheave changes by the in-run's material growth, the chord's
    growth over (1 + T/EA) plus its sag rope's (closed form), to the flux tension's
    stretch of the runs, 2 rhoA v^2 L_runs/EA (6.7e-6 m; measured 2.5e-6 m at the first,
    4.6e-6 m at the last sheave of 2 falls): the first and the last trolley sheave
    differ by the rope the falls take (7.5e-5 m over the 2 m). ~4 s CPU (2 falls)."""
    path = RopePath()
    (_t, xT, z, *dS), rr = _travel(falls, path, 4.0)
    L_total = rr.rope.sigma0[-1]
    M = rr.rope.bodies[0].mass
    dx = xT[-1] - xT[0]
    assert dx == pytest.approx(2.0, rel=1e-12)
    ref = np.array([_closed_form_depth(path, falls, M, L_total, x) for x in xT])
    dz_ref = -(ref - ref[0])
    tol = 2 * _flux_offset(falls, path, 20.0) + 1e-6
    err = np.max(np.abs(z - z[0] - dz_ref))
    assert err < tol
    assert abs(dz_ref[-1]) > 3 * tol  # the bundle's 0 would fail
    # the material flow over the trolley's sheaves
    L_f = (L_total - path.runs_length(20.0)) / falls
    T = (M / falls + SEC.rhoA * L_f) * G
    c_in, c_out = xT - path.root_sheave_x, path.jib_head_x - xT

    def material(c):
        return (c + _sag_rope(c, T)) / (1 + T / SEC.EA)

    first = material(c_in) - material(c_in[0])
    last = -(material(c_out) - material(c_out[0]))
    tol_S = 2 * SEC.rhoA * 0.5**2 * path.runs_length(20.0) / SEC.EA
    assert np.max(np.abs(dS[0] - first)) < tol_S
    assert np.max(np.abs(dS[-1] - last)) < tol_S
    assert abs((last - first)[-1]) > 3 * tol_S  # the falls' gain is resolved


def test_both_runs_to_the_jib_head_lower_the_hook_by_2dx_over_n():
    """The issue's literal path (RopePath(both_runs_to_head=True): root sheave -> a
    jib-head sheave -> back to the trolley; dead end at the jib head), 2 falls, the same
    travel (1 m in 2 s): both runs shorten by dx, the falls gain 2 dx/n, the hook drops
    by 1 m. Against the closed form (the bundle's static depth at x_T(t), sag included)
    to twice the flux offset (5.2e-6 m) plus 1e-6 m (measured 1.5e-6 m); and 2 dx/n
    itself to 1e-3 (the falls' added weight stretches the rope: 2.0e-4 relative
    measured). This is what the standard
    path's test would see if the reeving were wrong: it can fail."""
    path = RopePath(both_runs_to_head=True)
    (_t, xT, z, *_dS), rr = _travel(2, path, 2.0)
    L_total = rr.rope.sigma0[-1]
    M = rr.rope.bodies[0].mass
    ref = np.array([_closed_form_depth(path, 2, M, L_total, x) for x in xT])
    drop = z[0] - z
    tol = 2 * _flux_offset(2, path, 20.0) + 1e-6
    assert np.max(np.abs(drop - (ref - ref[0]))) < tol
    assert drop[-1] == pytest.approx(2 * (xT[-1] - xT[0]) / 2, rel=1e-3)


def _ramped_energy(h, t_end=0.8):
    """2 falls of 10 m, 3 t, the trolley started from rest at 20 m by a ConstantSpeed ramp
    (0.6 s) to 0.5 m/s: (t, E - E(0), the work of the trolley's sheaves on the rope)."""
    law = ConstantSpeed(20.0, 0.5, t_start=0.0, ramp=0.6)
    rr = reeved_sheave_rope(2, SEC, 10.0, 3000.0, law, elements=(1, 2, 2, 4))
    rope = rr.rope
    out = []

    def rec(_, s):
        out.append((s.t, sum(rope.energies(s.q, s.v).values()), rope.hold_power(s.t, s.lam)))

    rope.simulate(rr.quasi_static_state(0.0), t_end, h, on_output=rec)
    t, E, P = np.array(out).T
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
    return t, E - E[0], W


def test_energy_balance_with_the_moving_sheaves_work():
    """The trolley's sheaves do work on the rope, the integral of -lambda . c' over
    their constraint rows (``SheaveRope.hold_power``; the block's and the fixed sheaves'
    rows do none): E(t) - E(0) equals it (trapezoidal in time, like the step) while the
    trolley accelerates the block (375 J of kinetic energy at 0.5 m/s) and the falls
    start to swing (103 J by t = 0.8 s: the block lags behind the trolley). Second order
    in h: tolerance 1e-3 of the work at h = 0.02 s and a ratio > 3 between h = 0.04 and
    0.02 s (4 for second order; measured 0.121 J and 0.0295 J, ratio 4.1)."""
    bal = []
    for h in (0.04, 0.02):
        _t, dE, W = _ramped_energy(h)
        bal.append(float(np.max(np.abs(dE - W))))
    assert W[-1] > 50.0  # the trolley did accelerate the block
    assert bal[1] < 1e-3 * W[-1]
    assert bal[0] / bal[1] > 3.0


@pytest.mark.slow
def test_smooth_start_the_hook_moves_only_by_the_swing_and_the_stretch():
    """The trolley started from rest at 20 m (ConstantSpeed, 4 s ramp to 0.5 m/s, 6 m in
    14 s; h = 0.1 s), 2 falls of 30 m, 15.6 t, from the static state: the block swings
    (up to 0.026 rad, lifting it by 1.0 cm, as on the bundle model of
    tests/hoist/test_trolley_travel.py). Its distance from the trolley point, ell, then
    changes only by the runs' sag change (closed form, 1.0e-4 m over the 6 m) and the
    stretch that follows the falls' tension, (N/N0 - 1) s0 with s0 the static stretch
    of the falls and the runs that the hook's depth carries (docs/hoisting.md §4,
    0.356 m) and N the falls' mean tension at the block (up to 8e-4 of N0: the pendulum's
    Mg cos(theta) at the turning points, M(g + ell theta'^2) through the bottom, Mg /
    cos(theta) while accelerated): that is 2.9e-4 m at most. Tolerance 10 % of it (the
    bounce the ramp's tension change excites, 0.83 Hz against the ramp's 0.25 Hz, and
    the runs' own mass lagging behind the falls' tension) plus twice the flux offset:
    measured 2.1e-5 m. ~6 s CPU."""
    law = ConstantSpeed(20.0, 0.5, t_start=0.0, ramp=4.0)
    falls, L, M = 2, 30.0, 15600.0
    rr = reeved_sheave_rope(falls, SEC, L, M, law)
    rope = rr.rope
    out = []

    def rec(_, s):
        b, xT = rr.block_position(s.q), rr.trolley_position(s.t)
        out.append((xT, b[0] - xT, b[2], np.mean(rr.fall_tensions_at_block(s.q))))

    rope.simulate(rr.quasi_static_state(0.0), 14.0, 0.1, on_output=rec)
    xT, dxb, z, N = np.array(out).T
    ell = np.hypot(dxb, z)
    assert np.max(np.abs(np.arctan2(dxb, -z))) > 0.02  # it did swing
    path = RopePath()
    L_total = rope.sigma0[-1]
    ref = np.array([_closed_form_depth(path, falls, M, L_total, x) for x in xT])
    L_f = (L_total - path.runs_length(20.0)) / falls
    N_b = (M + falls * SEC.rhoA * L_f) * G
    s0 = (M * G * L_f / falls + SEC.rhoA * G * L_f**2 / 2) / SEC.EA
    s0 += N_b * path.runs_length(20.0) / (falls**2 * SEC.EA)
    stretch = (N / N[0] - 1) * s0
    res = ell - ell[0] - (ref - ref[0]) - stretch
    tol = 0.1 * np.max(np.abs(stretch)) + 2 * _flux_offset(falls, path, 20.0)
    assert np.max(np.abs(res)) < tol
