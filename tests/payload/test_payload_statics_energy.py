"""Statics of the slings (tension = the share of the weight that the geometry gives) and
the energy of a free swing without damping."""

import numpy as np

from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import simulate
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling

from . import rig

M_HOOK = 1000.0  # [kg]


def test_four_symmetric_slings_share_the_weight_by_their_angle():
    m = 2000.0
    body = RigidBody.box(m, (4.0, 1.0, 1.0))
    L, EA = 3.0, 5e7
    slings = tuple(Sling((sx * 2.0, sy * 0.5, 0.5), L, EA) for sx in (-1, 1) for sy in (-1, 1))
    sys = rig.system(5.0, M_HOOK, PayloadSpec(body, slings))
    st = sys.static_start()
    x = st.q
    N = sys.sling_tensions(x)
    hook = sys.hook_position(x)
    com, _ = sys.payload_pose(x)
    # each sling's direction at equilibrium: by symmetry each carries W / (4 cos a)
    d = sys.sling_vectors(x)  # hook point -> attachment, as deformed
    cos_a = -d[:, 2] / np.linalg.norm(d, axis=1)
    # exact up to the Newton tolerance: 1e-6 m x (EA / L) / T ~ 1e-6 relative (bound 1e-6)
    np.testing.assert_allclose(N, m * rig.G / (4 * cos_a), rtol=1e-6)
    # the same from the unstretched geometry: the stretch N/EA ~ 1.4e-4 changes cos a
    # by (1 - cos^2 a)/cos^2 a * N/EA ~ 1.3e-4 (bound 3e-4)
    cos0 = np.sqrt(L**2 - 2.0**2 - 0.5**2) / L
    np.testing.assert_allclose(N, m * rig.G / (4 * cos0), rtol=3e-4)
    # the trolley carries everything that hangs: hook, payload and the rope's weight
    W = (M_HOOK + m + rig.ROPE.rhoA * 5.0) * rig.G
    np.testing.assert_allclose(st.lam, [0.0, 0.0, -W], atol=1e-6 * W)
    np.testing.assert_allclose(com[:2], hook[:2], atol=1e-9)  # centre below the hook
    np.testing.assert_allclose(sys.payload_angles(x), 0.0, atol=1e-9)


def test_three_unequal_slings_share_the_weight_by_force_balance():
    # three slings of unequal length to an off-centre triangle: the body tilts until its
    # centre of mass is under the hook, and the tensions are the unique solution of the
    # hook-free body's balance sum T_k u_k = m g e_z (concurrent forces through the hook)
    m = 1500.0
    body = RigidBody.box(m, (3.0, 2.0, 0.6))
    pts = [(1.4, 0.9, 0.3), (-1.4, 0.6, 0.3), (0.2, -0.9, 0.3)]
    slings = tuple(Sling(p, Lk, 4e7) for p, Lk in zip(pts, (2.5, 2.8, 2.2), strict=True))
    sys = rig.system(5.0, M_HOOK, PayloadSpec(body, slings))
    x = sys.static_start().q
    N = sys.sling_tensions(x)
    hook = sys.hook_position(x)
    com, _ = sys.payload_pose(x)
    U = -sys.sling_vectors(x)  # attachment -> hook point
    U /= np.linalg.norm(U, axis=1)[:, None]
    T = np.linalg.solve(U.T, [0.0, 0.0, m * rig.G])
    assert np.all(T > 0)
    # the force balance holds to the Newton tolerance: 1e-6 m x EA/L / T ~ 4e-6; 1e-5
    np.testing.assert_allclose(N, T, rtol=1e-5)
    np.testing.assert_allclose(com[:2], hook[:2], atol=1e-6)
    assert np.max(np.abs(sys.payload_angles(x)[1:])) > 0.05  # it did tilt


def test_free_swing_conserves_energy_up_to_the_schemes_dissipation():
    # hook + payload swinging in both pendulum modes at once (a rigid velocity field from
    # equilibrium), no damping anywhere: the total energy (crane + bodies + slings) may
    # only fall, by at most what generalized-alpha takes from the modes: an oscillator at
    # w keeps |lambda(w h)|^2 of its energy per step (``rig.amplification``), so over N
    # steps the loss is <= E_swing (1 - |lambda(w_max h)|^(2N)), w_max the faster mode's
    # rate; a gain is bounded by the Newton tolerance (tol_q = 1e-6 m against forces
    # ~ 3e4 N: ~0.03 J in a state's energy).
    body = RigidBody.box(2000.0, (0.6, 0.6, 0.6))
    slings = tuple(Sling((sx * 0.3, sy * 0.3, 0.3), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    sys = rig.system(5.0, M_HOOK, PayloadSpec(body, slings))
    st = sys.static_start()
    E_rest = sys.energies(0.0, st.q, st.v)["total"]
    s0 = rig.swing_state(sys, st, np.array([0.0, -0.02, 0.01]), [np.array([0.03, 0.04, 0.0])])
    e0 = sys.energies(0.0, s0.q, s0.v)
    E0 = e0["total"]
    h, t_end = 0.05, 6.0
    scheme = generalized_alpha(0.8)
    outs, _, _ = simulate(sys, s0, t_end, h, scheme, output_every=10)
    E = np.array([sys.energies(s.t, s.q, s.v)["total"] for s in outs])
    E_swing = E0 - E_rest
    w_max = 4.6  # [rad/s]: the faster mode of this set-up (test_double_pendulum's closed form)
    N = round(t_end / h)
    loss_bound = E_swing * (1 - abs(rig.amplification(scheme, w_max * h)[0]) ** (2 * N))
    assert np.all(E - E0 < 0.03)  # measured: it never rises (loss 4.9e-3 J, bound 7.1e-3 J)
    assert E0 - E[-1] <= loss_bound
