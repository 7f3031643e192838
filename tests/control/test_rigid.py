"""The rigid reference pendulum against closed forms, and against the flexible rope."""

import math

import numpy as np
import pytest

from cranedyn.control import ClosedLoop, OpenLoop, compare_summaries, pendulum_frequency

from ._cases import CONSTANT_L, G, mean_period


def _nudge(t, m):
    """A short trolley move (0.2 m/s for 1 s, then stop): a small free sway."""
    return {"trolley_speed": 0.2 if t < 1.0 else 0.0}


def test_rigid_pendulum_period_is_the_small_angle_one():
    """Free sway after a nudge: period 2 pi sqrt(L/g) up to the amplitude correction
    (1 + theta0^2/16) ~ 1 + 4e-7 at theta0 = 0.15 deg; zero crossings of the 0.1 s
    samples by linear interpolation (error O((w h)^3) ~ 1e-4 s): 5e-5 relative."""
    L = 60.0
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", CONSTANT_L, t_end=80.0)
    r = loop.run(_nudge)
    late = r["t"] > 3.0
    P, z = mean_period(r["t"][late], r["sway_angle"][late])
    assert len(z) >= 8
    assert pytest.approx(2 * math.pi * math.sqrt(L / G), rel=5e-5) == P
    # its amplitude: the speed step dv = 0.2 m/s (ramps of 1/3 s at 0.6 m/s^2, short
    # against the period) gives theta0 ~ dv w / g; the two ramps 1 s apart partly
    # cancel: exact linear value |1 - e^{i w 1 s}| * (sinc of the ramp) ~ 0.40 * dv w/g
    w = math.sqrt(G / L)
    ramp = 0.2 / 0.6
    sinc = math.sin(w * ramp / 2) / (w * ramp / 2)
    theta0 = 0.2 * w / G * abs(1 - np.exp(1j * w * 1.0)) * sinc
    assert np.abs(r["sway_angle"][late]).max() == pytest.approx(theta0, rel=1e-3)


def test_pendulum_frequency():
    assert pendulum_frequency(60.0, G) == pytest.approx(math.sqrt(G / 60.0), rel=1e-15)
    # Rayleigh: (M + m/2) / (M + m/3); a rope as heavy as the hook: 1.5/1.333 -> 1.125
    assert pendulum_frequency(60.0, G, 100.0, 100.0) == pytest.approx(
        math.sqrt(G / 60.0 * 1.125), rel=1e-15
    )
    with pytest.raises(ValueError):
        pendulum_frequency(0.0)


@pytest.fixture(scope="module")
def both():
    """Open loop on the rigid pendulum and on the flexible rope (rigid track, coarse),
    constant rope length 60 m."""
    out = {}
    for model in ("rigid", "flexible"):
        loop = ClosedLoop.from_scenario("paper-straight", 0.1, model, CONSTANT_L)
        out[model] = (loop, loop.run(OpenLoop()))
    return out


def test_flexible_rope_hangs_lower_by_its_static_stretch(both):
    """At the static start the flexible payload is lower than the rigid one by the
    rope's elastic stretch: int_0^L T(p)/EA dp = (M g L + rhoA g L^2/2) / EA (linear
    strain measure, exact for the cubic elements: the strain varies linearly along
    the rope); Newton tolerance 1e-8 -> far below 1e-6 m."""
    loop = both["flexible"][0]
    sec = loop.plant.setup.parts.section
    M, L = loop.info.hook_mass, 60.0
    stretch = (M * G * L + sec.rhoA * G * L**2 / 2) / sec.EA
    dz = both["rigid"][1]["payload_z"][0] - both["flexible"][1]["payload_z"][0]
    assert dz == pytest.approx(stretch, abs=1e-6)
    # and the tension at the trolley is the weight of hook + rope
    assert both["flexible"][1]["tension"][0] == pytest.approx((M + sec.rhoA * L) * G, rel=1e-9)
    assert both["rigid"][1]["tension"][0] == pytest.approx(M * G, rel=1e-12)


def test_flexible_sway_period_versus_rigid(both):
    """The flexible rope's sway period is the rigid pendulum's corrected for its mass
    (Rayleigh, inextensible: factor sqrt((M + m/3)/(M + m/2)) = 0.9961 on the period)
    and its stretch (length L + stretch: sqrt(1 + 0.119/60) = 1.0010). Rayleigh's
    linear mode shape is an upper bound on the frequency, exact to O((m/M)^2): with
    m/M = 0.048, ~2e-4 relative; the 10-element rope resolves the first sway mode far
    better than that. Both swing at 3.6 deg: the amplitude correction (1 + theta0^2/16)
    = 1 + 2.4e-4 on both periods (next term ~1e-7). Tolerance 5e-4 on the period
    (flexible), 2e-5 on the rigid one (zero-crossing interpolation)."""
    rl, rf = both["rigid"][1], both["flexible"][1]
    loop = both["flexible"][0]
    sec = loop.plant.setup.parts.section
    M, L = loop.info.hook_mass, 60.0
    m = sec.rhoA * L
    stretch = (M * G * L + sec.rhoA * G * L**2 / 2) / sec.EA
    late = rl["t"] > 25.0
    Pr, _ = mean_period(rl["t"][late], rl["sway_angle"][late])
    Pf, _ = mean_period(rf["t"][late], rf["sway_angle"][late])
    amp_r = np.abs(rl["sway_angle"][late]).max()
    amp_f = np.abs(rf["sway_angle"][late]).max()
    assert Pr == pytest.approx(2 * math.pi * math.sqrt(L / G) * (1 + amp_r**2 / 16), rel=2e-5)
    expected = 2 * math.pi / pendulum_frequency(L + stretch, G, M, m) * (1 + amp_f**2 / 16)
    assert Pf == pytest.approx(expected, rel=5e-4)
    # the difference is reported run for run
    d = compare_summaries(rl.summary, rf.summary)
    assert set(d) >= {"tracking_rmse", "residual_sway_deg", "peak_sway_deg"}
