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

from dataclasses import dataclass
from functools import lru_cache
from math import sqrt
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit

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
def _point_vectors(qe, Na, Nb, el, g, a, b):
    """a = r_p, b = r_pp of element el at Gauss point g (written into a, b) and the
    invariants c = a.a, d = b.b, e = a.b."""
    for i in range(3):
        a[i] = 0.0
        b[i] = 0.0
        for k in range(4):
            a[i] += Na[el, g, k] * qe[el, k, i]
            b[i] += Nb[el, g, k] * qe[el, k, i]
    c = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
    d = b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
    e = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    return c, d, e


@njit(cache=True, inline="always")
def _point_derivatives(a, b, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee, ga, gb, Haa, Hab, Hbb):
    """Gradient (ga, gb) and Hessian blocks of W(c, d, e) with respect to a = r_p and
    b = r_pp at one point, c = a.a, d = b.b, e = a.b (chain rule; written into the
    arrays passed):  dW/da = 2 W_c a + W_e b,  dW/db = 2 W_d b + W_e a, and
    H_aa = 4 W_cc a a^T + 2 W_ce (a b^T + b a^T) + W_ee b b^T + 2 W_c I, etc."""
    for i in range(3):
        ga[i] = 2.0 * Wc * a[i] + We * b[i]
        gb[i] = 2.0 * Wd * b[i] + We * a[i]
        for j in range(3):
            Haa[i, j] = (
                4.0 * Wcc * a[i] * a[j]
                + 2.0 * Wce * (a[i] * b[j] + b[i] * a[j])
                + Wee * b[i] * b[j]
            )
            Hab[i, j] = (
                4.0 * Wcd * a[i] * b[j]
                + 2.0 * Wce * a[i] * a[j]
                + 2.0 * Wde * b[i] * b[j]
                + Wee * b[i] * a[j]
            )
            Hbb[i, j] = (
                4.0 * Wdd * b[i] * b[j]
                + 2.0 * Wde * (a[i] * b[j] + b[i] * a[j])
                + Wee * a[i] * a[j]
            )
        Haa[i, i] += 2.0 * Wc
        Hab[i, i] += We
        Hbb[i, i] += 2.0 * Wd


@njit(cache=True, inline="always")
def _add_point(Q, K, el, g, Na, Nb, w, ga, gb, Haa, Hab, Hbb, upper_only):
    """Add one Gauss point's share (weight w) to Q and K of element el:
    Q_k += w (N_a,k ga + N_b,k gb),  K_kj += w (N_a,k N_a,j H_aa + N_a,k N_b,j H_ab
    + N_b,k N_a,j H_ab^T + N_b,k N_b,j H_bb) for node pairs j >= k only if upper_only."""
    for k in range(4):
        nak = Na[el, g, k]
        nbk = Nb[el, g, k]
        for i in range(3):
            Q[el, k, i] += w * (nak * ga[i] + nbk * gb[i])
        for j in range(k if upper_only else 0, 4):
            naj = Na[el, g, j]
            nbj = Nb[el, g, j]
            caa = w * nak * naj
            cab = w * nak * nbj
            cba = w * nbk * naj
            cbb = w * nbk * nbj
            for i in range(3):
                for jj in range(3):
                    K[el, 3 * k + i, 3 * j + jj] += (
                        caa * Haa[i, jj] + cab * Hab[i, jj] + cba * Hab[jj, i] + cbb * Hbb[i, jj]
                    )


@njit(cache=True)
def _elastic_kernel(qe, Na, Nb, wl, EA, EI, m, slack, Q, K, U):
    """Accumulate Q (ne,4,3), K (ne,12,12), U (ne,) over one Gauss rule.

    qe (ne,4,3) nodal vectors; Na, Nb (ne,ng,4) N_p and N_pp at the points; wl (ne,ng)
    weights times element length [m]; EA, EI (ne,) [N], [N m^2]; slack: the axial
    law's delta (0: linear, ``axial_force``).
    """
    ne, ng = wl.shape
    a = np.empty(3)
    b = np.empty(3)
    ga = np.empty(3)
    gb = np.empty(3)
    Haa = np.empty((3, 3))
    Hab = np.empty((3, 3))
    Hbb = np.empty((3, 3))
    for el in range(ne):
        for g in range(ng):
            c, d, e = _point_vectors(qe, Na, Nb, el, g, a, b)
            W, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee = energy_partials(
                c, d, e, EA[el], EI[el], m, slack
            )
            _point_derivatives(
                a, b, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee, ga, gb, Haa, Hab, Hbb
            )
            w = wl[el, g]
            U[el] += w * W
            _add_point(Q, K, el, g, Na, Nb, w, ga, gb, Haa, Hab, Hbb, False)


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


@njit(cache=True)
def _accumulate_rule(qe, Na, Nb, wl, EA, EI, m, slack, Q, K):
    """One Gauss rule of ``_elastic_kernel`` without the energy, assembling only the
    upper block triangle of K (K is symmetric: the Hessian of U; mirrored by the caller).

    With EI = 0 (the axial rule) W depends on c alone, so W_d, W_e and every second
    partial but W_cc vanish: dW/db = 0, H_ab = H_bb = 0, and only the a-a coupling is
    accumulated (the terms skipped are exact zeros)."""
    ne, ng = wl.shape
    axial_only = EI == 0.0
    a = np.empty(3)
    b = np.empty(3)
    ga = np.empty(3)
    gb = np.empty(3)
    Haa = np.empty((3, 3))
    Hab = np.empty((3, 3))
    Hbb = np.empty((3, 3))
    for el in range(ne):
        for g in range(ng):
            c, d, e = _point_vectors(qe, Na, Nb, el, g, a, b)
            w = wl[el, g]
            if axial_only:
                _W, Wc, Wcc = _axial_partials(c, EA, slack)
                for i in range(3):
                    ga[i] = 2.0 * Wc * a[i]
                    for j in range(3):
                        Haa[i, j] = 4.0 * Wcc * a[i] * a[j]
                    Haa[i, i] += 2.0 * Wc
                for k in range(4):
                    nak = Na[el, g, k]
                    for i in range(3):
                        Q[el, k, i] += w * (nak * ga[i])
                    for j in range(k, 4):
                        caa = w * nak * Na[el, g, j]
                        for i in range(3):
                            for jj in range(3):
                                K[el, 3 * k + i, 3 * j + jj] += caa * Haa[i, jj]
                continue
            _W, Wc, Wd, We, Wcc, Wcd, Wce, Wee = _bending_partials(c, d, e, EI, m)
            _point_derivatives(
                a, b, Wc, Wd, We, Wcc, Wcd, Wce, 0.0, 0.0, Wee, ga, gb, Haa, Hab, Hbb
            )
            _add_point(Q, K, el, g, Na, Nb, w, ga, gb, Haa, Hab, Hbb, True)


@njit(cache=True)
def _elastic_kernel_2rules(qe, Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b, EA, EI, m, slack, Q, K):
    """Q (ne,4,3) and K (ne,12,12) of the axial rule (EA only) plus the bending rule
    (EI only), as two ``_elastic_kernel`` calls would give them (without U)."""
    _accumulate_rule(qe, Na_a, Nb_a, wl_a, EA, 0.0, m, slack, Q, K)
    _accumulate_rule(qe, Na_b, Nb_b, wl_b, 0.0, EI, m, slack, Q, K)
    ne = qe.shape[0]
    for el in range(ne):
        for r in range(12):
            for c in range(r // 3 * 3):
                K[el, r, c] = K[el, c, r]


@njit(cache=True)
def _accumulate_rule_forces(qe, Na, Nb, wl, EA, EI, m, slack, Q):
    """Q of one Gauss rule as ``_accumulate_rule`` accumulates it (same expressions,
    same order, so the same numbers), without the tangent: a Newton residual check."""
    ne, ng = wl.shape
    axial_only = EI == 0.0
    a = np.empty(3)
    b = np.empty(3)
    ga = np.empty(3)
    gb = np.empty(3)
    for el in range(ne):
        for g in range(ng):
            c, d, e = _point_vectors(qe, Na, Nb, el, g, a, b)
            w = wl[el, g]
            if axial_only:
                _W, Wc, _Wcc = _axial_partials(c, EA, slack)
                for i in range(3):
                    ga[i] = 2.0 * Wc * a[i]
                for k in range(4):
                    nak = Na[el, g, k]
                    for i in range(3):
                        Q[el, k, i] += w * (nak * ga[i])
                continue
            _W, Wc, Wd, We, _Wcc, _Wcd, _Wce, _Wee = _bending_partials(c, d, e, EI, m)
            for i in range(3):
                ga[i] = 2.0 * Wc * a[i] + We * b[i]
                gb[i] = 2.0 * Wd * b[i] + We * a[i]
            for k in range(4):
                nak = Na[el, g, k]
                nbk = Nb[el, g, k]
                for i in range(3):
                    Q[el, k, i] += w * (nak * ga[i] + nbk * gb[i])


@njit(cache=True)
def _add_ale(act, rhoA, sd, sdd, G1, G2, H11, H12, H22, qe, ve, Q, K, C):
    """ALE inertia of the elements ``act`` (docs/model.md §1; ``LengthTables.ale``):
    Q += Gd ve + Gq qe, K += Gq ⊗ I3, C = Gd ⊗ I3 (C zero on entry) with
    Gd = 2 rhoA (G1 s1d + G2 s2d), Gq = rhoA (H11 s1d^2 + 2 H12 s1d s2d + H22 s2d^2
    + G1 s1dd + G2 s2dd) from the length tables; K, C may be empty (forces only)."""
    gd = np.empty((4, 4))
    gq = np.empty((4, 4))
    tangent = K.shape[0] > 0
    for e in act:
        s1d, s2d, s1dd, s2dd = sd[e], sd[e + 1], sdd[e], sdd[e + 1]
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


@njit(cache=True)
def _chain_forces(
    q,
    v,
    Na_a,
    Nb_a,
    wl_a,
    Na_b,
    Nb_b,
    wl_b,
    EA,
    EI,
    m,
    slack,
    act,
    rhoA,
    sd,
    sdd,
    G1,
    G2,
    H11,
    H12,
    H22,
    fext,
    load_factor,
    F,
    K,
    C,
):
    """``LengthTables.chain_forces`` in one compiled call: gather the element vectors
    of q, v (6 per node), the elastic forces of both Gauss rules (with the tangent K
    when K is not empty), the ALE inertia of the elements ``act`` (with C when not
    empty), scattered into F, minus load_factor * fext. The same kernels in the same
    order as the separate calls (``gather``, ``elastic``/``elastic_forces_only``,
    ``add_ale``, ``scatter``), so the same numbers."""
    ne = wl_a.shape[0]
    qe = np.empty((ne, 4, 3))
    ve = np.empty((ne, 4, 3))
    _gather(q, qe)
    _gather(v, ve)
    Q = np.zeros((ne, 4, 3))
    if K.shape[0] > 0:
        _elastic_kernel_2rules(qe, Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b, EA, EI, m, slack, Q, K)
    else:
        _accumulate_rule_forces(qe, Na_a, Nb_a, wl_a, EA, 0.0, m, slack, Q)
        _accumulate_rule_forces(qe, Na_b, Nb_b, wl_b, 0.0, EI, m, slack, Q)
    if act.shape[0] > 0:
        _add_ale(act, rhoA, sd, sdd, G1, G2, H11, H12, H22, qe, ve, Q, K, C)
    _scatter(Q.reshape(ne, 12), F)
    if load_factor != 0.0:
        for i in range(F.shape[0]):
            F[i] -= load_factor * fext[i]


class ChainForceData(NamedTuple):
    """What ``chain_forces_kernel`` needs besides q, v: the length tables (``LengthTables``),
    the section, the curvature exponent m, the axial law's slack strain delta (0:
    linear; ``axial_force``), the moving elements ``act`` with the material
    rates sd, sdd [m/s, m/s^2] of the nodes, and the external load fext [N] with its
    factor. A time step builds it once per t (numba takes it as one argument)."""

    Na_a: np.ndarray
    Nb_a: np.ndarray
    wl_a: np.ndarray
    Na_b: np.ndarray
    Nb_b: np.ndarray
    wl_b: np.ndarray
    EA: float
    EI: float
    m: float
    slack: float
    act: np.ndarray
    rhoA: float
    sd: np.ndarray
    sdd: np.ndarray
    G1: np.ndarray
    G2: np.ndarray
    H11: np.ndarray
    H12: np.ndarray
    H22: np.ndarray
    fext: np.ndarray
    load_factor: float


@njit(cache=True)
def chain_forces_kernel(q, v, d, F, K, C):
    """``_chain_forces`` with its data in a ``ChainForceData`` d."""
    _chain_forces(
        q,
        v,
        d.Na_a,
        d.Nb_a,
        d.wl_a,
        d.Na_b,
        d.Nb_b,
        d.wl_b,
        d.EA,
        d.EI,
        d.m,
        d.slack,
        d.act,
        d.rhoA,
        d.sd,
        d.sdd,
        d.G1,
        d.G2,
        d.H11,
        d.H12,
        d.H22,
        d.fext,
        d.load_factor,
        F,
        K,
        C,
    )


@njit(cache=True)
def _strain_energy_kernel(qe, Na, Nb, wl, EA, EI, m, slack, U):
    """Accumulate the strain energy U (ne,) over one Gauss rule at the points of
    ``_accumulate_rule``, with its partials (axial: EI = 0; bending: EA = 0; both: the
    general ``energy_partials``), without the forces and tangent."""
    ne, ng = wl.shape
    for el in range(ne):
        for g in range(ng):
            a0 = a1 = a2 = b0 = b1 = b2 = 0.0
            for k in range(4):
                a0 += Na[el, g, k] * qe[el, k, 0]
                a1 += Na[el, g, k] * qe[el, k, 1]
                a2 += Na[el, g, k] * qe[el, k, 2]
                b0 += Nb[el, g, k] * qe[el, k, 0]
                b1 += Nb[el, g, k] * qe[el, k, 1]
                b2 += Nb[el, g, k] * qe[el, k, 2]
            c = a0 * a0 + a1 * a1 + a2 * a2
            d = b0 * b0 + b1 * b1 + b2 * b2
            e = a0 * b0 + a1 * b1 + a2 * b2
            if EI == 0.0:
                W = _axial_partials(c, EA, slack)[0]
            elif EA == 0.0:
                W = _bending_partials(c, d, e, EI, m)[0]
            else:
                W = energy_partials(c, d, e, EA, EI, m, slack)[0]
            U[el] += wl[el, g] * W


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


def _at_points(fun, xi, l):
    """fun(xi, l) evaluated for every element and point: (ne, ng, 4)."""
    return fun(xi[None, :], l[:, None])


def elastic_forces(qe, l, EA, EI, curvature="paper", quadrature=Quadrature(), slack=0.0):
    """Elastic forces of all elements at once.

    qe (ne,4,3) nodal vectors [m, -]; l (ne,) unstretched lengths [m]; EA [N], EI [N m^2]
    scalars or (ne,). curvature: "paper" (K = |r' x r''| / |r'|^2) or "exact" (/|r'|^3).
    slack: the axial law's half-width delta [-] (``axial_force``; 0: the linear law,
    > 0: tension-only; ``CableSection.slack``).
    Returns Q (ne,4,3) [N], K (ne,12,12) [N/m], U (ne,) strain energy [J].
    """
    qe = np.ascontiguousarray(qe, dtype=float)
    ne = qe.shape[0]
    l = np.asarray(l, dtype=float).reshape(ne)
    EA = np.broadcast_to(np.asarray(EA, dtype=float), (ne,)).copy()
    EI = np.broadcast_to(np.asarray(EI, dtype=float), (ne,)).copy()
    m = {"paper": 2.0, "exact": 3.0}.get(curvature)
    if m is None:
        raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
    Q = np.zeros((ne, 4, 3))
    K = np.zeros((ne, 12, 12))
    U = np.zeros(ne)
    zero = np.zeros(ne)
    for n, EAp, EIp in ((quadrature.axial, EA, zero), (quadrature.bending, zero, EI)):
        xi, w = gauss_rule(n)
        Na = _at_points(gen.shape_N_p, xi, l)
        Nb = _at_points(gen.shape_N_pp, xi, l)
        wl = w[None, :] * l[:, None]
        _elastic_kernel(qe, Na, Nb, wl, EAp, EIp, m, _slack(slack), Q, K, U)
    return Q, K, U


class PointRule:
    """Points xi (ng,) and their powers xi^2, xi^3 as numpy computes them (the inputs of
    the generated compiled twins ``gen.*_1``), with weights w (ng,)."""

    def __init__(self, xi, w=None):
        self.xi = np.ascontiguousarray(xi, dtype=float)
        self.xi2 = self.xi**2
        self.xi3 = self.xi**3
        self.w = None if w is None else np.ascontiguousarray(w, dtype=float)

    def shapes(self, fun_1, l: float, out=None):
        """fun_1 (a compiled twin ``gen.shape_*_1``) at these points for one length l:
        (ng, 4), the same numbers as ``_at_points(gen.shape_*, xi, [l])[0]``."""
        out = np.empty((self.xi.size, 4)) if out is None else out
        fun_1(self.xi, self.xi2, self.xi3, l, l * l, float(np.power(l, 3)), out)
        return out


@njit(cache=True)
def _element_tables(
    l, l3, ra, rb, Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b, mass4, mass12, load, G1, G2, H11, H12, H22
):
    """``LengthTables._compute`` of one element of length l (l3 = l**3 from numpy) into
    its rows of the tables; ra, rb: (xi, xi^2, xi^3, w) of the axial and bending rules.
    The generated twins evaluate the same expressions, so the numbers are the same;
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


class LengthTables:
    """Per-element tables that depend on the element lengths only, kept up to date.

    Shape-function derivatives at the Gauss points of both elastic rules, the
    quadrature weights times length, the scalar consistent mass (⊗ I3, per unit rhoA)
    and the consistent load vector. ``update(l)`` recomputes only the elements whose
    length changed since the last call (in the hoisting rope: the top element), so a
    time step does not re-evaluate the generated polynomials for the whole rope; one
    changed element goes through the compiled twins of the generated functions
    (``_element_tables``: the same numbers without numpy's per-call overhead).
    """

    def __init__(self, quadrature: Quadrature):
        self.quadrature = quadrature
        self.l = None
        self.version = 0  # incremented whenever ``update`` changes a table
        self._rules = tuple(
            PointRule(*gauss_rule(n)) for n in (quadrature.axial, quadrature.bending)
        )

    def _compute(self, l):
        out = {}
        for key, n in (("a", self.quadrature.axial), ("b", self.quadrature.bending)):
            xi, w = gauss_rule(n)
            out["Na_" + key] = _at_points(gen.shape_N_p, xi, l)
            out["Nb_" + key] = _at_points(gen.shape_N_pp, xi, l)
            out["wl_" + key] = w[None, :] * l[:, None]
        m = gen.matrix_mass(l)
        out["mass4"] = m
        out["mass12"] = np.einsum("...kj,ab->...kajb", m, np.eye(3)).reshape(l.shape + (12, 12))
        out["load"] = gen.vector_load(l)
        for name in ("G1", "G2", "H11", "H12", "H22"):
            out[name] = getattr(gen, "matrix_" + name)(l)
        return out

    def update(self, l: np.ndarray) -> LengthTables:
        l = np.asarray(l, dtype=float)
        if self.l is None or self.l.shape != l.shape:
            for k, v in self._compute(l).items():
                setattr(self, k, v)
            self.l = l.copy()
            self.zero = np.zeros(l.shape)
            self.version += 1
            return self
        changed = _changed(l, self.l)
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

    def ale(self, act, rhoA, s1d, s2d, s1dd, s2dd):
        """``ale_coefficients`` of the elements ``act`` from the tables."""
        rhoA = float(rhoA)
        s1d, s2d = s1d[:, None, None], s2d[:, None, None]
        s1dd, s2dd = s1dd[:, None, None], s2dd[:, None, None]
        G1, G2 = self.G1[act], self.G2[act]
        Gd = 2.0 * rhoA * (G1 * s1d + G2 * s2d)
        Gq = rhoA * (
            self.H11[act] * s1d**2
            + 2.0 * self.H12[act] * s1d * s2d
            + self.H22[act] * s2d**2
            + G1 * s1dd
            + G2 * s2dd
        )
        return Gd, Gq

    def elastic(self, qe, EA, EI, curvature="paper", slack=0.0):
        """Q (ne,4,3), K (ne,12,12) as ``elastic_forces`` for the current lengths."""
        m = {"paper": 2.0, "exact": 3.0}.get(curvature)
        if m is None:
            raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
        qe = np.ascontiguousarray(qe, dtype=float)
        ne = qe.shape[0]
        Q = np.zeros((ne, 4, 3))
        K = np.zeros((ne, 12, 12))
        _elastic_kernel_2rules(
            qe,
            self.Na_a,
            self.Nb_a,
            self.wl_a,
            self.Na_b,
            self.Nb_b,
            self.wl_b,
            float(EA),
            float(EI),
            m,
            _slack(slack),
            Q,
            K,
        )
        return Q, K

    def elastic_forces_only(self, qe, EA, EI, curvature="paper", slack=0.0):
        """Q (ne,4,3) of ``elastic`` without the tangent (a residual evaluation)."""
        m = {"paper": 2.0, "exact": 3.0}.get(curvature)
        if m is None:
            raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
        qe = np.ascontiguousarray(qe, dtype=float)
        Q = np.zeros((qe.shape[0], 4, 3))
        slack = _slack(slack)
        _accumulate_rule_forces(qe, self.Na_a, self.Nb_a, self.wl_a, float(EA), 0.0, m, slack, Q)
        _accumulate_rule_forces(qe, self.Na_b, self.Nb_b, self.wl_b, 0.0, float(EI), m, slack, Q)
        return Q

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
        [m/s, m/s^2], fext the external load [N] (float arrays) with its factor."""
        return ChainForceData(
            self.Na_a,
            self.Nb_a,
            self.wl_a,
            self.Na_b,
            self.Nb_b,
            self.wl_b,
            float(section.EA),
            float(section.EI),
            _curvature_exponent(curvature),
            _slack(section.slack),
            act,
            float(section.rhoA),
            sd,
            sdd,
            self.G1,
            self.G2,
            self.H11,
            self.H12,
            self.H22,
            fext,
            float(load_factor),
        )

    @staticmethod
    def chain_forces(q, v, data: ChainForceData, tangent=True):
        """Global elastic + ALE forces F (6 n_nodes,) [N] of the chained elements at q, v
        (6 per node), minus load_factor * fext, with the element tangent blocks
        K = dF/dq and C = dF/dv (ne, 12, 12; C None when no element moves), or K = C =
        None with tangent=False; one compiled call (``chain_forces_kernel``)."""
        ne = data.wl_a.shape[0]
        F = np.empty(6 * (ne + 1))
        moving = data.act.size > 0
        K = np.zeros((ne, 12, 12)) if tangent else _NO_BLOCKS
        C = np.zeros((ne, 12, 12)) if tangent and moving else _NO_BLOCKS
        chain_forces_kernel(q, v, data, F, K, C)
        if not tangent:
            return F, None, None
        return F, K, (C if moving else None)

    def add_ale(self, act, rhoA, sd, sdd, qe, ve, Q, K=None, C=None):
        """Add the ALE inertia of the elements ``act`` to Q (and to K, C when given;
        C must be zero there): the values of ``ale`` applied as ``CableModel`` does."""
        empty = np.zeros((0, 12, 12))
        _add_ale(
            np.asarray(act, np.int64),
            float(rhoA),
            np.asarray(sd, float),
            np.asarray(sdd, float),
            self.G1,
            self.G2,
            self.H11,
            self.H12,
            self.H22,
            qe,
            ve,
            Q,
            empty if K is None else K,
            empty if C is None else C,
        )

    def kinetic_matrices(self):
        """(P11, P12, P22) (ne,4,4) of the current lengths: only the kinetic energy
        needs them, so they are kept apart and brought up to date on demand."""
        names = ("P11", "P12", "P22")
        l = self.l
        if getattr(self, "_lP", None) is None or self._lP.shape != l.shape:
            self._P = tuple(getattr(gen, "matrix_" + n)(l) for n in names)
            self._lP = l.copy()
        else:
            changed = np.flatnonzero(l != self._lP)
            if changed.size == 1:  # the compiled twins: the same numbers, no numpy overhead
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

    def strain_energy(self, qe, EA, EI, curvature="paper", slack=0.0):
        """Strain energy U (ne,) [J] as ``elastic_forces`` gives it, for the current lengths."""
        m = {"paper": 2.0, "exact": 3.0}.get(curvature)
        if m is None:
            raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
        qe = np.ascontiguousarray(qe, dtype=float)
        U = np.zeros(qe.shape[0])
        slack = _slack(slack)
        _strain_energy_kernel(qe, self.Na_a, self.Nb_a, self.wl_a, float(EA), 0.0, m, slack, U)
        _strain_energy_kernel(qe, self.Na_b, self.Nb_b, self.wl_b, 0.0, float(EI), m, slack, U)
        return U


def damping_forces(qe, qde, l, D, s1d, s2d, n_gauss=5, slack=0.0):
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


def axial_strain(qe, l, xi):
    """Axial strain eps = |r'| - 1 at local points xi (ng,) of every element: (ne, ng)."""
    Na = _at_points(gen.shape_N_p, np.atleast_1d(np.asarray(xi, float)), np.asarray(l, float))
    a = np.einsum("egk,eki->egi", Na, qe)
    return np.linalg.norm(a, axis=-1) - 1.0


@njit(cache=True)
def _axial_forces(eps, EA, slack, out):
    for i in range(eps.shape[0]):
        out[i] = axial_force(eps[i], EA, slack)[0]


def axial_forces(eps, EA, slack=0.0):
    """The axial force N(eps) [N] of the axial law (``axial_force``) at strains eps [-]
    (any shape): EA eps (slack = 0) or the tension-only law with delta = slack."""
    eps = np.asarray(eps, dtype=float)
    out = np.empty(eps.size)
    _axial_forces(np.ascontiguousarray(eps).reshape(-1), float(EA), _slack(slack), out)
    return out.reshape(eps.shape)


# ---------------------------------------------------------------------------- inertia


def mass_coefficients(l, rhoA):
    """Scalar consistent mass rhoA l ∫ N_k N_j dxi (ne,4,4) [kg, kg m, kg m^2]."""
    return np.asarray(rhoA, float)[..., None, None] * gen.matrix_mass(l)


def ale_coefficients(l, rhoA, s1d, s2d, s1dd, s2dd):
    """Scalar ALE inertia matrices (ne,4,4): Q_AG = Gd qd + Gq q per element (⊗ I3).

    Gd = 2 rhoA (G1 s1d + G2 s2d) [kg/s], Gq = rhoA (H11 s1d^2 + 2 H12 s1d s2d +
    H22 s2d^2 + G1 s1dd + G2 s2dd) [kg/s^2]; both vanish for fixed material coordinates.
    """
    rhoA = np.asarray(rhoA, float)[..., None, None]
    s1d, s2d = np.asarray(s1d, float)[..., None, None], np.asarray(s2d, float)[..., None, None]
    s1dd, s2dd = np.asarray(s1dd, float)[..., None, None], np.asarray(s2dd, float)[..., None, None]
    G1, G2 = gen.matrix_G1(l), gen.matrix_G2(l)
    Gd = 2.0 * rhoA * (G1 * s1d + G2 * s2d)
    Gq = rhoA * (
        gen.matrix_H11(l) * s1d**2
        + 2.0 * gen.matrix_H12(l) * s1d * s2d
        + gen.matrix_H22(l) * s2d**2
        + G1 * s1dd
        + G2 * s2dd
    )
    return Gd, Gq


def material_point_kinematics(qe, qde, qdde, l, xi, s1d, s2d, s1dd, s2dd):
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
