"""The rope reeved over ALE sheaves (cable/sheave.py, docs/sheave.md): the generated
inertia against the kinetic energy and the element's own kinematics, the analytic
tangent against central differences, statics against force balance and the capstan
law, the Atwood machine against its closed form, energy conservation and the friction's
energy balance."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.cable import _sheave_generated as sg
from cranedyn.cable import sheave as S
from cranedyn.cable.element import material_point_kinematics
from cranedyn.cable.section import CableSection
from cranedyn.integrate.newton import NewtonOptions

G = 9.81
EPS = float(np.finfo(float).eps)


def _atwood(m1, m2, y1, y2, section, friction=None, n=4, dx2=0.0, inertia=0.0):
    """Two bodies on a rope over one fixed point sheave at the origin; body 1 hangs
    y1 below it on span a (material 0..y1), body 2 on span b, dx2 to the side."""
    p1, p2 = (0.0, 0.0, -y1), (dx2, 0.0, -y2)
    return S.SheaveRope(
        section,
        [
            S.rope_end(S.on_body(0, p1)),
            S.sheave(S.fixed((0, 0, 0)), friction, inertia),
            S.rope_end(S.on_body(1, p2)),
        ],
        [S.Span(y1, n), S.Span(math.hypot(dx2, y2), n)],
        bodies=[S.Body(m1, p1), S.Body(m2, p2)],
    )


def _two_fall(section, m, Lf, friction=None, xa=0.0, xb=0.0, n=4):
    """Dead end at (xa, 0, 0), the rope down to a sheave on a hook block of mass m,
    up to the held end at (xb, 0, 0); the spans pre-stretched by m g / (2 EA)."""
    top_a, top_b = (xa, 0.0, 0.0), (xb, 0.0, 0.0)
    blk = (0.5 * (xa + xb), 0.0, -Lf)
    e0 = m * G / (2.0 * section.EA)
    return S.SheaveRope(
        section,
        [
            S.rope_end(S.fixed(top_a)),
            S.sheave(S.on_body(0, blk), friction),
            S.rope_end(S.fixed(top_b)),
        ],
        [S.Span(math.dist(top_a, blk) / (1 + e0), n), S.Span(math.dist(top_b, blk) / (1 + e0), n)],
        bodies=[S.Body(m, blk)],
    )


# ----------------------------------------------------------------- the generated inertia


def test_kinetic_energy_is_the_elements_material_velocity_squared():
    """T_e of the generated code = 1/2 rhoA ∫ |v|^2 dp with v from the element's own ALE
    kinematics (element.material_point_kinematics), by 8-point Gauss (exact: |v|^2 is a
    polynomial of degree 6 in xi); tolerance 1e-12 relative (round-off)."""
    rng = np.random.default_rng(3)
    l = 1.7
    q, v = rng.standard_normal((4, 3)), rng.standard_normal((4, 3))
    sd = rng.standard_normal(2)
    xi, w = np.polynomial.legendre.leggauss(8)
    xi, w = 0.5 * (xi + 1), 0.5 * w
    _, vel, _ = material_point_kinematics(q, v, np.zeros((4, 3)), l, xi, sd[0], sd[1], 0.0, 0.0)
    ref = 0.5 * l * float(np.sum(w[:, None] * vel**2))
    T = sum(
        float(sg.kinetic_component(q[None, :, a], v[None, :, a], np.array([l]), sd[None])[0])
        for a in range(3)
    )
    assert pytest.approx(ref, rel=1e-12) == T


def test_inertia_operator_is_lagranges_operator_of_the_kinetic_energy():
    """The power identity of a kinetic energy quadratic in the rates: xd . L(x, xd, xdd)
    = dT/dt along any motion (L = d/dt dT/dxd - dT/dx). Checked on a polynomial motion
    of one element with moving material coordinates, dT/dt by central differences of
    the generated T (step 1e-4 s: truncation ~1e-8 relative); tolerance 1e-6 relative.
    And M = d2T/dxd2: T = 1/2 xd^T M xd (round-off)."""
    rng = np.random.default_rng(5)
    c = rng.standard_normal((3, 6, 4))  # (coefficient of t^k, dof: q0..q3, s1, s2)
    c[0, 4], c[0, 5] = 0.3, 2.1  # l = s2 - s1 stays near 1.8 m
    c[1:, 4:6] *= 0.1

    def at(t):
        x = c[0] + c[1] * t + c[2] * t**2 / 2
        xd = c[1] + c[2] * t
        return x, xd, c[2]

    t, h = 0.2, 1e-4
    for comp in range(4):

        def kin(tt):
            x, xd, _ = at(tt)
            l = np.array([x[5, comp] - x[4, comp]])
            return float(
                sg.kinetic_component(x[None, :4, comp], xd[None, :4, comp], l, xd[None, 4:6, comp])[
                    0
                ]
            )

        x, xd, xdd = at(t)
        l = np.array([x[5, comp] - x[4, comp]])
        L, K, C, M = np.empty((1, 6)), np.empty((1, 6, 6)), np.empty((1, 6, 6)), np.empty((1, 6, 6))
        sg.inertia_component(
            np.ascontiguousarray(x[None, :4, comp]), np.ascontiguousarray(xd[None, :4, comp]),
            np.ascontiguousarray(xdd[None, :4, comp]), l, np.ascontiguousarray(xd[None, 4:6, comp]),
            np.ascontiguousarray(xdd[None, 4:6, comp]), L, K, C, M,
        )  # fmt: skip
        power = float(xd[:, comp] @ L[0])
        dTdt = (kin(t + h) - kin(t - h)) / (2 * h)
        assert power == pytest.approx(dTdt, rel=1e-6, abs=1e-9)
        assert 0.5 * xd[:, comp] @ M[0] @ xd[:, comp] == pytest.approx(kin(t), rel=1e-12)


def test_tangents_match_central_differences():
    """K = dF/dx, C = dF/dxd, M = dF/dxdd of the whole rope (inertia, strain energy,
    gravity, friction; a sheave on a body, 2 spans) at a perturbed state with material
    sliding, against central differences (step 1e-6). Tolerance: the differences'
    round-off 10 eps max|F| / h plus 1e-7 of the largest entry (their truncation,
    O(h^2))."""
    sec = CableSection(EA=2e5, EI=50.0, rhoA=0.7)
    rope = S.SheaveRope(
        sec,
        [
            S.rope_end(S.fixed((-1, 0, 0))),
            S.sheave(S.on_body(0, (0, 0, -3)), S.SheaveFriction(0.4, 0.05)),
            S.rope_end(S.on_body(1, (1.5, 0, 0.5))),
        ],
        [S.Span(3.1, 3), S.Span(3.7, 2)],
        bodies=[S.Body(5.0, (0, 0, -3)), S.Body(3.0, (1.5, 0, 0.5))],
    )
    rng = np.random.default_rng(1)
    x = rope.initial_coordinates() + 0.01 * rng.standard_normal(rope.ndof)
    v, a = rng.standard_normal(rope.ndof), rng.standard_normal(rope.ndof)
    ev = rope.evaluate(x, v, a)
    assert ev.tangent is not None
    h = 1e-6
    for arg, mat in enumerate((ev.tangent.K, ev.tangent.C, ev.tangent.M)):
        fd = np.zeros_like(mat)
        for j in range(rope.ndof):
            p = [x.copy(), v.copy(), a.copy()]
            m = [x.copy(), v.copy(), a.copy()]
            p[arg][j] += h
            m[arg][j] -= h
            fd[:, j] = (
                rope.evaluate(*p, tangent=False).force - rope.evaluate(*m, tangent=False).force
            ) / (2 * h)
        tol = 10 * EPS * np.max(np.abs(ev.force)) / h + 1e-7 * np.max(np.abs(mat))
        assert np.max(np.abs(fd - mat)) < tol, (arg, np.max(np.abs(fd - mat)), tol)
    assert np.array_equal(ev.tangent.M, ev.tangent.M.T)


# ----------------------------------------------------------------- statics


def test_two_falls_carry_half_the_block_each_and_the_rope_weight_above():
    """Frictionless sheave on a hook block of m = 200 kg, vertical falls of 10 m: each
    fall carries m g / 2 at the sheave and m g / 2 + rhoA g S at the dead end (S the
    dead-end fall's material length). The exact solution (strain linear in p, r
    quadratic) lies in the cubic elements' space, so the tolerance is Newton's, 1e-9
    relative."""
    sec = CableSection(EA=1e6, EI=20.0, rhoA=1.5)
    m = 200.0
    rope = _two_fall(sec, m, 10.0)
    x, _ = rope.static_equilibrium()
    Ta, Tb = rope.sheave_tensions(x, 1)
    assert Ta == pytest.approx(m * G / 2, rel=1e-9)
    assert Tb == pytest.approx(m * G / 2, rel=1e-9)
    Sk = x[rope.sheave_index[1]]
    assert rope.node_tension(x, 0) == pytest.approx(m * G / 2 + sec.rhoA * G * Sk, rel=1e-9)
    assert rope.node_tension(x, rope.n_nodes - 1) == pytest.approx(
        m * G / 2 + sec.rhoA * G * (rope.sigma0[-1] - Sk), rel=1e-9
    )


def test_inclined_falls_equal_tension_and_equal_angles():
    """Top ends 4 m apart at equal height: a frictionless sheave carries equal tensions on
    both sides (the s-equation at rest, docs/sheave.md §3), so the block's horizontal
    balance puts the falls at equal angles to the vertical. Tolerance 1e-9 (Newton)."""
    sec = CableSection(EA=1e6, EI=20.0, rhoA=1.5)
    rope = _two_fall(sec, 200.0, 10.0, xa=-1.0, xb=3.0)
    x, _ = rope.static_equilibrium()
    Ta, Tb = rope.sheave_tensions(x, 1)
    assert Ta == pytest.approx(Tb, rel=1e-9)
    na, nb = rope.station_nodes(1)
    ua, ub = -x[6 * na + 3 : 6 * na + 6], x[6 * nb + 3 : 6 * nb + 6]
    ang_a = math.atan2(ua[0], ua[2])
    ang_b = math.atan2(-ub[0], ub[2])
    assert ang_a == pytest.approx(ang_b, abs=1e-9)
    assert abs(ang_a) > 0.1  # a real inclination, not the vertical case again


@pytest.mark.parametrize("w", [1e-2, -1e-2])
def test_capstan_ratio_while_slipping(w):
    """The rope slipping over the block's sheave at w = dS/dt = ±1 cm/s (>> slip_speed =
    1e-4 m/s, where tanh = 1 - 4e-87): the tension ratio across the sheave is
    e^(±mu theta) (mu = 0.1, theta = pi), and the falls hold the block. Tolerances:
    ratio 1e-9 (Newton). The block's balance Ta + Tb = m g holds up to inertia forces of
    order rhoA w^2 = 1.5e-4 N (the momentum flux of the material turning at the point
    sheave, 2 rhoA w^2, and the convective inertia of this state, in which the material
    moves along the fixed spans at a speed growing from 0 at the ends to w at the sheave):
    bound 4 rhoA w^2."""
    sec = CableSection(EA=1e6, EI=20.0, rhoA=1.5)
    m = 200.0
    fr = S.SheaveFriction.capstan(0.1, math.pi, slip_speed=1e-4)
    rope = _two_fall(sec, m, 10.0, friction=fr)
    xd = np.zeros(rope.ndof)
    xd[rope.sheave_index[1]] = w
    x, _ = rope.static_equilibrium(xd=xd)
    Ta, Tb = rope.sheave_tensions(x, 1)
    assert Ta / Tb == pytest.approx(math.exp(math.copysign(0.1 * math.pi, w)), rel=1e-9)
    assert abs(Ta + Tb - m * G) < 4 * sec.rhoA * w * w
    assert rope.friction_power(x, xd) > 0.0


def test_friction_at_rest_leaves_the_tensions_equal():
    """At w = 0 the regularised law is frictionless (tanh 0 = 0): equal tensions, 1e-9."""
    sec = CableSection(EA=1e6, EI=20.0, rhoA=1.5)
    rope = _two_fall(sec, 200.0, 10.0, friction=S.SheaveFriction.efficiency(0.9), xa=-1.0, xb=3.0)
    x, _ = rope.static_equilibrium()
    Ta, Tb = rope.sheave_tensions(x, 1)
    assert Ta == pytest.approx(Tb, rel=1e-9)


# ----------------------------------------------------------------- dynamics


@pytest.mark.parametrize(("inertia", "t_end"), [(0.0, 0.8), (3.0, 0.4)])
def test_atwood_machine_against_the_closed_form(inertia, t_end):
    """m1 = 12 kg, m2 = 8 kg on a rope of rhoA = 0.5 kg/m hanging y1 = 2.5 m, y2 = 1.5 m
    from a fixed frictionless sheave (rotary inertia J/R^2 = 0 or 3 kg), from rest:
    y1'' = g (m1 - m2 + rhoA (y1 - y2)) / (m1 + m2 + rhoA L + J/R^2) (docs/sheave.md §5),
    so y1(t) = -A/B + (y1(0) + A/B) cosh(sqrt(B) t). h = 0.01 s (trapezoidal rule).
    Tolerance 2e-5 m: the closed form's rope is inextensible, this one stretches by
    m1 g y1 / EA = 3e-6 m; the time step's error is 7e-6 m at h = 0.01 and 4e-6 m at
    0.005 (measured, J = 0). The sheave's material coordinate follows body 1 (S = y1 up
    to the stretch): the rope flows over the sheave."""
    sec = CableSection(EA=1e8, EI=10.0, rhoA=0.5)
    m1, m2, y1, y2 = 12.0, 8.0, 2.5, 1.5
    L, mu = y1 + y2, sec.rhoA
    mt = m1 + m2 + mu * L + inertia
    A, B = G * (m1 - m2 - mu * L) / mt, 2 * mu * G / mt
    rope = _atwood(m1, m2, y1, y2, sec, inertia=inertia)
    x0 = rope.initial_coordinates()
    out = []
    rope.simulate(
        rope.consistent_state(0.0, x0, np.zeros_like(x0)), t_end, 0.01,
        on_output=lambda _, s: out.append((s.t, -rope.body_position(s.q, 0)[2], s.q[rope.sheave_index[1]])),
    )  # fmt: skip
    t, y, Sk = np.array(out).T
    exact = -A / B + (y1 + A / B) * np.cosh(math.sqrt(B) * t)
    assert np.max(np.abs(y - exact)) < 2e-5
    assert np.max(np.abs(Sk - y)) < 1e-5
    assert Sk[-1] - Sk[0] > 0.6 * t_end**2


def _energy_drift(h, t_end=0.4):
    sec = CableSection(EA=2e5, EI=5.0, rhoA=0.5)
    rope = _atwood(12.0, 8.0, 2.5, 1.5, sec, dx2=0.3)
    x0 = rope.initial_coordinates()
    E = []
    opts = NewtonOptions(tol_q=1e-10, tol_r=1e-10)
    _, fin, _ = rope.simulate(
        rope.consistent_state(0.0, x0, np.zeros_like(x0)), t_end, h, options=opts,
        on_output=lambda _, s: E.append(sum(rope.energies(s.q, s.v).values())),
    )  # fmt: skip
    return float(np.max(np.abs(np.array(E) - E[0]))), rope.energies(fin.q, fin.v)["kinetic"]


def test_energy_is_conserved_to_the_integrators_order():
    """No damping, no friction, a fixed sheave: T + U + V is conserved up to the
    trapezoidal rule's O(h^2) error (the rope swings: body 2 hangs 0.3 m to the side).
    Measured drift 1.7e-3 J at h = 0.01 s, 4.0e-4 J at 0.005 s over 0.6 s (ratio 4.2);
    required here over 0.4 s: below 1e-4 of the kinetic energy at h = 0.005 and a ratio
    above 3 between the two step sizes (second order: 4)."""
    d1, _ = _energy_drift(0.01)
    d2, kin = _energy_drift(0.005)
    assert d2 < 1e-4 * kin
    assert d1 / d2 > 3.0


def test_atwood_with_sheave_friction_against_the_capstan_ode():
    """With capstan friction (mu theta = 0.2) the sheave's law N_a = e^(mu theta) N_b
    while the rope runs towards body 1 gives, for an inextensible rope, (m1 + rhoA y1)
    (g - y1'') = e^(mu theta) (m2 + rhoA y2)(g + y1''), an ODE in y1 integrated by
    scipy (rtol 1e-11). Tolerance 3e-5 m after 0.6 s: the stretch (3e-6 m), the time
    step (h = 0.01 s: ~1e-5 m) and the regularisation (slip_speed 1e-4 m/s is passed
    within 1e-4 s: < 1e-8 m). The energy lost equals the friction's work, the integral
    of F_f S' (trapezoidal in time), to 1e-3 of that work."""
    sec = CableSection(EA=1e8, EI=10.0, rhoA=0.5)
    m1, m2, y1, y2 = 16.0, 8.0, 2.5, 1.5
    L, mu, e = y1 + y2, sec.rhoA, math.exp(0.2)
    fr = S.SheaveFriction(0.2, slip_speed=1e-4)
    rope = _atwood(m1, m2, y1, y2, sec, friction=fr)

    def rhs(_, z):
        ya, yb = z[0], L - z[0]
        A, B = m1 + mu * ya, e * (m2 + mu * yb)
        return [z[1], G * (A - B) / (A + B)]

    x0 = rope.initial_coordinates()
    out = []
    rope.simulate(
        rope.consistent_state(0.0, x0, np.zeros_like(x0)), 0.6, 0.01,
        on_output=lambda _, s: out.append(
            (s.t, -rope.body_position(s.q, 0)[2], sum(rope.energies(s.q, s.v).values()), rope.friction_power(s.q, s.v))
        ),
    )  # fmt: skip
    t, y, E, P = np.array(out).T
    ref = solve_ivp(rhs, (0, t[-1]), [y1, 0.0], t_eval=t, rtol=1e-11, atol=1e-12).y[0]
    assert np.max(np.abs(y - ref)) < 3e-5
    work = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
    assert work[-1] > 1.0
    assert abs((E[0] - E[-1]) - work[-1]) < 1e-3 * work[-1]


# ----------------------------------------------------------------- input


def test_bad_input_is_named():
    sec = CableSection(EA=1e6, EI=20.0, rhoA=1.5)
    with pytest.raises(ValueError, match="first and the last station"):
        S.SheaveRope(
            sec, [S.sheave(S.fixed((0, 0, 0))), S.rope_end(S.fixed((0, 0, -1)))], [S.Span(1.0, 2)]
        )
    with pytest.raises(ValueError, match="one span fewer"):
        S.SheaveRope(sec, [S.rope_end(S.fixed((0, 0, 0))), S.rope_end(S.fixed((0, 0, -1)))], [])
    with pytest.raises(ValueError, match="must be held"):
        S.SheaveRope(
            sec,
            [
                S.rope_end(S.fixed((0, 0, 0))),
                S.sheave(S.free((0, 0, -1))),
                S.rope_end(S.fixed((1, 0, 0))),
            ],
            [S.Span(1.0, 2), S.Span(1.0, 2)],
        )
    with pytest.raises(ValueError, match=r"hold.body = 3"):
        S.SheaveRope(
            sec,
            [S.rope_end(S.on_body(3, (0, 0, 0))), S.rope_end(S.fixed((0, 0, -1)))],
            [S.Span(1.0, 2)],
        )
    with pytest.raises(ValueError, match="mu_theta"):
        S.SheaveFriction(-0.1)
    with pytest.raises(ValueError, match="efficiency"):
        S.SheaveFriction.efficiency(1.2)
    with pytest.raises(ValueError, match=r"span\.length"):
        S.Span(0.0, 2)
    with pytest.raises(ValueError, match="damping"):
        S.SheaveRope(
            CableSection(EA=1e6, EI=20.0, rhoA=1.5, damping=1.0),
            [S.rope_end(S.fixed((0, 0, 0))), S.rope_end(S.fixed((0, 0, -1)))],
            [S.Span(1.0, 2)],
        )


@pytest.mark.slow
def test_generated_code_is_current():
    """The committed _sheave_generated.py is what sheave_generate.py renders (~15 s)."""
    from cranedyn.cable import sheave_generate

    assert sheave_generate.TARGET.read_text() == sheave_generate.render()


def test_the_docs_example_runs(capsys):
    """docs/sheave.md §8's example runs as printed, and friction makes the tight side
    (span a, towards the falling m1) carry 1/eta = 1/0.95 times the slack side's tension
    while slipping; in motion up to the S-row's inertia terms, of order rhoA w^2 / N =
    0.5 x 0.53^2 / 40 = 3.5e-3 at the end (0.3 s): tolerance 5e-3 (measured 5.8e-4)."""
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parents[2] / "docs/sheave.md").read_text()
    block = re.findall(r"```python\n(.*?)```", text, re.S)[0]
    exec(compile(block, "docs/sheave.md example", "exec"), {})
    Ta, Tb = (
        float(v) for v in re.findall(r"\(([-0-9.e+]+), ([-0-9.e+]+)\)", capsys.readouterr().out)[0]
    )
    assert Ta / Tb == pytest.approx(1 / 0.95, rel=5e-3)


def _lifted_atwood(h, t_end, ac=2.0):
    """The Atwood machine of ``test_atwood_machine_against_the_closed_form`` on a sheave
    lifted with the constant acceleration ac from rest: (t, y1 below the sheave, E, the
    power the sheave's constraint force puts into the rope)."""
    sec = CableSection(EA=1e8, EI=10.0, rhoA=0.5)
    m1, m2, y1, y2 = 12.0, 8.0, 2.5, 1.5

    def lift(t):
        return np.array([0, 0, 0.5 * ac * t * t]), np.array([0, 0, ac * t]), np.array([0, 0, ac])

    p1, p2 = (0.0, 0.0, -y1), (0.0, 0.0, -y2)
    rope = S.SheaveRope(
        sec,
        [S.rope_end(S.on_body(0, p1)), S.sheave(S.moving(lift)), S.rope_end(S.on_body(1, p2))],
        [S.Span(y1, 4), S.Span(y2, 4)],
        bodies=[S.Body(m1, p1), S.Body(m2, p2)],
    )
    rows = [r for r, (_, j) in enumerate(rope.con_rows) if j == 1]
    out = []

    def rec(_, s):
        cd = rope.holds(s.t)[1]
        P = -sum(float(s.lam[3 * r : 3 * r + 3] @ cd[3 * r : 3 * r + 3]) for r in rows)
        y = lift(s.t)[0][2] - rope.body_position(s.q, 0)[2]
        out.append((s.t, y, sum(rope.energies(s.q, s.v).values()), P))

    x0 = rope.initial_coordinates()
    rope.simulate(rope.consistent_state(0.0, x0, 0 * x0), t_end, h, on_output=rec)
    return np.array(out).T, (m1, m2, y1, y2, sec.rhoA)


def test_a_moving_sheave_the_closed_form_in_its_frame_and_the_work_it_does():
    """A sheave lifted at ac = 2 m/s^2 (a 'moving' hold, c'' in the constraint): in its
    frame gravity is g + ac, so y1 (below the sheave) follows the closed form of the
    fixed sheave with g -> g + ac; tolerance 2e-5 m as there (measured 7.0e-6 m at
    h = 0.01 s). The energy grows by the work of the sheave's constraint force on the
    rope, ∫ -lambda . c' dt (trapezoidal in time like the step): the balance is second
    order, its largest error over 0.4 s 2.5e-2 J at h = 0.01 s and 6.1e-3 J at 0.005 s
    of 40 J (measured; most of it from the start, where the unstretched rope snaps taut
    and rings in its axial mode, omega = 1800 rad/s, which the step does not resolve);
    required: below 5e-4 of the work at h = 0.005 s and a ratio above 3 (second order:
    4)."""
    bal = []
    for h in (0.01, 0.005):
        (t, y, E, P), (m1, m2, y1, y2, mu) = _lifted_atwood(h, 0.4)
        ge, L = G + 2.0, y1 + y2
        mt = m1 + m2 + mu * L
        A, B = ge * (m1 - m2 - mu * L) / mt, 2 * mu * ge / mt
        exact = -A / B + (y1 + A / B) * np.cosh(math.sqrt(B) * t)
        assert np.max(np.abs(y - exact)) < 2e-5
        W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(t))])
        bal.append(float(np.max(np.abs(E - E[0] - W))))
    assert bal[1] < 5e-4 * W[-1]
    assert bal[0] / bal[1] > 3.0
