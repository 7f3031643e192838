"""Hook and payload under a slewing jib (the rigid option): the steady conical deflection
of the double pendulum at constant slew speed against its closed form, and the energy
balance of a slewing start step by step with the slewing drive's work.

Closed form (steady rotation at W about the mast, trolley at radius r; hook m1 on the
rope of stretched length L1, payload m2 with its centre l2 below the hook, a cube: its
second moment is isotropic, so the centrifugal field has no moment about its centre).
In the frame turning with the jib every mass is at rest under gravity and m W^2 rho;
the lower body hangs along its sling pyramid's axis, the rope along the resultant of
both:

    tan th2 = W^2 rho2 / g,   tan th1 = W^2 (m1 rho1 + m2 rho2) / ((m1 + m2) g),
    rho1 = r + L1 sin th1,    rho2 = rho1 + l2 sin th2,
    L1 = L1_rest (1 + (T1 - T1_rest) / EA),  T1 = (m1 + m2) g / cos th1 (the rope's stretch).

The start: the rotating system's equilibrium (forces - W^2 M P x = 0, P the horizontal
projection of every 3-vector coordinate, solved as the payload's statics) with the
velocities of the rigid rotation, W e_z x (every 3-vector). The run uses the crane's own
slewing (the trolley point turned by the slew law): if that or the coupling were wrong,
the state would leave the cone.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import fsolve

from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import consistent_state, simulate
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.integrate.system import Forces
from cranedyn.motion.profiles import Constant, FunctionLaw, Trapezoidal
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh
from cranedyn.system.payload import (
    PayloadEnergyAccounts,
    PayloadSpec,
    RigidBody,
    Sling,
    StructuredPayloadSystem,
)

from . import rig

M1, M2 = 1000.0, 2000.0  # hook, payload [kg]
L1 = 5.0  # rope [m]
A = 0.6  # the cube's edge [m]
SLINGS = tuple(Sling((sx * A / 2, sy * A / 2, A / 2), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))


def _slewing_system(law) -> StructuredPayloadSystem:
    p = CraneParts(
        RigidTrack(rig.H), rig.ROPE, Constant(rig.X_T), Constant(L1), M1,
        rule=RemeshRule(L1), slew_law=law,
    )  # fmt: skip
    crane = CraneModel(p, RopeMesh.initial(L1, p.rule, 2))
    return StructuredPayloadSystem(crane, PayloadSpec(RigidBody.box(M2, (A, A, A)), SLINGS))


class _Rotating:
    """The payload system in the frame turning at W [rad/s] about z: the centrifugal
    load W^2 M P x added to the forces (F - W^2 M P x, tangent K - W^2 M P)."""

    def __init__(self, system: StructuredPayloadSystem, w: float):
        self.system, self.w2 = system, w * w
        self.P = np.tile([1.0, 1.0, 0.0], system.ndof // 3)
        self.MP = system.mass(0.0) @ sp.diags(self.P)

    def __getattr__(self, name):
        return getattr(self.system, name)

    def forces(self, t, x, v, load_factor=1.0):
        f = self.system.forces(t, x, v, load_factor)
        return Forces(f.F - self.w2 * (self.MP @ x), f.K - self.w2 * self.MP, f.C)


def _cone(w, L1_rest, T1_rest, l2, EA):
    """(th1, th2) [rad] of the closed form (module docstring)."""
    g, r = rig.G, rig.X_T

    def res(th):
        t1, t2 = th
        L = L1_rest * (1 + ((M1 + M2) * g / np.cos(t1) - T1_rest) / EA)
        rho1 = r + L * np.sin(t1)
        rho2 = rho1 + l2 * np.sin(t2)
        return [
            np.tan(t2) - w * w * rho2 / g,
            np.tan(t1) - w * w * (M1 * rho1 + M2 * rho2) / ((M1 + M2) * g),
        ]

    return fsolve(res, [0.05, 0.05], xtol=1e-14)


def test_constant_slew_speed_holds_the_double_pendulum_on_its_closed_form_cone():
    w = 0.2  # [rad/s]: W^2 r / g = 0.08, cone angles ~ 0.09 rad
    law = FunctionLaw(
        lambda t: (w * np.asarray(t), np.full(np.shape(t), w), np.zeros(np.shape(t))),
        t_start=0.0,
        t_end=np.inf,
    )
    sys_ = _slewing_system(law)
    rest = _slewing_system(None).static_start()
    node_rest = rest.q[sys_.i_node : sys_.i_node + 3]
    top = np.array([rig.X_T, 0.0, rig.H])
    L1_rest = float(np.linalg.norm(node_rest - top))
    l2 = float(np.linalg.norm(node_rest - sys_.payload_pose(rest.q)[0]))
    th1, th2 = _cone(w, L1_rest, (M1 + M2) * rig.G, l2, rig.ROPE.EA)
    # the steady state: the turning frame's statics, then the rigid rotation's velocities
    x, _ = StructuredPayloadSystem._anchored_static(
        _Rotating(sys_, w), 0.0, None, 4, NewtonOptions()
    )
    X = x.reshape(-1, 3)
    v = (w * np.column_stack([-X[:, 1], X[:, 0], np.zeros(len(X))])).ravel()
    s0 = consistent_state(sys_, 0.0, x, v)
    h, t_end = 0.05, 6.0
    outs, _, _ = simulate(sys_, s0, t_end, h, generalized_alpha(0.8), output_every=2)
    for s in outs:
        c, sn = np.cos(w * s.t), np.sin(w * s.t)
        Rt = np.array([[c, sn, 0.0], [-sn, c, 0.0], [0.0, 0.0, 1.0]])  # R_z(-W t)
        hook = Rt @ s.q[sys_.i_node : sys_.i_node + 3]
        pay = Rt @ sys_.payload_pose(s.q)[0]
        d1 = hook - top
        d2 = pay - hook
        # the cone's angles in the jib's plane, nothing across it. Tolerance 5e-4 of
        # the angle: the rope's bending boundary layer sqrt(EI / T) / L1 = 1.2e-4, its
        # mass 5e-5 of the hook's, the scheme's error on the circular motion
        # (W h)^2 = 1e-4, the stretch formula's T1 ~ 1e-5 (measured: the turning
        # statics on the closed form to 1.3e-7, the run within 7.6e-5)
        assert np.arctan2(d1[0], -d1[2]) == pytest.approx(th1, rel=5e-4)
        assert np.arctan2(d2[0], -d2[2]) == pytest.approx(th2, rel=5e-4)
        assert abs(d1[1]) < 1e-3 * abs(d1[0]) and abs(d2[1]) < 1e-3 * abs(d2[0])
    # the cone is not the hanging position: 0.4 m out at the hook, 0.7 m at the payload
    assert th1 > 0.08 and th2 > th1


def test_slewing_start_balances_energy_with_the_slewing_drives_work_every_step():
    # the jib accelerates to 0.1 rad/s in 2 s and runs on: the payload swings, the slewing
    # drive's work (torque x rate, with the structure's and the rope's pull) changes the
    # energy of crane and bodies. With the trapezoidal rule (rho_inf = 1: no numerical
    # dissipation) each step's E1 - E0 - W is the work meter's trapezoidal error,
    # O(h^2) of the step's work, and Newton's tolerance (~1e-2 J, tol_q 1e-6 m x
    # forces 3e4 N); their sum over the run stays below 1e-4 of the drive's work
    # (measured 0.55 J of 1.9e4 J: 3e-5; the crane's account alone misses 1.4e4 J).
    law = Trapezoidal(0.0, 0.4, v_max=0.1, a_max=0.05, t_start=0.0)
    sys_ = _slewing_system(law)
    st = sys_.static_start()
    acc = PayloadEnergyAccounts()
    h = 0.02
    outs, _, _ = simulate(sys_, st, 4.0, h, generalized_alpha(1.0), output_every=1, step_check=acc)
    a = [acc.account(sys_, s) for s in outs]
    P = np.array([ai[2]["slew"] + ai[2]["trolley"] + ai[2]["hoist"] for ai in a])
    E = np.array([ai[0] for ai in a])
    W = np.concatenate([[0.0], np.cumsum(0.5 * h * (P[1:] + P[:-1]))])
    res = E - E[0] - W
    W_slew = np.max(np.abs(W))
    assert W_slew > 500.0  # the drive did work: the turning crane's kinetic energy
    assert np.max(np.abs(res)) < 1e-4 * W_slew
    steps = np.diff(res)
    assert np.max(steps) < 0.05  # no step gains beyond Newton's tolerance (measured 0.018 J)
