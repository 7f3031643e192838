"""A long payload turning: the bifilar yaw oscillation under a lifting beam against its
closed form, and free turns of several revolutions (no rotation parameters to wrap).

Bifilar yaw. A rigid hook block (a lifting beam: hook points at x = +-d) carries a long
payload on two vertical slings of length L to attachment points at x = +-d. The rope has
no torsion stiffness and the block hangs from it on a swivel, so the block's yaw psi_h
and the payload's psi_p are held only by the slings. Each sling carries T = m_p g / 2
(symmetry); a relative turn phi = psi_p - psi_h deflects it sideways by d phi over L, a
restoring moment 2 T d (d phi / L) on each body:

    J_h psi_h'' = kappa phi,   J_p psi_p'' = -kappa phi,   kappa = m_p g d^2 / L
    => phi'' + kappa (1/J_p + 1/J_h) phi = 0,   w^2 = m_p g d^2 / L (1/J_p + 1/J_h)

(J_h -> infinity: the classic bifilar suspension w^2 = m g d^2 / (J L)). By the crane's
two mirror symmetries the yaw decouples from the swings and the bounce in the
linearisation. Started with zero total angular momentum (J_h psi_h' + J_p psi_p' = 0),
the relative mode alone is excited; its frequency is fitted to phi(t).
"""

import numpy as np
import pytest

from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import simulate
from cranedyn.system.payload import HookBlock, PayloadSpec, RigidBody, Sling

from . import rig

M_H, M_P = 1500.0, 3000.0  # lifting beam, payload [kg]
D = 1.5  # half-span of the sling points [m]
L_SLING = 2.0  # [m]
# Tolerance on w, relative: the slings' stretch is in L (measured at equilibrium); the
# bars' compliance (rigidity frequency 100 Hz against 0.7 Hz) shifts w by ~(0.7/100)^2 = 5e-5;
# amplitude (phi ~ 1e-2 rad): the bifilar's nonlinearity ~phi^2/8 ~ 1e-5; the time step's
# own shift is removed by ``rig.numerical_frequency``. 2e-4.
RTOL = 2e-4


def test_bifilar_yaw_frequency_matches_closed_form():
    hook = HookBlock(
        RigidBody.box(M_H, (2 * D + 1.0, 0.3, 0.3)),
        rope_point=(0.0, 0.0, 0.15),
        hook_points=((-D, 0.0, -0.15), (D, 0.0, -0.15)),
    )
    body = RigidBody.box(M_P, (6.0, 0.4, 0.4))
    slings = (Sling((-D, 0.0, 0.2), L_SLING, 5e7, 0), Sling((D, 0.0, 0.2), L_SLING, 5e7, 1))
    sys = rig.system(5.0, 0.0, PayloadSpec(body, slings, hook=hook))
    st = sys.static_start()
    x = st.q
    np.testing.assert_allclose(sys.sling_tensions(x), M_P * rig.G / 2, rtol=1e-9)
    hb = sys.points(x, 0).mean(axis=0) + np.array([D, 0.0, -0.15])  # upper end, beam upright
    att = sys.payload_pose(x)[0] + np.array([D, 0.0, 0.2])
    L = float(np.linalg.norm(hb - att))  # the stretched sling
    Jh, Jp = hook.body.inertia_matrix[2, 2], body.inertia_matrix[2, 2]
    w = np.sqrt(M_P * rig.G * D**2 / L * (1 / Jp + 1 / Jh))
    rate = 1e-2 * w  # relative yaw amplitude 1e-2 rad
    wz_p, wz_h = rate * Jh / (Jh + Jp), -rate * Jp / (Jh + Jp)
    s0 = rig.swing_state(sys, st, np.zeros(3), [np.array([0, 0, wz_h]), np.array([0, 0, wz_p])])
    h = 0.02
    scheme = generalized_alpha(0.8)
    outs, _, _ = simulate(sys, s0, 1.1 * 2 * np.pi / w, h, scheme)
    t = np.array([s.t for s in outs])
    phi = np.array(
        [sys.payload_angles(s.q)[0] - sys.pose(s.q, 0)[1].as_euler("ZYX")[0] for s in outs]
    )
    w_fit = rig.fit_frequency(t, phi, 0.9 * w)
    assert w_fit == pytest.approx(rig.numerical_frequency(scheme, w, h)[0], rel=RTOL)


@pytest.mark.slow  # two runs, ~200 steps on the sparse path: ~15 s on one core
def test_payload_turns_freely_through_revolutions():
    # a payload on one hook point spinning about its vertical principal axis (which
    # passes through the hook: no gravity moment, no sling stretch from the turn, and
    # its angular momentum about the axis is conserved): the yaw, unwrapped, grows at
    # the spin rate W through two revolutions, with nothing to re-chart. The discrete
    # rate is W (1 + c (W h)^2) at second order (measured c ~ -0.35: the points move on
    # chords held by the bars), so the rates of runs at h and h/2 are Richardson-
    # extrapolated; what remains is O(W h)^4 ~ 1e-4 relative and the bars' centrifugal
    # stretch (W / 2 pi f_r)^2 = 1e-5: the extrapolated rate must be W within 1e-4.
    body = RigidBody.box(2000.0, (4.0, 1.0, 1.0))
    slings = tuple(Sling((sx * 2.0, sy * 0.5, 0.5), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    sys = rig.system(5.0, 1000.0, PayloadSpec(body, slings))
    st = sys.static_start()
    W = 2.0  # [rad/s]
    s0 = rig.swing_state(sys, st, np.zeros(3), [np.array([0.0, 0.0, W])])
    scheme = generalized_alpha(0.8)
    rates = []
    for h, t_end in ((0.05, 2 * 2 * np.pi / W + 0.3), (0.025, 1.5)):
        outs, _, _ = simulate(sys, s0, t_end, h, scheme, output_every=2)
        t = np.array([s.t for s in outs])
        yaw = np.unwrap([sys.payload_angles(s.q)[0] for s in outs])
        rates.append(np.polyfit(t, yaw, 1)[0])
        # rigid throughout: the points stay at the body's offsets (Kabsch residual);
        # the bars' stretch under the centripetal load is ~ W^2 r / (2 pi f_r)^2 ~ 1e-5 m
        for s in outs:
            c, R = sys.payload_pose(s.q)
            assert np.max(np.abs(sys.points(s.q, 0) - c - R.apply(np.array(body.offsets)))) < 1e-4
    assert yaw[-1] < W * t[-1] * 1.01  # (the last run)
    r_h, r_h2 = rates
    assert abs(r_h / W - 1) > 1e-3  # the step's own error is visible at h ...
    assert (r_h - W) / (r_h2 - W) == pytest.approx(4.0, rel=0.1)  # ... and second order
    assert (4 * r_h2 - r_h) / 3 == pytest.approx(W, rel=1e-4)
