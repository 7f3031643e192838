"""Element-level checks of the 12-DOF Timoshenko beam (beam.py)."""

import numpy as np
import pytest

from cranedyn.structure import beam
from cranedyn.structure.assembly import assemble, nodal_load, rigid_translation
from cranedyn.structure.material import Q345
from cranedyn.structure.model import StructureModel
from cranedyn.structure.sections import box
from cranedyn.structure.solve import modes, static_solve

E, G, RHO = Q345.E, Q345.G, Q345.rho
SEC = box("b", 0.3, 0.2, 0.01, 0.016)  # Iy != Iz, so axis mix-ups show
L0 = 0.9  # short member: Phi = 12EI/(kGA L^2) ~ 0.1, so the shear terms matter


def _one(L=L0, sec=SEC):
    k = beam.local_stiffness(E, G, sec.A, sec.Iy, sec.Iz, sec.J, sec.Avy, sec.Avz, L)[0]
    m = beam.local_mass(RHO, E, G, sec.A, sec.Iy, sec.Iz, sec.Avy, sec.Avz, L)[0]
    return k, m


def _rigid_modes(X1, X2):
    """The six rigid-body motions of a 2-node element with nodes at X1, X2 (global)."""
    out = []
    for d in np.eye(3):
        out.append(np.concatenate([d, 0 * d, d, 0 * d]))
    for w in np.eye(3):
        out.append(np.concatenate([np.cross(w, X1), w, np.cross(w, X2), w]))
    return np.array(out).T


def test_symmetry_and_definiteness():
    k, m = _one()
    assert np.allclose(k, k.T, rtol=0, atol=1e-9 * np.abs(k).max())
    assert np.allclose(m, m.T, rtol=0, atol=1e-14 * np.abs(m).max())
    ek = np.linalg.eigvalsh(k)
    # exactly 6 rigid-body zero eigenvalues (relative to the largest), the rest positive
    assert np.sum(np.abs(ek) < 1e-10 * ek.max()) == 6 and ek.min() > -1e-10 * ek.max()
    assert np.linalg.eigvalsh(m).min() > 0


def test_rigid_body_modes_give_zero_force_in_any_orientation():
    rng = np.random.default_rng(1)
    for _ in range(5):
        X1, X2 = rng.normal(size=3), rng.normal(size=3)
        L, R = beam.local_axes(X1[None], X2[None], rng.normal(size=(1, 3)))
        T = beam.transformation(R)
        kl = beam.local_stiffness(E, G, SEC.A, SEC.Iy, SEC.Iz, SEC.J, SEC.Avy, SEC.Avz, L)
        kg = beam.to_global(kl, T)[0]
        f = kg @ _rigid_modes(X1, X2)
        assert np.abs(f).max() < 1e-9 * np.abs(kg).max()


def test_mass_and_rigid_translation_kinetic_energy_exact():
    _k, m = _one()
    rx = _rigid_modes(np.zeros(3), np.array([L0, 0, 0]))
    mass = RHO * SEC.A * L0
    for i in range(3):  # r^T M r = rho A L for each translation (2 T / v^2)
        assert rx[:, i] @ m @ rx[:, i] == pytest.approx(mass, rel=1e-13)
    # rotation about the local x axis through the element: rotary inertia rho Ip L
    assert rx[:, 3] @ m @ rx[:, 3] == pytest.approx(RHO * SEC.Ip * L0, rel=1e-13)
    # rigid rotation about local z at node 1: int rho A x^2 dx + rho Iz L (rotary)
    assert rx[:, 5] @ m @ rx[:, 5] == pytest.approx(
        RHO * SEC.A * L0**3 / 3 + RHO * SEC.Iz * L0, rel=1e-12
    )


def _fk_shape(xi, L, P):
    """Friedman & Kosmatka (1993) exact interpolation for v and theta (order v1, th1, v2, th2)."""
    c = 1 / (1 + P)
    Nv = c * np.array(
        [
            2 * xi**3 - 3 * xi**2 - P * xi + 1 + P,
            L * (xi**3 - (2 + P / 2) * xi**2 + (1 + P / 2) * xi),
            -2 * xi**3 + 3 * xi**2 + P * xi,
            L * (xi**3 - (1 - P / 2) * xi**2 - P / 2 * xi),
        ]
    )
    Nt = c * np.array(
        [
            6 / L * (xi**2 - xi),
            3 * xi**2 - (4 + P) * xi + 1 + P,
            -6 / L * (xi**2 - xi),
            3 * xi**2 - (2 - P) * xi,
        ]
    )
    dNv = (
        c
        * np.array(
            [
                6 * xi**2 - 6 * xi - P,
                L * (3 * xi**2 - (4 + P) * xi + 1 + P / 2),
                -6 * xi**2 + 6 * xi + P,
                L * (3 * xi**2 - (2 - P) * xi - P / 2),
            ]
        )
        / L
    )
    dNt = (
        c
        * np.array(
            [6 / L * (2 * xi - 1), 6 * xi - (4 + P), -6 / L * (2 * xi - 1), 6 * xi - (2 - P)]
        )
        / L
    )
    return Nv, Nt, dNv, dNt


def test_bending_blocks_equal_quadrature_of_the_interpolation():
    """Re-derive the x-y bending stiffness and mass by Gauss quadrature (exact for these
    polynomials with 6 points) of the Friedman-Kosmatka functions; agreement to round-off."""
    k, m = _one()
    L = L0
    P = 12 * E * SEC.Iz / (G * SEC.Avy * L**2)
    assert P > 0.05  # the check is meaningful only with a sizeable shear parameter
    g, wg = np.polynomial.legendre.leggauss(6)
    xi, wg = (g + 1) / 2, wg / 2
    kq = np.zeros((4, 4))
    mq = np.zeros((4, 4))
    for x, w in zip(xi, wg):
        Nv, Nt, dNv, dNt = _fk_shape(x, L, P)
        gam = dNv - Nt
        kq += w * L * (E * SEC.Iz * np.outer(dNt, dNt) + G * SEC.Avy * np.outer(gam, gam))
        mq += w * L * (RHO * SEC.A * np.outer(Nv, Nv) + RHO * SEC.Iz * np.outer(Nt, Nt))
    idx = [1, 5, 7, 11]
    assert np.allclose(k[np.ix_(idx, idx)], kq, rtol=1e-11, atol=1e-11 * np.abs(kq).max())
    assert np.allclose(m[np.ix_(idx, idx)], mq, rtol=1e-11, atol=1e-11 * np.abs(mq).max())


def _frame(rot=None):
    """A small non-planar 3-member frame, optionally rotated rigidly by rot."""
    rot = np.eye(3) if rot is None else rot
    X = np.array([[0, 0, 0], [0, 0, 3.0], [2.5, 0.4, 3.0], [2.5, 2.0, 2.0]]) @ rot.T
    el = np.array([[0, 1], [1, 2], [2, 3]])
    vxz = np.array([[1.0, 0.3, 0.0], [0.0, 0.2, 1.0], [0.0, 0.0, 1.0]]) @ rot.T
    return StructureModel(X, el, ["b"] * 3, vxz, {"b": SEC}, supports=[(0, (1,) * 6)])


def test_rotation_invariance():
    """Same response (rotated) and same frequencies when the whole problem is rotated."""
    rng = np.random.default_rng(7)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    F, Mo = np.array([1e3, -2e3, 5e2]), np.array([300.0, 100.0, -50.0])
    res = []
    for rot in (np.eye(3), Q):
        mdl = _frame(rot)
        f = nodal_load(mdl, 3, force=rot @ F, moment=rot @ Mo)
        u = static_solve(mdl, f).u.reshape(-1, 6)
        res.append((u[:, :3] @ rot, u[:, 3:] @ rot, modes(mdl, 6)[0]))
    (u0, r0, w0), (u1, r1, w1) = res
    assert np.allclose(u0, u1, rtol=0, atol=1e-10 * np.abs(u0).max())
    assert np.allclose(r0, r1, rtol=0, atol=1e-10 * np.abs(r0).max())
    assert np.allclose(w0, w1, rtol=1e-9)


def test_assembled_rigid_translation_mass():
    mdl = _frame()
    K, M = assemble(mdl)
    total = RHO * SEC.A * mdl.element_lengths().sum()
    for d in np.eye(3):
        r = rigid_translation(mdl, d)
        assert r @ (M @ r) == pytest.approx(total, rel=1e-13)
        assert np.abs(K @ r).max() < 1e-6 * abs(K).max()


def test_local_axes_follow_vecxz_convention():
    _L, R = beam.local_axes(np.zeros((1, 3)), np.array([[0.0, 0, 2.0]]), np.array([[1.0, 0, 0]]))
    # vertical member, vecxz = +X: local y = vecxz x x = X x Z = -Y, z = x x y = +X (OpenSees)
    assert np.allclose(R[0], [[0, 0, 1], [0, -1, 0], [1, 0, 0]])
    with pytest.raises(ValueError):
        beam.local_axes(np.zeros((1, 3)), np.array([[0.0, 0, 2.0]]), np.array([[0.0, 0, 1.0]]))
