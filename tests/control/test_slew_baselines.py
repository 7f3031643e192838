"""Baselines on the slewing axis (rigid slewing pendulum, the built-in slew-90).

The reference for the residual sway is the linear pendulum in the inertial frame
(small sway: the payload's horizontal offset e from the trolley point P obeys
e'' + w0^2 e = -P''(t), isotropic, no Coriolis in that frame), driven from rest by the
trolley point's actual acceleration P'' = x_T (theta'' e_t - theta'^2 e_r) along the
slew drive's law: after the motion stops at theta_f, the tangential sway oscillates
at w0 with amplitude |-sin(theta_f) C_x + cos(theta_f) C_y| / (w0 L) (C the Fourier
integral of P'' at w0) -- the closed form a ZV shaper nulls for the theta'' part.
"""

import math

import numpy as np
import pytest

from cranedyn.control import ClosedLoop, InputShaper, LQRSwayDamping, OpenLoop, PDSwayDamping

G = 9.81
RIGID = {"structure.model": "rigid", "rope.element_length": 5.0, "solver.dt": 0.05}


@pytest.fixture(scope="module")
def slew_runs():
    loop = ClosedLoop.from_scenario("slew-90", 0.1, "rigid", RIGID)
    loop.set_t_end(loop.settle_t_end())
    out = {}
    for name, ctrl in (
        ("open-loop", OpenLoop()),
        ("zv", InputShaper("ZV")),
        ("zvd", InputShaper("ZVD")),
        ("lqr", LQRSwayDamping()),
        ("pd", PDSwayDamping()),
    ):
        res = loop.run(ctrl)
        slew = loop.plant.slew
        out[name] = (res, slew, loop.plant.trolley(0.0)[0], loop.plant.hoist(0.0)[0])
    return out


def _linear_tangential_residual(slew, x_T, L, t_end, g=G):
    """The module docstring's closed form (quadrature on 40 000 points of the drive's
    exact law: error << 1e-6 of the amplitude)."""
    t = np.linspace(0.0, t_end, 40001)
    th, w, a = (np.array(v) for v in slew.sample(t))
    e_r = np.stack([np.cos(th), np.sin(th)])
    e_t = np.stack([-np.sin(th), np.cos(th)])
    Pdd = x_T * (a * e_t - w * w * e_r)
    w0 = math.sqrt(g / L)
    C = np.trapezoid(-Pdd * np.exp(-1j * w0 * t), t, axis=1)
    thf = th[-1]
    return abs(-math.sin(thf) * C[0] + math.cos(thf) * C[1]) / (w0 * L)


def test_open_loop_residual_is_the_linear_pendulums(slew_runs):
    """The unshaped slew's residual tangential sway against the closed form: within 3 %
    (small-angle error at ~2 deg: 1e-3; the residual window's 0.1 s sampling of the
    peak: 1 - cos(w0 T/2) ~ 2e-4; the radial-tangential coupling of the finite angles)."""
    res, slew, x_T, L = slew_runs["open-loop"]
    ref = math.degrees(_linear_tangential_residual(slew, x_T, L, res.info.motion_end))
    got = res.summary["residual_sway_tangential_deg"]
    assert ref > 0.5  # a slew that leaves a visible sway
    assert got == pytest.approx(ref, rel=0.03)


@pytest.mark.parametrize(("name", "bound"), [("zv", 0.3), ("zvd", 0.2)])
def test_shaped_slew_leaves_little_tangential_sway(slew_runs, name, bound):
    """The shaped slew (impulses at sqrt(g/L), the rope length measured) against the
    unshaped one, and against the closed form for its own drive law (2 %: measured
    0.05 %). Not zero: while the jib turns at W the sway pair is at sqrt(g/L) +- W
    (the Coriolis split, test_rigid_slew), 17 % off the shaper's frequency at 0.8 rpm
    with a 40 m rope, and the centripetal part x_T theta'^2 is not shaped; a ZV's
    residual for a frequency error d is ~ |cos(pi/2 (1 + d))| ~ 0.26, a ZVD's ~ its
    square: the bounds 0.3 and 0.2 of the unshaped residual (measured 0.23, 0.17)."""
    res, slew, x_T, L = slew_runs[name]
    base = slew_runs["open-loop"][0].summary["residual_sway_tangential_deg"]
    got = res.summary["residual_sway_tangential_deg"]
    assert got < bound * base
    ref = math.degrees(_linear_tangential_residual(slew, x_T, L, res.summary["t_residual_slew"]))
    assert got == pytest.approx(ref, rel=0.02)
    assert res.summary["slew_angle_final_deg"] == pytest.approx(90.0, abs=0.05)


@pytest.mark.parametrize("name", ["lqr", "pd"])
def test_feedback_damps_both_sway_components(slew_runs, name):
    """PD/LQR on both components: the slew still reaches 90 deg (0.5 deg), both
    residual sways well below the open loop's (a third)."""
    res = slew_runs[name][0]
    base = slew_runs["open-loop"][0].summary
    s = res.summary
    assert s["slew_angle_final_deg"] == pytest.approx(90.0, abs=0.5)
    assert s["residual_sway_tangential_deg"] < base["residual_sway_tangential_deg"] / 3
    assert s["residual_sway_radial_deg"] < base["residual_sway_radial_deg"] / 3


def test_flexible_plant_slews_like_the_rigid_pendulum():
    """The flexible rope on a rigid track (CraneParts.slew_law = the loop's slew drive)
    against the rigid slewing pendulum, the same open-loop slew-90 to 14 s: the same
    slew angle (the same drive law, exactly), the tangential and radial sway within
    0.05 deg (rope mass: the rigid plant's rope is massless; 5 elements on 40 m;
    measured 0.025 deg over the whole slew)."""
    runs = {}
    for model in ("rigid", "flexible"):
        loop = ClosedLoop.from_scenario("slew-90", 0.2, model, RIGID, t_end=14.0)
        runs[model] = loop.run(OpenLoop())
    a, b = runs["rigid"], runs["flexible"]
    assert np.array_equal(a["slew_angle"], b["slew_angle"])
    assert a["slew_angle"][-1] > math.radians(15)
    for k in ("sway_tangential", "sway_angle"):
        assert np.degrees(np.abs(a[k] - b[k]).max()) < 0.05, k
    assert np.degrees(np.abs(b["sway_tangential"]).max()) > 1.0
