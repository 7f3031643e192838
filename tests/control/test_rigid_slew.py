"""The rigid slewing pendulum (control/rigid.py) against independent checks.

* its right-hand side against the Euler-Lagrange equations SymPy derives from the
  Lagrangian written in the inertial frame (no turning frame, no Coriolis algebra);
* the Jacobi integral (energy in the turning frame) at fixed length, fixed trolley
  and constant slew speed;
* the linearised rotating pendulum (Coriolis splits the sway pair into
  sqrt(g/L) +- Omega) and the relative equilibrium under constant slewing;
* a full slew + trolley + hoist motion against a tightly solved Cartesian ODE of a
  point mass on a rope of length L(t) under a point moving on the turning jib;
* no slewing: the planar plant's numbers exactly.
"""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq

from cranedyn.control import ClosedLoop
from cranedyn.control.drives import SLEW_LIMITS, DriveLimits, SpeedDrive
from cranedyn.control.rigid import slew_torque, slewing_pendulum_rhs

from ._cases import RIGID_TRACK

G = 9.81


def _lagrange_accels():
    """(a'', b'') as functions of (a, a', b, b', x, x', x'', L, L', L'', th, th', th'')
    from the Lagrangian of the point mass in the inertial frame."""
    t = sp.symbols("t")
    a, b, x, L, th = (sp.Function(n)(t) for n in ("a", "b", "x", "L", "th"))
    g = sp.Rational(981, 100)
    c, s = sp.cos(th), sp.sin(th)
    # slewing-frame point: trolley at radius x plus the rope L n(a, b); then R_z(theta)
    rr = x + L * sp.sin(a) * sp.cos(b)
    rt = L * sp.sin(b)
    p = sp.Matrix([c * rr - s * rt, s * rr + c * rt, -L * sp.cos(a) * sp.cos(b)])
    v = p.diff(t)
    lag = v.dot(v) / 2 - g * p[2]
    eqs = [sp.diff(lag.diff(q.diff(t)), t) - lag.diff(q) for q in (a, b)]
    syms = sp.symbols("a ad add b bd bdd x xd xdd L Ld Ldd th thd thdd")
    subs = {}
    for f, (s0, s1, s2) in zip(
        (a, b, x, L, th), (syms[0:3], syms[3:6], syms[6:9], syms[9:12], syms[12:15])
    ):
        subs[f.diff(t, 2)] = s2
        subs[f.diff(t)] = s1
        subs[f] = s0
    eqs = [sp.expand(e.subs(subs)) for e in eqs]
    # the equations are linear in (a'', b''): M (a'', b'') = rest, solved numerically
    M, rest = sp.linear_eq_to_matrix(eqs, [syms[2], syms[5]])
    args = [syms[i] for i in (0, 1, 3, 4, 6, 7, 8, 9, 10, 11, 12, 13, 14)]
    fM, fr = sp.lambdify(args, M, "numpy"), sp.lambdify(args, rest, "numpy")

    def accels(*v):
        return np.linalg.solve(np.array(fM(*v), float), np.array(fr(*v), float).ravel())

    return accels


def test_rhs_equals_the_inertial_lagrangian():
    """Tolerance 1e-10 relative: two algebraically equal expressions in double precision
    (values O(1), a few hundred operations)."""
    f = _lagrange_accels()
    rng = np.random.default_rng(3)
    for _ in range(40):
        a, ad, b, bd = rng.uniform(-0.6, 0.6, 4)
        x = (rng.uniform(5, 60), rng.uniform(-1, 1), rng.uniform(-0.6, 0.6))
        L = (rng.uniform(5, 60), rng.uniform(-1, 1), rng.uniform(-0.6, 0.6))
        th = (rng.uniform(-3, 3), rng.uniform(-0.1, 0.1), rng.uniform(-0.02, 0.02))
        ours = slewing_pendulum_rhs([a, ad, b, bd], G, x, L, th)[0]
        ref = f(a, ad, b, bd, *x, *L, *th)
        scale = 1.0 + abs(ref[0]) + abs(ref[1])
        assert abs(ours[1] - ref[0]) < 1e-10 * scale
        assert abs(ours[3] - ref[1]) < 1e-10 * scale
        assert ours[0] == ad and ours[2] == bd


def test_tension_and_slew_torque_are_newtons_laws():
    """T/m = -(p'' - g) . n, and the slew torque / m = (p x p'')_z (the payload's angular
    momentum rate about z), with p'' from finite differences of the exact inertial
    position along a trajectory (central differences, h = 1e-4 s: error O(h^2) ~ 1e-7)."""

    # integrate the pendulum under analytic drive laws, then difference p(t)
    def xf(t):
        return (30 + 2 * np.sin(0.3 * t), 0.6 * np.cos(0.3 * t), -0.18 * np.sin(0.3 * t))

    def Lf(t):
        return (25 + np.sin(0.2 * t), 0.2 * np.cos(0.2 * t), -0.04 * np.sin(0.2 * t))

    def tf(t):
        return (0.05 * t * t, 0.1 * t, 0.1)

    def rhs(t, y):
        return slewing_pendulum_rhs(y, G, xf(t), Lf(t), tf(t))[0]

    sol = solve_ivp(
        rhs,
        (0, 8),
        [0.1, 0.0, -0.05, 0.02],
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
        dense_output=True,
    )

    def pos(t):
        a, _, b, _ = sol.sol(t)
        x, L, th = xf(t)[0], Lf(t)[0], tf(t)[0]
        rr, rt = x + L * math.sin(a) * math.cos(b), L * math.sin(b)
        c, s = math.cos(th), math.sin(th)
        return np.array([c * rr - s * rt, s * rr + c * rt, -L * math.cos(a) * math.cos(b)])

    h = 1e-4
    for t in (2.0, 4.5, 7.0):
        acc = (pos(t + h) - 2 * pos(t) + pos(t - h)) / h**2
        d = pos(t) - np.array([math.cos(tf(t)[0]) * xf(t)[0], math.sin(tf(t)[0]) * xf(t)[0], 0])
        n = d / np.linalg.norm(d)
        T_ref = -float((acc - np.array([0, 0, -G])) @ n)
        T = slewing_pendulum_rhs(sol.sol(t), G, xf(t), Lf(t), tf(t))[1]
        assert abs(T - T_ref) < 1e-5 * G
        # the slew torque (per payload mass) = the rate of the angular momentum about z,
        # (p x p'')_z; n_t the rope direction's tangential part in the turning frame
        th = tf(t)[0]
        n_t = -math.sin(th) * n[0] + math.cos(th) * n[1]
        H_dot = pos(t)[0] * acc[1] - pos(t)[1] * acc[0]
        assert abs(slew_torque(xf(t)[0], T, n_t) - H_dot) < 1e-5 * xf(t)[0] * G


def test_planar_case_is_the_planar_equation():
    """b = b' = 0, no slewing: the planar equation term by term (to rounding, 1e-14)."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        a, ad = rng.uniform(-1, 1, 2)
        x = (30.0, rng.uniform(-1, 1), rng.uniform(-1, 1))
        L = (rng.uniform(5, 60), rng.uniform(-1, 1), rng.uniform(-1, 1))
        d, T = slewing_pendulum_rhs([a, ad, 0.0, 0.0], G, x, L, (0.7, 0.0, 0.0))
        planar = -(2 * L[1] * ad + G * math.sin(a) + x[2] * math.cos(a)) / L[0]
        assert abs(d[1] - planar) < 1e-14 * (1 + abs(planar))
        assert d[3] == 0.0
        T_planar = G * math.cos(a) + L[0] * ad * ad - L[2] - x[2] * math.sin(a)
        assert abs(T - T_planar) < 1e-13 * G


@pytest.fixture(scope="module")
def rigid_slew_loop():
    return ClosedLoop.from_scenario(
        "paper-straight", 0.5, "rigid", RIGID_TRACK, slewing=True, use_cache=False
    )


def _jacobi(plant):
    """Energy per mass in the turning frame at constant slew speed w [J/kg]:
    |v_rel|^2/2 - w^2 (r_r^2 + r_t^2)/2 + g z (fixed trolley and rope length)."""
    a, ad, b, bd = plant.y
    x = plant.trolley(plant.t)[0]
    L = plant.hoist(plant.t)[0]
    w = plant.slew(plant.t)[1]
    n = np.array([math.sin(a) * math.cos(b), math.sin(b), -math.cos(a) * math.cos(b)])
    na = np.array([math.cos(a) * math.cos(b), 0, math.sin(a) * math.cos(b)])
    nb = np.array([-math.sin(a) * math.sin(b), math.cos(b), math.cos(a) * math.sin(b)])
    v = L * (na * ad + nb * bd)
    r = np.array([x, 0, 0]) + L * n
    return 0.5 * v @ v - 0.5 * w * w * (r[0] ** 2 + r[1] ** 2) + G * r[2]


def test_jacobi_integral_at_constant_slew_speed(rigid_slew_loop):
    """Fixed rope and trolley, slewing at the T8063's top speed from a swinging start:
    the Jacobi integral is conserved. DOP853 at rtol 1e-9 over 120 s (~20 sway
    periods): relative drift measured ~1e-9; bound 1e-7 of the kinetic scale g L."""
    plant = rigid_slew_loop.plant
    plant.reset()
    w = SLEW_LIMITS.v_max
    plant.slew = SpeedDrive(SLEW_LIMITS, 0.0, v0=w, name="slew")
    plant.y = np.array([0.08, 0.01, -0.05, 0.02])
    J0 = _jacobi(plant)
    scale = G * plant.hoist(0.0)[0]
    for k in range(240):
        t0, t1 = 0.5 * k, 0.5 * (k + 1)
        plant.trolley.command(t0, t1, speed=0.0)
        plant.hoist.command(t0, t1, speed=0.0)
        plant.slew.command(t0, t1, speed=w)
        plant.advance(t1)
        assert abs(_jacobi(plant) - J0) < 1e-7 * scale
    assert abs(plant.slew(plant.t)[0] - w * 120.0) < 1e-12 * 120


def _linear_matrix(g, L, W):
    """The linearised rotating pendulum, states (u, u', v, v') = L (a, a', b, b'):
    u'' = 2 W v' + W^2 u - g u / L,  v'' = -2 W u' + W^2 v - g v / L (+ W^2 R: a
    constant load, no effect on the frequencies)."""
    k = g / L - W * W
    return np.array([[0, 1, 0, 0], [-k, 0, 0, 2 * W], [0, 0, 0, 1], [0, -2 * W, -k, 0]], float)


def test_coriolis_splits_the_sway_pair():
    """The linear system's frequencies are exactly sqrt(g/L) +- W (closed form; 1e-12),
    and the nonlinear pendulum with the pivot on the axis follows the linear solution
    from a small start (amplitude 1e-4 rad: nonlinear terms ~ 1e-8 relative; bound 1e-6)."""
    L, W = 30.0, 0.3  # a fast slew makes the split large
    M = _linear_matrix(G, L, W)
    w = np.sort(np.abs(np.linalg.eigvals(M).imag))
    w0 = math.sqrt(G / L)
    assert np.allclose(w[::2], [w0 - W, w0 + W], rtol=0, atol=1e-12)
    eps = 1e-4
    y0 = np.array([eps, 0.0, 0.0, 0.3 * eps])

    def rhs(t, y):
        return slewing_pendulum_rhs(y, G, (0.0, 0.0, 0.0), (L, 0.0, 0.0), (W * t, W, 0.0))[0]

    for t in (5.0, 17.0, 40.0):
        sol = solve_ivp(rhs, (0, t), y0, method="DOP853", rtol=1e-12, atol=1e-16)
        lin = expm(M * t) @ (L * y0)
        assert np.allclose(L * sol.y[:, -1], lin, rtol=0, atol=1e-6 * L * eps)


def test_relative_equilibrium_under_constant_slewing():
    """Trolley at R = 40 m, slewing at the top speed: the payload hangs out at the
    angle a0 with tan a0 = W^2 (R + L sin a0) / g, at rest in the turning frame
    (accelerations 0 to rounding, 1e-14; the tension m g / cos a0)."""
    R, L, W = 40.0, 30.0, SLEW_LIMITS.v_max
    a0 = brentq(lambda a: math.tan(a) - W * W * (R + L * math.sin(a)) / G, 0.0, 0.5)
    d, T = slewing_pendulum_rhs([a0, 0, 0, 0], G, (R, 0, 0), (L, 0, 0), (1.0, W, 0.0))
    assert abs(d[1]) < 1e-14 and abs(d[3]) < 1e-14
    assert abs(T - G / math.cos(a0)) < 1e-12 * G
    # and 1.6 degrees is what the T8063 shows at 40 m and 0.8 rpm
    assert 0.027 < a0 < 0.030


def _cartesian_reference(plant, t_end, y_start):
    """The payload's inertial position by a Cartesian ODE: d = p - P, P the pivot on the
    turning jib, d'' = g - P'' - lam d with lam from |d|^2 = L^2 differentiated twice
    (index reduction); rtol 1e-12, restarted at the drives' breakpoints."""
    drives = (plant.trolley, plant.hoist, plant.slew)

    def pivot(t):
        (x, xd, xdd), (th, w, wd) = plant.trolley(t), plant.slew(t)
        c, s = math.cos(th), math.sin(th)
        e_r, e_t = np.array([c, s, 0.0]), np.array([-s, c, 0.0])
        P = x * e_r
        V = xd * e_r + x * w * e_t
        A = (xdd - x * w * w) * e_r + (2 * xd * w + x * wd) * e_t
        return P, V, A

    def rhs(t, y):
        d, dv = y[:3], y[3:]
        L, Ld, Ldd = plant.hoist(t)
        A = pivot(t)[2]
        gv = np.array([0.0, 0.0, -G])
        lam = (d @ (gv - A) + dv @ dv - L * Ldd - Ld * Ld) / (L * L)
        return np.concatenate([dv, gv - A - lam * d])

    bps = sorted({s.t0 for dr in drives for s in dr.segments if 0 < s.t0 < t_end})
    y = y_start
    for a, b in zip([0.0] + bps, bps + [t_end]):
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-12)
        y = sol.y[:, -1]
    return y[:3] + pivot(t_end)[0]


def test_full_motion_against_the_cartesian_pendulum(rigid_slew_loop):
    """Slew by 60 deg (speed command with the acceleration limit), the trolley out by
    10 m and the hoist down 5 m at once: the payload's 3D position agrees with the
    Cartesian reference to 1e-5 m over 60 s (plant at rtol 1e-9 on angles of a 60 m
    rope: ~1e-7 m per unit of accumulated phase error)."""
    loop = rigid_slew_loop
    loop.reset()
    plant = loop.plant
    z0 = plant.z
    L0 = plant.hoist(0.0)[0]
    x0 = plant.trolley(0.0)[0]

    def ctrl(t, m):
        return {
            "trolley_speed": 0.8 if t < 12.5 else 0.0,
            "hoist_speed": 0.5 if t < 10.0 else 0.0,
            "slew_speed": SLEW_LIMITS.v_max if m["slew_angle"] < math.radians(55) else 0.0,
        }

    meas = loop.reset()
    while loop.t < 60.0 - 1e-9:
        meas = loop.step(ctrl(loop.t, meas))
    tr = loop.truth
    assert tr["slew_angle"] > math.radians(55)
    assert abs(tr["sway_tangential"]) > 1e-3  # the slew swung the payload sideways
    y0 = np.array([0.0, 0.0, -L0, 0.0, 0.0, 0.0])
    p_ref = _cartesian_reference(plant, 60.0, y0)
    p = np.array([tr["payload_x"], tr["payload_y"], tr["payload_z"] - z0])
    assert np.linalg.norm(p - p_ref) < 1e-5
    assert x0 > 0


def test_no_slewing_gives_the_planar_numbers():
    """A slewing plant that is never turned, and the planar plant: identical series
    (the planar equation is used while not turning and in the jib's plane); the
    planar loop has none of the slewing keys."""
    runs = {}
    for slewing in (False, True):
        loop = ClosedLoop.from_scenario(
            "paper-straight", 0.5, "rigid", RIGID_TRACK, slewing=slewing, use_cache=False
        )
        loop.set_t_end(20.0)
        runs[slewing] = loop.run(lambda t, m: {"trolley_speed": 0.5 if t < 8 else 0.0})
    a, b = runs[False], runs[True]
    assert "slew_angle" not in a.series and "sway_tangential" not in a.series
    for k in a.series:
        assert np.array_equal(a.series[k], b.series[k]), k
    assert np.all(b["sway_tangential"] == 0.0) and np.all(b["payload_y"] == 0.0)


def test_slew_drive_limits_and_planar_refusal():
    """The slew drive ramps at a_max to the commanded speed (clipped at v_max); a
    planar loop refuses a slew command and slewing sensors, naming them."""
    loop = ClosedLoop.from_scenario(
        "paper-straight",
        0.5,
        "rigid",
        RIGID_TRACK,
        slewing=True,
        use_cache=False,
        slew_limits=DriveLimits(v_max=0.05, a_max=0.01),
    )
    loop.reset()
    for _ in range(12):
        loop.step({"slew_speed": 1.0})
    _th, w, acc = loop.plant.slew(2.0)
    assert acc == pytest.approx(0.01, abs=1e-15) and w == pytest.approx(0.02, abs=1e-15)
    assert loop.plant.slew(6.0)[1] == pytest.approx(0.05, abs=1e-15)
    planar = ClosedLoop.from_scenario("paper-straight", 0.5, "rigid", RIGID_TRACK)
    planar.reset()
    with pytest.raises(ValueError, match="does not slew"):
        planar.step({"slew_speed": 0.01})
    bad = ClosedLoop.from_scenario(
        "paper-straight", 0.5, "rigid", RIGID_TRACK, sensors=["sway_tangential"]
    )
    with pytest.raises(ValueError, match=r"sway_tangential.*does not slew"):
        bad.reset()
