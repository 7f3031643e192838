"""Independent reference solutions for the verification tests of cranedyn.

Nothing in this module imports or re-uses cranedyn finite-element code: every
result is a closed form or the solution of an ODE / eigenproblem solved with
SciPy to a tight tolerance.  The derivations are written out in
``docs/verification-references.md``; the docstrings state the equations, the
assumptions and the units (SI throughout: m, kg, s, N, rad).

Contents
--------
1. Static hanging rope:        :func:`hanging_rope_elongation`, :func:`hanging_rope_tension`,
                               :func:`hanging_rope_position`
2. Cantilever elastica:        :func:`elastica_cantilever_tip`,
                               :func:`elastica_cantilever_tip_moment`
3. Hanging string modes:       :func:`hanging_string_frequencies`,
                               :func:`pendulum_period_corrected`
4. Variable-length pendulum:   :func:`variable_length_pendulum`,
                               :func:`linear_pendulum_constant_hoist_speed`
5. Time-integrator spectra:    :func:`newmark_amplification`, :func:`newmark_spectral_radius`,
                               :func:`generalized_alpha_parameters`,
                               :func:`generalized_alpha_amplification`,
                               :func:`generalized_alpha_spectral_radius`,
                               :func:`arnold_bruls_amplification`,
                               :func:`arnold_bruls_spectral_radius`,
                               :func:`arnold_bruls_amplitude_ratio`,
                               :func:`algorithmic_dissipation`, :func:`sdof_free_response`
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeAlias, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..constants import G

__all__ = [
    "AlphaParameters",
    "Dissipation",
    "PendulumSolution",
    "algorithmic_dissipation",
    "arnold_bruls_amplification",
    "arnold_bruls_amplitude_ratio",
    "arnold_bruls_spectral_radius",
    "elastica_cantilever_tip",
    "elastica_cantilever_tip_moment",
    "generalized_alpha_amplification",
    "generalized_alpha_parameters",
    "generalized_alpha_spectral_radius",
    "hanging_rope_elongation",
    "hanging_rope_position",
    "hanging_rope_tension",
    "hanging_string_frequencies",
    "hanging_string_frequency_determinant",
    "linear_pendulum_constant_hoist_speed",
    "newmark_amplification",
    "newmark_spectral_radius",
    "pendulum_period_corrected",
    "sdof_free_response",
    "variable_length_pendulum",
]

G_DEFAULT = G


# =============================================================================
# 1. Static hanging rope
# =============================================================================


FloatOrArray: TypeAlias = "float | NDArray[np.float64]"
"""A scalar for a scalar argument, an array of its shape for an array argument."""


def hanging_rope_tension(
    p: ArrayLike, L: float, rhoA: float, m_tip: float, *, g: float = G_DEFAULT
) -> FloatOrArray:
    """Axial force N(p) [N] in a vertical rope hanging from a fixed top point.

    Material coordinate ``p`` [m] is the *unstretched* arc length measured from
    the top support (p = 0) down to the tip mass (p = L), as in the platform's
    hoisting rope (docs/model.md section 2: p grows downwards).  The rope has mass
    ``rhoA`` [kg/m] per unit *unstretched* length, so the weight of the material
    below p does not depend on the stretch and the static tension is exact:

        N(p) = g * (m_tip + rhoA * (L - p))

    Valid for any constitutive law (it is pure statics of the material below p).
    """
    p = np.asarray(p, dtype=float)
    return g * (m_tip + rhoA * (L - p))


def hanging_rope_elongation(
    L: float, rhoA: float, m_tip: float, EA: float, *, g: float = G_DEFAULT
) -> float:
    """Static elongation [m] of a vertical rope with a tip mass, N = EA * eps.

    Strain eps = |dr/dp| - 1 with p the unstretched arc length, constitutive law
    N = EA eps (linear in the Green-Cauchy-type engineering strain of the
    ANCF cable, docs/model.md section 1).  Integrating eps = N(p)/EA over 0..L:

        Delta = int_0^L N(p)/EA dp = (m_tip g L + rhoA g L^2 / 2) / EA

    Exact (no small-strain approximation) for this strain measure, because the
    weight per unit material length is stretch independent.
    """
    return (m_tip * g * L + 0.5 * rhoA * g * L**2) / EA


def hanging_rope_position(
    p: ArrayLike, L: float, rhoA: float, m_tip: float, EA: float, *, g: float = G_DEFAULT
) -> FloatOrArray:
    """Static downward distance [m] of material point p below the top support.

        z(p) = int_0^p (1 + N/EA) dp' = p + g/EA * ((m_tip + rhoA L) p - rhoA p^2 / 2)

    so z(L) = L + hanging_rope_elongation(...).
    """
    p = np.asarray(p, dtype=float)
    return p + g / EA * ((m_tip + rhoA * L) * p - 0.5 * rhoA * p**2)


# =============================================================================
# 2. Cantilever elastica
# =============================================================================


def _elastica_elliptic(a2: float) -> tuple[float, float]:
    """Non-dimensional tip (dx/L, dz/L) of the tip-loaded elastica, a2 = P L^2/EI.

    Closed form (Bisshopp & Drucker 1945; Frisch-Fay 1962) with parameter
    m = k^2 = (1 + sin theta_L)/2 and amplitude phi_1 = arcsin(1/sqrt(2 m)):

        sqrt(a2)            = K(m) - F(phi_1, m)
        z_L / L             = 1 - 2 (E(m) - E(phi_1, m)) / sqrt(a2)
        x_L / L             = sqrt(2 (2 m - 1)) / sqrt(a2)
    """
    a = math.sqrt(a2)

    def parts(q):  # q = 1 - m, to keep resolution when m -> 1 (large loads)
        m = 1.0 - q
        phi1 = math.asin(min(1.0, 1.0 / math.sqrt(2.0 * m)))
        K = special.ellipkm1(q)
        F1 = special.ellipkinc(phi1, m)
        return m, phi1, K, F1

    def f(logq):
        _, _, K, F1 = parts(math.exp(logq))
        return K - F1 - a

    # f -> -a < 0 at m = 1/2 (q = 1/2); f -> +inf as q -> 0.
    lo = math.log(1e-300)
    hi = math.log(0.5)
    logq = brentq(f, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=500)
    m, phi1, _K, _F1 = parts(math.exp(logq))
    E = special.ellipe(m)
    E1 = special.ellipeinc(phi1, m)
    z = 1.0 - 2.0 * (E - E1) / a
    x = math.sqrt(2.0 * (2.0 * m - 1.0)) / a
    return 1.0 - x, z


def _elastica_shooting(a2: float, rtol: float = 1e-12) -> tuple[float, float]:
    """Same as :func:`_elastica_elliptic` by shooting on theta'' = -a2 cos(theta).

    Non-dimensional arc length sigma = s/L in [0, 1]; theta(0) = 0 (clamped,
    horizontal), unknown kappa0 = theta'(0), condition theta'(1) = 0 (no
    moment at the free end).  x' = cos(theta), z' = sin(theta) (z downwards).
    The physical root is the first sign change of theta'(1; kappa0) met when
    kappa0 is decreased from a2 (where theta' > 0 on [0, 1)); see the doc.
    """

    def rhs(s, y):
        th, k = y[0], y[1]
        return [k, -a2 * math.cos(th), math.cos(th), math.sin(th)]

    def integrate(k0):
        sol = solve_ivp(
            rhs, (0.0, 1.0), [0.0, k0, 0.0, 0.0], method="DOP853", rtol=rtol, atol=rtol * 1e-3
        )
        return sol.y[:, -1]

    def resid(k0):
        return integrate(k0)[1]

    hi = a2  # theta'(1) >= 0 here (theta' = a2 - a2 int cos >= 0)
    n_scan = 64
    grid = hi * (1.0 - np.arange(1, n_scan + 1) / n_scan)
    r_hi = resid(hi)
    k_prev = hi
    root = None
    for k in grid:
        r = resid(k) if k > 0 else -1.0
        if r < 0.0 <= r_hi:
            root = brentq(
                resid,
                k,
                k_prev,
                xtol=1e-15 * max(1.0, a2),
                rtol=4 * np.finfo(float).eps,
                maxiter=500,
            )
            break
        r_hi, k_prev = r, k
    if root is None:  # pragma: no cover - only for pathological loads
        raise RuntimeError("elastica shooting: no bracket found")
    _th, k, x, z = integrate(root)
    return 1.0 - x, z


def elastica_cantilever_tip(
    P: float, L: float, EI: float, method: str = "elliptic"
) -> tuple[float, float]:
    """Tip displacement of a cantilever elastica under a vertical dead tip load.

    Inextensible, unshearable Euler-Bernoulli elastica of length ``L`` [m],
    bending stiffness ``EI`` [N m^2], clamped horizontally at s = 0, loaded at
    the free end s = L by a dead vertical force ``P`` [N] (direction fixed in
    space).  With theta(s) the tangent angle measured *downwards* from the
    horizontal and M = EI theta' the bending moment:

        EI theta'(s) = P (x_L - x(s))   =>   EI theta'' = -P cos(theta)
        theta(0) = 0,   theta'(L) = 0,   x' = cos(theta),   z' = sin(theta).

    Returns ``(dx, dz)`` [m]: ``dx = L - x_L`` the horizontal shortening
    (towards the clamp, >= 0) and ``dz = z_L`` the tip deflection in the load
    direction (>= 0 for P >= 0; a negative P gives the mirror image).

    ``method="elliptic"`` (default): closed form with complete/incomplete elliptic
    integrals (Bisshopp & Drucker 1945), root found to ~1e-15 in m.
    ``method="shooting"``: independent shooting with DOP853, rtol 1e-12, + brentq.
    Below P L^2/EI = 0.02 the elliptic branch uses the perturbation series
    dz/L = a/3 - 4a^3/105 + 47a^5/5775 - 21584a^7/10135125,
    dx/L = a^2/15 - 4a^4/315 + 2126a^6/675675 - 356164a^8/402026625 (a = P L^2/EI),
    because the closed form cancels digits there.
    Small-load limit: dz -> P L^3/(3 EI); for P L^2/EI = 1, dz/L = 0.30172,
    dx/L = 0.05643.
    """
    if P == 0.0:
        return 0.0, 0.0
    sign = 1.0 if P > 0 else -1.0
    a2 = abs(P) * L**2 / EI
    if method == "elliptic":
        if a2 < 0.02:
            # The closed form loses digits to cancellation in 1 - 2(E - E1)/a
            # at small loads (~1e-9 relative at a2 = 1e-3); use the regular
            # perturbation series of the elastica (derived with sympy, see
            # the doc).  Truncation error < 1e-3 a2^9 < 1e-18 here.
            zL = (
                a2 / 3.0
                - 4.0 * a2**3 / 105.0
                + 47.0 * a2**5 / 5775.0
                - 21584.0 * a2**7 / 10135125.0
            )
            dxL = (
                a2**2 / 15.0
                - 4.0 * a2**4 / 315.0
                + 2126.0 * a2**6 / 675675.0
                - 356164.0 * a2**8 / 402026625.0
            )
        else:
            dxL, zL = _elastica_elliptic(a2)
    elif method == "shooting":
        dxL, zL = _elastica_shooting(a2)
    else:
        raise ValueError(f"unknown method {method!r}")
    return dxL * L, sign * zL * L


def elastica_cantilever_tip_moment(M: float, L: float, EI: float) -> tuple[float, float]:
    """Tip displacement of a cantilever elastica under a pure tip moment.

    Constant moment M [N m] => constant curvature theta' = M/EI: the beam is a
    circular arc of radius R = EI/M and opening angle phi = M L/EI [rad]:

        x_L = R sin(phi),   z_L = R (1 - cos(phi))

    Returns ``(dx, dz) = (L - x_L, z_L)`` [m], same conventions as
    :func:`elastica_cantilever_tip` (M > 0 bends the tip in +z, i.e. the same
    side as a positive P).  Exact for all phi (phi = 2 pi closes the circle).
    """
    phi = M * L / EI
    if abs(phi) < 1e-4:
        dxL = phi**2 / 6.0 - phi**4 / 120.0
        zL = phi / 2.0 - phi**3 / 24.0
    else:
        dxL = 1.0 - math.sin(phi) / phi
        zL = 2.0 * math.sin(0.5 * phi) ** 2 / phi
    return dxL * L, zL * L


# =============================================================================
# 3. Heavy hanging string with a tip mass (rope pendulum), transverse modes
# =============================================================================


def hanging_string_frequency_determinant(
    omega: ArrayLike, L: float, rhoA: float, m_tip: float, *, g: float = G_DEFAULT
) -> FloatOrArray:
    """Frequency determinant D(omega) of the inextensible hanging string.

    With xi = m_tip/rhoA + x (x up from the tip mass) and z = 2 omega sqrt(xi/g)
    the mode is Y = A J0(z) + B Y0(z); the tip-mass condition
    -m omega^2 Y = m g Y_x at z0 = 2 omega sqrt(m_tip/(rhoA g)) reads
    A J2(z0) + B Y2(z0) = 0 and the pinned top Y(z1) = 0,
    z1 = 2 omega sqrt((m_tip/rhoA + L)/g), so

        D(omega) = J2(z0) Y0(z1) - Y2(z0) J0(z1) = 0.

    For m_tip = 0 it degenerates to J0(z1) = 0 (returned as such).
    """
    omega = np.asarray(omega, dtype=float)
    if m_tip == 0.0:
        return special.j0(2.0 * omega * math.sqrt(L / g))
    z0 = 2.0 * omega * math.sqrt(m_tip / (rhoA * g))
    z1 = 2.0 * omega * math.sqrt((m_tip / rhoA + L) / g)
    # normalised by the large-argument amplitude to keep D of order one
    return (special.jv(2, z0) * special.y0(z1) - special.yv(2, z0) * special.j0(z1)) * np.sqrt(
        z0 * z1
    )


def _bessel_frequencies(L: float, rhoA: float, m_tip: float, g: float, n: int) -> np.ndarray:
    """First n roots of the Bessel frequency equation (bracket scan + brentq)."""
    if rhoA == 0.0:
        raise ValueError("rhoA = 0: massless string, use the rigid pendulum sqrt(g/L)")
    if m_tip == 0.0:
        zeros = special.jn_zeros(0, n)
        return zeros / (2.0 * math.sqrt(L / g))
    # Scan steps: the fundamental is ~sqrt(g/L) or below; higher modes are spaced
    # by ~ pi / tau, tau = wave travel time top <-> tip (WKB).  Below the first
    # root the step is 1/40 of the smaller of the two scales, above it 1/40 of
    # pi/tau, so no pair of roots can be skipped (D has no poles for omega > 0).
    xi0, xi1 = m_tip / rhoA, m_tip / rhoA + L
    tau = 2.0 * (math.sqrt(xi1) - math.sqrt(xi0)) / math.sqrt(g)
    w_pend = math.sqrt(g / xi1)  # lower bound-ish scale of the fundamental
    step = min(w_pend, math.pi / tau) / 40.0

    def f(w):
        return float(hanging_string_frequency_determinant(w, L, rhoA, m_tip, g=g))

    roots: list[float] = []
    w_lo = step * 1e-3
    f_lo = f(w_lo)
    chunk = 2000
    while len(roots) < n:
        if roots:
            step = math.pi / tau / 40.0
        ws = w_lo + step * np.arange(1, chunk + 1)
        fs = np.asarray(hanging_string_frequency_determinant(ws, L, rhoA, m_tip, g=g))
        prev_w, prev_f = w_lo, f_lo
        for w, fw in zip(ws, fs):
            if prev_f == 0.0:
                roots.append(prev_w)
            elif prev_f * fw < 0.0:
                roots.append(
                    brentq(f, prev_w, w, xtol=1e-14 * w, rtol=4 * np.finfo(float).eps, maxiter=500)
                )
            if len(roots) >= n:
                break
            if len(roots) == 1 and step < math.pi / tau / 40.0:
                break  # restart the scan with the coarser step
            prev_w, prev_f = w, fw
        w_lo, f_lo = w, fw
    return np.array(roots[:n])


def _shooting_residual(omega, L, rhoA, m_tip, g, EA, rtol=1e-11, return_solution=False):
    """v(L; omega) for the (extensible) hanging string, shooting from the tip.

    Material coordinate p (unstretched), up from the tip mass; static tension
    T(p) = g (m_tip + rhoA p), stretch lam = 1 + T/EA.  First-order system in
    v and the transverse force w = (T/lam) v_p:

        v_p = lam w / T,        w_p = -rhoA omega^2 v,
        v(0) = 1,  w(0) = -m_tip omega^2        (tip mass: m v_tt = w),

    residual v(L) (pinned top).  EA = None / inf gives lam = 1.
    For m_tip = 0 the tip is singular (T(0) = 0); regular start v = 1,
    v_p = -omega^2/g (from g (p v_p)_p + omega^2 v = 0), handled by starting at
    a small p0 with the two-term series.
    """
    inv_EA = 0.0 if (EA is None or not np.isfinite(EA)) else 1.0 / EA
    w2 = omega * omega

    def rhs(p, y):
        T = g * (m_tip + rhoA * p)
        lam = 1.0 + T * inv_EA
        return [lam * y[1] / T, -rhoA * w2 * y[0]]

    if m_tip > 0.0:
        p0, y0 = 0.0, [1.0, -m_tip * w2]
    else:
        # series about the singular tip (inextensible leading order; EA terms
        # enter at O(p^2) relative and are below tolerance for p0 tiny)
        p0 = 1e-8 * L
        c = w2 / g
        v0 = 1.0 - c * p0 + c * c * p0**2 / 4.0
        vp0 = -c + c * c * p0 / 2.0
        T0 = g * rhoA * p0
        y0 = [v0, T0 / (1.0 + T0 * inv_EA) * vp0]
    sol = solve_ivp(
        rhs, (p0, L), y0, method="DOP853", rtol=rtol, atol=1e-14, dense_output=return_solution
    )
    if return_solution:
        return sol
    return sol.y[0, -1]


def hanging_string_frequencies(
    L: float, rhoA: float, m_tip: float, g: float = G_DEFAULT, EA: float | None = None, n: int = 3
) -> np.ndarray:
    """First ``n`` transverse natural circular frequencies [rad/s] of a rope pendulum.

    A heavy string (material length ``L`` [m], ``rhoA`` [kg/m] per unstretched
    length) pinned at the top, a point mass ``m_tip`` [kg] at the free lower
    end, small in-plane transverse oscillations about the vertical static state.
    x (or material p) is measured up from the tip mass.

    Inextensible (``EA is None``): T(x) = g (m_tip + rhoA x),

        rhoA y_tt = (T y_x)_x,   y(L) = 0,   m_tip y_tt = T y_x at x = 0,

    solved with Bessel functions (see
    :func:`hanging_string_frequency_determinant`), roots by bracket scan + brentq.

    Extensible (``EA`` [N] given): static stretch eps = T/EA, the linearised
    transverse equation in material coordinates is

        rhoA y_tt = ( T/(1+eps) y_p )_p,   m_tip y_tt = T/(1+eps) y_p at p = 0,

    solved by shooting (DOP853, rtol 1e-11) + brentq.  Brackets are scanned
    outwards from the inextensible roots (stretch lowers them by O(eps)); a
    root is accepted only if its eigenfunction has the mode's number of
    interior zeros (mode k: k-1), so large stretches are handled too.
    Assumptions: linear elastic N = EA eps, no bending stiffness, no damping,
    mass per unit unstretched length (so stretch does not change the mass).
    """
    if EA is None or not np.isfinite(EA):
        return _bessel_frequencies(L, rhoA, m_tip, g, n)
    w_in = _bessel_frequencies(L, rhoA, m_tip, g, n + 1)  # n+1: gap above the last mode

    def f(w):
        return _shooting_residual(w, L, rhoA, m_tip, g, EA)

    out = []
    for i, w0 in enumerate(w_in[:n]):
        # Bracket scan outwards from the inextensible root w0, alternately below
        # and above, in relative steps small against the gap to the neighbouring
        # inextensible roots (so a root of another mode is met, if ever, only
        # after this one).  Each candidate root is accepted only if its
        # eigenfunction has the mode's number of interior zeros.
        gaps = [w0 - (w_in[i - 1] if i > 0 else 0.0)]
        if i + 1 < len(w_in):
            gaps.append(w_in[i + 1] - w0)
        step = min(0.02, 0.1 * min(gaps) / w0)
        cache = {}

        def fc(k):
            if k not in cache:
                cache[k] = f(w0 * (1.0 + k * step))
            return cache[k]

        root = None
        kmax = int(0.9 / step)
        for k in range(1, kmax + 1):
            for lo, hi in ((-k, -k + 1), (k - 1, k)):
                if w0 * (1.0 + lo * step) <= 0.0:
                    continue
                if fc(lo) * fc(hi) < 0.0:
                    cand = brentq(
                        f,
                        w0 * (1.0 + lo * step),
                        w0 * (1.0 + hi * step),
                        xtol=1e-14 * w0,
                        rtol=4 * np.finfo(float).eps,
                        maxiter=500,
                    )
                    if _interior_zeros(cand, L, rhoA, m_tip, g, EA) == i:
                        root = cand
                        break
            if root is not None:
                break
        if root is None:
            raise RuntimeError(f"extensible string: no root found for mode {i + 1}")
        out.append(root)
    return np.array(out)


def _interior_zeros(omega, L, rhoA, m_tip, g, EA):
    """Number of sign changes of the shooting eigenfunction v(p) in (0, L)."""
    sol = _shooting_residual(omega, L, rhoA, m_tip, g, EA, return_solution=True)
    pp = np.linspace(0.0 if m_tip > 0 else 1e-8 * L, L * (1 - 1e-6), 4001)
    v = sol.sol(pp)[0]
    return int(np.sum(v[:-1] * v[1:] < 0.0))


def pendulum_period_corrected(
    L: float, rhoA: float, m_tip: float, EA: float | None = None, *, g: float = G_DEFAULT
) -> float:
    """Rope-pendulum period [s], rigid pendulum corrected to first order.

    Rayleigh quotient of the transverse problem with the linear (rigid
    pendulum) mode shape Y(p) = 1 - p/L, p up from the tip:

        omega^2 = int T/(1+eps) Y_p^2 dp / (m_tip + int rhoA Y^2 dp)
                = (g/L) (1 + mu/2 - eps0 (1 + mu + mu^2/3) + O(eps^2)) / (1 + mu/3)

    with mu = rhoA L / m_tip (rope/tip mass ratio) and eps0 = m_tip g / EA
    (static stretch at the tip).  To first order in (mu, eps0):

        omega^2 = (g/L) (1 + mu/6 - eps0),
        T = 2 pi sqrt(L/g) (1 - mu/12 + eps0/2).

    Error is O(mu^2, mu eps0, eps0^2) (Rayleigh: error quadratic in the
    mode-shape error, which is O(mu, eps0)).  EA None means inextensible.
    """
    mu = rhoA * L / m_tip
    eps0 = 0.0 if (EA is None or not np.isfinite(EA)) else m_tip * g / EA
    return 2.0 * math.pi * math.sqrt(L / g) * (1.0 - mu / 12.0 + eps0 / 2.0)


# =============================================================================
# 4. Planar variable-length pendulum with a moving pivot
# =============================================================================


@dataclass
class PendulumSolution:
    """Solution of :func:`variable_length_pendulum` at the requested times.

    t [s], theta [rad] (from the downward vertical, positive towards +x),
    theta_dot [rad/s], tension_per_mass [N/kg = m/s^2] (rope tension T/m),
    L [m] rope length, x_rel, z_rel [m] payload position relative to the pivot.
    """

    t: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    tension_per_mass: np.ndarray
    L: np.ndarray
    x_rel: np.ndarray
    z_rel: np.ndarray


def variable_length_pendulum(
    t_eval: ArrayLike,
    L_of_t: Callable[[float], float],
    Ld_of_t: Callable[[float], float],
    Ldd_of_t: Callable[[float], float],
    x_pivot_dd_of_t: Callable[[float], float],
    theta0: float,
    thetad0: float,
    *,
    g: float = G_DEFAULT,
    rtol: float = 1e-12,
    atol: float = 1e-14,
) -> PendulumSolution:
    """Exact planar pendulum of prescribed length L(t) with a moving pivot.

    Point mass m on a massless inextensible rope of prescribed length L(t) [m]
    hanging from a pivot that moves horizontally with prescribed acceleration
    x_p''(t) [m/s^2] (only the acceleration enters).  Mass at
    (x_p + L sin theta, -L cos theta) with z up; theta from the downward
    vertical, positive towards +x.  Lagrange (or Newton in polar components):

        L theta'' + 2 L' theta' + g sin(theta) + x_p'' cos(theta) = 0

    and the radial balance gives the rope tension per unit mass

        T/m = g cos(theta) + L theta'^2 - L'' - x_p'' sin(theta).

    Solved with DOP853, rtol 1e-12 (default).  ``t_eval`` must be increasing;
    the initial conditions (theta0 [rad], thetad0 [rad/s]) are at t_eval[0].
    Hoisting up means L' < 0.  Returns a :class:`PendulumSolution`.
    """
    t_eval = np.asarray(t_eval, dtype=float)

    def rhs(t, y):
        th, om = y
        L = L_of_t(t)
        thdd = -(2.0 * Ld_of_t(t) * om + g * math.sin(th) + x_pivot_dd_of_t(t) * math.cos(th)) / L
        return [om, thdd]

    sol = solve_ivp(
        rhs,
        (t_eval[0], t_eval[-1]),
        [theta0, thetad0],
        method="DOP853",
        t_eval=t_eval,
        rtol=rtol,
        atol=atol,
    )
    if not sol.success:  # pragma: no cover
        raise RuntimeError(sol.message)
    th, om = sol.y
    Lv = np.array([L_of_t(t) for t in t_eval])
    Lddv = np.array([Ldd_of_t(t) for t in t_eval])
    apv = np.array([x_pivot_dd_of_t(t) for t in t_eval])
    T = g * np.cos(th) + Lv * om**2 - Lddv - apv * np.sin(th)
    return PendulumSolution(
        t=t_eval,
        theta=th,
        theta_dot=om,
        tension_per_mass=T,
        L=Lv,
        x_rel=Lv * np.sin(th),
        z_rel=-Lv * np.cos(th),
    )


def linear_pendulum_constant_hoist_speed(
    t: ArrayLike, L0: float, v: float, theta0: float, thetad0: float, *, g: float = G_DEFAULT
) -> tuple[FloatOrArray, FloatOrArray]:
    """Exact solution of the *linearised* pendulum with L = L0 + v t (v != 0).

        L theta'' + 2 v theta' + g theta = 0
    In the variable L (dL = v dt) this is L theta_LL + 2 theta_L + (g/v^2) theta = 0,
    whose solutions are theta = L^(-1/2) Z_1(u), u = 2 sqrt(g L)/|v|
    (Z_1 = J_1, Y_1).  Constants from theta(0) = theta0, theta'(0) = thetad0.
    Returns (theta, theta_dot) at times t [s].  Independent reference for the
    nonlinear solver at small amplitude (difference O(theta^3)).
    """
    t = np.asarray(t, dtype=float)
    c = 2.0 * math.sqrt(g) / abs(v)

    def basis(L):
        u = c * np.sqrt(L)
        f1 = special.j1(u) / np.sqrt(L)
        f2 = special.y1(u) / np.sqrt(L)
        # d/dL [L^-1/2 Z1(u)] = L^-1/2 Z1'(u) du/dL - 1/2 L^-3/2 Z1(u), du/dL = c/(2 sqrt L)
        # Z1'(u) = Z0(u) - Z1(u)/u
        d1 = (special.j0(u) - special.j1(u) / u) * c / (2.0 * L) - 0.5 * special.j1(u) / L**1.5
        d2 = (special.y0(u) - special.y1(u) / u) * c / (2.0 * L) - 0.5 * special.y1(u) / L**1.5
        return f1, f2, d1, d2

    f1, f2, d1, d2 = basis(L0)
    A = np.array([[f1, f2], [d1 * v, d2 * v]])
    a, b = np.linalg.solve(A, [theta0, thetad0])
    L = L0 + v * t
    F1, F2, D1, D2 = basis(L)
    return a * F1 + b * F2, v * (a * D1 + b * D2)


# =============================================================================
# 5. Time-integrator spectral analysis (linear undamped SDOF, q'' + omega^2 q = 0)
# =============================================================================


@dataclass(frozen=True)
class AlphaParameters:
    """Generalized-alpha parameters (Chung & Hulbert 1993 / Arnold & Bruls 2007)."""

    alpha_m: float
    alpha_f: float
    beta: float
    gamma: float


def generalized_alpha_parameters(rho_inf: float) -> AlphaParameters:
    """Optimal generalized-alpha parameters for a given rho_inf in [0, 1].

        alpha_m = (2 rho_inf - 1)/(rho_inf + 1),   alpha_f = rho_inf/(rho_inf + 1),
        gamma   = 1/2 - alpha_m + alpha_f,          beta = (1/4)(1 - alpha_m + alpha_f)^2.

    The same numbers serve the Chung-Hulbert form and the Arnold-Bruls form
    (whose gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2/4 are identical).
    """
    if not 0.0 <= rho_inf <= 1.0:
        raise ValueError("rho_inf must be in [0, 1]")
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    return AlphaParameters(am, af, beta, gamma)


def newmark_amplification(omega_h: float, beta: float, gamma: float) -> np.ndarray:
    """Amplification matrix of Newmark's method for q'' + omega^2 q = 0.

    State X_n = (q_n, h v_n, h^2 a_n); with Omega = omega h:

        q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1})
        v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1})
        a_{n+1} = -omega^2 q_{n+1}

    written as L X_{n+1} = R X_n, returned A = L^{-1} R (3x3).
    """
    W = omega_h**2
    Lm = np.array([[1.0, 0.0, -beta], [0.0, 1.0, -gamma], [W, 0.0, 1.0]])
    Rm = np.array([[1.0, 1.0, 0.5 - beta], [0.0, 1.0, 1.0 - gamma], [0.0, 0.0, 0.0]])
    return np.linalg.solve(Lm, Rm)


def generalized_alpha_amplification(
    omega_h: float, rho_inf: float | None = None, params: AlphaParameters | None = None
) -> np.ndarray:
    """Amplification matrix of Chung-Hulbert generalized-alpha (3x3).

    Convention (Chung & Hulbert 1993): x_{n+1-alpha} = (1-alpha) x_{n+1} + alpha x_n,
    balance  M a_{n+1-alpha_m} + K q_{n+1-alpha_f} = 0, Newmark updates for q, v.
    For the SDOF, state X = (q, h v, h^2 a), Omega = omega h:

        (1-alpha_m) A_{n+1} + alpha_m A_n + Omega^2 ((1-alpha_f) q_{n+1} + alpha_f q_n) = 0
        q_{n+1} = q_n + V_n + (1/2 - beta) A_n + beta A_{n+1}
        V_{n+1} = V_n + (1 - gamma) A_n + gamma A_{n+1}

    Give ``rho_inf`` (optimal parameters) or explicit ``params``.
    """
    p = params if params is not None else generalized_alpha_parameters(_rho_inf(rho_inf))
    W = omega_h**2
    am, af, b, gm = p.alpha_m, p.alpha_f, p.beta, p.gamma
    Lm = np.array([[1.0, 0.0, -b], [0.0, 1.0, -gm], [W * (1.0 - af), 0.0, 1.0 - am]])
    Rm = np.array([[1.0, 1.0, 0.5 - b], [0.0, 1.0, 1.0 - gm], [-W * af, 0.0, -am]])
    return np.linalg.solve(Lm, Rm)


def arnold_bruls_amplification(
    omega_h: float, rho_inf: float | None = None, params: AlphaParameters | None = None
) -> np.ndarray:
    """Amplification matrix of the Arnold-Bruls generalized-alpha method (4x4).

    Equations of motion satisfied exactly at t_{n+1}: qdd_{n+1} = -omega^2 q_{n+1};
    acceleration-like variable a:

        (1-alpha_m) a_{n+1} + alpha_m a_n = (1-alpha_f) qdd_{n+1} + alpha_f qdd_n
        q_{n+1} = q_n + h v_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1}
        v_{n+1} = v_n + h (1-gamma) a_n + h gamma a_{n+1}

    State X = (q, h v, h^2 a, h^2 qdd) -- the true acceleration is carried as a
    separate variable, so this is written independently of the 3x3 Chung-Hulbert
    matrix (for linear constant-coefficient problems the nonzero eigenvalues
    coincide; a test shows it).  Parameters: alpha_m = (2 rho-1)/(rho+1),
    alpha_f = rho/(rho+1), gamma = 1/2 + alpha_f - alpha_m, beta = (gamma+1/2)^2/4.
    """
    if params is None:
        rho_inf = _rho_inf(rho_inf)
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError("rho_inf must be in [0, 1]")
        am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
        af = rho_inf / (rho_inf + 1.0)
        gm = 0.5 + af - am
        b = 0.25 * (gm + 0.5) ** 2
    else:
        am, af, b, gm = params.alpha_m, params.alpha_f, params.beta, params.gamma
    W = omega_h**2
    # unknowns (q1, V1, A1, Qdd1); rows: q-update, v-update, EOM, a-recurrence
    Lm = np.array(
        [
            [1.0, 0.0, -b, 0.0],
            [0.0, 1.0, -gm, 0.0],
            [W, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0 - am, -(1.0 - af)],
        ]
    )
    Rm = np.array(
        [
            [1.0, 1.0, 0.5 - b, 0.0],
            [0.0, 1.0, 1.0 - gm, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -am, af],
        ]
    )
    return np.linalg.solve(Lm, Rm)


def _rho_inf(rho_inf: float | None) -> float:
    if rho_inf is None:
        raise ValueError("give rho_inf (the optimal parameters) or explicit params")
    return rho_inf


def _spectral_radius(A: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def _vectorise(fun: Callable[[float], float], omega_h: ArrayLike) -> FloatOrArray:
    oh = np.asarray(omega_h, dtype=float)
    if oh.ndim == 0:
        return fun(float(oh))
    return np.array([fun(float(x)) for x in oh.ravel()]).reshape(oh.shape)


def newmark_spectral_radius(omega_h: ArrayLike, beta: float, gamma: float) -> FloatOrArray:
    """Spectral radius of Newmark's amplification matrix (scalar or array omega_h)."""
    return _vectorise(lambda x: _spectral_radius(newmark_amplification(x, beta, gamma)), omega_h)


def generalized_alpha_spectral_radius(omega_h: ArrayLike, rho_inf: float) -> FloatOrArray:
    """Spectral radius of Chung-Hulbert generalized-alpha; -> rho_inf as omega_h -> inf."""
    return _vectorise(
        lambda x: _spectral_radius(generalized_alpha_amplification(x, rho_inf)), omega_h
    )


def arnold_bruls_spectral_radius(omega_h: ArrayLike, rho_inf: float) -> FloatOrArray:
    """Spectral radius of the Arnold-Bruls generalized-alpha amplification matrix."""
    return _vectorise(lambda x: _spectral_radius(arnold_bruls_amplification(x, rho_inf)), omega_h)


@dataclass
class Dissipation:
    """Spectral characteristics of a scheme at one omega*h.

    spectral_radius: max |eigenvalue|; amplitude_ratio: |lambda_principal|, the
    per-step amplitude ratio of the physical (principal) mode; damping_ratio
    xi_bar and period_elongation (T_bar - T)/T from lambda = exp(Omega_bar (-xi_bar +- i))
    (Hughes 1987): Omega_bar = arg(lambda), xi_bar = -ln|lambda| / Omega_bar,
    period_elongation = omega_h / Omega_bar - 1.  NaN where the principal roots
    are real (beyond the bifurcation).
    """

    omega_h: float
    spectral_radius: float
    amplitude_ratio: float
    damping_ratio: float
    period_elongation: float


def algorithmic_dissipation(A: np.ndarray, omega_h: float) -> Dissipation:
    """Damping ratio, period elongation, amplitude ratio from an amplification matrix.

    The principal roots are the complex-conjugate pair of A (the spurious
    roots of these schemes are real).  ``A`` from any of the *_amplification
    functions at the same ``omega_h``.
    """
    lam = np.linalg.eigvals(A)
    rho = float(np.max(np.abs(lam)))
    cplx = lam[np.abs(lam.imag) > 1e-14 * max(1.0, rho)]
    if cplx.size == 0:
        return Dissipation(omega_h, rho, float("nan"), float("nan"), float("nan"))
    l1 = cplx[np.argmax(cplx.imag)]
    Ob = float(np.angle(l1))
    amp = float(abs(l1))
    xi = -math.log(amp) / Ob
    return Dissipation(omega_h, rho, amp, xi, omega_h / Ob - 1.0)


def arnold_bruls_amplitude_ratio(omega_h: ArrayLike, rho_inf: float) -> FloatOrArray:
    """Per-step amplitude ratio |lambda_principal| of Arnold-Bruls generalized-alpha.

    After n steps of free vibration (once the spurious root has decayed) the
    amplitude is multiplied by ratio**n = exp(-n xi_bar Omega_bar).
    """
    return _vectorise(
        lambda x: (
            algorithmic_dissipation(arnold_bruls_amplification(x, rho_inf), x).amplitude_ratio
        ),
        omega_h,
    )


class DiscreteResponse(TypedDict):
    """Arrays (n_steps + 1,) of :func:`sdof_free_response`: t [s], q, v, a, qdd."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    qdd: np.ndarray


def sdof_free_response(
    scheme: str,
    omega: float,
    h: float,
    n_steps: int,
    q0: float,
    v0: float,
    *,
    rho_inf: float | None = None,
    beta: float | None = None,
    gamma: float | None = None,
) -> DiscreteResponse:
    """Exact discrete response of a scheme for q'' + omega^2 q = 0 (bit-for-bit reference).

    ``scheme`` in {"newmark", "chung_hulbert", "arnold_bruls"}.  Starts with
    a_0 = qdd_0 = -omega^2 q0 (consistent initial acceleration, the usual
    choice).  Returns dict with arrays t, q, v, a (a: Newmark/C-H acceleration or
    Arnold-Bruls pseudo-acceleration) and qdd (true acceleration).
    """
    Oh = omega * h
    a0 = -(omega**2) * q0
    if scheme == "newmark":
        if beta is None or gamma is None:
            raise ValueError("scheme 'newmark': give beta and gamma")
        A = newmark_amplification(Oh, beta, gamma)
        X = np.array([q0, h * v0, h * h * a0])
    elif scheme == "chung_hulbert":
        A = generalized_alpha_amplification(Oh, rho_inf)
        X = np.array([q0, h * v0, h * h * a0])
    elif scheme == "arnold_bruls":
        A = arnold_bruls_amplification(Oh, rho_inf)
        X = np.array([q0, h * v0, h * h * a0, h * h * a0])
    else:
        raise ValueError(scheme)
    out = np.empty((n_steps + 1, X.size))
    out[0] = X
    for k in range(n_steps):
        X = A @ X
        out[k + 1] = X
    q, v, a = out[:, 0], out[:, 1] / h, out[:, 2] / h**2
    qdd = (
        out[:, 3] / h**2
        if scheme == "arnold_bruls"
        else (-(omega**2) * q if scheme == "newmark" else a)
    )
    return DiscreteResponse(t=h * np.arange(n_steps + 1), q=q, v=v, a=a, qdd=qdd)
