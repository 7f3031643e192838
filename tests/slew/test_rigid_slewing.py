"""Slewing on the rigid structure option: the rope and hook swing in 3D under a rigid jib
turning about z (docs/crane.md §7). References: the linearised rotating spherical
pendulum (frequencies), a tightly solved ODE of a rigid pendulum under a point moving on
a circle (a full 3D motion), and the planar crane (a slew law at rest)."""

import numpy as np
import pytest
from scipy.optimize import least_squares

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed, JerkLimited
from cranedyn.system import CraneParts, RemeshRule, RigidTrack, RopeMesh, run
from cranedyn.system.slewing import rotation_z

from .pendulum import lean_angle, moving_point_pendulum, rotating_pendulum_frequencies

H = 66.5  # track height [m]
G = 9.81
OMEGA_TOP = 0.8 * 2 * np.pi / 60  # T8063 top slewing speed 0.8 rpm [rad/s]
# a light rope (rho / 1000: 0.07 kg on 30 m against a 3000 kg hook) so that the rope is
# the massless rod of the references; its axial stretch m g / EA = 1.9e-3 is put into
# the reference length
LIGHT = CableSection.circular(radius=0.01, E=50e9, rho=7.85)
M_HOOK = 3000.0  # [kg]
L_ROPE = 30.0  # free rope length [m]
L_EFF = L_ROPE * (1 + M_HOOK * G / LIGHT.EA)  # the stretched pendulum length [m]


def _rope_chord(ws, s):
    """(top node, hook) positions [m] of a recorded state."""
    pos = ws.rope.positions(s.q[ws.n_struct :])
    return pos[0], pos[-1]


def test_rotating_pendulum_frequencies_split_by_coriolis():
    # fixed rope, trolley at 40 m, the jib ramped (30 s, jerk-limited) to the top speed
    # 0.8 rpm and then turning steadily: in the turning frame the hook oscillates about
    # its outward lean phi0 with the two frequencies of the linearised rotating spherical
    # pendulum, w0 -+ W split by the Coriolis coupling (0.488 and 0.655 rad/s)
    r = 40.0
    ramp = 30.0
    p = CraneParts(
        RigidTrack(H),
        LIGHT,
        Constant(r),
        Constant(L_ROPE),
        M_HOOK,
        rule=RemeshRule(3.0),
        slew_law=ConstantSpeed(0.0, OMEGA_TOP, ramp=ramp),
    )
    res = run(p, RopeMesh.initial(L_ROPE, p.rule, 10), 120.0, 0.02, generalized_alpha(0.8),
              output_every=5)  # fmt: skip
    assert not res.events
    t, a, b = [], [], []
    for ws, s in res.states:
        top, hook = _rope_chord(ws, s)
        d = rotation_z(-p.slew_law(s.t)[0]) @ (hook - top)  # in the turning frame
        t.append(s.t)
        a.append(np.arctan2(d[0], -d[2]))  # radial sway
        b.append(np.arcsin(d[1] / np.linalg.norm(d)))  # tangential sway
    t, a, b = np.array(t), np.array(a), np.array(b)
    w1, w2 = rotating_pendulum_frequencies(r, L_EFF, OMEGA_TOP, G)
    sel = t > ramp + 2.0  # steady turning
    ts, As, Bs = t[sel] - t[sel][0], a[sel], b[sel]

    def misfit(x):
        wa, wb, a0, *c = x
        modes = np.array([np.cos(wa * ts), np.sin(wa * ts), np.cos(wb * ts), np.sin(wb * ts)])
        return np.concatenate([a0 + np.array(c[:4]) @ modes - As, np.array(c[4:]) @ modes - Bs])

    fit = least_squares(misfit, [1.01 * w1, 0.99 * w2, As.mean()] + [0.01] * 8, x_scale="jac")
    wa, wb, a0 = fit.x[:3]
    # measured: 1.7e-5 and 1.0e-5; the sway amplitude 0.027 rad shifts a pendulum's
    # frequency by ~a^2/16 = 4.5e-5 and generalized-alpha's period error at w h = 0.013
    # is ~(w h)^2/12 = 1.4e-5: 1e-4 bounds both with margin, while the split itself is
    # 2 W / w0 = 29 % (a planar or Coriolis-free model fails by far)
    assert abs(wa / w1 - 1) < 1e-4 and abs(wb / w2 - 1) < 1e-4, (wa, w1, wb, w2)
    # the mean radial lean = the centrifugal equilibrium (measured 4e-8 rad)
    assert a0 == pytest.approx(lean_angle(r, L_EFF, OMEGA_TOP, G), abs=1e-6)
    assert np.max(np.abs(fit.fun)) < 1e-5  # two modes describe the motion (measured 8e-8)


def _circle_point(trolley, slew):
    """The rope's top point R_z(theta) (x_T, 0, H) with its velocity and acceleration."""

    def point(t):
        (x, xd, xdd), (th, w, wd) = trolley(t), slew(t)
        e, n = np.array([np.cos(th), np.sin(th), 0.0]), np.array([-np.sin(th), np.cos(th), 0.0])
        r = x * e + np.array([0.0, 0.0, H])
        v = xd * e + x * w * n
        acc = (xdd - x * w * w) * e + (2 * xd * w + x * wd) * n
        return r, v, acc

    return point


def test_full_3d_motion_against_rigid_pendulum_ode():
    # a 90 degree slew (jerk-limited, 0.8 rpm top speed) while the trolley runs in from
    # 40 m to 25 m: the hook swings radially and tangentially by up to ~2 m; the same
    # motion of a point mass on a rigid rod (moving_point_pendulum, rtol 1e-10)
    slew = JerkLimited(0.0, np.pi / 2, OMEGA_TOP, 0.03, 0.02, t_start=1.0)
    trolley = JerkLimited(40.0, 25.0, 0.8, 0.3, 0.3, t_start=3.0)
    p = CraneParts(
        RigidTrack(H), LIGHT, trolley, Constant(L_ROPE), M_HOOK, rule=RemeshRule(3.0),
        slew_law=slew,
    )  # fmt: skip
    dt = 0.01
    res = run(p, RopeMesh.initial(L_ROPE, p.rule, 10), 40.0, dt, generalized_alpha(0.8),
              output_every=10)  # fmt: skip
    assert not res.events
    t = np.array([s.t for _, s in res.states])
    hook = np.array([_rope_chord(ws, s)[1] for ws, s in res.states])
    ref = moving_point_pendulum(_circle_point(trolley, slew), L_EFF, hook[0], np.zeros(3), t, G)
    swing = np.max(np.linalg.norm(hook - _top_path(trolley, slew, t, L_EFF), axis=1))
    assert swing > 1.0  # a real 3D swing (measured ~2 m)
    err = np.max(np.linalg.norm(hook - ref, axis=1))
    # measured 5.6 mm at dt = 0.01 s (5.3 mm at 0.005 s: not the time step) and 0.65 mm
    # with a 10x stiffer rope: the elastic rope's stretch, whose tension varies with the
    # swing (static stretch m g L / EA = 57 mm), not the slewing; 1 cm bounds it
    assert err < 1e-2, err


def _top_path(trolley, slew, t, L):
    """The hook's position if it hung plumb under the moving top point [m] (nt, 3)."""
    pt = _circle_point(trolley, slew)
    return np.array([pt(ti)[0] - np.array([0.0, 0.0, L]) for ti in t])


@pytest.mark.parametrize("law", [None, Constant(0.0)])
def test_slew_at_rest_reproduces_the_planar_crane_exactly(law):
    # the same run with no slewing law and with theta(t) = 0: bitwise equal states
    trolley = JerkLimited(14.0, 20.0, 1.0, 0.5, 0.5, t_start=0.5)
    hoist = JerkLimited(30.0, 26.0, 0.5, 0.5, 0.5, t_start=0.5)
    runs = []
    for slew in (None, law):
        p = CraneParts(
            RigidTrack(H), LIGHT, trolley, hoist, M_HOOK, rule=RemeshRule(3.0), slew_law=slew
        )
        runs.append(run(p, RopeMesh.initial(30.0, p.rule, 10), 8.0, 0.05, generalized_alpha(0.8)))
    (a, b) = runs
    assert len(a.states) == len(b.states)
    for (_, sa), (_, sb) in zip(a.states, b.states):
        assert np.array_equal(sa.q, sb.q) and np.array_equal(sa.lam, sb.lam)
    assert a.work[-1]["trolley"] == b.work[-1]["trolley"]
    assert a.work[-1]["hoist"] == b.work[-1]["hoist"]
