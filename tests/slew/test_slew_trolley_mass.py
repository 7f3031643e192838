"""The trolley's own mass on the turning, deforming jib (docs/crane.md §7.7): its
slewing-frame terms (Coriolis, Euler, centrifugal) in the structure's forces, their
exact tangents (finite differences; the rank-3 Woodbury part of the Newton matrix),
the planar trolley mass reproduced bitwise by a slew at rest, the slew torque of a
point mass on a turning rigid arm against d/dt(m r^2 W), and the energy balance of a
slewing run with a trolley mass on the flexible crane."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha, newmark
from cranedyn.motion.profiles import Constant, ConstantSpeed, JerkLimited
from cranedyn.scenario.build import reduced_t8063
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)
from cranedyn.system.crane import structure_forces

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
OMEGA_TOP = 0.8 * 2 * np.pi / 60  # T8063 top slewing speed [rad/s]
M_T = 5000.0  # trolley mass [kg] (the T8063's trolley is of this order)


def quadratic_slew(t: float) -> tuple[float, float, float]:
    """theta = 0.3 + 0.05 t + 0.01 t^2 [rad]: W and W' both nonzero at every t."""
    return 0.3 + 0.05 * t + 0.01 * t * t, 0.05 + 0.02 * t, 0.02


@pytest.fixture(scope="module")
def t8063():
    return reduced_t8063(20, True, 0.01)


def crane(structure, trolley_mass=M_T, slew_law=quadratic_slew, trolley=None):
    # trolley accelerating out (x_T'' = 0.5 m/s^2 at t = 1 s), rope paid out
    trolley = ConstantSpeed(14.0, 1.0, ramp=2.0) if trolley is None else trolley
    p = CraneParts(
        structure, ROPE, trolley, ConstantSpeed(30.0, 0.5, ramp=2.0),
        3000.0, trolley_mass=trolley_mass, rule=RemeshRule(2.0), slew_law=slew_law,
    )  # fmt: skip
    return CraneModel(p, RopeMesh.initial(30.0, p.rule))


def random_state(model, seed=0):
    st = static_start(model)
    rng = np.random.default_rng(seed)
    n = model.ndof
    return st.q + 1e-3 * rng.normal(size=n), 0.1 * rng.normal(size=n), rng.normal(size=n)


def test_trolley_mass_slewing_tangents_equal_finite_differences(t8063):
    model = crane(t8063)
    ws = model.workspace()
    t = 1.0
    x, v, _ = random_state(model)
    ns = model.n_struct
    f = ws.forces(t, x, v)
    K, C = f.K.toarray(), f.C.toarray()
    # the structure's forces are affine in (eta, eta') (the trolley's acceleration is
    # linear in them, J depends on t only): central differences are exact up to
    # round-off, |F| eps / h ~ 1e-16 |F| / 1e-2 (measured 1.4e-16 of max |K|, 5e-12 of
    # max |C|); 1e-9 catches any term missing from the tangent (the frame's terms are
    # > 1e-3 of C, asserted below)
    h = 1e-2
    track, sx = ws.track_at(t), ws.slew_structure(t)

    def Fs(dx, dv):  # the structure's forces (what forces() assembles into F[:ns])
        return structure_forces(ws, track, x[:ns] + dx, v[:ns] + dv, 1.0, sx)

    assert np.array_equal(Fs(0.0, 0.0), f.F[:ns])
    Kfd, Cfd = np.empty((ns, ns)), np.empty((ns, ns))
    for j in range(ns):
        e = np.zeros(ns)
        e[j] = h
        Kfd[:, j] = (Fs(e, 0.0) - Fs(-e, 0.0)) / (2 * h)
        Cfd[:, j] = (Fs(0.0, e) - Fs(0.0, -e)) / (2 * h)
    np.testing.assert_allclose(K[:ns, :ns], Kfd, rtol=0, atol=1e-9 * np.abs(K[:ns, :ns]).max())
    np.testing.assert_allclose(C[:ns, :ns], Cfd, rtol=0, atol=1e-9 * np.abs(C[:ns, :ns]).max())
    # the trolley's slewing terms are present and not small against the planar ones
    planar = crane(t8063, slew_law=None).workspace().forces(t, x, v)
    dC = C[:ns, :ns] - planar.C.toarray()[:ns, :ns]
    assert np.abs(dC).max() > 1e-3 * np.abs(C[:ns, :ns]).max()


def test_newton_matrix_keeps_the_trolley_slewing_tangent_exactly(t8063):
    # the structured solver's A_s = diag + J^T W (rank 3) must be M + gp C + bp K of the
    # trolley's terms exactly; only the structure's own K_x, C_x are left out by design
    # (docs/crane.md §7.1). Solve against the dense matrix: agreement to the solve's
    # round-off, cond ~ 1e8 here (rope stiffness against unit modal mass): 1e-6 relative
    # (measured 1.2e-15; leaving out m_T J^T (gp A_etad + bp A_eta) changes it by 2.2e-5)
    model = crane(t8063)
    ws = model.workspace()
    t, gp, bp = 1.0, 0.05, 6.25e-4
    x, v, _ = random_state(model)
    op = ws.step_operator(t)
    _, tangent = op.forces(x, v)
    solver = op.jacobian(tangent, gp, bp)
    f = ws.forces(t, x, v)
    K, C = f.K.toarray(), f.C.toarray()
    ns = model.n_struct
    sx = ws.slew_structure(t)
    Kx, Cx, _ = model.slew.matrices(*sx[4])
    K[:ns, :ns] -= Kx
    C[:ns, :ns] -= Cx
    A = ws.mass(t).toarray() + gp * C + bp * K
    G = ws.constraints(t, x, v).jac.toarray()
    dense = np.block([[A, G.T], [G, np.zeros((3, 3))]])
    b = np.random.default_rng(3).normal(size=model.ndof + 3)
    ref = np.linalg.solve(dense, b)
    np.testing.assert_allclose(solver.solve(b), ref, rtol=0, atol=1e-6 * np.abs(ref).max())


def test_composed_residual_equals_the_sparse_api_with_trolley_mass_and_slewing(t8063):
    # the step operator's composed equations against CraneModel.mass/forces/constraints:
    # the same terms summed in different orders, round-off (as tests/system)
    from cranedyn.integrate.dynamics import _saddle_residual

    model = crane(t8063)
    x, v, qdd = random_state(model)
    lam = np.array([1e3, -2e3, 3e4])
    t, bp = 1.0, 2.5e-5
    op = model.step_operator(t)
    F, _ = op.forces(x, v)
    phi, G = op.constraints(x, v)
    R = np.empty(model.ndof + 3)
    _saddle_residual(op.mass_times(qdd), F, G, lam, phi, bp, x, R)
    f = model.forces(t, x, v)
    con = model.constraints(t, x, v)
    R2 = np.concatenate([model.mass(t) @ qdd + f.F + con.jac.T @ lam, con.phi / bp])
    np.testing.assert_allclose(R, R2, rtol=0, atol=1e-12 * np.abs(R2).max())


def test_slew_at_rest_reproduces_the_planar_trolley_mass_exactly(t8063):
    # the T8063 crane with a 5 t trolley accelerating out and the rope paid out, 1.5 s:
    # no slew law against theta = 0 at rest: bitwise equal states (R_z(0) = I exactly;
    # the frame's terms are skipped when W = W' = 0)
    out = []
    for slew in (None, Constant(0.0)):
        model = crane(t8063, M_T, slew)
        out.append(run(model.parts, model.mesh, 1.5, 0.05, generalized_alpha(0.9)))
    a, b = out
    assert len(a.states) == len(b.states) > 20
    for (_, sa), (_, sb) in zip(a.states, b.states):
        assert np.array_equal(sa.q, sb.q) and np.array_equal(sa.v, sb.v)
        assert np.array_equal(sa.lam, sb.lam)


def test_slew_at_rest_at_an_angle_is_the_planar_trolley_mass_turned(t8063):
    # theta = 0.7 rad at rest: the same equations turned by R_z(0.7), so the modal state
    # is the planar one and the rope the planar one turned, up to the round-off of the
    # turned arrays (measured 6e-16 on eta and the rope, 6e-13 on lambda; 1e-9 leaves
    # room and catches any frame term acting at rest)
    from cranedyn.system.slewing import rotation_z

    out = []
    for slew in (None, Constant(0.7)):
        model = crane(t8063, M_T, slew)
        out.append(run(model.parts, model.mesh, 1.5, 0.05, generalized_alpha(0.9)))
    R = rotation_z(0.7)
    ns = t8063.n
    (_, sa), (_, sb) = out[0].states[-1], out[1].states[-1]
    eta_a, eta_b = sa.q[:ns], sb.q[:ns]
    assert np.max(np.abs(eta_b - eta_a)) <= 1e-9 * np.max(np.abs(eta_a))
    qa, qb = sa.q[ns:].reshape(-1, 3), sb.q[ns:].reshape(-1, 3)
    np.testing.assert_allclose(qb, qa @ R.T, rtol=0, atol=1e-9 * np.abs(qa).max())
    np.testing.assert_allclose(sb.lam, R @ sa.lam, rtol=0, atol=1e-9 * np.abs(sa.lam).max())


def test_rigid_arm_slew_torque_of_the_trolley_is_d_dt_m_r2_omega():
    # a point mass m at radius r(t) on a rigid arm turning at W(t) needs the torque
    # d/dt(m r^2 W) = m (r^2 W' + 2 r r' W) about z (polar form), against the code's
    # Cartesian m (r_P x r_P'')_z: the trolley's share is the torque with the mass
    # minus without it. Exact up to round-off (1e-9 of the torque)
    slew = JerkLimited(0.0, np.pi / 2, OMEGA_TOP, 0.01, 0.004, t_start=1.0)
    trolley = ConstantSpeed(14.0, 1.0, ramp=4.0)
    m_on, m_off = (crane(RigidTrack(66.5), m, slew, trolley) for m in (M_T, 0.0))
    st = static_start(m_on)
    checked = 0
    for t in np.linspace(0.0, 30.0, 61):
        r, rd, _ = trolley(t)
        _, w, wd = slew(t)
        tau = m_on.slew_torque(t, st.q, st.v, st.lam) - m_off.slew_torque(t, st.q, st.v, st.lam)
        ref = M_T * (r * r * wd + 2 * r * rd * w)
        assert tau == pytest.approx(ref, rel=1e-9, abs=1e-9 * M_T * 80**2 * 0.01)
        checked += abs(ref) > 1e3
    assert checked > 20


def _balance(r):
    """max |E - E0 - W - remesh jumps| [J] and max |W| [J] over the outputs."""
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] + w["slew"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    return np.abs((E - E[0]) - W - jumps).max(), np.abs(W).max(), r.work[-1]


def test_flexible_slew_with_trolley_mass_energy_equals_drive_work(t8063):
    # the T8063 (20 modes + static corrections, 1 % damping, its work metered) with a
    # 5 t trolley running out while the jib accelerates to the top slewing speed and the
    # rope is paid out; trapezoidal Newmark (no numerical dissipation)
    slew = JerkLimited(0.0, np.pi / 4, OMEGA_TOP, 0.02, 0.02, t_start=0.5)
    model = crane(t8063, M_T, slew)
    r = run(model.parts, model.mesh, 6.0, 0.02, newmark(), output_every=25)
    err, W, work = _balance(r)
    assert W > 1e5 and abs(work["slew"]) > 1e4 and abs(work["trolley"]) > 1e3
    # the trapezoidal metering of the powers and of the damping at dt = 0.02 s and the
    # Newton tolerance: measured 2.3e-5 of the largest work (3.0e5 J), 7.2e-6 at
    # dt = 0.01 s (the metering error, ~2nd order); bound 1e-4. Leaving out the trolley's
    # share of the slew torque, m_T (r_P x r_P'')_z, breaks it by 1.4e4 J (4.7e-2)
    assert err < 1e-4 * W, (err, W)
