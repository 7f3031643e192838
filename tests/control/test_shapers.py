"""Input shapers against the textbook, and the ZV/ZVD theory on the rigid pendulum."""

import math

import numpy as np
import pytest

from cranedyn.control import ClosedLoop, InputShaper, OpenLoop, Smoother, shaper_impulses

from ._cases import CONSTANT_L, G, max_linear_residual


def _vibration(A, tau, omega, zeta):
    """Residual vibration ratio V(omega) of an impulse sequence on a damped oscillator
    of natural frequency omega (Singer & Seering 1990)."""
    wd = omega * math.sqrt(1 - zeta * zeta)
    e = np.exp(zeta * omega * tau)
    return math.hypot(np.sum(A * e * np.cos(wd * tau)), np.sum(A * e * np.sin(wd * tau))) / np.sum(
        A
    )


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.2])
def test_impulses_are_the_textbook_ones(zeta):
    w = 0.4
    K = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    Td = 2 * math.pi / (w * math.sqrt(1 - zeta**2))
    A, t = shaper_impulses("ZV", w, zeta)
    assert pytest.approx([1 / (1 + K), K / (1 + K)], abs=1e-15) == A
    assert t == pytest.approx([0.0, Td / 2], abs=1e-12)
    A, t = shaper_impulses("zvd", w, zeta)
    assert (
        pytest.approx([1 / (1 + K) ** 2, 2 * K / (1 + K) ** 2, K**2 / (1 + K) ** 2], abs=1e-15) == A
    )
    assert t == pytest.approx([0.0, Td / 2, Td], abs=1e-12)
    # the defining properties: zero vibration at omega (ZV, ZVD) and zero derivative
    # with respect to omega (ZVD): central difference with h = 1e-4 w, error O(h^2)
    assert _vibration(*shaper_impulses("ZV", w, zeta), w, zeta) < 1e-14
    A, t = shaper_impulses("ZVD", w, zeta)
    assert _vibration(A, t, w, zeta) < 1e-14
    h = 1e-4 * w
    dV = (_vibration(A, t, w + h, zeta) - _vibration(A, t, w - h, zeta)) / (2 * h)
    assert abs(dV) < 1e-6
    with pytest.raises(ValueError):
        shaper_impulses("ZVDD", w)


def test_phase_tuning_is_the_textbook_one_at_constant_length():
    """With omega constant the phase-accumulated delays are i pi / omega: the shaped law
    equals the fixed-frequency one (to round-off of the accumulated phase)."""
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", CONSTANT_L, t_end=40.0)
    w = math.sqrt(G / 60.0)
    fixed = loop.run(InputShaper("ZVD", frequency=w))
    auto = InputShaper("ZVD")  # tuning="phase", from the measured rope length
    auto.omega = lambda m: w if m["rope_length"] == 60.0 else math.nan
    r = loop.run(auto)
    assert len(auto._hist_w) == len(r["t"]) - 1
    assert np.allclose(r["trolley_speed"], fixed["trolley_speed"], rtol=0, atol=1e-12)
    assert np.allclose(r["sway_angle"], fixed["sway_angle"], rtol=0, atol=1e-12)


def _nonlinear_bound(r, drive, L):
    """Bound [rad] on the residual amplitude caused by the pendulum's nonlinearity.

    L th'' + g th + a = L f, f = (g/L)(th - sin th) + (a/L)(1 - cos th): the linear
    response to f has residual amplitude <= int |f| dt / omega (over the whole run, so
    at any instant of it). Midpoint rule per
    control period (the drive's acceleration there, theta averaged over the period's
    ends): theta is smooth on the 0.1 s scale, the sway period being 15.5 s."""
    t, th = r["t"], r["sway_angle"]
    tm = 0.5 * (t[1:] + t[:-1])
    thm = 0.5 * (th[1:] + th[:-1])
    a = np.array([drive(x)[2] for x in tm])
    f = (G / L) * (thm - np.sin(thm)) + (a / L) * (1 - np.cos(thm))
    return float(np.sum(np.abs(f) * np.diff(t))) / math.sqrt(G / L)


@pytest.mark.parametrize("kind", ["ZV", "ZVD"])
def test_shaper_residual_on_the_rigid_pendulum_is_near_zero(kind):
    """ZV/ZVD cancel the residual of a linear undamped pendulum exactly. Here (rigid
    pendulum, constant L = 60 m, shaper tuned to sqrt(g/L)) what remains is set by

    * the control-period sampling: the drive runs one constant acceleration per period,
      the period average of the shaped acceleration; a jump da of the shaped
      acceleration inside a period shifts the input's first moment by at most
      da T^2 / 8, so the linear residual |int a e^{iwt} dt| / (L w) is at most
      sum |da| T^2 / (8 L) over the jumps off the 0.1 s grid: those of the delayed
      impulses (total amplitude <= 1/2 for ZV, 3/4 for ZVD) times the total variation
      of the open-loop acceleration (4 a_max = 2 m/s^2). The linear residual of the law
      the drive actually ran (with the shaper's slow position correction) is computed
      exactly from its segments and must respect that bound;
    * the nonlinearity (sin, cos of a 1-2 deg sway): bounded by _nonlinear_bound;

    so the sway after the shaped command ends (motion end + last impulse time) is at
    most the sum of the two. (The sway from a rope-length change is absent here.)
    """
    L, T = 60.0, 0.1
    loop = ClosedLoop.from_scenario("paper-straight", T, "rigid", CONSTANT_L)
    w = math.sqrt(G / L)
    ol = loop.run(OpenLoop()).summary["residual_sway_deg"]
    r = loop.run(InputShaper(kind, frequency=w))
    t_end = float(r["t"][-1])
    A, tau = shaper_impulses(kind, w)
    t_shaped = loop.info.motion_end + tau[-1]
    win = r["t"] >= t_shaped
    res = float(np.abs(r["sway_angle"][win]).max())
    lin = max_linear_residual(loop.plant.trolley, L, w, t_shaped, t_end)
    samp_bound = (1.0 - A[0]) * 4 * 0.5 * T**2 / (8 * L)
    assert lin <= samp_bound
    nl = _nonlinear_bound(r, loop.plant.trolley, L)
    assert res <= lin + nl
    # the bound is no formality: below 1e-3 of the open loop's residual (3.6 deg)
    assert lin + nl < 1e-3 * math.radians(ol)
    assert r.summary["final_position_error"] < 1e-3  # rest-to-rest at the path's end


def test_rayleigh_mistuning_costs_what_theory_says():
    """Tuned with the rope-mass correction (M + m/2)/(M + m/3) on the massless-rope
    pendulum, the ZV shaper is off by d = 0.39 % in frequency; its residual is then
    |cos(pi (1 + d) / 2)| ~ (pi/2) d of the unshaped one (to first order in d, plus the
    nonlinear floor ~1e-3 deg measured above)."""
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", CONSTANT_L)
    info = loop.info
    m = info.rope_mass_per_length * 60.0
    M = info.hook_mass
    d = math.sqrt((M + m / 2) / (M + m / 3)) - 1.0
    ol = loop.run(OpenLoop()).summary["residual_sway_deg"]
    zv = loop.run(InputShaper("ZV")).summary["residual_sway_deg"]
    expected = abs(math.cos(math.pi / 2 * (1 + d))) * ol
    assert zv == pytest.approx(expected, abs=1.5e-3)


def test_moving_average_smoother_nulls_the_sway_at_constant_length():
    """A moving average over one sway period 2 pi / omega has a zero of its transfer
    function at omega: same floor as the shapers (sampling + nonlinearity), the window
    being one impulse train of total amplitude 1 (bound with 1 instead of 1/2)."""
    L, T = 60.0, 0.1
    loop = ClosedLoop.from_scenario("paper-straight", T, "rigid", CONSTANT_L)
    w = math.sqrt(G / L)
    W = 2 * math.pi / w
    r = loop.run(Smoother(window=W))
    t_smooth = loop.info.motion_end + W
    win = r["t"] >= t_smooth
    lin = max_linear_residual(loop.plant.trolley, L, w, t_smooth, float(r["t"][-1]))
    assert lin <= 1.0 * 4 * 0.5 * T**2 / (8 * L)
    nl = _nonlinear_bound(r, loop.plant.trolley, L)
    assert float(np.abs(r["sway_angle"][win]).max()) <= lin + nl
