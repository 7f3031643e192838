"""The paper-straight run's sway against the rigid pendulum of the same motion.

The payload's departure from the ideal path along x is, to first order, the swing of
a pendulum of length L(t) hanging from the trolley x_T(t):

    L theta'' + 2 L' theta' + g sin(theta) = -x_T'' cos(theta),   x = x_T + L sin(theta),

solved with SciPy's DOP853 to 1e-10 (verify.references.variable_length_pendulum,
independent of cranedyn's elements). The flexible
crane differs by the rope's elastic stretch (0.12 m on 60 m), the rope's own mass (2 %
of the hook's: the effective pendulum is ~0.7 % shorter, its period ~0.35 % shorter)
and the jib's deflection under the moving hook (slowly varying, 0.35 m at most). The
amplitude is then the same to well under 1 % (bound on the x RMS: 3 %; measured 0.8 %
over 20 s), while the period difference drifts the phase: over 20 s (1.3 periods) by
2 pi (20/15.5) 0.0035 = 0.028 rad, i.e. ~0.07 m on the 2.4 m swing (measured 0.074 m).
The pointwise bound, 0.12 m, allows a period difference of 0.6 %.
"""

import numpy as np
import pytest

from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build
from cranedyn.verify.references import variable_length_pendulum

G = 9.81


def rigid_pendulum_x(trolley, rope, t):
    """Payload x [m] of the rigid pendulum hanging from the trolley, from rest at t = 0."""
    sol = variable_length_pendulum(
        t,
        lambda s: rope(s)[0],
        lambda s: rope(s)[1],
        lambda s: rope(s)[2],
        lambda s: trolley(s)[2],
        0.0,
        0.0,
        g=G,
        rtol=1e-10,
        atol=1e-12,
    )
    return np.array([trolley(s)[0] for s in t]) + sol.x_rel


def test_swing_matches_the_rigid_pendulum(tmp_path):
    import xarray as xr

    scenario = builtin_scenario("paper-straight")
    setup = build(scenario)
    out = run_scenario(scenario, tmp_path, t_stop=20.0)
    assert out.status == "completed"
    with xr.open_dataset(tmp_path / "results.nc") as ds:
        t = ds["time"].values
        ex_flex = ds["payload_x"].values - ds["ideal_x"].values
        ex_rigid = (
            rigid_pendulum_x(setup.parts.trolley_law, setup.parts.rope_length, t)
            - ds["ideal_x"].values
        )
    rms_flex, rms_rigid = np.sqrt(np.mean(ex_flex**2)), np.sqrt(np.mean(ex_rigid**2))
    assert rms_rigid > 0.5  # the unshaped start does excite a metre-scale swing
    assert rms_flex == pytest.approx(rms_rigid, rel=0.03)
    assert np.abs(ex_flex - ex_rigid).max() < 0.12
