"""The rigid-body representation and the exact tangents (quick checks, no time loop).

- the equimomental point set has the body's mass, centre and inertia tensor exactly;
- a body point's barycentric weights reproduce it under any rigid motion (large turns
  included) and the pose recovered from the points is the motion's;
- dF/dx of bars, pin and slings (taut, in the blend and slack) against central
  differences of F: the difference quotient's error is O(dx^2 F''') ~ 1e-9 of max |K|
  at dx = 1e-6 m (measured ~1e-9), bound 1e-6.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from cranedyn.system.payload import HookBlock, PayloadSpec, RigidBody, Sling

from . import rig


def test_equimomental_points_carry_mass_centre_and_inertia():
    J = np.array([[900.0, 40.0, -25.0], [40.0, 700.0, 10.0], [-25.0, 10.0, 400.0]])
    body = RigidBody(1500.0, tuple(map(tuple, J)))
    a = body.offsets
    np.testing.assert_allclose(a.sum(axis=0), 0.0, atol=1e-12)
    E = body.mass / 4 * a.T @ a
    np.testing.assert_allclose(np.trace(E) * np.eye(3) - E, J, rtol=1e-12, atol=1e-10)
    box = RigidBody.box(12.0, (1.0, 2.0, 3.0))
    np.testing.assert_allclose(np.diag(box.inertia_matrix), [13.0, 10.0, 5.0], rtol=1e-14)


def test_body_rejects_inertia_without_volume():
    with pytest.raises(ValueError, match="smaller than the sum of the other two"):
        RigidBody(10.0, ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 2.0)))  # a flat disc's J
    with pytest.raises(ValueError, match="mass"):
        RigidBody.box(-1.0, (1.0, 1.0, 1.0))


@pytest.mark.parametrize("rotvec", [[0.0, 0.0, 3.1], [2.0, -1.5, 0.7], [0.0, 3.0, 0.0]])
def test_rigid_motion_weights_and_pose_are_exact_for_large_turns(rotvec):
    body = RigidBody.box(2000.0, (6.0, 0.5, 0.4))
    R = Rotation.from_rotvec(rotvec)
    c = np.array([3.0, -2.0, 10.0])
    pts = c + R.apply(np.array(body.offsets))
    p = np.array([2.5, 0.2, 0.2])  # a sling point, outside the tetrahedron
    w = body.weights(p)
    np.testing.assert_allclose(w @ pts, c + R.apply(p), atol=1e-12)
    spec = PayloadSpec(body, (Sling(tuple(p), 3.0, 1e7),))
    sys = rig.system(5.0, 1000.0, spec)
    x = np.zeros(sys.ndof)
    x[sys.start[0] :] = pts.ravel()
    c_fit, R_fit = sys.pose(x, 0)
    np.testing.assert_allclose(c_fit, c, atol=1e-12)
    assert (R_fit * R.inv()).magnitude() < 1e-12


def _fd_check(sys, x, v):
    K = sys.forces(0.0, x, v).K.toarray()
    Kfd = np.empty_like(K)
    dx = 1e-6
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = dx
        Kfd[:, j] = (sys.forces(0.0, x + e, v).F - sys.forces(0.0, x - e, v).F) / (2 * dx)
    assert np.max(np.abs(K - Kfd)) < 1e-6 * np.max(np.abs(K))


def test_tangent_matches_central_differences_point_hook():
    body = RigidBody.box(2000.0, (4.0, 1.0, 1.0))
    slings = tuple(Sling((sx * 2.0, sy * 0.5, 0.5), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    sys = rig.system(5.0, 1000.0, PayloadSpec(body, slings, yaw=2.5))
    x = sys.static_start(load_steps=2).q
    rng = np.random.default_rng(1)
    # a perturbed state turned far from the start: taut, blended and slack slings
    x = x.copy()
    pts = sys.points(x, 0)
    c = pts.mean(axis=0)
    R = Rotation.from_rotvec([0.3, -0.2, 2.0])
    x[sys.start[0] :] = (c + R.apply(pts - c)).ravel() + 1e-3 * rng.standard_normal(12)
    N = sys.sling_tensions(x)
    assert np.any(N == 0.0) and np.any(N > 0.0)  # slack and taut branches exercised
    _fd_check(sys, x, 1e-2 * rng.standard_normal(x.size))


def test_tangent_matches_central_differences_hook_block():
    hook = HookBlock(
        RigidBody.box(800.0, (3.0, 0.3, 0.4)),
        rope_point=(0.0, 0.0, 0.2),
        hook_points=((-1.2, 0.0, -0.2), (1.2, 0.0, -0.2)),
    )
    body = RigidBody.box(3000.0, (6.0, 0.5, 0.5))
    slings = (Sling((-1.2, 0.0, 0.25), 2.0, 5e7, 0), Sling((1.2, 0.0, 0.25), 2.0, 5e7, 1))
    sys = rig.system(5.0, 0.0, PayloadSpec(body, slings, hook=hook))
    x = sys.static_start(load_steps=2).q
    rng = np.random.default_rng(2)
    _fd_check(sys, x + 1e-3 * rng.standard_normal(x.size), 1e-2 * rng.standard_normal(x.size))


def test_hook_block_needs_the_rope_node_massless():
    hook = HookBlock(RigidBody.box(800.0, (1.0, 1.0, 1.0)))
    spec = PayloadSpec(RigidBody.box(100.0, (1.0, 1.0, 1.0)), (Sling((0, 0, 0.5), 1.0, 1e7),), hook)
    with pytest.raises(ValueError, match="hook_mass"):
        rig.system(5.0, 1000.0, spec)


@pytest.mark.parametrize("with_block", [False, True])
def test_structured_step_equals_the_sparse_path(with_block):
    # the crane's banded step with the bodies coupled by the rank-3 update solves the
    # same equations as the sparse LU path: with full Newton the same iterates up to
    # round-off of the two factorisations (measured 1e-14 m after 10 steps; bound 1e-10 m)
    from cranedyn.integrate import generalized_alpha
    from cranedyn.integrate.dynamics import simulate
    from cranedyn.integrate.newton import NewtonOptions
    from cranedyn.system.payload import PayloadSystem, StructuredPayloadSystem

    body = RigidBody.box(2000.0, (4.0, 1.0, 1.0))
    slings = tuple(Sling((sx * 2.0, sy * 0.5, 0.5), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    hook = HookBlock(RigidBody.box(800.0, (1.0, 1.0, 1.0))) if with_block else None
    spec = PayloadSpec(body, slings, hook=hook)
    finals = []
    for cls in (PayloadSystem, StructuredPayloadSystem):
        sys = cls(rig.crane(5.0, 0.0 if with_block else 1000.0), spec)
        st = sys.static_start(load_steps=2)
        w = [np.array([0.03, 0.04, 0.2])]
        s0 = rig.swing_state(
            sys, st, np.array([0.0, -0.02, 0.01]), [np.zeros(3), *w] if hook else w
        )
        opts = NewtonOptions(reuse_jacobian=False)
        _, last, _ = simulate(sys, s0, 0.5, 0.05, generalized_alpha(0.8), opts)
        finals.append(last)
    np.testing.assert_allclose(finals[1].q, finals[0].q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(finals[1].lam, finals[0].lam, rtol=1e-10)
