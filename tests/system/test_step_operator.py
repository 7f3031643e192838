"""The crane's step operator: its one-call step residual (``saddle_residual``) against
the same equations composed from ``mass_times`` / ``forces`` / ``constraints``, and
both against the sparse ``MechanicalSystem`` API (mass, forces, constraints)."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate.dynamics import _saddle_residual
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.scenario.build import reduced_t8063
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh, static_start

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
# The three evaluations sum the same terms in different orders (and the sparse API
# through scipy's products): they agree to round-off of the largest term, ~1e-16
# relative; 1e-12 leaves room for the sums yet catches any missing or wrong term.
ROUND_OFF = 1e-12


@pytest.fixture(scope="module")
def t8063():
    return reduced_t8063(20, True, 0.01)


def crane(structure, trolley_mass=0.0):
    # trolley running out and rope paid out at t = 3 s: the top element slides (ALE terms)
    p = CraneParts(
        structure,
        ROPE,
        ConstantSpeed(14.0, 1.0, ramp=2.0),
        ConstantSpeed(30.0, 0.5, ramp=2.0),
        3000.0,
        trolley_mass=trolley_mass,
        rule=RemeshRule(2.0),
    )
    model = CraneModel(p, RopeMesh.initial(30.0, p.rule))
    st = static_start(model)
    rng = np.random.default_rng(0)
    n = model.ndof
    x = st.q + 1e-3 * rng.normal(size=n)
    v = 0.1 * rng.normal(size=n)
    qdd = rng.normal(size=n)
    lam = st.lam + 10.0 * rng.normal(size=3)
    return model, x, v, qdd, lam


def composed(op, model, t, qdd, x, v, lam, bp):
    F, _ = op.forces(x, v)
    phi, G = op.constraints(x, v)
    R = np.empty(model.ndof + 3)
    fmax, qmax = _saddle_residual(op.mass_times(qdd), F, G, lam, phi, bp, x, R)
    return R, fmax, qmax


def sparse_api(model, t, qdd, x, v, lam, bp):
    f = model.forces(t, x, v)
    con = model.constraints(t, x, v)
    R1 = model.mass(t) @ qdd + f.F + con.jac.T @ lam
    return np.concatenate([R1, con.phi / bp])


@pytest.mark.parametrize("which", ["rigid", "t8063"])
def test_one_call_residual_equals_the_composed_equations(which, t8063):
    structure = RigidTrack(66.5) if which == "rigid" else t8063
    model, x, v, qdd, lam = crane(structure)
    t, bp = 3.0, 2.5e-5
    op = model.step_operator(t)
    assert model.rope.moving_elements(t).size  # the ALE path is exercised
    R, fmax, qmax, tangent = op.saddle_residual(qdd, x, v, lam, bp, True)
    Rc, fmax_c, qmax_c = composed(model.step_operator(t), model, t, qdd, x, v, lam, bp)
    Rs = sparse_api(model, t, qdd, x, v, lam, bp)
    scale = max(fmax, np.abs(R[-3:]).max())
    assert np.abs(R - Rc).max() <= ROUND_OFF * scale
    assert np.abs(R - Rs).max() <= ROUND_OFF * scale
    assert (fmax, qmax) == pytest.approx((fmax_c, qmax_c), rel=ROUND_OFF)
    # forces-only evaluation: the same residual; the tangent kept for the Jacobian
    R0 = op.saddle_residual(qdd, x, v, lam, bp, False)[0]
    assert np.array_equal(R0, R)
    assert tangent.absmax() == pytest.approx(np.abs(model.forces(t, x, v).K).max(), rel=ROUND_OFF)


def test_a_trolley_mass_takes_the_general_path(t8063):
    model, x, v, qdd, lam = crane(t8063, trolley_mass=5000.0)
    assert model.step_operator(3.0).saddle_residual(qdd, x, v, lam, 2.5e-5, False) is None
