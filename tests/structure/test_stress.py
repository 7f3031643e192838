"""Stress recovery vs hand formulas (axial, bending, shear, torsion) and reduced vs full."""

import numpy as np
import pytest

from cranedyn.structure.assembly import gravity_load, nodal_load, point_load
from cranedyn.structure.sections import angle, box, circular_hollow
from cranedyn.structure.solve import static_solve
from cranedyn.structure.stress import StressMap, section_forces, stress_map, von_mises

from .helpers import line_model


def test_cantilever_root_stress_bending_and_shear():
    sec = box("b", 0.4, 0.25, 0.012, 0.02)
    L, P = 3.0, 5e4
    m = line_model(L, 6, sec)
    u = static_solve(m, nodal_load(m, 6, force=(0, 0, -P))).u
    F = section_forces(m, u)
    # root section (end 1 of element 0): shear Vz = -P... sign: the part beyond pulls down
    assert F[0, 0, 2] == pytest.approx(-P, rel=1e-10)
    assert abs(F[0, 0, 4]) == pytest.approx(P * L, rel=1e-10)  # |My| = P L
    s = von_mises(m, u)
    sig = P * L * 0.2 / sec.Iy  # extreme fibre z = h/2
    tau = P / sec.Avz
    assert s.sigma_vm[0] == pytest.approx(np.sqrt(sig**2 + 3 * tau**2), rel=1e-10)
    assert s.sigma_vm.argmax() == 0  # the root element is the most stressed


def test_axial_and_torsion_stress():
    sec = circular_hollow("c", 0.2, 0.01)
    m = line_model(2.0, 3, sec)
    u = static_solve(m, nodal_load(m, 3, force=(1e5, 0, 0))).u
    s = von_mises(m, u)
    assert np.allclose(s.sigma_vm, 1e5 / sec.A, rtol=1e-10)
    assert np.allclose(s.sigma_axial, 1e5 / sec.A, rtol=1e-10)  # tension positive
    u = static_solve(m, nodal_load(m, 3, moment=(2e4, 0, 0))).u
    s = von_mises(m, u)
    tau = 2e4 * 0.1 / sec.J  # T r / J
    assert np.allclose(s.sigma_vm, np.sqrt(3) * tau, rtol=1e-10)


def test_angle_minor_axis_bending_peaks_at_heel_or_toes():
    sec = angle("L", 0.1, 0.01)
    m = line_model(1.5, 4, sec)
    P = 2e3
    u = static_solve(m, nodal_load(m, 4, force=(0, 0, -P))).u  # bending about local y (minor)
    s = von_mises(m, u)
    z = np.array(sec.points)[:, 1]
    sig = P * 1.5 * np.abs(z).max() / sec.Iy
    tau = P / sec.Avz
    assert s.sigma_vm[0] == pytest.approx(np.sqrt(sig**2 + 3 * tau**2), rel=1e-10)


def test_self_weight_end_forces():
    """Under self-weight the end forces must balance the member's weight: clamped-clamped beam,
    root moment w L^2/12 (independent closed form), with self_weight=1; without the
    correction the FE end moments would be zero (nodes do not rotate)."""
    sec = box("b", 0.3, 0.2, 0.01, 0.015)
    L = 4.0
    m = line_model(L, 1, sec, fixed_nodes=(0, 1))
    u = static_solve(m, gravity_load(m)).u
    w = 7850 * sec.A * 9.81
    F = section_forces(m, u, self_weight=1.0)
    assert abs(F[0, 0, 4]) == pytest.approx(w * L**2 / 12, rel=1e-10)
    assert abs(F[0, 0, 2]) == pytest.approx(w * L / 2, rel=1e-10)


def test_reduced_stresses_equal_full(crane, reduced):
    m, K, M = crane
    from cranedyn.structure.assembly import point_load

    f = gravity_load(m, M=M) + point_load(m, "jib_tip", (0, 0, -36e3))
    u = static_solve(m, f, K).u
    s_full = von_mises(m, u, self_weight=1.0)
    eta = reduced.static_response(reduced.modal_force(f))
    s_red = reduced.stresses(eta, self_weight=1.0)
    # the correction basis spans both loads exactly: only round-off (1e-6 of the peak) differs
    assert np.allclose(s_red.sigma_vm, s_full.sigma_vm, rtol=0, atol=1e-6 * s_full.sigma_vm.max())


def test_stress_map_equals_full_recovery(crane, reduced):
    """The precomputed map of modal states (the recorder's and the limits' stresses) gives
    the full recovery's stresses of u = Phi eta, with and without self-weight."""
    m, _, M = crane

    f = gravity_load(m, M=M) + point_load(m, "jib_tip", (0, 0, -36e3))
    eta = reduced.static_response(reduced.modal_force(f))
    sm = stress_map(reduced)
    assert stress_map(reduced) is sm  # built once per structure
    full = reduced.stresses(eta, self_weight=1.0)
    assert np.allclose(sm.von_mises(eta), full.sigma_vm, rtol=1e-10, atol=0)
    assert np.allclose(
        sm.end_forces(eta), np.concatenate([-full.forces[:, 0], full.forces[:, 1]], axis=1)
    )
    block = sm.von_mises_block(np.stack([eta, 0.5 * eta]), self_weight=False)
    assert np.allclose(block[1], 0.5 * block[0], rtol=1e-12)
    # Phi eta as a block product (BLAS-3) differs in round-off from the matrix-vector one
    tol = 1e-9 * block[0].max()
    assert np.allclose(block[0], reduced.stresses(eta, self_weight=0.0).sigma_vm, rtol=0, atol=tol)
    s = StressMap(reduced).mode_seminorms()
    i = 3
    exact = reduced.stresses(np.eye(reduced.n)[i], 0.0).sigma_vm.max()
    assert s[i] == pytest.approx(exact, rel=1e-9)


def test_member_loop_equals_dense_recovery(crane):
    """The compiled member loop (kT's nonzero entries only, the shear as a root of a sum of
    squares) against the recovery written out densely in numpy (f = kT u_e - f_sw, the
    section forces at both ends, np.hypot for the shear) on the T8063's 1434 members, for
    random displacements that load every dof: equal to round-off (the dense matmul sums
    in another order; 1e-12 of each member's stress is ~1e4 ulp of headroom)."""
    from cranedyn.structure.stress import StressRecovery

    m, _, _ = crane
    rec = StressRecovery.of(m)
    ptr, _, _ = rec.kT_rows
    assert ptr[-1] == np.count_nonzero(rec.kT) < rec.kT.size  # the zeros are skipped
    rng = np.random.default_rng(7)
    U = rng.normal(scale=1e-3, size=(m.n_nodes * 6, 3))
    got = rec.peak_von_mises(U, self_weight=1.0)
    for c in range(U.shape[1]):
        f = np.einsum("eij,ej->ei", rec.kT, U[rec.dofs, c]) - rec.f_sw
        best = np.zeros(rec.n_elements)
        for end, sg in ((0, -1.0), (1, 1.0)):
            N, Vy, Vz, T, My, Mz = (sg * f[:, 6 * end + k] for k in range(6))
            A, Wt, Avy, Avz = rec.props[:, 0], rec.props[:, 3], rec.props[:, 4], rec.props[:, 5]
            tau = np.abs(T) / Wt + np.hypot(Vy / Avy, Vz / Avz)
            sig = N[:, None] / A[:, None] + My[:, None] * rec.zI - Mz[:, None] * rec.yI
            best = np.maximum(best, np.max(np.sqrt(sig**2 + 3 * tau[:, None] ** 2), axis=1))
        np.testing.assert_allclose(got[c], best, rtol=1e-12, atol=0)


def test_member_loop_nan_rule(crane):
    """A NaN at any recovery point makes the member's peak NaN, whatever the other points
    give (the loop's peaks propagate NaN: ``np.maximum``), an overflow gives inf, and the
    members not touching the spoilt dofs keep their stresses, bit for bit; against the
    recovery in numpy (np.max propagates NaN too)."""
    from cranedyn.structure.stress import StressRecovery

    m, _, _ = crane
    rec = StressRecovery.of(m)
    rng = np.random.default_rng(3)
    U = rng.normal(scale=1e-3, size=(m.n_nodes * 6, 3))
    clean = rec.peak_von_mises(U, self_weight=1.0)
    spoilt = (10, 500, 900)
    U[spoilt[0], 0], U[spoilt[1], 1], U[spoilt[2], 2] = np.nan, np.inf, 1e300
    got = rec.peak_von_mises(U, self_weight=1.0)
    with np.errstate(all="ignore"):
        for c, dof in enumerate(spoilt):
            # kT's zeros skipped, as the loop does (0 * NaN would spoil every end force)
            prod = rec.kT * U[rec.dofs, c][:, None, :]
            prod[rec.kT == 0] = 0.0
            f = prod.sum(axis=2) - rec.f_sw
            want = np.zeros(rec.n_elements)
            for end, sg in ((0, -1.0), (1, 1.0)):
                N, Vy, Vz, T, My, Mz = (sg * f[:, 6 * end + k] for k in range(6))
                A, Wt, Avy, Avz = (rec.props[:, j] for j in (0, 3, 4, 5))
                tau = np.abs(T) / Wt + np.sqrt((Vy / Avy) ** 2 + (Vz / Avz) ** 2)
                sig = N[:, None] / A[:, None] + My[:, None] * rec.zI - Mz[:, None] * rec.yI
                want = np.maximum(want, np.max(np.sqrt(sig**2 + 3 * tau[:, None] ** 2), axis=1))
            touched = (rec.dofs == dof).any(axis=1)
            assert np.array_equal(np.isnan(got[c]), np.isnan(want))
            assert np.array_equal(np.isinf(got[c]), np.isinf(want))
            assert not np.isfinite(got[c, touched]).all()
            ok = np.isfinite(want)
            np.testing.assert_allclose(got[c, ok], want[ok], rtol=1e-12, atol=0)
            assert np.array_equal(got[c, ~touched], clean[c, ~touched])
    assert np.isnan(got[0]).any() and np.isinf(got[2]).any()


def test_block_stresses_do_not_depend_on_the_block(reduced):
    # the recorder's blocks end at flush_every rows or at its wall-clock flush, so a
    # state's stresses must not depend on how many states share its block: the same bits
    # from blocks of 1, 3, 29, 100 and 256 states and from the whole set (OpenBLAS
    # computes a partial last column tile with other kernels: without the padding of
    # von_mises_block's product the columns differ in the last bits)
    sm = stress_map(reduced)
    rng = np.random.default_rng(3)
    etas = rng.standard_normal((256, reduced.n)) * 0.02
    whole = sm.von_mises_block(etas)
    for size in (1, 3, 29, 100, 256):
        parts = np.concatenate(
            [sm.von_mises_block(etas[i : i + size]) for i in range(0, 256, size)]
        )
        np.testing.assert_array_equal(parts, whole)
