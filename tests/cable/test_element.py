"""Element-level verification of the ALE-ANCF cable element (docs/model.md §1)."""

import numpy as np
import pytest

from cranedyn.cable import _generated as gen
from cranedyn.cable.assembly import kron_i3
from cranedyn.cable.element import (
    Quadrature,
    ale_coefficients,
    damping_forces,
    elastic_forces,
    gauss_rule,
    mass_coefficients,
    material_point_kinematics,
)

# a steel wire rope, radius 10 mm, E = 50 GPa: EA/EI = 4 / r^2 = 4e4 per m^2
EA_ROPE = 50e9 * np.pi * 0.01**2
EI_ROPE = 50e9 * np.pi * 0.01**4 / 4


def random_state(rng, ne=4, amp=0.3):
    """Randomly deformed element coordinates (strains and curvatures of order amp)."""
    l = rng.uniform(0.5, 2.0, ne)
    qe = np.zeros((ne, 4, 3))
    for e in range(ne):
        t = rng.normal(size=3)
        t /= np.linalg.norm(t)
        qe[e, 0] = rng.normal(size=3)
        qe[e, 1] = t + amp * rng.normal(size=3)
        qe[e, 2] = qe[e, 0] + l[e] * t + amp * l[e] * rng.normal(size=3)
        qe[e, 3] = t + amp * rng.normal(size=3)
    return qe, l


def fd_jacobian(fun, x, h):
    """Central finite differences of fun (ne,4,3)->(ne,4,3) per element: (ne,12,12)."""
    ne = x.shape[0]
    J = np.zeros((ne, 12, 12))
    for i in range(12):
        dx = np.zeros((ne, 12))
        dx[:, i] = h
        dx = dx.reshape(ne, 4, 3)
        J[:, :, i] = (fun(x + dx) - fun(x - dx)).reshape(ne, 12) / (2 * h)
    return J


@pytest.mark.parametrize("curvature", ["paper", "exact"])
@pytest.mark.parametrize("EA,EI", [(EA_ROPE, 0.0), (0.0, EI_ROPE), (EA_ROPE, EI_ROPE)])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tangent_matches_central_differences(curvature, EA, EI, seed):
    # central differences have error O(h^2 q''') ~ 1e-10 relative at h = 1e-5 and
    # round-off ~ eps |Q| / h ~ 1e-11 relative: 1e-6 leaves a wide margin, yet a
    # wrong term (e.g. the paper's EA-for-EI typo) is off by O(1).
    qe, l = random_state(np.random.default_rng(seed))
    _Q, K, _U = elastic_forces(qe, l, EA, EI, curvature)
    Kfd = fd_jacobian(lambda x: elastic_forces(x, l, EA, EI, curvature)[0], qe, 1e-5)
    err = np.abs(K - Kfd).max() / np.abs(K).max()
    assert err < 1e-6
    assert np.abs(K - np.swapaxes(K, 1, 2)).max() <= 1e-12 * np.abs(K).max()


@pytest.mark.parametrize("curvature", ["paper", "exact"])
def test_force_is_energy_gradient(curvature):
    qe, l = random_state(np.random.default_rng(7))
    Q, _, _U = elastic_forces(qe, l, EA_ROPE, EI_ROPE, curvature)
    h = 1e-6
    for i in range(12):
        dq = np.zeros((qe.shape[0], 12))
        dq[:, i] = h
        dq = dq.reshape(qe.shape)
        dU = (
            elastic_forces(qe + dq, l, EA_ROPE, EI_ROPE, curvature)[2]
            - elastic_forces(qe - dq, l, EA_ROPE, EI_ROPE, curvature)[2]
        ) / (2 * h)
        np.testing.assert_allclose(dU, Q.reshape(-1, 12)[:, i], rtol=0, atol=1e-6 * np.abs(Q).max())


def test_damping_tangents_match_central_differences():
    rng = np.random.default_rng(3)
    qe, l = random_state(rng)
    qde = rng.normal(size=qe.shape)
    D = rng.uniform(1.0, 5.0, qe.shape[0])
    s1d, s2d = rng.normal(size=qe.shape[0]), rng.normal(size=qe.shape[0])
    _Q, K, C = damping_forces(qe, qde, l, D, s1d, s2d)
    Kfd = fd_jacobian(lambda x: damping_forces(x, qde, l, D, s1d, s2d)[0], qe, 1e-6)
    Cfd = fd_jacobian(lambda x: damping_forces(qe, x, l, D, s1d, s2d)[0], qde, 1e-6)
    assert np.abs(K - Kfd).max() / np.abs(K).max() < 1e-6
    assert np.abs(C - Cfd).max() / np.abs(C).max() < 1e-6


def test_damping_force_is_axial_force_times_strain_rate():
    # a straight element stretching uniformly at strain rate epsd carries D * epsd
    l, D, epsd, eps = 2.0, 7.0, 0.3, 0.01
    u = np.array([0.0, 0.6, 0.8])
    qe = np.array([[np.zeros(3), (1 + eps) * u, (1 + eps) * l * u, (1 + eps) * u]])
    qde = np.array([[np.zeros(3), epsd * u, epsd * l * u, epsd * u]])
    Q, _, _ = damping_forces(qe, qde, np.array([l]), np.array([D]), [0.0], [0.0])
    np.testing.assert_allclose(Q[0, 2], D * epsd * u, rtol=1e-12)
    np.testing.assert_allclose(Q[0, 0], -D * epsd * u, rtol=1e-12)


def _stretched_arc(radius, eps, n=4, length=2.0):
    """Nodal coordinates of elements on a circular arc stretched uniformly by eps."""
    s = np.linspace(0.0, length, n + 1)
    r = (1 + eps) * radius * np.stack([np.sin(s / radius), 0 * s, 1 - np.cos(s / radius)], 1)
    g = (1 + eps) * np.stack([np.cos(s / radius), 0 * s, np.sin(s / radius)], 1)
    qe = np.stack([r[:-1], g[:-1], r[1:], g[1:]], axis=1)
    return qe, np.diff(s)


@pytest.mark.parametrize("eps", [1e-3, 1e-4])
def test_curvature_forms_agree_at_rope_strains(eps):
    # K_paper = |r' x r''| / |r'|^2 = |r'| K_exact, so on a uniformly stretched arc the
    # bending energies differ by the factor (1 + eps)^2 ~ 1 + 2 eps (up to the element's
    # interpolation error of the arc, ~(l/R)^4 ~ 1e-5 here), and forces by O(eps).
    # The c-dependence of K^2 also gives an axial force of order EI K^2 that differs
    # between the forms; against the rope's total forces (tension EA eps) the two forms
    # differ by at most ~ eps + EI K^2 / (EA eps).
    R = 8.0
    qe, l = _stretched_arc(radius=R, eps=eps)
    Up = elastic_forces(qe, l, 0.0, EI_ROPE, "paper")[2]
    Ux = elastic_forces(qe, l, 0.0, EI_ROPE, "exact")[2]
    assert Up.sum() / Ux.sum() - 1 == pytest.approx(2 * eps, rel=0.05)
    Qp = elastic_forces(qe, l, EA_ROPE, EI_ROPE, "paper")[0]
    Qx = elastic_forces(qe, l, EA_ROPE, EI_ROPE, "exact")[0]
    bound = 10 * (eps + EI_ROPE / (R**2 * EA_ROPE * eps))
    assert np.abs(Qp - Qx).max() / np.abs(Qx).max() < bound


def test_mass_matrix_total_mass_and_rigid_translation():
    rhoA = 2.466
    for l in (0.3, 1.0, 4.7):
        M = kron_i3(mass_coefficients(np.array([l]), rhoA))[0]
        u = np.array([0.3, -1.2, 2.0])
        qd = np.concatenate([u, np.zeros(3), u, np.zeros(3)])
        # kinetic energy of rigid translation: (1/2) m |u|^2 with m = rhoA l
        assert qd @ M @ qd / 2 == pytest.approx(0.5 * rhoA * l * u @ u, rel=1e-14)
        # total mass of the translational partition
        e = np.concatenate([np.ones(3), np.zeros(3), np.ones(3), np.zeros(3)])
        assert e @ M @ e / 3 == pytest.approx(rhoA * l, rel=1e-14)
        assert np.allclose(M, M.T) and np.all(np.linalg.eigvalsh(M) > 0)


def test_mass_matrix_equals_quadrature_of_shape_functions():
    # independent of the generator: 4-point Gauss is exact for the degree-6 integrand
    xi, w = gauss_rule(4)
    l = 1.7
    N = gen.shape_N(xi, l)
    M = l * np.einsum("g,gk,gj->kj", w, N, N)
    np.testing.assert_allclose(gen.matrix_mass(l), M, rtol=1e-13, atol=1e-15)


def test_shape_functions_interpolate_nodes():
    l = 1.3
    N0, N1 = gen.shape_N(0.0, l), gen.shape_N(1.0, l)
    Np0, Np1 = gen.shape_N_p(0.0, l), gen.shape_N_p(1.0, l)
    np.testing.assert_allclose(N0, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(N1, [0, 0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(Np0, [0, 1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(Np1, [0, 0, 0, 1], atol=1e-15)


def _moving_element(t):
    """A deforming element with moving material coordinates: q(t), s1(t), s2(t)."""
    base = np.array([[0.1, 0.2, 0.3], [1.0, 0.1, -0.2], [1.1, 0.4, 0.1], [0.9, -0.1, 0.3]])
    q = base + np.array([[np.sin(1.3 * t + k + i) for i in range(3)] for k in range(4)]) * 0.2
    s1 = 0.4 + 0.3 * t + 0.1 * t**2
    s2 = 1.9 - 0.2 * t + 0.05 * np.sin(2 * t)
    return q, s1, s2


def _r_at_material_point(p, t):
    q, s1, s2 = _moving_element(t)
    l = s2 - s1
    return gen.shape_N((p - s1) / l, l) @ q


def _derivs(fun, t, h):
    return (fun(t + h) - fun(t - h)) / (2 * h), (fun(t + h) - 2 * fun(t) + fun(t - h)) / h**2


def test_material_point_velocity_and_acceleration_vs_time_differences():
    t, h = 0.37, 1e-4
    q, s1, s2 = _moving_element(t)
    qd, qdd = _derivs(lambda tt: _moving_element(tt)[0], t, h)
    (s1d, s2d), (s1dd, s2dd) = _derivs(lambda tt: np.array(_moving_element(tt)[1:]), t, h)
    l = s2 - s1
    for p in (s1 + 0.1 * l, s1 + 0.5 * l, s1 + 0.93 * l):
        xi = (p - s1) / l
        _, v, a = material_point_kinematics(q, qd, qdd, l, [xi], s1d, s2d, s1dd, s2dd)
        v_fd, a_fd = _derivs(lambda tt: _r_at_material_point(p, tt), t, h)
        # central differences: error O(h^2) ~ 1e-8 (v), O(h^2) + eps/h^2 ~ 1e-7 (a)
        np.testing.assert_allclose(v[0], v_fd, atol=1e-7)
        np.testing.assert_allclose(a[0], a_fd, atol=1e-5)


def test_node_fixed_in_space_with_sliding_rope_has_tangential_material_velocity():
    # docs/model.md §1's check: at xi = 0, v = qd_1 - r_1' s1_dot
    l, s1d = 1.4, 0.8
    q = np.array([[0, 0, 0], [0.6, 0, 0.8], [0.6 * l, 0, 0.8 * l], [0.6, 0, 0.8]], float)
    _, v, _ = material_point_kinematics(q, 0 * q, 0 * q, l, [0.0], s1d, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(v[0], -q[1] * s1d, atol=1e-14)


def test_ale_inertia_force_vs_quadrature_of_time_differences():
    # Q_AG = l ∫ rhoA S^T r_dd dxi with r_dd = a - S qdd from time differences of r(p, t)
    rhoA, t, h = 3.1, 0.81, 1e-4
    q, s1, s2 = _moving_element(t)
    qd, qdd = _derivs(lambda tt: _moving_element(tt)[0], t, h)
    (s1d, s2d), (s1dd, s2dd) = _derivs(lambda tt: np.array(_moving_element(tt)[1:]), t, h)
    l = s2 - s1
    xi, w = gauss_rule(8)
    Q_ref = np.zeros((4, 3))
    for xg, wg in zip(xi, w):
        p = s1 + xg * l
        _, a_fd = _derivs(lambda tt: _r_at_material_point(p, tt), t, h)
        N = gen.shape_N(xg, l)
        r_dd = a_fd - N @ qdd
        Q_ref += wg * l * rhoA * np.outer(N, r_dd)
    Gd, Gq = ale_coefficients(np.array(l), rhoA, s1d, s2d, s1dd, s2dd)
    Q = Gd @ qd + Gq @ q
    np.testing.assert_allclose(Q, Q_ref, atol=1e-5 * np.abs(Q_ref).max())


def test_ale_terms_vanish_for_fixed_material():
    Gd, Gq = ale_coefficients(np.array([1.0, 2.0]), 2.0, 0.0, 0.0, 0.0, 0.0)
    assert not Gd.any() and not Gq.any()


def test_quadrature_orders_are_validated():
    with pytest.raises(ValueError, match=r"quadrature\.axial"):
        Quadrature(axial=0)
