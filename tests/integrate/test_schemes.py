"""The integrators against the analytic amplification matrices of their schemes."""

import numpy as np
import pytest
import scipy.sparse as sp

from cranedyn.integrate import Forces, Prescribed, generalized_alpha, newmark, simulate, step
from cranedyn.integrate.dynamics import State
from cranedyn.verify.references import arnold_bruls_spectral_radius, newmark_spectral_radius


class Oscillator:
    """Linear SDOF m qdd + k q = 0 (m = 1 kg, k = omega^2 N/m)."""

    ndof = 1

    def __init__(self, omega):
        self.k = omega**2

    def mass(self, t):
        return sp.identity(1, format="csr")

    def forces(self, t, q, v, load_factor=1.0):
        return Forces(self.k * q, sp.csr_matrix([[self.k]]), sp.csr_matrix((1, 1)))

    def prescribed(self, t):
        e = np.zeros(0)
        return Prescribed(np.zeros(0, int), e, e, e)


def numerical_amplification(scheme, omega, h):
    """3x3 map (q, v, a) -> (q, v, a) of one step, from steps of the basis states."""
    sysm = Oscillator(omega)
    A = np.zeros((3, 3))
    for j in range(3):
        x = np.eye(3)[j]
        st = State(0.0, x[:1].copy(), x[1:2].copy(), -sysm.k * x[:1], x[2:].copy())
        new, _ = step(sysm, st, h, scheme)
        A[:, j] = [new.q[0], new.v[0], new.a[0]]
    return A


@pytest.mark.parametrize("omega_h", [0.01, 0.3, 1.0, 10.0, 1e3])
@pytest.mark.parametrize("rho_inf", [0.0, 0.5, 0.8, 1.0])
def test_generalized_alpha_spectral_radius(omega_h, rho_inf):
    A = numerical_amplification(generalized_alpha(rho_inf), omega=2.0, h=omega_h / 2.0)
    rho = np.abs(np.linalg.eigvals(A)).max()
    # a linear step: the implementation's amplification equals the scheme's exactly
    # (linear: Newton's first update is exact, the next one only confirms it, so the
    # difference is round-off whatever tol_q)
    assert rho == pytest.approx(float(arnold_bruls_spectral_radius(omega_h, rho_inf)), abs=1e-8)


@pytest.mark.parametrize("omega_h", [0.1, 2.0, 100.0])
@pytest.mark.parametrize("beta,gamma", [(0.25, 0.5), (0.3025, 0.6)])
def test_newmark_spectral_radius(omega_h, beta, gamma):
    A = numerical_amplification(newmark(beta, gamma), omega=1.0, h=omega_h)
    lam = np.linalg.eigvals(A)
    # with alpha_m = alpha_f = 0 the third (a) eigenvalue is 0; the others are Newmark's
    rho = np.sort(np.abs(lam))[-1]
    assert rho == pytest.approx(float(newmark_spectral_radius(omega_h, beta, gamma)), abs=1e-8)


def test_generalized_alpha_is_second_order():
    # period error of a free oscillation: halving h must divide the phase error by ~4
    omega, T = 2 * np.pi, 5.25  # q(T) = 0: the phase error shows linearly
    errs = []
    for h in (0.025, 0.0125, 0.00625):  # whole numbers of steps to T
        outs, _, _ = simulate(
            Oscillator(omega),
            State(
                0.0,
                np.array([1.0]),
                np.array([0.0]),
                np.array([-(omega**2)]),
                np.array([-(omega**2)]),
            ),
            T,
            h,
            generalized_alpha(0.7),
        )
        errs.append(abs(outs[-1].q[0] - np.cos(omega * T)))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 1.8) & (orders < 2.3)), orders


def test_scheme_parameters_are_validated():
    with pytest.raises(ValueError, match="rho_inf"):
        generalized_alpha(1.5)
    with pytest.raises(ValueError, match="gamma"):
        newmark(0.25, 0.4)
    with pytest.raises(ValueError, match="beta"):
        newmark(0.1, 0.5)
