"""Slewing on the flexible T8063 (the reduced structure in the slewing frame,
docs/crane.md §7): statics at fixed slew angles against the full FE model turned to that
angle, the planar crane reproduced by a slew at rest, and the sizes of what the frame
neglects at the top slewing speed (measured, system.slewing.neglected_terms)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.motion.profiles import Constant
from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build
from cranedyn.structure.assembly import gravity_load, nodal_load
from cranedyn.structure.model import NDOF_NODE
from cranedyn.structure.solve import static_solve
from cranedyn.system import CraneModel, RopeMesh, run, static_start
from cranedyn.system.slewing import neglected_terms, rotation_z

OMEGA_TOP = 0.8 * 2 * np.pi / 60  # T8063 top slewing speed [rad/s]


@pytest.fixture(scope="module")
def setup():
    return build(builtin_scenario("paper-straight"))


def _static(setup, theta, x_T=40.0, L=40.0):
    p = dataclasses.replace(
        setup.parts,
        trolley_law=Constant(x_T),
        rope_length=Constant(L),
        slew_law=None if theta is None else Constant(theta),
    )
    model = CraneModel(p, RopeMesh.initial(L, p.rule, round(L / p.rule.Ls)))
    ws = model.workspace()
    return ws, static_start(ws)


@pytest.mark.parametrize("theta", [0.7, np.pi / 2, 2.5])
def test_statics_at_a_fixed_slew_angle_equal_the_full_model_turned(setup, theta):
    ws0, s0 = _static(setup, None)
    ws, s = _static(setup, theta)
    n = ws.n_struct
    R = rotation_z(theta)
    # the structure's state in the slewing frame is that of the planar crane, the rope
    # hangs from the turned trolley point (the equations are those of the planar crane
    # turned by R: equal to round-off, measured 4e-21 relative at 2.5 rad)
    eta0, eta = s0.q[:n], s.q[:n]
    assert np.max(np.abs(eta - eta0)) <= 1e-9 * np.max(np.abs(eta0))
    hook0 = ws0.rope.positions(s0.q[n:])[-1]
    hook = ws.rope.positions(s.q[n:])[-1]
    np.testing.assert_allclose(hook, R @ hook0, atol=1e-9)
    np.testing.assert_allclose(s.lam, R @ s0.lam, rtol=1e-9, atol=1e-6)
    # against the full FE model: its static response to gravity and the rope's pull at
    # the trolley station, turned by R, at the jib tip (the crane: R J_tip eta). The
    # reduced basis holds the static responses to vertical track loads and to gravity,
    # so the only difference is the as-built shift and the basis' round-off
    st = setup.parts.structure
    model = st.model
    base = st.base  # the reduced structure under the as-built shift
    pull = R.T @ s.lam  # the force on the structure [N], in the slewing frame
    nodes, w, _ = model.track.point_weights(40.0)
    f = gravity_load(model)
    for node, wk in zip(nodes, w):
        nodal_load(model, int(node), force=wk * pull, f=f)
    u = static_solve(model, f).u
    # the jib tip and the mast's top (the mast's response to the same jib load)
    for point in ("jib_tip", "mast_top"):
        nodes_p, w_p = model.point(point)
        u_p = sum(wk * u[NDOF_NODE * k : NDOF_NODE * k + 3] for k, wk in zip(nodes_p, w_p))
        _, J_p = base.point_jacobian(point)
        crane_p = R @ (J_p @ eta)  # the crane's displacement there, inertial frame
        # measured: |difference| / |u| = 1e-10 at the jib tip, 8e-11 at the mast top
        # (0.49 m sway under the counterweight moment; the static responses to
        # track loads and gravity are in the basis' span: exact up to round-off); 1e-6
        # of the deflection (2.3 m at the tip)
        np.testing.assert_allclose(crane_p, R @ u_p, atol=1e-6 * np.linalg.norm(u_p))


@pytest.mark.parametrize("law", [Constant(0.0)])
def test_zero_slew_reproduces_paper_straight_exactly(setup, law):
    # the first 3 s of paper-straight (trolley accelerating, rope shortening) with no
    # slewing law and with theta(t) = 0: bitwise equal states
    out = []
    for slew in (None, law):
        p = dataclasses.replace(setup.parts, slew_law=slew)
        out.append(
            run(p, setup.mesh, 3.0, setup.scenario.solver.dt, setup.scheme, options=setup.options)
        )
    a, b = out
    assert len(a.states) == len(b.states) > 50
    for (_, sa), (_, sb) in zip(a.states, b.states):
        assert np.array_equal(sa.q, sb.q) and np.array_equal(sa.v, sb.v)
        assert np.array_equal(sa.lam, sb.lam)


@pytest.mark.slow  # ~10 s (30 s on a loaded machine): 4 dense 380x380 eigenproblems, 5 FE solves
def test_neglected_terms_at_top_slewing_speed(setup):
    # measured on the T8063 (n_modes = 100 + static corrections) at 0.8 rpm and 0.02
    # rad/s^2 (docs/crane.md §7.4); the bounds are 2-3x the measured values, so a change
    # of the model that makes a neglected term matter fails here
    m = neglected_terms(setup.parts.structure, OMEGA_TOP, 0.02)
    assert m["mast_Iz_share"] < 0.01  # measured 0.0039: the still mast's inertia
    assert m["mast_load_share"] < 0.1  # measured 0.058 (mostly its torsional inertia)
    assert m["freq_shift"] < 0.02  # measured 0.0082: what the kept terms do
    assert m["mast_freq_shift"] < 2e-3  # measured 6.1e-4: the mast's wrong share of it
    assert m["rotary_freq_shift"] < 1e-6  # measured 2.4e-7: Omega x psi terms
    assert m["mast_anisotropy"] < 1e-4  # measured 8.3e-6: the square lattice mast


def test_slew_terms_are_the_kinetic_energy_of_the_turning_structure(setup):
    # T = 1/2 V^T M V with V = Phi eta' + W (S Phi eta + a) over the full FE model's
    # DoFs (consistent mass M, S = e_z x on the translations, a the rigid rotation field;
    # system.slewing), against the modal form 1/2 eta'^2 + SlewTerms.kinetic_extra, and
    # H = dT/dW and dH/dt against central differences
    from cranedyn.system.slewing import dof_fields, slew_terms

    st = setup.parts.structure
    terms = slew_terms(st)
    M, S, a = dof_fields(st.model)
    Phi = np.asarray(st.Phi)
    rng = np.random.default_rng(7)
    n = Phi.shape[1]
    eta = 1e-2 * rng.standard_normal(n) * np.sqrt(np.abs(st.eta_gravity) + 1.0)
    etad, etadd = rng.standard_normal(n), rng.standard_normal(n)

    def T_full(w, e, ed):
        V = Phi @ ed + w * (S @ (Phi @ e) + a)
        return 0.5 * V @ (M @ V)

    for w in (0.0, OMEGA_TOP, -0.3):
        modal = 0.5 * etad @ etad + terms.kinetic_extra(w, eta, etad)
        assert modal == pytest.approx(T_full(w, eta, etad), rel=1e-10)
        h = 1e-4  # T is quadratic in W: the central difference is exact up to round-off
        H_fd = (T_full(w + h, eta, etad) - T_full(w - h, eta, etad)) / (2 * h)
        assert terms.angular_momentum(w, eta, etad) == pytest.approx(H_fd, rel=1e-7)
    # dH/dt along eta(t) = eta + t etad + t^2/2 etadd, W(t) = W0 + t Wd
    w0, wd, h = OMEGA_TOP, 0.01, 1e-4

    def H_at(t):
        e, ed = eta + t * etad + 0.5 * t * t * etadd, etad + t * etadd
        return terms.angular_momentum(w0 + t * wd, e, ed)

    rate = terms.angular_momentum_rate(w0, wd, eta, etad, etadd)
    assert rate == pytest.approx((H_at(h) - H_at(-h)) / (2 * h), rel=1e-6)
