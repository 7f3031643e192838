"""Dynamic verification of cable models: rope pendulum, energy, dissipation, sliding material."""

import numpy as np
import pytest
import scipy.linalg as sla

from cranedyn.cable import Cable, CableSection
from cranedyn.integrate import generalized_alpha, newmark
from cranedyn.verify.references import hanging_string_frequencies

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)  # Table 2 of the paper
M_HOOK = 30440.0 / 9.81  # [kg]
L_ROPE = 60.0  # [m]


def rope_pendulum(n_elements=10):
    cab = Cable.straight((0, 0, 0), (0, 0, -L_ROPE), n_elements, ROPE)
    cab.fix(0).add_point_mass(-1, M_HOOK).set_gravity((0, 0, -9.81))  # pinned top
    model = cab.build()
    return model, model.static_equilibrium()


def rotate_about_y(model, q, angle, stretch=1.0):
    """The static configuration swung rigidly by angle [rad] about the pivot (origin)."""
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    Q = q.reshape(-1, 6).copy()
    Q[:, :3] = stretch * Q[:, :3] @ R.T
    Q[:, 3:] = stretch * Q[:, 3:] @ R.T
    return Q.ravel()


def upward_crossings(t, x):
    i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def test_rope_pendulum_period():
    model, q = rope_pendulum()
    res = model.simulate(
        model.state(rotate_about_y(model, q, 0.02)),
        t_end=35.0,
        dt=0.02,
        scheme=generalized_alpha(0.9),
    )
    tc = upward_crossings(res.t, res.positions[:, -1, 0])
    period = np.mean(np.diff(tc))
    # reference: heavy extensible string with tip mass (Bessel / shooting), small
    # amplitude; the finite amplitude adds theta0^2/16 = 2.5e-5 relative
    omega = hanging_string_frequencies(L_ROPE, ROPE.rhoA, M_HOOK, g=9.81, EA=ROPE.EA, n=1)[0]
    ref = 2 * np.pi / omega
    assert period == pytest.approx(ref, rel=5e-3)  # the bound
    # what the discretisation actually achieves (10 elements, h = 0.02 s): period
    # error of generalized-alpha ~ (omega h)^2 / 12 ~ 5e-6, spatial error ~ 1e-5
    assert period == pytest.approx(ref, rel=2e-4)


def test_trapezoidal_newmark_conserves_energy_of_free_swing():
    model, q = rope_pendulum()
    res = model.simulate(
        model.state(rotate_about_y(model, q, 0.1)), t_end=20.0, dt=0.02, scheme=newmark(0.25, 0.5)
    )
    E = res.energies()
    total = E["kinetic"] + E["gravity"] + E["strain"]
    swing = E["kinetic"].max()
    # the trapezoidal rule conserves the energy of linear systems exactly; here the
    # geometric nonlinearity leaves an O(h^2) oscillating error, bounded (no drift)
    # at 1e-5 of the swing energy over more than a period (measured ~4e-7)
    assert np.abs(total - total[0]).max() < 1e-5 * swing


def test_generalized_alpha_damps_only_high_frequencies():
    # hook bouncing on the rope (axial mode, omega ~ 9 rad/s, omega h ~ 0.9) and
    # swinging (omega ~ 0.4 rad/s, omega h ~ 0.04), h = 0.1 s, about 2 swing periods
    model, q = rope_pendulum()
    q0 = rotate_about_y(model, q, 0.01, stretch=1 + 0.01 / (L_ROPE + 0.12))
    d_static = np.linalg.norm(model.positions(q)[-1])

    def amplitudes(scheme):
        res = model.simulate(model.state(q0), t_end=31.0, dt=0.1, scheme=scheme)
        tip = res.positions[:, -1]
        d = np.linalg.norm(tip, axis=1) - d_static
        w = len(d) // 6
        return (
            np.abs(d[:w]).max(),
            np.abs(d[-w:]).max(),
            np.abs(tip[: 2 * w, 0]).max(),
            np.abs(tip[-2 * w :, 0]).max(),
        )

    b0, b1, s0, s1 = amplitudes(generalized_alpha(0.5))
    assert b1 < 0.2 * b0  # the high-frequency bounce is damped out
    # the swing keeps its amplitude: sampling error of the max (omega h)^2/8 ~ 2e-4
    assert s1 > (1 - 1e-3) * s0
    b0, b1, s0, s1 = amplitudes(newmark(0.25, 0.5))
    assert b1 > 0.95 * b0  # the trapezoidal rule does not damp it


def _sliding_string(v_material, n_elements=40, span=10.0, eps=1e-3):
    """Straight rope pre-stretched by eps between two fixed points, all nodes Eulerian."""
    sec = CableSection(EA=1e6, EI=1e-4, rhoA=1.0)
    x = np.linspace(0.0, span, n_elements + 1)
    pos = np.stack([x, 0 * x, 0 * x], axis=1)
    grad = np.repeat([[1 + eps, 0.0, 0.0]], n_elements + 1, axis=0)
    s0 = x / (1 + eps)
    sd = v_material / (1 + eps)  # material coordinate rate [m/s]
    cab = Cable(pos, grad, s0, sec)
    cab.set_material_motion(lambda t: (s0 + sd * t, np.full_like(s0, sd), np.zeros_like(s0)))
    cab.fix(0).fix(-1)
    return cab.build(), sec, eps


def test_sliding_taut_rope_stays_in_equilibrium():
    model, sec, eps = _sliding_string(v_material=-15.0)
    res = model.simulate(model.state(), t_end=1.0, dt=0.01, scheme=generalized_alpha(0.8))
    # material streams through every node; nothing may move, and the tension stays
    # EA eps (no spurious ALE forces): round-off only
    assert np.abs(res.q - model.q0).max() < 1e-10
    N = model.tension(res.t[-1], res.q[-1], xi=np.linspace(0, 1, 5))
    np.testing.assert_allclose(N, sec.EA * eps, rtol=1e-9)


@pytest.mark.parametrize("speed_ratio", [0.0, 0.5])
def test_axially_moving_string_frequencies(speed_ratio):
    # A string travelling at speed v between fixed guides has the transverse
    # frequencies omega_n = n pi (c^2 - v^2) / (c L), c^2 = T / rho (Wickert & Mote
    # 1990), rho the mass per spatial length. This checks the ALE gyroscopic
    # (s_dot q_dot) and convective (s_dot^2 q) terms against a closed form.
    span, eps = 10.0, 1e-3
    sec_T = 1e6 * eps
    rho = 1.0 / (1 + eps)
    c = np.sqrt(sec_T / rho)
    model, _sec, _ = _sliding_string(v_material=speed_ratio * c, span=span, eps=eps)
    t = 0.0
    pres = model.prescribed(t)
    free = np.ones(model.ndof, bool)
    free[pres.index] = False
    f = model.forces(t, model.q0, np.zeros(model.ndof))
    M = model.mass(t).toarray()[np.ix_(free, free)]
    K = f.K.toarray()[np.ix_(free, free)]
    C = f.C.toarray()[np.ix_(free, free)]
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = sla.eigvals(A)
    w = np.sort(np.abs(lam.imag[lam.imag > 1e-6]))
    v = speed_ratio * c
    ref = np.arange(1, 4) * np.pi * (c**2 - v**2) / (c * span)
    # transverse modes come in pairs (y and z); 40 cubic elements resolve mode 3 to ~1e-8
    got = w[[0, 2, 4]]
    np.testing.assert_allclose(got, ref, rtol=1e-5)
    np.testing.assert_allclose(w[[1, 3, 5]], ref, rtol=1e-5)


def test_prescribed_top_motion_is_followed_exactly():
    cab = Cable.straight((0, 0, 0), (0, 0, -20.0), 6, ROPE)
    amp, om = 0.5, 1.3
    cab.prescribe(
        0,
        position=lambda t: (
            np.array([amp * np.sin(om * t), 0, 0]),
            np.array([amp * om * np.cos(om * t), 0, 0]),
            np.array([-amp * om**2 * np.sin(om * t), 0, 0]),
        ),
    )
    cab.add_point_mass(-1, 500.0).set_gravity()
    model = cab.build()
    q = model.static_equilibrium()
    res = model.simulate(model.state(q), t_end=2.0, dt=0.01)
    np.testing.assert_allclose(res.positions[:, 0, 0], amp * np.sin(om * res.t), atol=1e-14)
    np.testing.assert_allclose(res.velocities[:, 0, 0], amp * om * np.cos(om * res.t), atol=1e-13)
    assert np.abs(res.positions[-1, -1, 0]) > 1e-4  # the hook responds
