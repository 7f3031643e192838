"""Every baseline reduces the residual sway of the open loop on the built-in cases."""

import math

import pytest

from cranedyn.control import ClosedLoop
from cranedyn.control.compare import BASELINES

from ._cases import RIGID_TRACK

# Required reduction of the residual sway against the open loop. The shapers, the
# one-period moving average and the sway feedback null (or damp) the sway mode: their
# floor on the rigid pendulum is set by the rope-length change during the move (the
# shapers are exact only at constant frequency) -- measured 0.4 % .. 8 % of the open
# loop; 10 % is required. The first-order low-pass with tau = 1/omega only attenuates
# the mode by |1/(1 + i omega tau)| = 1/sqrt(2) (0.707, measured 0.71): below 0.8.
REDUCTION = {"zv": 0.1, "zvd": 0.1, "smoother": 0.1, "lowpass": 0.8, "pd": 0.1, "lqr": 0.1}


def _residuals(scenario, model, overrides):
    loop = ClosedLoop.from_scenario(scenario, 0.1, model, overrides)
    loop.set_t_end(loop.settle_t_end())
    return {name: loop.run(f()).summary for name, f in BASELINES.items()}


def _check(s):
    ol = s["open-loop"]["residual_sway_deg"]
    assert ol > 2.0  # the open loop leaves a real sway (2-3.5 deg)
    for name, limit in REDUCTION.items():
        r = s[name]["residual_sway_deg"]
        assert math.isfinite(r), name
        assert r < limit * ol, (name, r, ol)


@pytest.mark.parametrize(
    "scenario",
    [
        "paper-straight",
        # the curve adds the second path shape at 30 s: `make test-all`
        pytest.param("paper-curve", marks=pytest.mark.slow),
    ],
)
def test_baselines_reduce_residual_sway_rigid_pendulum(scenario):
    _check(_residuals(scenario, "rigid", RIGID_TRACK))


# slow (20-45 s): the default suite must stay under 5 min on 2 cores; `make test-all` runs it
@pytest.mark.slow
def test_baselines_reduce_residual_sway_flexible_rope():
    """The same on the flexible rope (rigid track, Ls = 6 m): ~15 s."""
    _check(_residuals("paper-straight", "flexible", RIGID_TRACK))


def test_lowpass_attenuation_is_the_first_order_one():
    """At constant rope length the low-pass (tau = 1/omega) leaves 1/sqrt(2) of the
    open loop's residual, up to the nonlinear floor (~1e-3 deg) and the Rayleigh
    mistuning of tau (0.4 %, changing |H| by 0.2 %): 1 % tolerance."""
    from ._cases import CONSTANT_L

    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", CONSTANT_L)
    ol = loop.run(BASELINES["open-loop"]()).summary["residual_sway_deg"]
    lp = loop.run(BASELINES["lowpass"]()).summary["residual_sway_deg"]
    assert lp / ol == pytest.approx(1 / math.sqrt(2), rel=1e-2)
