"""Sheave friction of the reeving (docs/hoisting.md §3, (F1)-(F5)): the regularised
efficiency law, the tensions of every segment against the closed forms, the loss, and
the tangents by central differences. Pure functions: no run (~0.1 s)."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.system.reeving import Reeving, RopePath, SheaveFriction

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
ETA, N = 0.97, 1.5e5  # a sheave on rolling bearings; 15.3 t on the bundle [N]
FAST = 1.0  # m/s: 1000 slip speeds, tanh = 1 in double precision


@pytest.mark.parametrize("n", [2, 4])
def test_steady_tensions_closed_forms(n):
    rv = Reeving(n, ROPE, efficiency=ETA)
    T = rv.segment_tensions(N, fall_rate=-FAST)  # hoisting, trolley standing
    s = sum(ETA**i for i in range(1, n + 1))
    # (F4): T_k = eta^(n-k) T_n, the falls sum to N, the out-run (dead end) carries
    # T_1 (its sheave is still), in-run T_n / eta, winch line T_n / eta^2 =
    # N / (eta sum eta^i); round-off 1e-15
    falls = T[1 : n + 1]
    assert falls.sum() == pytest.approx(N, rel=1e-14)
    np.testing.assert_allclose(falls, falls[-1] * ETA ** (n - np.arange(1, n + 1)), rtol=1e-14)
    assert T[0] == pytest.approx(falls[0], rel=1e-14)
    assert T[n + 1] == pytest.approx(falls[-1] / ETA, rel=1e-14)
    assert T[n + 2] == pytest.approx(N / (ETA * s), rel=1e-14)
    # the textbook's reeving efficiency (FEM 1.001): N / (n T_n) = (1 - eta^n)/(n (1 - eta))
    assert N / (n * falls[-1]) == pytest.approx((1 - ETA**n) / (n * (1 - ETA)), rel=1e-14)


def test_direction_reversal():
    rv = Reeving(4, ROPE, efficiency=ETA)
    up = rv.segment_tensions(N, fall_rate=-FAST)
    down = rv.segment_tensions(N, fall_rate=+FAST)
    s_low = sum(ETA ** (-i) for i in range(1, 5))
    # lowering: eta -> 1/eta, the winch's line holds back N / (sum eta^-i / eta)
    assert down[-1] == pytest.approx(N * ETA / s_low, rel=1e-14)
    assert up[-1] > N / 4 > down[-1]
    np.testing.assert_allclose(down[2:5] / down[1:4], ETA, rtol=1e-14)
    # at rest all equal (static friction indeterminate: the regularised law gives 1)
    np.testing.assert_array_equal(rv.segment_tensions(N, 0.0), N / 4)
    # through zero the ratio is smooth and odd in the speed: ln a(-w) = -ln a(w)
    f = SheaveFriction(ETA, 1e-3)
    w = np.linspace(-5e-3, 5e-3, 11)
    la = f.log_ratio(w)[0]
    np.testing.assert_allclose(la, -la[::-1], atol=1e-17)
    assert np.all(np.diff(la) > 0)


def test_trolley_travel_turns_the_dead_end_sheave():
    rv = Reeving(4, ROPE, efficiency=ETA)
    # winch still, trolley running out fast: the rope runs over every trolley and block
    # sheave at v towards the winch, the root sheave is still (F2)
    w = rv.sheave_speeds(0.0, FAST)
    np.testing.assert_array_equal(w, [FAST] * 5 + [0.0])
    T = rv.segment_tensions(N, 0.0, FAST)
    np.testing.assert_allclose(T[1:6] / T[0:5], 1 / ETA, rtol=1e-14)
    assert T[6] == T[5]  # the winch line = the in-run across the still root sheave
    jib = rv.jib_loads(N, 0.0, FAST)
    assert jib["trolley_x"] < 0  # the in-run pulls harder: the runs hold the trolley back


@pytest.mark.parametrize("u, v", [(0.7, 0.0), (-0.4, 0.0), (0.3, -0.5), (2e-4, 1e-4), (0.0, 0.0)])
def test_loss_by_parts(u, v):
    """(F5): sum_k (T_{k+1} - T_k) w_k = T_w n u - N u - (T_out - T_in) v, and >= 0."""
    rv = Reeving(4, ROPE, efficiency=ETA)
    P = rv.friction_power(N, -u, v)
    T = rv.segment_tensions(N, -u, v)
    assert P >= 0.0
    assert abs(P - (T[-1] * 4 * u - N * u - (T[0] - T[5]) * v)) <= 1e-9 * N


def test_tangents_by_central_differences():
    """d rho/du, d rho/dv of (F3) and dc/du of the runs' compliance with the unequal run
    tensions, at speeds inside and past the slip speed (w_s = 0.01 m/s). Central
    differences with h = 1e-7 m/s: truncation O(h^2 rho''') ~ 1e-9, round-off
    eps / h ~ 1e-9 relative to rho ~ 0.25."""
    rv = Reeving(4, ROPE, RopePath(), ETA, slip_speed=0.01)
    h = 1e-7
    for u, v in ((0.003, 0.0), (-0.008, 0.004), (0.05, -0.02)):
        _rho, du, dv = rv.tension_ratios(u, v)
        fd_u = (rv.tension_ratios(u + h, v)[0] - rv.tension_ratios(u - h, v)[0]) / (2 * h)
        fd_v = (rv.tension_ratios(u, v + h)[0] - rv.tension_ratios(u, v - h)[0]) / (2 * h)
        np.testing.assert_allclose(du, fd_u, rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(dv, fd_v, rtol=1e-6, atol=1e-7)
        if abs(u) < 0.01:  # inside the regularisation: a real derivative [s/m]
            assert np.abs(du).max() > 0.1
        c, dc = rv.compliance_at(40.0, u, v)
        fd_c = (rv.compliance_at(40.0, u + h, v)[0] - rv.compliance_at(40.0, u - h, v)[0]) / (2 * h)
        assert dc == pytest.approx(fd_c, rel=1e-6, abs=1e-9 * c)


def test_eta_one_is_frictionless_to_the_bit():
    a, b = Reeving(4, ROPE), Reeving(4, ROPE, efficiency=1.0, slip_speed=0.5)
    for rate in (-0.5, 0.0, 0.3):
        assert np.array_equal(b.fall_tensions(N, rate, 0.2), np.full(4, N / 4))
        assert b.run_tensions(N, rate) == a.run_tensions(N, rate)
        assert b.friction_power(N, rate, 0.2) == 0.0
    assert b.compliance_at(40.0, 0.3, 0.1) == (a.compliance(40.0), 0.0)


def test_bad_friction_keys_are_named():
    with pytest.raises(ValueError, match=r"hoist\.sheave_efficiency"):
        Reeving(4, ROPE, efficiency=0.4)
    with pytest.raises(ValueError, match=r"hoist\.sheave_slip_speed"):
        Reeving(4, ROPE, efficiency=0.9, slip_speed=0.0)
