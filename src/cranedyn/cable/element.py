"""The ALE-ANCF cable element: elastic forces, tangent stiffness, axial damping, inertia.

Element unknowns per element: four nodal vectors q_e = [r_1, r_1', r_2, r_2'] (3 each,
m and -), flattened as index 3 k + i (k: nodal vector, i: x, y, z). The material
coordinates s_1, s_2 of the element are known functions of time (docs/model.md §1).

Elastic model (Gerstmayr & Irschik, docs/model.md §1). With a = r', b = r'' at a point and
the invariants c = a.a, d = b.b, e = a.b, the energy density is

    W(c, d, e) = EA/2 (sqrt(c) - 1)^2 + EI/2 (c d - e^2) c^(-m),

because |a x b|^2 = c d - e^2 and K^2 = |a x b|^2 / g^2 with g = c (paper, m = 2) or
g = c^(3/2) (exact curvature, m = 3). Writing K^2 this way (not K = |a x b| / g) keeps
W smooth at zero curvature, where |a x b| has no derivative. Chain rule, W_x = dW/dx:

    dW/da = 2 W_c a + W_e b,          dW/db = 2 W_d b + W_e a
    H_aa = 4 W_cc a a^T + 2 W_ce (a b^T + b a^T) + W_ee b b^T + 2 W_c I
    H_ab = 4 W_cd a b^T + 2 W_ce a a^T + 2 W_de b b^T + W_ee b a^T + W_e I     (d2W/da db)
    H_bb = 4 W_dd b b^T + 2 W_de (a b^T + b a^T) + W_ee a a^T + 2 W_d I

and with a = sum N_p,k q_k, b = sum N_pp,k q_k, dp = l dxi:

    Q_el,k = l ∫ (N_p,k dW/da + N_pp,k dW/db) dxi
    K_el,kj = l ∫ (N_p,k N_p,j H_aa + N_p,k N_pp,j H_ab + N_pp,k N_p,j H_ab^T + N_pp,k N_pp,j H_bb) dxi

The partials of W are generated symbolically (``generate.py``).

Gauss orders (defaults, both settable). Axial: 5 points. For small strain
W_a ~ EA/8 (c - 1)^2 and c is a quartic in xi (a = r' is quadratic), so the energy is
a polynomial of degree 8, integrated exactly by 5 points (exact to degree 9); fewer
points under-integrate the stretching energy of curved states. Bending: 4 points; the
numerator c d - e^2 = |a x b|^2 is of degree 6 (a x b is cubic), exact with 4 points
(degree 7) when c is nearly constant, as it is at rope strains (< 1 %).

Axial Kelvin-Voigt damping: a viscous axial force D eps_dot (D in N s) with the
material strain rate eps_dot = u . (da/dt at fixed p), u = a/|a|, where
da/dt|_p = sum N_p,k qd_k + sum (dN_p,k/ds1 s1d + dN_p,k/ds2 s2d) q_k includes the
convective part of sliding material. Its generalised force Q_d,k = l ∫ D eps_dot N_p,k u dxi,
with tangents (P = (I - u u^T)/|a|, C_j = convective coefficient of q_j):

    dQ_d,k/dqd_j = l ∫ D N_p,k N_p,j u u^T
    dQ_d,k/dq_j  = l ∫ D [N_p,k N_p,j u (P da/dt)^T + N_p,k C_j u u^T + eps_dot N_p,k N_p,j P]
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from math import sqrt
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from . import _generated as gen
from .assembly import _gather, _scatter

if TYPE_CHECKING:
    from .section import CableSection


@lru_cache(maxsize=64)
def _gauss_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    xi, wi = 0.5 * (x + 1.0), 0.5 * w
    xi.flags.writeable = False
    wi.flags.writeable = False
    return xi, wi


def gauss_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on [0, 1] (n points, exact to degree 2n - 1)."""
    return _gauss_rule(int(n))


@dataclass(frozen=True)
class Quadrature:
    """Gauss orders of the elastic integrals (points per element)."""

    axial: int = 5
    bending: int = 4

    def __post_init__(self):
        for name in ("axial", "bending"):
            n = getattr(self, name)
            if not (isinstance(n, int) and 1 <= n <= 20):
                raise ValueError(f"quadrature.{name} = {n!r}: must be an integer in [1, 20]")


@njit(cache=True, inline="always")
def _point_invariants(qe, Na, Nb, el, g):
    """a = r_p = sum N_p,k q_k and b = r_pp of element el at Gauss point g, with the
    invariants c = a.a, d = b.b, e = a.b: (a0, a1, a2, b0, b1, b2, c, d, e). The sums run
    in scalars (registers), not through arrays: a chain of dependent loads and stores
    costs more than the arithmetic."""
    a0 = a1 = a2 = b0 = b1 = b2 = 0.0
    for k in range(4):
        na = Na[el, g, k]
        nb = Nb[el, g, k]
        x0 = qe[el, k, 0]
        x1 = qe[el, k, 1]
        x2 = qe[el, k, 2]
        a0 += na * x0
        a1 += na * x1
        a2 += na * x2
        b0 += nb * x0
        b1 += nb * x1
        b2 += nb * x2
    c = a0 * a0 + a1 * a1 + a2 * a2
    d = b0 * b0 + b1 * b1 + b2 * b2
    e = a0 * b0 + a1 * b1 + a2 * b2
    return a0, a1, a2, b0, b1, b2, c, d, e


@njit(cache=True, inline="always")
def _point_vectors(qe, Na, Nb, el, g, a, b):
    """``_point_invariants`` with a, b written into the arrays a, b; returns (c, d, e)."""
    a[0], a[1], a[2], b[0], b[1], b[2], c, d, e = _point_invariants(qe, Na, Nb, el, g)
    return c, d, e


@njit(cache=True, inline="always")
def axial_force(eps, EA, slack):
    """(N, dN/deps) [N, N] of the axial law at strain eps [-]: the one definition of it.

    slack = 0: the linear law N = EA eps (a bar: it pushes in compression). slack =
    delta > 0: the tension-only rope law (a rope cannot push), C1 in eps:

        N = EA eps                      eps >= delta
        N = EA (eps + delta)^2 / (4 delta)    |eps| < delta
        N = 0                           eps <= -delta
    """
    if slack == 0.0 or eps >= slack:
        return EA * eps, EA
    if eps <= -slack:
        return 0.0, 0.0
    s = eps + slack
    return EA * s * s / (4.0 * slack), EA * s / (2.0 * slack)


@njit(cache=True, inline="always")
def _axial_partials(c, EA, slack):
    """(W, W_c, W_cc) of the axial energy density W(c) [J/m], c = r'.r', eps = sqrt(c) - 1,
    W = integral of N(eps) (``axial_force``), W_c = N / (2 sqrt c),
    W_cc = N'(eps) / (4 c) - N / (4 c^(3/2)).

    In the linear branch (slack = 0, or eps >= delta) these are the expressions of
    ``gen.energy_partials(c, d, e, EA, 0, m)`` operation for operation,
    W = EA/2 (sqrt c - 1)^2, W_c = EA/2 (1 - 1/sqrt c), W_cc = EA/4 c^(-3/2), so a rope
    in tension gets the same forces and tangent with or without the tension-only law.
    The energy is W = int_{-delta}^{eps} N: zero while slack, EA (eps + delta)^3 /
    (12 delta) in the blend and EA eps^2/2 + EA delta^2/6 in tension (the constant
    makes it continuous; it has no force)."""
    sc = sqrt(c)
    eps = sc - 1.0
    if slack == 0.0 or eps >= slack:
        W = 0.5 * EA * (sc - 1.0) ** 2
        if slack != 0.0:
            W += EA * slack * slack / 6.0
        W_c = 0.5 * EA - 0.5 * EA / sc
        W_cc = 0.25 * EA / (c * sc)
        return W, W_c, W_cc
    if eps <= -slack:
        return 0.0, 0.0, 0.0
    s = eps + slack
    N = EA * s * s / (4.0 * slack)
    dN = EA * s / (2.0 * slack)
    W = EA * s * s * s / (12.0 * slack)
    return W, N / (2.0 * sc), dN / (4.0 * c) - N / (4.0 * c * sc)


@njit(cache=True, inline="always")
def energy_partials(c, d, e, EA, EI, m, slack):
    """(W, W_c, W_d, W_e, W_cc, W_cd, W_ce, W_dd, W_de, W_ee) of the energy density at
    any curvature exponent m: the axial law (``_axial_partials``) plus the generated
    bending partials (``gen.energy_partials`` with EA = 0, whose axial terms are exact
    zeros then). The general reference of ``elastic_forces``."""
    Wa, Wac, Wacc = _axial_partials(c, EA, slack)
    W, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee = gen.energy_partials(c, d, e, 0.0, EI, m)
    return W + Wa, Wc + Wac, Wd, We, Wcc + Wacc, Wcd, Wce, Wdd, Wde, Wee


@njit(cache=True, inline="always")
def _bending_partials(c, d, e, EI, m):
    """(W, W_c, W_d, W_e, W_cc, W_cd, W_ce, W_ee) of the bending energy at m = 2 (paper)
    or m = 3 (exact) from the generated integer-power forms; W_dd = W_de = 0."""
    if m == 2.0:
        return gen.bending_partials_paper(c, d, e, EI)
    return gen.bending_partials_exact(c, d, e, EI)


@njit(cache=True, inline="always")
def _point_partials(c, d, e, EA, EI, m, slack):
    """(W, W_c, W_d, W_e, W_cc, W_cd, W_ce, W_ee) of the energy density at a point: the
    axial law (``_axial_partials``, when EA != 0) plus the generated bending partials
    (``_bending_partials``, when EI != 0); W_dd = W_de = 0. What every elastic path
    integrates (``_assemble_rule``)."""
    W = Wc = Wd = We = Wcc = Wcd = Wce = Wee = 0.0
    if EI != 0.0:
        W, Wc, Wd, We, Wcc, Wcd, Wce, Wee = _bending_partials(c, d, e, EI, m)
    if EA != 0.0:
        Wa, Wac, Wacc = _axial_partials(c, EA, slack)
        W += Wa
        Wc += Wac
        Wcc += Wacc
    return W, Wc, Wd, We, Wcc, Wcd, Wce, Wee


@njit(cache=True, inline="always")
def _point_energy(c, d, e, EA, EI, m, slack):
    """W of ``_point_partials`` alone (the same partial functions, their first value),
    for the energy-only paths: the compiler then drops the derivatives."""
    W = 0.0
    if EI != 0.0:
        W = _bending_partials(c, d, e, EI, m)[0]
    if EA != 0.0:
        W += _axial_partials(c, EA, slack)[0]
    return W


@njit(cache=True)
def energy_density(c, d, e, EA, EI, m, slack):
    """W(c, d, e) [J/m] of the element's energy density (``_point_partials``): the axial
    law of strain sqrt(c) - 1 plus EI/2 (c d - e^2) c^(-m); c = r'.r', d = r''.r'',
    e = r'.r''; m = 2 (paper) or 3 (exact curvature)."""
    return _point_energy(c, d, e, EA, EI, m, slack)


# what _assemble_rule accumulates into K
TANGENT_NONE = 0  # no tangent (K may be empty)
TANGENT_UPPER = 1  # the node-pair blocks j >= k only (K is symmetric: mirrored by the caller)
TANGENT_FULL = 2  # all 16 node-pair blocks


@njit(cache=True, inline="always")
def _add_gradient(Q, el, g, Na, Nb, w, a, b, Wc, Wd, We, bending, ga, gb):
    """Q_el,k += w (N_p,k dW/da + N_pp,k dW/db) with dW/da = 2 W_c a + W_e b and
    dW/db = 2 W_d b + W_e a (dW/db = 0 and only W_c taken without bending)."""
    if bending:
        for i in range(3):
            ga[i] = 2.0 * Wc * a[i] + We * b[i]
            gb[i] = 2.0 * Wd * b[i] + We * a[i]
        for k in range(4):
            nak = Na[el, g, k]
            nbk = Nb[el, g, k]
            for i in range(3):
                Q[el, k, i] += w * (nak * ga[i] + nbk * gb[i])
    else:
        for i in range(3):
            ga[i] = 2.0 * Wc * a[i]
        for k in range(4):
            nak = Na[el, g, k]
            for i in range(3):
                Q[el, k, i] += w * (nak * ga[i])


@njit(cache=True)
def _assemble_rule(qe, Na, Nb, wl, EA, EI, m, slack, tangent, Q, K, U):
    """The Gauss-point loop of the elastic element with its tangent, one rule (the forces
    or the energy alone have loops of their own, ``_forces_rule`` and ``_energy_rule``:
    the same point partials and, per entry, the same operations).

    qe (ne,4,3) nodal vectors; Na, Nb (ne,ng,4) N_p and N_pp at the points; wl (ne,ng)
    weights times element length [m]; EA [N], EI [N m^2], m, slack: the energy density
    (``_point_partials``). At every point, with w = wl[el, g], a = r_p, b = r_pp:

        U_el += w W                                                (U not empty)
        Q_el,k += w (N_p,k dW/da + N_pp,k dW/db)                    (Q not empty)
        K_el,kj += w (N_p,k N_p,j H_aa + N_p,k N_pp,j H_ab
                      + N_pp,k N_p,j H_ab^T + N_pp,k N_pp,j H_bb)   (``tangent``)

    tangent: TANGENT_UPPER (blocks j >= k) or TANGENT_FULL. With EI = 0
    (the axial rule) W depends on c alone: dW/db = 0, H_ab = H_bb = 0 and only the a-a
    coupling is accumulated (the terms skipped are exact zeros)."""
    ne, ng = wl.shape
    forces = Q.shape[0] > 0
    energy = U.shape[0] > 0
    bending = EI != 0.0
    a = np.empty(3)
    b = np.empty(3)
    ga = np.empty(3)
    gb = np.zeros(3)
    Haa = np.empty((3, 3))
    Hab = np.empty((3, 3))
    Hbb = np.empty((3, 3))
    for el in range(ne):
        for g in range(ng):
            w = wl[el, g]
            c, d, e = _point_vectors(qe, Na, Nb, el, g, a, b)
            W, Wc, Wd, We, Wcc, Wcd, Wce, Wee = _point_partials(c, d, e, EA, EI, m, slack)
            if energy:
                U[el] += w * W
            if forces:
                _add_gradient(Q, el, g, Na, Nb, w, a, b, Wc, Wd, We, bending, ga, gb)
            if not bending:
                for i in range(3):
                    for j in range(3):
                        Haa[i, j] = 4.0 * Wcc * a[i] * a[j]
                    Haa[i, i] += 2.0 * Wc
                for k in range(4):
                    nak = Na[el, g, k]
                    for j in range(k if tangent == TANGENT_UPPER else 0, 4):
                        caa = w * nak * Na[el, g, j]
                        for i in range(3):
                            for jj in range(3):
                                K[el, 3 * k + i, 3 * j + jj] += caa * Haa[i, jj]
                continue
            _point_hessian(a, b, Wc, Wd, We, Wcc, Wcd, Wce, Wee, Haa, Hab, Hbb)
            for k in range(4):
                nak = Na[el, g, k]
                nbk = Nb[el, g, k]
                for j in range(k if tangent == TANGENT_UPPER else 0, 4):
                    naj = Na[el, g, j]
                    nbj = Nb[el, g, j]
                    caa = w * nak * naj
                    cab = w * nak * nbj
                    cba = w * nbk * naj
                    cbb = w * nbk * nbj
                    for i in range(3):
                        for jj in range(3):
                            K[el, 3 * k + i, 3 * j + jj] += (
                                caa * Haa[i, jj]
                                + cab * Hab[i, jj]
                                + cba * Hab[jj, i]
                                + cbb * Hbb[i, jj]
                            )


@njit(cache=True, inline="always")
def _point_hessian(a, b, Wc, Wd, We, Wcc, Wcd, Wce, Wee, Haa, Hab, Hbb):
    """Hessian blocks of W(c, d, e) with respect to a = r_p and b = r_pp at one point,
    c = a.a, d = b.b, e = a.b, W_dd = W_de = 0 (chain rule; written into the arrays):
    H_aa = 4 W_cc a a^T + 2 W_ce (a b^T + b a^T) + W_ee b b^T + 2 W_c I,
    H_ab = 4 W_cd a b^T + 2 W_ce a a^T + W_ee b a^T + W_e I,
    H_bb = W_ee a a^T + 2 W_d I."""
    for i in range(3):
        for j in range(3):
            Haa[i, j] = (
                4.0 * Wcc * a[i] * a[j]
                + 2.0 * Wce * (a[i] * b[j] + b[i] * a[j])
                + Wee * b[i] * b[j]
            )
            Hab[i, j] = 4.0 * Wcd * a[i] * b[j] + 2.0 * Wce * a[i] * a[j] + Wee * b[i] * a[j]
            Hbb[i, j] = Wee * a[i] * a[j]
        Haa[i, i] += 2.0 * Wc
        Hab[i, i] += We
        Hbb[i, i] += 2.0 * Wd


class ElasticLaw(NamedTuple):
    """The elastic constants as the kernels take them: EA [N], EI [N m^2], the curvature
    exponent m (2 paper, 3 exact) and the axial law's slack strain delta (0: linear;
    ``axial_force``)."""

    EA: float
    EI: float
    m: float
    slack: float


class ElementRules(NamedTuple):
    """The two Gauss rules of every element: N_p, N_pp (ne, ng, 4) at the points and the
    weights times length wl (ne, ng) [m], axial (``_a``) and bending (``_b``)."""

    Na_a: np.ndarray
    Nb_a: np.ndarray
    wl_a: np.ndarray
    Na_b: np.ndarray
    Nb_b: np.ndarray
    wl_b: np.ndarray


class AleData(NamedTuple):
    """The ALE inertia of the elements ``act`` (int64, those with a moving end): rhoA
    [kg/m], the nodes' material rates sd, sdd [m/s, m/s^2] and the length tables G1, G2,
    H11, H12, H22 (ne, 4, 4) per unit rhoA."""

    act: np.ndarray
    rhoA: float
    sd: np.ndarray
    sdd: np.ndarray
    G1: np.ndarray
    G2: np.ndarray
    H11: np.ndarray
    H12: np.ndarray
    H22: np.ndarray


@njit(cache=True, inline="always")
def _point_gradient(qe, Na, el, g):
    """r' = sum_k N_p,k q_k at Gauss point g of element el, as three scalars (the axial
    rule's only invariant is c = r'.r'; no r'' formed)."""
    a0 = a1 = a2 = 0.0
    for k in range(4):
        na = Na[el, g, k]
        a0 += na * qe[el, k, 0]
        a1 += na * qe[el, k, 1]
        a2 += na * qe[el, k, 2]
    return a0, a1, a2


@njit(cache=True)
def _energy_rule(qe, Na, Nb, wl, EA, EI, m, slack, U):
    """``_assemble_rule`` of the energy alone (U_el += w W at every point), as a loop of
    its own: measured 1.5x faster than the general loop's energy-only branch (which,
    made a loop of its own inside it, slows the forces-only path by ~1.5x instead). The
    axial rule (EI = 0) forms a and c = a.a alone, as ``_forces_rule`` does: the same
    operations for c (the same bits), without b = r_pp, which W(c) does not use."""
    ne, ng = wl.shape
    bending = EI != 0.0
    for el in range(ne):
        u = 0.0
        for g in range(ng):
            if bending:
                c, d, e = _point_invariants(qe, Na, Nb, el, g)[6:]
                u += wl[el, g] * _point_energy(c, d, e, EA, EI, m, slack)
                continue
            a0, a1, a2 = _point_gradient(qe, Na, el, g)
            c = a0 * a0 + a1 * a1 + a2 * a2
            u += wl[el, g] * _point_energy(c, 0.0, 0.0, EA, 0.0, m, slack)
        U[el] += u


@njit(cache=True)
def _forces_rule(qe, Na, Nb, wl, EA, EI, m, slack, Q):
    """``_assemble_rule`` of the forces alone (Q_el,k += w (N_p,k dW/da + N_pp,k dW/db)
    at every point), as a loop of its own for the residual evaluations of Newton: the
    same operations on every entry of Q in the same order (the same bits), with a, b
    and the gradients in scalars and, in the axial rule (EI = 0), without b = r_pp,
    which W(c) does not need. Measured 19 -> 15 us for the two rules of 60 elements."""
    ne, ng = wl.shape
    bending = EI != 0.0
    for el in range(ne):
        for g in range(ng):
            w = wl[el, g]
            if not bending:
                a0, a1, a2 = _point_gradient(qe, Na, el, g)
                c = a0 * a0 + a1 * a1 + a2 * a2
                Wc = _point_partials(c, 0.0, 0.0, EA, 0.0, m, slack)[1]
                g0, g1, g2 = 2.0 * Wc * a0, 2.0 * Wc * a1, 2.0 * Wc * a2
                for k in range(4):
                    nak = Na[el, g, k]
                    Q[el, k, 0] += w * (nak * g0)
                    Q[el, k, 1] += w * (nak * g1)
                    Q[el, k, 2] += w * (nak * g2)
                continue
            a0, a1, a2, b0, b1, b2, c, d, e = _point_invariants(qe, Na, Nb, el, g)
            _, Wc, Wd, We, _, _, _, _ = _point_partials(c, d, e, EA, EI, m, slack)
            # dW/da = 2 W_c a + W_e b, dW/db = 2 W_d b + W_e a
            ga0 = 2.0 * Wc * a0 + We * b0
            ga1 = 2.0 * Wc * a1 + We * b1
            ga2 = 2.0 * Wc * a2 + We * b2
            gb0 = 2.0 * Wd * b0 + We * a0
            gb1 = 2.0 * Wd * b1 + We * a1
            gb2 = 2.0 * Wd * b2 + We * a2
            for k in range(4):
                nak = Na[el, g, k]
                nbk = Nb[el, g, k]
                Q[el, k, 0] += w * (nak * ga0 + nbk * gb0)
                Q[el, k, 1] += w * (nak * ga1 + nbk * gb1)
                Q[el, k, 2] += w * (nak * ga2 + nbk * gb2)


@njit(cache=True)
def _elastic(qe, rules, law, tangent, Q, K, U):
    """Q (ne,4,3), K (ne,12,12), U (ne,) (each skipped when empty) of the axial rule (EA
    only) plus the bending rule (EI only): ``_assemble_rule`` twice; without a tangent
    ``_forces_rule`` and ``_energy_rule`` twice each (Q, then U); with TANGENT_UPPER the
    lower block triangle of K is mirrored from the upper one."""
    r = rules
    if tangent == TANGENT_NONE:
        if Q.shape[0] > 0:
            _forces_rule(qe, r.Na_a, r.Nb_a, r.wl_a, law.EA, 0.0, law.m, law.slack, Q)
            _forces_rule(qe, r.Na_b, r.Nb_b, r.wl_b, 0.0, law.EI, law.m, law.slack, Q)
        if U.shape[0] > 0:
            _energy_rule(qe, r.Na_a, r.Nb_a, r.wl_a, law.EA, 0.0, law.m, law.slack, U)
            _energy_rule(qe, r.Na_b, r.Nb_b, r.wl_b, 0.0, law.EI, law.m, law.slack, U)
        return
    _assemble_rule(qe, r.Na_a, r.Nb_a, r.wl_a, law.EA, 0.0, law.m, law.slack, tangent, Q, K, U)
    _assemble_rule(qe, r.Na_b, r.Nb_b, r.wl_b, 0.0, law.EI, law.m, law.slack, tangent, Q, K, U)
    if tangent == TANGENT_UPPER:
        for el in range(qe.shape[0]):
            for i in range(12):
                for j in range(i // 3 * 3):
                    K[el, i, j] = K[el, j, i]


@njit(cache=True, inline="always")
def _ale_element(e, rhoA, s1d, s2d, s1dd, s2dd, G1, G2, H11, H12, H22, gd, gq):
    """The scalar ALE inertia matrices (4,4) of element e (docs/model.md §1), into gd, gq:

    Gd = 2 rhoA (G1 s1d + G2 s2d) [kg/s],
    Gq = rhoA (H11 s1d^2 + 2 H12 s1d s2d + H22 s2d^2 + G1 s1dd + G2 s2dd) [kg/s^2]."""
    for k in range(4):
        for j in range(4):
            g1, g2 = G1[e, k, j], G2[e, k, j]
            gd[k, j] = 2.0 * rhoA * (g1 * s1d + g2 * s2d)
            gq[k, j] = rhoA * (
                H11[e, k, j] * s1d**2
                + 2.0 * H12[e, k, j] * s1d * s2d
                + H22[e, k, j] * s2d**2
                + g1 * s1dd
                + g2 * s2dd
            )


@njit(cache=True)
def _ale_blocks(rhoA, s1d, s2d, s1dd, s2dd, G1, G2, H11, H12, H22, Gd, Gq):
    """``_ale_element`` of every element (rates per element (ne,)) into Gd, Gq (ne,4,4)."""
    for e in range(G1.shape[0]):
        _ale_element(
            e, rhoA[e], s1d[e], s2d[e], s1dd[e], s2dd[e], G1, G2, H11, H12, H22, Gd[e], Gq[e]
        )


@njit(cache=True)
def _add_ale(ale, qe, ve, Q, K, C):
    """ALE inertia of the elements ``ale.act`` (``_ale_element``): Q += Gd ve + Gq qe,
    K += Gq ⊗ I3, C = Gd ⊗ I3 (C zero on entry); K, C may be empty (forces only)."""
    gd = np.empty((4, 4))
    gq = np.empty((4, 4))
    tangent = K.shape[0] > 0
    sd, sdd = ale.sd, ale.sdd
    for e in ale.act:
        _ale_element(
            e,
            ale.rhoA,
            sd[e],
            sd[e + 1],
            sdd[e],
            sdd[e + 1],
            ale.G1,
            ale.G2,
            ale.H11,
            ale.H12,
            ale.H22,
            gd,
            gq,
        )
        for k in range(4):
            for i in range(3):
                acc_d = 0.0
                acc_q = 0.0
                for j in range(4):
                    acc_d += gd[k, j] * ve[e, j, i]
                    acc_q += gq[k, j] * qe[e, j, i]
                Q[e, k, i] += acc_d + acc_q
        if tangent:
            for k in range(4):
                for j in range(4):
                    for i in range(3):
                        K[e, 3 * k + i, 3 * j + i] += gq[k, j]
                        C[e, 3 * k + i, 3 * j + i] = gd[k, j]


_NO_BLOCKS = np.zeros((0, 12, 12))
_NO_VALUES = np.zeros(0)


class ChainForceData(NamedTuple):
    """What ``chain_forces_kernel`` needs besides q, v: the element rules of the length
    tables, the elastic law, the ALE inertia of the moving elements, and the external
    load fext [N] with its factor. A time step builds it once per t (numba takes it as
    one argument)."""

    rules: ElementRules
    law: ElasticLaw
    ale: AleData
    fext: np.ndarray
    load_factor: float

    @property
    def act(self) -> np.ndarray:
        """The moving elements (``AleData.act``)."""
        return self.ale.act


def kernel_tuple(d: ChainForceData) -> tuple:
    """``d`` as the compiled kernels take it (``chain_forces_kernel``): a plain tuple of
    plain tuples. Numba's dispatcher types a plain tuple in its C code and a named tuple
    in Python: ≈ 3 µs more per call for the 21 leaves of a ``ChainForceData`` (measured),
    ≈ 10 % of a residual evaluation of the 60-element rope."""
    return (tuple(d.rules), tuple(d.law), tuple(d.ale), d.fext, d.load_factor)


@njit(cache=True, inline="always")
def _chain_data(t):
    """The ``ChainForceData`` of its ``kernel_tuple`` (the names back, in compiled code)."""
    return ChainForceData(ElementRules(*t[0]), ElasticLaw(*t[1]), AleData(*t[2]), t[3], t[4])


@njit(cache=True)
def chain_forces_kernel(q, v, data, F, K, C):
    """``LengthTables.chain_forces`` in one compiled call: gather the element vectors of
    q, v (6 per node), the elastic forces of both Gauss rules (``_elastic``; the upper
    triangle of the tangent K, mirrored, when K is not empty), the ALE inertia of the
    moving elements (``_add_ale``; with C when not empty), scattered into F, minus
    load_factor * fext. data: the ``kernel_tuple`` of a ``ChainForceData``."""
    d = _chain_data(data)
    ne = d.rules.wl_a.shape[0]
    qe = np.empty((ne, 4, 3))
    _gather(q, qe)
    Q = np.zeros((ne, 4, 3))
    tangent = TANGENT_UPPER if K.shape[0] > 0 else TANGENT_NONE
    _elastic(qe, d.rules, d.law, tangent, Q, K, np.zeros(0))
    if d.ale.act.shape[0] > 0:  # the rates enter the ALE terms only
        ve = np.empty((ne, 4, 3))
        _gather(v, ve)
        _add_ale(d.ale, qe, ve, Q, K, C)
    _scatter(Q.reshape(ne, 12), F)
    if d.load_factor != 0.0:
        for i in range(F.shape[0]):
            F[i] -= d.load_factor * d.fext[i]


@njit(cache=True)
def _damping_kernel(qe, qde, Na, Cv, wl, D, slack, Q, K, C):
    """Accumulate the axial Kelvin-Voigt force and its tangents (see module docstring),
    gated by the axial law's g(eps) = N'(eps)/EA (``axial_force``; 1 for the linear law):
    a slack rope has no internal friction to push with."""
    ne, ng = wl.shape
    a = np.empty(3)
    ad = np.empty(3)
    u = np.empty(3)
    Pad = np.empty(3)
    P = np.empty((3, 3))
    for el in range(ne):
        if D[el] == 0.0:
            continue
        for g in range(ng):
            for i in range(3):
                a[i] = 0.0
                ad[i] = 0.0
                for k in range(4):
                    a[i] += Na[el, g, k] * qe[el, k, i]
                    ad[i] += Na[el, g, k] * qde[el, k, i] + Cv[el, g, k] * qe[el, k, i]
            na = np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
            for i in range(3):
                u[i] = a[i] / na
            epsd = u[0] * ad[0] + u[1] * ad[1] + u[2] * ad[2]
            gate, dgate = 1.0, 0.0
            if slack != 0.0:
                gate = axial_force(na - 1.0, 1.0, slack)[1]
                if gate == 0.0:
                    continue  # slack: no force, no tangent
                dgate = 1.0 / (2.0 * slack) if gate < 1.0 else 0.0
            for i in range(3):
                for j in range(3):
                    P[i, j] = -u[i] * u[j] / na
                P[i, i] += 1.0 / na
            for i in range(3):
                Pad[i] = P[i, 0] * ad[0] + P[i, 1] * ad[1] + P[i, 2] * ad[2]
            w = wl[el, g] * D[el] * gate
            wg = wl[el, g] * D[el] * dgate * epsd  # d(gate)/d(eps) eps_dot, deps/da = u
            for k in range(4):
                nak = Na[el, g, k]
                for i in range(3):
                    Q[el, k, i] += w * epsd * nak * u[i]
                for j in range(4):
                    naj = Na[el, g, j]
                    cvj = Cv[el, g, j]
                    for i in range(3):
                        for jj in range(3):
                            C[el, 3 * k + i, 3 * j + jj] += w * nak * naj * u[i] * u[jj]
                            K[el, 3 * k + i, 3 * j + jj] += (
                                w
                                * (
                                    nak * naj * u[i] * Pad[jj]
                                    + nak * cvj * u[i] * u[jj]
                                    + epsd * nak * naj * P[i, jj]
                                )
                                + wg * nak * naj * u[i] * u[jj]
                            )


def _curvature_exponent(curvature: str) -> float:
    """m of the bending energy's c^(-m): 2 for the paper's curvature, 3 for the exact one."""
    m = {"paper": 2.0, "exact": 3.0}.get(curvature)
    if m is None:
        raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
    return m


def _slack(slack) -> float:
    """The axial law's delta as a float, checked (0: linear; > 0: tension-only)."""
    slack = float(slack)
    if not (slack >= 0.0 and np.isfinite(slack)):
        raise ValueError(f"slack = {slack!r}: must be a finite strain >= 0 (0: linear law)")
    return slack


@lru_cache(maxsize=32)
def _elastic_law(EA: float, EI: float, curvature: str, slack: float) -> ElasticLaw:
    """``ElasticLaw`` of the arguments, checked (memoised: a step asks for it per call)."""
    return ElasticLaw(float(EA), float(EI), _curvature_exponent(curvature), _slack(slack))


def _at_points(fun, xi, l):
    """fun(xi, l) evaluated for every element and point: (ne, ng, 4)."""
    return fun(xi[None, :], l[:, None])


class PointRule:
    """Points xi (ng,) and their powers xi^2, xi^3 as numpy computes them (the inputs of
    the generated compiled twins ``gen.*_1``), with weights w (ng,)."""

    def __init__(self, xi: ArrayLike, w: ArrayLike | None = None):
        self.xi = np.ascontiguousarray(xi, dtype=float)
        self.xi2 = self.xi**2
        self.xi3 = self.xi**3
        self.w = None if w is None else np.ascontiguousarray(w, dtype=float)

    def shapes(
        self, fun_1: Callable[..., None], l: float, out: np.ndarray | None = None
    ) -> np.ndarray:
        """fun_1 (a compiled twin ``gen.shape_*_1``, printed by ``generate.py`` from the
        expression of ``gen.shape_*``) at these points for one length l: (ng, 4)."""
        out = np.empty((self.xi.size, 4)) if out is None else out
        fun_1(self.xi, self.xi2, self.xi3, l, l * l, float(np.power(l, 3)), out)
        return out


@njit(cache=True)
def _element_tables(
    l, l3, ra, rb, Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b, mass4, mass12, load, G1, G2, H11, H12, H22
):
    """``LengthTables._compute`` of one element of length l (l3 = l**3 from numpy) into
    its rows of the tables; ra, rb: (xi, xi^2, xi^3, w) of the axial and bending rules.
    The compiled twins ``gen.*_1`` are printed from the expressions of ``gen.*``;
    mass12 = mass4 ⊗ I3 (+0.0 off the diagonal, as ``np.einsum`` gives it)."""
    l2 = l * l
    for r, Na, Nb, wl in ((ra, Na_a, Nb_a, wl_a), (rb, Na_b, Nb_b, wl_b)):
        xi, xi2, xi3, w = r
        gen.shape_N_p_1(xi, xi2, xi3, l, l2, l3, Na)
        gen.shape_N_pp_1(xi, xi2, xi3, l, l2, l3, Nb)
        for g in range(w.shape[0]):
            wl[g] = w[g] * l
    gen.matrix_mass_1(l, l2, l3, mass4)
    for k in range(4):
        for j in range(4):
            for a in range(3):
                for b in range(3):
                    mass12[3 * k + a, 3 * j + b] = mass4[k, j] if a == b else 0.0
    gen.vector_load_1(l, l2, l3, load)
    gen.matrix_G1_1(l, l2, l3, G1)
    gen.matrix_G2_1(l, l2, l3, G2)
    gen.matrix_H11_1(l, l2, l3, H11)
    gen.matrix_H12_1(l, l2, l3, H12)
    gen.matrix_H22_1(l, l2, l3, H22)


@njit(cache=True)
def _changed(l, old):
    """Indices i with l[i] != old[i] (as np.flatnonzero(l != old))."""
    n = 0
    for i in range(l.shape[0]):
        if l[i] != old[i]:
            n += 1
    out = np.empty(n, dtype=np.int64)
    n = 0
    for i in range(l.shape[0]):
        if l[i] != old[i]:
            out[n] = i
            n += 1
    return out


def _element_rules(l: np.ndarray, quadrature: Quadrature) -> ElementRules:
    """The ``ElementRules`` of elements of lengths l (ne,) [m] (the generated shape
    functions, C-contiguous: the one array layout the kernels are compiled for)."""
    out = []
    for n in (quadrature.axial, quadrature.bending):
        xi, w = gauss_rule(n)
        out.append(np.ascontiguousarray(_at_points(gen.shape_N_p, xi, l)))
        out.append(np.ascontiguousarray(_at_points(gen.shape_N_pp, xi, l)))
        out.append(np.ascontiguousarray(w[None, :] * l[:, None]))
    return ElementRules(*out)


def elastic_forces(
    qe: np.ndarray,
    l: np.ndarray,
    EA: float | np.ndarray,
    EI: float | np.ndarray,
    curvature: str = "paper",
    *,
    quadrature: Quadrature = Quadrature(),
    slack: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Elastic forces of all elements at once (the stand-alone API: builds the tables).

    qe (ne,4,3) nodal vectors [m, -]; l (ne,) unstretched lengths [m]; EA [N], EI [N m^2]
    scalars or (ne,). curvature: "paper" (K = |r' x r''| / |r'|^2) or "exact" (/|r'|^3).
    slack: the axial law's half-width delta [-] (``axial_force``; 0: the linear law,
    > 0: tension-only; ``CableSection.slack``).
    Returns Q (ne,4,3) [N], K (ne,12,12) [N/m] (all blocks assembled), U (ne,) strain
    energy [J].
    """
    qe = np.ascontiguousarray(qe, dtype=float)
    ne = qe.shape[0]
    l = np.asarray(l, dtype=float).reshape(ne)
    EA = np.broadcast_to(np.asarray(EA, dtype=float), (ne,))
    EI = np.broadcast_to(np.asarray(EI, dtype=float), (ne,))
    m, slack = _curvature_exponent(curvature), _slack(slack)
    rules = _element_rules(l, quadrature)
    Q = np.zeros((ne, 4, 3))
    K = np.zeros((ne, 12, 12))
    U = np.zeros(ne)
    uniform = ne == 0 or (np.ptp(EA) == 0.0 and np.ptp(EI) == 0.0)
    # the kernels take the section's constants as scalars: elements of other sections
    # one at a time
    parts = [slice(0, ne)] if uniform else [slice(e, e + 1) for e in range(ne)]
    for p in parts:
        if p.stop == p.start:
            continue
        law = ElasticLaw(float(EA[p.start]), float(EI[p.start]), m, slack)
        sub = ElementRules(*(x[p] for x in rules))
        _elastic(qe[p], sub, law, TANGENT_FULL, Q[p], K[p], U[p])
    return Q, K, U


class LengthTables:
    """Per-element tables that depend on the element lengths only, kept up to date.

    Shape-function derivatives at the Gauss points of both elastic rules (``rules``),
    the quadrature weights times length, the scalar consistent mass (⊗ I3, per unit
    rhoA), the consistent load vector and the ALE matrices. ``update(l)`` recomputes
    only the elements whose length changed since the last call (in the hoisting rope:
    the top element), so a time step does not re-evaluate the generated polynomials for
    the whole rope; one changed element goes through the compiled twins of the
    generated functions (``_element_tables``).
    """

    __slots__ = (
        "G1",
        "G2",
        "H11",
        "H12",
        "H22",
        "Na_a",
        "Na_b",
        "Nb_a",
        "Nb_b",
        "_P",
        "_lP",
        "_rules",
        "l",
        "last_change",
        "load",
        "mass4",
        "mass12",
        "quadrature",
        "rules",
        "version",
        "wl_a",
        "wl_b",
    )

    def __init__(self, quadrature: Quadrature):
        self.quadrature = quadrature
        self.version = 0  # incremented whenever ``update`` changes a table
        # (version before, elements changed) of the last update that changed a table
        # (None: all of them): a table derived from these can update just those rows
        self.last_change: tuple[int, np.ndarray | None] = (-1, None)
        self._rules = tuple(
            PointRule(*gauss_rule(n)) for n in (quadrature.axial, quadrature.bending)
        )
        # the tables of no elements until the first ``update``
        self._set(self._compute(np.zeros(0)))
        self.l = np.zeros(0)
        self._lP = np.zeros(0)  # the lengths of the kinetic matrices _P
        self._P: tuple[np.ndarray, np.ndarray, np.ndarray] = (np.zeros((0, 4, 4)),) * 3

    def _compute(self, l: np.ndarray) -> dict[str, np.ndarray]:
        out = dict(_element_rules(l, self.quadrature)._asdict())
        m = gen.matrix_mass(l)
        out["mass4"] = m
        out["mass12"] = np.einsum("...kj,ab->...kajb", m, np.eye(3)).reshape(l.shape + (12, 12))
        out["load"] = gen.vector_load(l)
        for name in ("G1", "G2", "H11", "H12", "H22"):
            out[name] = getattr(gen, "matrix_" + name)(l)
        return {k: np.ascontiguousarray(v, dtype=float) for k, v in out.items()}

    def _set(self, t: dict[str, np.ndarray]) -> None:
        self.Na_a, self.Nb_a, self.wl_a = t["Na_a"], t["Nb_a"], t["wl_a"]
        self.Na_b, self.Nb_b, self.wl_b = t["Na_b"], t["Nb_b"], t["wl_b"]
        self.mass4, self.mass12, self.load = t["mass4"], t["mass12"], t["load"]
        self.G1, self.G2 = t["G1"], t["G2"]
        self.H11, self.H12, self.H22 = t["H11"], t["H12"], t["H22"]
        self.rules = ElementRules(self.Na_a, self.Nb_a, self.wl_a, self.Na_b, self.Nb_b, self.wl_b)

    def update(self, l: np.ndarray) -> LengthTables:
        """Bring the tables to the element lengths l (ne,) [m]; returns self."""
        l = np.asarray(l, dtype=float)
        if self.version == 0 or self.l.shape != l.shape:
            self._set(self._compute(l))
            self.l = l.copy()
            self.last_change = (self.version, None)
            self.version += 1
            return self
        changed = _changed(l, self.l)
        if changed.size:
            self.last_change = (self.version, changed)
        if changed.size == 1:
            i = int(changed[0])
            li = float(l[i])
            ra, rb = ((r.xi, r.xi2, r.xi3, r.w) for r in self._rules)
            _element_tables(
                li,
                float(np.power(li, 3)),
                ra,
                rb,
                self.Na_a[i],
                self.Nb_a[i],
                self.wl_a[i],
                self.Na_b[i],
                self.Nb_b[i],
                self.wl_b[i],
                self.mass4[i],
                self.mass12[i],
                self.load[i],
                self.G1[i],
                self.G2[i],
                self.H11[i],
                self.H12[i],
                self.H22[i],
            )
            self.l[i] = li
            self.version += 1
        elif changed.size:
            for k, v in self._compute(l[changed]).items():
                getattr(self, k)[changed] = v
            self.l[changed] = l[changed]
            self.version += 1
        return self

    def law(self, EA: float, EI: float, curvature: str = "paper", slack: float = 0.0) -> ElasticLaw:
        """The ``ElasticLaw`` of EA [N], EI [N m^2], the curvature form and slack, checked."""
        return _elastic_law(float(EA), float(EI), curvature, float(slack))

    def elastic(
        self,
        qe: np.ndarray,
        EA: float,
        EI: float,
        curvature: str = "paper",
        *,
        slack: float = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Q (ne,4,3), K (ne,12,12) of ``elastic_forces`` for the current lengths (the upper
        block triangle of K assembled, the lower one mirrored)."""
        qe = np.ascontiguousarray(qe, dtype=float)
        ne = qe.shape[0]
        Q = np.zeros((ne, 4, 3))
        K = np.zeros((ne, 12, 12))
        law = self.law(EA, EI, curvature, slack)
        _elastic(qe, self.rules, law, TANGENT_UPPER, Q, K, _NO_VALUES)
        return Q, K

    def elastic_forces_only(
        self,
        qe: np.ndarray,
        EA: float,
        EI: float,
        curvature: str = "paper",
        *,
        slack: float = 0.0,
    ) -> np.ndarray:
        """Q (ne,4,3) of ``elastic`` without the tangent (a residual evaluation)."""
        qe = np.ascontiguousarray(qe, dtype=float)
        Q = np.zeros((qe.shape[0], 4, 3))
        law = self.law(EA, EI, curvature, slack)
        # ``_elastic``'s two ``_forces_rule`` calls, made here: numba types the arrays
        # and floats in C, the named tuples of rules and law in Python (≈ 2-3 µs)
        _forces_rule(qe, self.Na_a, self.Nb_a, self.wl_a, law.EA, 0.0, law.m, law.slack, Q)
        _forces_rule(qe, self.Na_b, self.Nb_b, self.wl_b, 0.0, law.EI, law.m, law.slack, Q)
        return Q

    def strain_energy(
        self,
        qe: np.ndarray,
        EA: float,
        EI: float,
        curvature: str = "paper",
        *,
        slack: float = 0.0,
    ) -> np.ndarray:
        """Strain energy U (ne,) [J] of ``elastic_forces`` for the current lengths."""
        qe = np.ascontiguousarray(qe, dtype=float)
        U = np.zeros(qe.shape[0])
        law = self.law(EA, EI, curvature, slack)
        # ``_elastic``'s two ``_energy_rule`` calls (as in ``elastic_forces_only``)
        _energy_rule(qe, self.Na_a, self.Nb_a, self.wl_a, law.EA, 0.0, law.m, law.slack, U)
        _energy_rule(qe, self.Na_b, self.Nb_b, self.wl_b, 0.0, law.EI, law.m, law.slack, U)
        return U

    def ale_data(self, act: np.ndarray, rhoA: float, sd: np.ndarray, sdd: np.ndarray) -> AleData:
        """The ``AleData`` of the elements act (int64) with the nodes' material rates sd,
        sdd (n_nodes,) [m/s, m/s^2] and these tables."""
        return AleData(
            np.ascontiguousarray(act, dtype=np.int64),
            float(rhoA),
            np.ascontiguousarray(sd, dtype=float),
            np.ascontiguousarray(sdd, dtype=float),
            self.G1,
            self.G2,
            self.H11,
            self.H12,
            self.H22,
        )

    def chain_data(
        self,
        section: CableSection,
        curvature: str,
        *,
        act: np.ndarray,
        sd: np.ndarray,
        sdd: np.ndarray,
        fext: np.ndarray,
        load_factor: float,
    ) -> ChainForceData:
        """The ``ChainForceData`` of the current tables, the section and curvature:
        act, the moving elements (int64 indices), sd, sdd the nodes' material rates
        [m/s, m/s^2], fext the external load [N] with its factor."""
        return ChainForceData(
            self.rules,
            self.law(section.EA, section.EI, curvature, section.slack),
            self.ale_data(act, section.rhoA, sd, sdd),
            np.ascontiguousarray(fext, dtype=float),
            float(load_factor),
        )

    @staticmethod
    def chain_forces(
        q: np.ndarray, v: np.ndarray, data: ChainForceData, tangent: bool = True
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        """Global elastic + ALE forces F (6 n_nodes,) [N] of the chained elements at q, v
        (6 per node), minus load_factor * fext, with the element tangent blocks
        K = dF/dq and C = dF/dv (ne, 12, 12; C None when no element moves), or K = C =
        None with tangent=False; one compiled call (``chain_forces_kernel``)."""
        ne = data.rules.wl_a.shape[0]
        F = np.empty(6 * (ne + 1))
        moving = data.ale.act.size > 0
        K = np.zeros((ne, 12, 12)) if tangent else _NO_BLOCKS
        C = np.zeros((ne, 12, 12)) if tangent and moving else _NO_BLOCKS
        chain_forces_kernel(q, v, kernel_tuple(data), F, K, C)
        if not tangent:
            return F, None, None
        return F, K, (C if moving else None)

    def add_ale(
        self,
        qe: np.ndarray,
        ve: np.ndarray,
        Q: np.ndarray,
        K: np.ndarray | None = None,
        C: np.ndarray | None = None,
        *,
        act: np.ndarray,
        rhoA: float,
        sd: np.ndarray,
        sdd: np.ndarray,
    ) -> None:
        """Add the ALE inertia of the elements ``act`` (``_add_ale``) to Q (and to K, C
        when given; C must be zero there)."""
        _add_ale(
            self.ale_data(act, rhoA, sd, sdd),
            qe,
            ve,
            Q,
            _NO_BLOCKS if K is None else K,
            _NO_BLOCKS if C is None else C,
        )

    def kinetic_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(P11, P12, P22) (ne,4,4) of the current lengths: only the kinetic energy
        needs them, so they are kept apart and brought up to date on demand."""
        names = ("P11", "P12", "P22")
        l = self.l
        if self._lP.shape != l.shape:
            P11, P12, P22 = (getattr(gen, "matrix_" + n)(l) for n in names)
            self._P = (P11, P12, P22)
            self._lP = l.copy()
        else:
            changed = np.flatnonzero(l != self._lP)
            if changed.size == 1:  # the compiled twins, without numpy's per-call overhead
                i = int(changed[0])
                li = float(l[i])
                l3 = float(np.power(li, 3))
                for P, n in zip(self._P, names):
                    getattr(gen, "matrix_" + n + "_1")(li, li * li, l3, P[i])
                self._lP[i] = li
            elif changed.size:
                for P, n in zip(self._P, names):
                    P[changed] = getattr(gen, "matrix_" + n)(l[changed])
                self._lP[changed] = l[changed]
        return self._P


def damping_forces(
    qe: np.ndarray,
    qde: np.ndarray,
    l: ArrayLike,
    D: ArrayLike,
    s1d: ArrayLike,
    s2d: ArrayLike,
    *,
    n_gauss: int = 5,
    slack: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Axial Kelvin-Voigt damping of all elements.

    qe, qde (ne,4,3) nodal vectors and their rates; l (ne,) [m]; D (ne,) damping
    coefficient [N s] (axial force per unit strain rate); s1d, s2d (ne,) material
    coordinate rates [m/s]; slack: the axial law's delta (0: linear, the damping acts
    at any strain; > 0: tension-only, the damping force D eps_dot is scaled by
    g(eps) = N'(eps)/EA, 1 in tension, 0 while slack). Returns Q (ne,4,3) [N],
    K = dQ/dq (ne,12,12), C = dQ/dqd.
    """
    qe = np.ascontiguousarray(qe, dtype=float)
    qde = np.ascontiguousarray(qde, dtype=float)
    ne = qe.shape[0]
    xi, w = gauss_rule(n_gauss)
    l = np.asarray(l, dtype=float).reshape(ne)
    Na = _at_points(gen.shape_N_p, xi, l)
    Cv = (
        _at_points(gen.shape_dNp_ds1, xi, l) * np.asarray(s1d, float).reshape(ne)[:, None, None]
        + _at_points(gen.shape_dNp_ds2, xi, l) * np.asarray(s2d, float).reshape(ne)[:, None, None]
    )
    wl = w[None, :] * l[:, None]
    Q = np.zeros((ne, 4, 3))
    K = np.zeros((ne, 12, 12))
    C = np.zeros((ne, 12, 12))
    D = np.broadcast_to(np.asarray(D, dtype=float), (ne,)).copy()
    _damping_kernel(qe, qde, Na, Cv, wl, D, _slack(slack), Q, K, C)
    return Q, K, C


def axial_strain(qe: np.ndarray, l: ArrayLike, xi: ArrayLike) -> np.ndarray:
    """Axial strain eps = |r'| - 1 at local points xi (ng,) of every element: (ne, ng)."""
    Na = _at_points(gen.shape_N_p, np.atleast_1d(np.asarray(xi, float)), np.asarray(l, float))
    a = np.einsum("egk,eki->egi", Na, qe)
    return np.linalg.norm(a, axis=-1) - 1.0


@njit(cache=True)
def _axial_forces(eps, EA, slack, out):
    for i in range(eps.shape[0]):
        out[i] = axial_force(eps[i], EA, slack)[0]


def axial_forces(eps: ArrayLike, EA: float, slack: float = 0.0) -> np.ndarray:
    """The axial force N(eps) [N] of the axial law (``axial_force``) at strains eps [-]
    (any shape): EA eps (slack = 0) or the tension-only law with delta = slack."""
    eps = np.asarray(eps, dtype=float)
    out = np.empty(eps.size)
    _axial_forces(np.ascontiguousarray(eps).reshape(-1), float(EA), _slack(slack), out)
    return out.reshape(eps.shape)


# ---------------------------------------------------------------------------- inertia


def mass_coefficients(l: ArrayLike, rhoA: ArrayLike) -> np.ndarray:
    """Scalar consistent mass rhoA l ∫ N_k N_j dxi (ne,4,4) [kg, kg m, kg m^2]."""
    return np.asarray(rhoA, float)[..., None, None] * gen.matrix_mass(l)


def ale_coefficients(
    l: ArrayLike,
    rhoA: ArrayLike,
    s1d: ArrayLike,
    s2d: ArrayLike,
    s1dd: ArrayLike,
    s2dd: ArrayLike,
) -> tuple[np.ndarray, np.ndarray]:
    """Scalar ALE inertia matrices (..., 4, 4) (``_ale_element``): Q_AG = Gd qd + Gq q per
    element (⊗ I3), l [m], rhoA [kg/m] and the material rates broadcast together.

    Gd = 2 rhoA (G1 s1d + G2 s2d) [kg/s], Gq = rhoA (H11 s1d^2 + 2 H12 s1d s2d +
    H22 s2d^2 + G1 s1dd + G2 s2dd) [kg/s^2]; both vanish for fixed material coordinates.
    """
    args = [np.asarray(x, dtype=float) for x in (l, rhoA, s1d, s2d, s1dd, s2dd)]
    shape = np.broadcast_shapes(*(x.shape for x in args))
    flat = [np.ascontiguousarray(np.broadcast_to(x, shape)).reshape(-1) for x in args]
    l = flat[0]
    tabs = [
        np.ascontiguousarray(getattr(gen, "matrix_" + n)(l), dtype=float)
        for n in ("G1", "G2", "H11", "H12", "H22")
    ]
    Gd = np.empty((l.size, 4, 4))
    Gq = np.empty((l.size, 4, 4))
    rhoA, s1d, s2d, s1dd, s2dd = flat[1:]
    G1, G2, H11, H12, H22 = tabs
    _ale_blocks(rhoA, s1d, s2d, s1dd, s2dd, G1, G2, H11, H12, H22, Gd, Gq)
    return Gd.reshape(shape + (4, 4)), Gq.reshape(shape + (4, 4))


def material_point_kinematics(
    qe: np.ndarray,
    qde: np.ndarray,
    qdde: np.ndarray,
    l: float,
    xi: ArrayLike,
    s1d: float,
    s2d: float,
    s1dd: float,
    s2dd: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity and acceleration of material points (docs/model.md §1).

    For one element: qe, qde, qdde (4,3); xi (n,) local points; returns r, v, a (n,3)
    in m, m/s, m/s^2, with v = S qd + (dS/ds1 s1d + dS/ds2 s2d) q and
    a = S qdd + 2 Sdot qd + Sddot q.
    """
    xi = np.atleast_1d(np.asarray(xi, float))
    N = gen.shape_N(xi, l)
    Nd = gen.shape_dN_ds1(xi, l) * s1d + gen.shape_dN_ds2(xi, l) * s2d
    Ndd = (
        gen.shape_d2N_ds1ds1(xi, l) * s1d**2
        + 2.0 * gen.shape_d2N_ds1ds2(xi, l) * s1d * s2d
        + gen.shape_d2N_ds2ds2(xi, l) * s2d**2
        + gen.shape_dN_ds1(xi, l) * s1dd
        + gen.shape_dN_ds2(xi, l) * s2dd
    )
    r = N @ qe
    v = N @ qde + Nd @ qe
    a = N @ qdde + 2.0 * Nd @ qde + Ndd @ qe
    return r, v, a
