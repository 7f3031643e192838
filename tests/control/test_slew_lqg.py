"""The slew-axis LQG on the pendulum + mast twist model (control/slew_lqg.py).

Checks: the model's open-loop modes against their closed forms; the rigid-design gains
(what PD/LQR apply) unstable on it, as measured on the flexible T8063; the LQG's closed
loop (plant + filter + regulator) stable over the rope lengths and trolley radii that
slew-90 and pick-and-place reach, at both compare periods, also with the twist
frequency and the payload coupling mistuned; and the controller class running exactly
the designed loop (its commands on the discrete linear plant against the closed-loop
matrix's powers).
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.linalg import expm

from cranedyn.constants import G
from cranedyn.control.controllers import OpenLoop, lqr_gain
from cranedyn.control.loop import ClosedLoop
from cranedyn.control.slew_lqg import (
    T8063_TWIST_DAMPING,
    T8063_TWIST_OMEGA,
    SlewLQG,
    closed_loop_matrix,
    slew_lqg_design,
    twist_pendulum_model,
)

HOOK = 3102.9561671763504 + 5000.0  # [kg] slew-90's hook + payload


def _disc(A, B, T):
    n = A.shape[0]
    E = expm(np.block([[A, B], [np.zeros((1, n + 1))]]) * T)
    return E[:n, :n], E[:n, n:]


def _max_re(M, T):
    """Largest continuous-time real part [1/s] of a discrete closed loop's eigenvalues."""
    return float(np.max(np.log(np.abs(np.linalg.eigvals(M)))) / T)


def test_model_modes_closed_form():
    """Without the payload's torque on the jib the model's modes are the twist mode
    -zeta w1 +- i w1 sqrt(1 - zeta^2), the pendulum +- i sqrt(g/L) and the ring's double
    integrator (1e-9: an eigenvalue solve of a 6x6 matrix)."""
    L, xT = 40.0, 40.0
    A, _, _ = twist_pendulum_model(L, xT, G, hook_mass=0.0)
    w1, z = T8063_TWIST_OMEGA, T8063_TWIST_DAMPING
    want = [0, 0, complex(-z * w1, w1 * math.sqrt(1 - z * z)),
            complex(-z * w1, -w1 * math.sqrt(1 - z * z)),
            1j * math.sqrt(G / L), -1j * math.sqrt(G / L)]  # fmt: skip
    got = np.linalg.eigvals(A)
    for w in want:
        assert np.min(np.abs(got - w)) < 1e-7, (w, got)


def test_rigid_design_gains_destabilise_the_twist_mode():
    """The finding this controller answers: the rigid pendulum's LQR gains (LQRSwayDamping,
    q = (1, 1, 1000, 1000), r = 4) on the slew axis, u = x_T theta'' = -K [x_T theta,
    x_T theta', b, b'], are stable without the twist and unstable with it (docs/control.md:
    +0.15 1/s at L = x_T = 40 m)."""
    L = xT = 40.0
    K = lqr_gain(L, G, (1.0, 1.0, 1000.0, 1000.0), 4.0)
    A, B, _ = twist_pendulum_model(L, xT, G, hook_mass=0.0)
    F = np.zeros((1, 6))  # theta'' = -(K . [xT th, xT th', b, b']) / xT
    F[0, [0, 1, 4, 5]] = [K[0], K[1], K[2] / xT, K[3] / xT]
    assert np.max(np.linalg.eigvals(A - B @ F).real) > 0.1
    # the same gains without the twist mode (the rigid structure): stable
    keep = [0, 1, 4, 5]
    A0, B0 = A[np.ix_(keep, keep)].copy(), B[keep]
    A0[3, :] = [0, 0, -G / L, 0]
    B0[3, 0] = -xT / L
    assert np.max(np.linalg.eigvals(A0 - B0 @ F[:, keep]).real) < -0.1


def _ranges(name):
    """(rope lengths, trolley radii) [m] the scenario's laws pass through."""
    info = ClosedLoop.from_scenario(name, 0.1, "rigid").info
    ts = np.linspace(0.0, info.motion_end if math.isfinite(info.motion_end) else 60, 200)
    L = [info.hoist_ref(t)[0] for t in ts]
    x = [info.trolley_ref(t)[0] for t in ts]
    return (min(L), max(L)), (min(x), max(x))


@pytest.mark.parametrize("scenario", ["slew-90", "pick-and-place"])
def test_lqg_closed_loop_stable_over_the_scenarios_range(scenario):
    """All 12 closed-loop eigenvalues (plant + Kalman filter + regulator) in the left
    half-plane (Re < -0.05 1/s, a margin, not just < 0) on a grid over the rope lengths
    and trolley radii of the scenario, control periods 0.1 and 0.2 s; and still stable
    (Re < 0) with the twist frequency 15 % off and the payload's coupling halved or
    doubled (the model's uncertain parts: the mode's frequency with the payload on
    it, the inertia share)."""
    (L0, L1), (x0, x1) = _ranges(scenario)
    for T in (0.1, 0.2):
        for L in np.linspace(L0, L1, 4):
            for xT in np.linspace(x0, x1, 3):
                d = slew_lqg_design(L, xT, T, G, HOOK)
                assert _max_re(closed_loop_matrix(d), T) < -0.05, (L, xT, T)
                for f, mf in ((0.85, 1.0), (1.15, 1.0), (1.0, 0.5), (1.0, 2.0)):
                    A, B, _ = twist_pendulum_model(L, xT, G, HOOK * mf, w1=T8063_TWIST_OMEGA * f)
                    Ad, Bd = _disc(A, B, T)
                    assert _max_re(closed_loop_matrix(d, Ad, Bd), T) < 0.0, (L, xT, T, f, mf)


def test_controller_runs_the_designed_loop():
    """SlewLQG's slew commands on the discrete linear plant (no limits, reference at
    rest) equal the closed-loop matrix's evolution: the same state to 1e-12 after 300
    periods (the class and closed_loop_matrix implement the same filter and regulator)."""
    T, L, xT = 0.1, 40.0, 40.0
    c = SlewLQG()
    info = SimpleNamespace(period=T, g=G, hook_mass=HOOK, slew_ref=None, theta0=0.0,
                           slew_limits=None)  # fmt: skip
    c.info = info  # type: ignore[assignment]
    c._s, c._a, c._last_t = None, 0.0, None
    c.feedback_after = -math.inf  # feedback from the start (no slewing law to wait for)
    d = c.design(L, xT)
    s = np.array([0.01, 0.0, 0.002, 0.0, 0.03, -0.01])  # ring, twist, sway off rest
    z = np.concatenate([s, [s[0], s[1], 0.0, 0.0, s[4], s[5]]])  # the class's start
    Mcl = closed_loop_matrix(d)
    for _ in range(300):
        m = {"slew_angle": s[0], "slew_rate": s[1], "sway_tangential": s[4],
             "sway_tangential_rate": s[5], "rope_length": L, "trolley_position": xT}  # fmt: skip
        a = c._slew_accel(0.0, m)
        if _ == 0:  # the first update: the class starts from the measured state
            z[6:] = c._s
        else:
            np.testing.assert_allclose(c._s, z[6:], atol=1e-12)
        s = d.Ad @ s + d.Bd[:, 0] * a
        z = Mcl @ z
        np.testing.assert_allclose(s, z[:6], atol=1e-12)
    assert np.max(np.abs(s)) < 1e-3  # and it settled


@pytest.mark.slow  # two 110 s runs of the flexible T8063 (Ls = 8 m): ~1-2 min
def test_lqg_damps_slew_90_on_the_flexible_t8063():
    """slew-90 on the flexible T8063 (coarse rope, Ls = 8 m), 110 s (the LQG moves the
    ring until ~80 s): the open loop leaves 5.0 deg of tangential residual sway (the
    twist mode), the LQG below 0.1 deg (measured 0.0003 deg; PD/LQR: 15-18 deg,
    growing), the radial not worse, the slew ending at 90 deg (0.05 deg: the filter's
    sway damping settles the ring to its reference)."""
    loop = ClosedLoop.from_scenario("slew-90", 0.1, "flexible", {"rope.element_length": 8.0})
    loop.set_t_end(110.0)
    ol = loop.run(OpenLoop()).summary
    lqg = loop.run(SlewLQG()).summary
    assert ol["residual_sway_tangential_deg"] > 3.0
    assert lqg["residual_sway_tangential_deg"] < 0.1
    assert lqg["residual_sway_radial_deg"] <= ol["residual_sway_radial_deg"]
    assert lqg["slew_angle_final_deg"] == pytest.approx(90.0, abs=0.05)
