"""Cross-checks of the variable-length, moving-pivot pendulum reference."""

import math

import numpy as np
import pytest
from scipy.special import ellipk

from cranedyn.verify import references as R

G = 9.81


def zero(t):
    return 0.0


def const(c):
    return lambda t: c


@pytest.mark.parametrize("theta0", [1e-3, 0.5, 1.5, 2.8])
def test_constant_length_finite_amplitude_period(theta0):
    """Period 4 sqrt(L/g) K(sin^2(theta0/2)): after one exact period the state returns.

    DOP853 at rtol 1e-12 over one period: state error ~1e-11; tolerance 1e-9.
    Tension at the bottom g (3 - 2 cos theta0) (energy) and at the turning point g cos theta0.
    """
    L = 20.0
    T = 4.0 * math.sqrt(L / G) * ellipk(math.sin(theta0 / 2) ** 2)
    s = R.variable_length_pendulum(
        np.array([0.0, T / 4, T / 2, T]), const(L), zero, zero, zero, theta0, 0.0
    )
    assert s.theta[3] == pytest.approx(theta0, abs=1e-9)
    assert s.theta_dot[3] == pytest.approx(0.0, abs=1e-9)
    assert s.theta[1] == pytest.approx(0.0, abs=1e-9)
    assert s.theta[2] == pytest.approx(-theta0, abs=1e-9)
    assert s.tension_per_mass[1] == pytest.approx(G * (3 - 2 * math.cos(theta0)), rel=1e-9)
    assert s.tension_per_mass[0] == pytest.approx(G * math.cos(theta0), abs=1e-9)
    # a 0.1 % error in the period would be detected
    s2 = R.variable_length_pendulum(
        np.array([0.0, 1.001 * T]), const(L), zero, zero, zero, theta0, 0.0
    )
    assert abs(s2.theta_dot[1]) > 1e-6


def test_constant_pivot_acceleration_is_tilted_gravity():
    """x_p'' = a const: exact pendulum in g_eff = sqrt(g^2 + a^2) about theta_e = -atan(a/g).

    Finite amplitude A about theta_e: period 4 sqrt(L/g_eff) K(sin^2(A/2));
    at rest at theta_e the tension is g_eff.
    """
    L, a, A = 15.0, 2.0, 0.4
    ge = math.hypot(G, a)
    th_e = -math.atan2(a, G)
    T = 4.0 * math.sqrt(L / ge) * ellipk(math.sin(A / 2) ** 2)
    s = R.variable_length_pendulum(
        np.array([0.0, T / 2, T]), const(L), zero, zero, const(a), th_e + A, 0.0
    )
    assert s.theta[2] == pytest.approx(th_e + A, abs=1e-9)
    assert s.theta[1] == pytest.approx(th_e - A, abs=1e-9)
    assert s.tension_per_mass[0] == pytest.approx(ge * math.cos(A), rel=1e-10)
    s = R.variable_length_pendulum(np.array([0.0, 10.0]), const(L), zero, zero, const(a), th_e, 0.0)
    assert s.theta[1] == pytest.approx(th_e, abs=1e-12)
    assert s.tension_per_mass[1] == pytest.approx(ge, rel=1e-12)


def test_tension_and_equation_vs_differentiated_trajectory():
    """Newton's law checked on the payload trajectory itself.

    The payload acceleration is obtained by 6th-order central differences of its
    position (x_p + L sin th, -L cos th), with x_p, L prescribed analytically;
    the rope force per unit mass f = a - g_vec must be radial (checks the
    theta equation) with magnitude -f.e_r = T/m (checks the tension formula).
    FD step 1e-2 s: truncation ~h^6 f^(7) ~ 1e-9, round-off ~1e-14/h^2 ~ 1e-10.
    """
    L0, dL, W = 30.0, 5.0, 0.3
    Ap, Wp = 1.5, 0.5

    def Lf(t):
        return L0 + dL * math.sin(W * t)

    def Ldf(t):
        return dL * W * math.cos(W * t)

    def Lddf(t):
        return -dL * W**2 * math.sin(W * t)

    def xp(t):
        return Ap * math.sin(Wp * t)

    def xpdd(t):
        return -Ap * Wp**2 * math.sin(Wp * t)

    h = 1e-2
    c = np.array(
        [1 / 90, -3 / 20, 3 / 2, -49 / 18, 3 / 2, -3 / 20, 1 / 90]
    )  # 2nd derivative, O(h^6)
    for tc in [3.0, 11.0, 17.5]:
        t = np.concatenate([[0.0], tc + h * np.arange(-3, 4)])
        s = R.variable_length_pendulum(t, Lf, Ldf, Lddf, xpdd, 0.3, -0.05)
        X = np.array([xp(tt) for tt in t[1:]]) + s.x_rel[1:]
        Z = s.z_rel[1:]
        ax, az = c @ X / h**2, c @ Z / h**2
        th = s.theta[4]
        fx, fz = ax - 0.0, az + G  # rope force per unit mass = a - g_vec
        er = np.array([math.sin(th), -math.cos(th)])
        et = np.array([math.cos(th), math.sin(th)])
        assert fx * et[0] + fz * et[1] == pytest.approx(0.0, abs=2e-8)
        assert -(fx * er[0] + fz * er[1]) == pytest.approx(s.tension_per_mass[4], abs=2e-8)


def test_linear_hoisting_vs_bessel_solution():
    """L = L0 + v t, small amplitude: exact linear solution L^-1/2 Z_1(2 sqrt(gL)/|v|).

    Nonlinear minus linear is O(theta0^2) relative (frequency shift theta^2/16
    accumulated over ~200 rad of phase): with theta0 = 1e-5, < 1e-7 relative.
    Both lowering (v > 0) and hoisting (v < 0).
    """
    for L0, v in [(40.0, -0.01), (20.0, 0.02)]:
        t = np.linspace(0.0, 1000.0, 501)
        th0, thd0 = 1e-5, 2e-6
        s = R.variable_length_pendulum(t, lambda t: L0 + v * t, const(v), zero, zero, th0, thd0)
        th, thd = R.linear_pendulum_constant_hoist_speed(t, L0, v, th0, thd0)
        amp = np.max(np.abs(th))
        assert np.max(np.abs(s.theta - th)) < 1e-7 * amp
        assert np.max(np.abs(s.theta_dot - thd)) < 1e-7 * np.max(np.abs(thd))


def test_adiabatic_invariant_slow_hoisting():
    """Slow hoisting 40 m -> 20 m over ~180 periods: E/omega is an adiabatic invariant.

    E = L^2 thd^2/2 + g L (1 - cos th) per unit mass, omega = sqrt(g/L); the
    invariant holds to O(|L'|/(L omega)) ~ 1e-3 (and amplitude^2/16 ~ 1e-5 for the
    nonlinearity), so the tolerance is 5e-3; the amplitude grows as L^(-3/4)
    (2^(3/4) = 1.68 here), checked to 1 %.  A ramp 100x faster breaks the invariant.
    """
    L0, L1, Tt = 40.0, 20.0, 2000.0
    v = (L1 - L0) / Tt
    t = np.linspace(0.0, Tt, 200001)
    s = R.variable_length_pendulum(t, lambda t: L0 + v * t, const(v), zero, zero, 0.01, 0.0)
    E = 0.5 * s.L**2 * s.theta_dot**2 + G * s.L * (1 - np.cos(s.theta))
    J = E / np.sqrt(G / s.L)
    assert np.max(np.abs(J / J[0] - 1)) < 5e-3
    amp_end = np.max(np.abs(s.theta[t > Tt - 20.0]))
    assert amp_end / 0.01 == pytest.approx((L1 / L0) ** -0.75, rel=1e-2)
    # fast ramp (20 s): invariant visibly violated
    t = np.linspace(0.0, 20.0, 2001)
    s = R.variable_length_pendulum(
        t, lambda t: L0 + 100 * v * t, const(100 * v), zero, zero, 0.01, 0.0
    )
    E = 0.5 * s.L**2 * s.theta_dot**2 + G * s.L * (1 - np.cos(s.theta))
    J = E / np.sqrt(G / s.L)
    assert abs(J[-1] / J[0] - 1) > 2e-2
