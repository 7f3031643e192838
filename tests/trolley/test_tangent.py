"""The driven trolley's step Jacobian against central differences of its residual
(system/trolley_crane.py, docs/trolley.md §3): every block, the s_T row and column
(track tangent, the interpolated mode shapes' derivative J' on the flexible jib, the
trolley mass's transport terms, the drive's and the rolling resistance's derivatives,
d(Phi_x^T lambda)/dx) included."""

import numpy as np
import pytest

from cranedyn.motion.profiles import Constant
from cranedyn.system import CraneParts, RemeshRule, RopeMesh
from cranedyn.system.track import RigidTrack
from cranedyn.system.trolley_crane import TrolleyCrane, TrolleyStepOperator
from cranedyn.system.trolley_drive import TrolleyDrive, trolley_speed_command
from cranedyn.system.winch import WinchDrive

from . import rig


def _model(structure):
    rule = RemeshRule(2.0)
    parts = CraneParts(
        structure, rig.ROPE, Constant(14.3), Constant(10.0), 1000.0, trolley_mass=500.0, rule=rule
    )
    motor = WinchDrive(
        drum_radius=0.2, drum_inertia=1.0, motor_inertia=0.01, gear_ratio=10.0,
        rated_torque=500.0, base_speed=100.0, kp=300.0, ki=900.0, brake_torque=100.0,
        brake_slip_speed=0.05, command=trolley_speed_command((1.0, 2.0), (0.0, 0.6), 0.2),
    )  # fmt: skip
    return TrolleyCrane(parts, RopeMesh.initial(10.0, rule, 5), TrolleyDrive(motor, 0.02, 0.05))


def _check(model, tol):
    state, sys_ = model.static_state()
    rng = np.random.default_rng(1)
    n = model.ndof
    x = state.q + 1e-3 * rng.standard_normal(n)
    x[-1] = state.q[-1] + 0.01  # inside one track segment
    v = 0.1 * rng.standard_normal(n)
    v[-1] = 0.03  # on the brake's and the rolling law's slopes (v_eps = 0.05 m/s)
    qdd = rng.standard_normal(n)
    lam = state.lam + 10.0 * rng.standard_normal(3)
    op = TrolleyStepOperator(sys_, 0.7)  # brake engaged (t < 1 s: the command is held at 0)

    def R(*args):
        return op.evaluate(*args, 1.0, False)[0]

    tan = op.evaluate(qdd, x, v, lam, 1.0, True)[3]
    A00, A10, A01 = (op.jacobian_matrix(tan, gp, bp) for gp, bp in ((0, 0), (1, 0), (0, 1)))
    # (arg index, analytic block (rows, cols), step)
    blocks = (
        (0, A00[:n, :n], 1e-6, slice(0, n)),  # d/dx''
        (2, (A10 - A00)[:n, :n], 1e-6, slice(0, n)),  # d/dv
        (1, (A01 - A00)[:n, :n], 1e-6, slice(0, n)),  # d/dx
        (3, A00[:n, n:], 1e-3, slice(0, n)),  # d/dlambda
        (1, A00[n:, :n], 1e-6, slice(n, n + 3)),  # Phi_x
    )
    args0 = (qdd, x, v, lam)
    for k, A, h0, rows in blocks:
        fd = np.zeros_like(A)
        for j in range(A.shape[1]):
            a = [np.array(u, float) for u in args0]
            b = [np.array(u, float) for u in args0]
            h = h0 * max(1.0, abs(a[k][j]))
            a[k][j] += h
            b[k][j] -= h
            fd[:, j] = ((R(*a) - R(*b)) / (2.0 * h))[rows]
        err = np.abs(fd - A).max()
        assert err < tol * max(1.0, np.abs(A).max()), (k, err, np.abs(A).max())
        # the new row and column on their own (they are a small part of max |A|)
        assert np.abs(fd[-1] - A[-1]).max() < tol * max(1.0, np.abs(A[-1]).max()) * 10, k
        assert np.abs(fd[:, -1] - A[:, -1]).max() < tol * max(1.0, np.abs(A).max()), k


def test_tangent_on_the_rigid_track():
    """Central differences, relative step 1e-6: truncation ~ h^2 |R'''| and round-off
    ~ eps |R| / h = 2e-10 of the largest entry (the rope's 1.9e7 N/m stiffness).
    Measured 1.4e-10 (x), 6e-10 (x''), the s_T row 1.3e-6 absolute; bound 1e-8."""
    _check(_model(RigidTrack(20.0)), 1e-8)


@pytest.mark.slow  # the T8063's 20 modes + static corrections (~5-10 s to build when cold)
def test_tangent_on_the_flexible_t8063():
    """The same on the reduced T8063 (J, J' of the interpolated mode shapes at s_T):
    measured 1.3e-9 (x), 2.7e-9 (x''); bound 1e-8."""
    from cranedyn.scenario.build import reduced_t8063

    _check(_model(reduced_t8063(20, True, 0.01)), 1e-8)


def test_the_brake_is_engaged_where_the_tangent_is_checked():
    m = _model(RigidTrack(20.0))
    assert m.drive.motor.brake_engaged(0.7) and m.drive.motor.brake_torque > 0
