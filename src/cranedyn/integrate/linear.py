"""Structured linear algebra for the step Jacobian of the coupled crane.

The Newton matrix of a step (``dynamics.py``) of the crane, in the unknowns
[eta (n_s), q (n_r), lambda (m)], is

    [ A_s   0    G_s^T ]      A_s = D + U W          (D diagonal; U W of rank <= 3, optional:
    [ 0    A_r   G_r^T ]                              the trolley mass's m_T J^T J terms)
    [ G_s  G_r   0     ]      A_r banded             (chained 12x12 rope element blocks:
                                                     half bandwidth 11 in the 6-per-node order)

with m = 3 constraint rows. ``BorderedBandedSolver`` solves it without forming it:

    y = A^{-1} b,  Y = A^{-1} G^T       (A_s: diagonal + Woodbury; A_r: one banded factorisation)
    S = G Y  (m x m Schur complement),  lambda = S^{-1} (G y - c),  x = y - Y lambda.

The cost is linear in the rope's nodes (banded factorisation, O(n_r bw^2)) and in the
modes (O(n_s m)), instead of a sparse LU of the whole saddle matrix. The rope's banded
matrix is summed straight from its element blocks (``add_chain_blocks``), with no
COO/CSR step. A_r need not be symmetric (the ALE and damping terms are not).

The crane's constraint acts on the rope's top node, its first 3 coordinates
(G_r = [I_3, 0]). Factorising A_r from the bottom up (A_r = U L, ``band_ul``) then
leaves G_r A_r^-1 G_r^T = (A_r^-1)[:3, :3] in the leading 3x3 blocks of the factors;
a first solve takes two banded substitutions; from the second solve on (modified Newton
solves many times with one factorisation) Y = A_r^-1 G_r^T is kept and each takes one. It exchanges no rows; a pivot smaller than ``PIVOT_THRESHOLD`` times its column
(not met by the mass-dominated Newton matrices of a time step, but possible in
principle) sends the solve to the partially pivoted band LU (``band_lu``, LAPACK
dgbtf2's algorithm).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from numba import njit

# half bandwidth of chained 12x12 blocks overlapping by 6 coordinates
CHAIN_BANDWIDTH = 11


def band_storage(n: int, bw: int = CHAIN_BANDWIDTH) -> np.ndarray:
    """Zeroed LAPACK general-band storage (3 bw + 1, n) for dgbsv (kl = ku = bw): entry
    a[i, j] lives at ab[2 bw + i - j, j]; the first bw rows are dgbsv's fill-in space."""
    return np.zeros((3 * bw + 1, n), order="F")


@njit(cache=True)
def add_chain_blocks(ab, blocks, factor, bw):
    """ab += factor * (chained element blocks (ne, 12, 12), element e at offset 6 e).
    (Column by column: a column of ab is contiguous in its Fortran order.)"""
    ne = blocks.shape[0]
    d = 2 * bw
    for e in range(ne):
        o = 6 * e
        for j in range(12):
            for i in range(12):
                ab[d + i - j, o + j] += factor * blocks[e, i, j]


@njit(cache=True)
def refresh_chain_columns(ab, blocks, diag, elements, bw):
    """The columns of ab that the chained blocks ``elements`` touch, summed anew as
    ``add_chain_blocks`` (factor 1) then ``add_band_diagonal`` (factor 1) sum them on a
    zeroed ab: each entry 0 + the blocks covering it in element order + the diagonal,
    so the matrix equals the one summed whole from the same blocks (ab holds that sum
    for blocks that differ from ``blocks`` in these elements' only)."""
    ne = blocks.shape[0]
    d = 2 * bw
    for k in range(elements.shape[0]):
        e0 = elements[k]
        for j in range(6 * e0, 6 * e0 + 12):
            for r in range(ab.shape[0]):
                ab[r, j] = 0.0
            for e in range(max(0, j // 6 - 1), min(ne, j // 6 + 1)):  # blocks covering j
                o = 6 * e
                for i in range(12):
                    ab[d + o + i - j, j] += 1.0 * blocks[e, i, j - o]
            ab[d, j] += 1.0 * diag[j]


@njit(cache=True)
def band_newton_matrix(abM, abK, bp, C, gp, bw, out):
    """out = abM + bp abK, then += gp (chained blocks C (ne, 12, 12); C may be empty):
    the rope block M + gp C + bp K of the Newton matrix in band storage, in one pass
    (the same operations as ``abM + bp * abK`` followed by ``add_chain_blocks``)."""
    for j in range(abM.shape[1]):
        for r in range(abM.shape[0]):
            out[r, j] = abM[r, j] + bp * abK[r, j]
    add_chain_blocks(out, C, gp, bw)


@njit(cache=True)
def add_band_diagonal(ab, diag, factor, bw):
    """ab += factor * diag(diag)."""
    d = 2 * bw
    for j in range(diag.shape[0]):
        ab[d, j] += factor * diag[j]


@njit(cache=True)
def chain_kron_matvec(scalar_blocks, diag, x):
    """diag * x + (chained blocks m ⊗ I3) @ x (a new array), m = scalar_blocks (ne, 4, 4):
    the rope's M x (the sums of the 12x12 blocks m ⊗ I3 without their zero entries)."""
    out = diag * x
    ne = scalar_blocks.shape[0]
    for e in range(ne):
        o = 6 * e
        for k in range(4):
            for a in range(3):
                acc = 0.0
                for j in range(4):
                    acc += scalar_blocks[e, k, j] * x[o + 3 * j + a]
                out[o + 3 * k + a] += acc
    return out


@njit(cache=True)
def chain_absmax(ab, bw):
    """max |a_ij| of the matrix held in band storage (the fill-in rows excluded)."""
    m = 0.0
    for j in range(ab.shape[1]):  # column by column (contiguous in Fortran order)
        for r in range(bw, ab.shape[0]):
            v = abs(ab[r, j])
            if v > m:
                m = v
    return m


@njit(cache=True)
def band_lu(ab, bw, ipiv):
    """In-place LU with partial pivoting of the band matrix in ``band_storage`` layout
    (LAPACK dgbtf2's algorithm, kl = ku = bw); False if a pivot is exactly zero."""
    n = ab.shape[1]
    kv = 2 * bw
    ju = 0
    for j in range(n):
        km = min(bw, n - 1 - j)
        p = 0
        big = abs(ab[kv, j])
        for r in range(1, km + 1):
            v = abs(ab[kv + r, j])
            if v > big:
                big, p = v, r
        ipiv[j] = j + p
        if big == 0.0:
            return False
        ju = max(ju, min(j + bw + p, n - 1))
        if p != 0:
            for c in range(j, ju + 1):
                t = ab[kv + j - c, c]
                ab[kv + j - c, c] = ab[kv + j + p - c, c]
                ab[kv + j + p - c, c] = t
        piv = ab[kv, j]
        for r in range(1, km + 1):
            ab[kv + r, j] /= piv
        for c in range(j + 1, ju + 1):
            u = ab[kv + j - c, c]
            if u != 0.0:
                for r in range(1, km + 1):
                    ab[kv + j + r - c, c] -= ab[kv + r, j] * u
    return True


@njit(cache=True)
def band_lu_solve(ab, bw, ipiv, B):
    """Solve with the factors of ``band_lu`` for B (n, k) in place."""
    n = ab.shape[1]
    kv = 2 * bw
    k = B.shape[1]
    for j in range(n):
        km = min(bw, n - 1 - j)
        p = ipiv[j]
        if p != j:
            for c in range(k):
                t = B[j, c]
                B[j, c] = B[p, c]
                B[p, c] = t
        for r in range(1, km + 1):
            f = ab[kv + r, j]
            for c in range(k):
                B[j + r, c] -= f * B[j, c]
    for j in range(n - 1, -1, -1):
        piv = ab[kv, j]
        for c in range(k):
            B[j, c] /= piv
        for i in range(max(0, j - kv), j):
            f = ab[kv + i - j, j]
            if f != 0.0:
                for c in range(k):
                    B[i, c] -= f * B[j, c]


# threshold pivoting (as in sparse direct solvers): a pivot is accepted without a row
# exchange when |a_jj| >= PIVOT_THRESHOLD max_i |a_ij| in its column; otherwise the
# solver falls back to the partially pivoted LU.
PIVOT_THRESHOLD = 0.1


@njit(cache=True, inline="always")
def _ul_eliminate(ab, kv, j, w):
    """One elimination step of ``band_ul``: the pivot column's w entries above the
    diagonal (already divided by the pivot) times row j's entries left of it, taken
    from the columns c = j - w ... j - 1 (a column's rows are contiguous). Called with
    the literal ``CHAIN_BANDWIDTH`` for w where the band is full, the loops have a
    trip count the compiler knows and unrolls: the same operations in the same order,
    about half the time of the loop over a run-time bound (41 -> 23 us for n_r = 294)."""
    i0 = j - w
    for c in range(i0, j):
        f = ab[kv + j - c, c]
        if f != 0.0:
            b = kv + i0 - c
            for k in range(w):
                ab[b + k, c] -= ab[kv - w + k, j] * f


@njit(cache=True)
def band_ul(ab, bw, threshold):
    """In-place UL factorisation A = U L without row exchanges, eliminating from the last
    unknown up (``band_storage`` layout): U unit upper (its entries above the diagonal
    stored in place of A's), L lower with the pivots on the diagonal. False, with ab
    partly overwritten, if a pivot fails the threshold test |a_jj| >= threshold |a_ij|.

    Eliminating from the bottom leaves the top-left block of A^-1 in the leading blocks
    of the factors: (A^-1)[:m, :m] = L[:m, :m]^-1 U[:m, :m]^-1 (``ul_leading_inverse``),
    which is the Schur complement that constraint rows on the first m unknowns need."""
    n = ab.shape[1]
    kv = 2 * bw
    for j in range(n - 1, -1, -1):
        i0 = max(0, j - bw)
        piv = ab[kv, j]
        big = 0.0
        for i in range(i0, j):
            big = max(big, abs(ab[kv + i - j, j]))
        if not abs(piv) >= threshold * big or piv == 0.0:
            return False
        for i in range(i0, j):
            ab[kv + i - j, j] /= piv
        if bw == CHAIN_BANDWIDTH and j - i0 == CHAIN_BANDWIDTH:  # a full band: known widths
            _ul_eliminate(ab, 2 * CHAIN_BANDWIDTH, j, CHAIN_BANDWIDTH)
        else:
            _ul_eliminate(ab, kv, j, j - i0)
    return True


@njit(cache=True, inline="always")
def _ul_up(ab, kv, x, j, w):
    """x[j - w : j] -= U[j - w : j, j] x[j]: a step of ``ul_solve``'s z = U^-1 x."""
    xj = x[j]
    if xj != 0.0:
        for k in range(w):
            x[j - w + k] -= ab[kv - w + k, j] * xj


@njit(cache=True, inline="always")
def _ul_down(ab, kv, x, j, w):
    """x[j] = (x[j] - L[j, j - w : j] x[j - w : j]) / L[j, j]: a step of L^-1 z."""
    acc = x[j]
    for k in range(w):
        acc -= ab[kv + w - k, j - w + k] * x[j - w + k]
    x[j] = acc / ab[kv, j]


@njit(cache=True)
def ul_solve(ab, bw, x):
    """x <- A^-1 x with the factors of ``band_ul``: z = U^-1 x (bottom up), then L^-1 z.
    (Where the band is full the steps take the literal ``CHAIN_BANDWIDTH``: loops of a
    known trip count, as ``_ul_eliminate``; the same operations in the same order.)"""
    n = ab.shape[1]
    kv = 2 * bw
    full = bw == CHAIN_BANDWIDTH
    for j in range(n - 1, -1, -1):
        if full and j >= CHAIN_BANDWIDTH:
            _ul_up(ab, 2 * CHAIN_BANDWIDTH, x, j, CHAIN_BANDWIDTH)
        else:
            _ul_up(ab, kv, x, j, j - max(0, j - bw))
    for j in range(n):
        if full and j >= CHAIN_BANDWIDTH:
            _ul_down(ab, 2 * CHAIN_BANDWIDTH, x, j, CHAIN_BANDWIDTH)
        else:
            _ul_down(ab, kv, x, j, j - max(0, j - bw))


@njit(cache=True)
def ul_leading_inverse(ab, bw, m):
    """(A^-1)[:m, :m] from the factors of ``band_ul`` (m <= bw + 1): L_mm^-1 U_mm^-1."""
    kv = 2 * bw
    Z = np.zeros((m, m))  # U_mm^-1, column by column (unit upper triangular)
    for k in range(m):
        Z[k, k] = 1.0
        for j in range(k, -1, -1):
            for i in range(j):
                Z[i, k] -= ab[kv + i - j, j] * Z[j, k]
    for k in range(m):  # L_mm^-1 Z (forward substitution)
        for j in range(m):
            acc = Z[j, k]
            for c in range(j):
                acc -= ab[kv + j - c, c] * Z[c, k]
            Z[j, k] = acc / ab[kv, j]
    return Z


@njit(cache=True)
def _solve_small(S, g):
    """S^-1 g for a small dense S (Gaussian elimination with partial pivoting, on
    copies); NaN if S is singular."""
    m = g.shape[0]
    A = S.copy()
    x = g.copy()
    for j in range(m):
        p = j
        for r in range(j + 1, m):
            if abs(A[r, j]) > abs(A[p, j]):
                p = r
        if A[p, j] == 0.0:
            for i in range(m):
                x[i] = np.nan
            return x
        if p != j:
            for c in range(m):
                A[j, c], A[p, c] = A[p, c], A[j, c]
            x[j], x[p] = x[p], x[j]
        for r in range(j + 1, m):
            f = A[r, j] / A[j, j]
            for c in range(j, m):
                A[r, c] -= f * A[j, c]
            x[r] -= f * x[j]
    for j in range(m - 1, -1, -1):
        acc = x[j]
        for c in range(j + 1, m):
            acc -= A[j, c] * x[c]
        x[j] = acc / A[j, j]
    return x


@njit(cache=True)
def _schur_structure(d, G_s, S):
    """S += G_s D^-1 G_s^T (the structure's share of the Schur complement, A_s = D)."""
    m, ns = G_s.shape
    for r in range(m):
        for i in range(ns):
            gi = G_s[r, i] / d[i]
            for c in range(m):
                S[r, c] += gi * G_s[c, i]


@njit(cache=True)
def _factor_leading(d, ul, bw, G_s, threshold):
    """UL factors of A_r in place (``band_ul``) and the Schur complement
    S = G_s D^-1 G_s^T + (A_r^-1)[:m, :m] of constraint rows G_r = [I_m, 0] (from the
    leading blocks of the factors); (False, S) if a pivot fails the threshold test."""
    m = G_s.shape[0]
    if not band_ul(ul, bw, threshold):
        return False, np.zeros((m, m))
    S = ul_leading_inverse(ul, bw, m)
    _schur_structure(d, G_s, S)
    return True, S


@njit(cache=True)
def _leading_columns(ul, bw, m):
    """Y = A_r^-1 [I_m; 0] (n_r, m) from the factors of ``band_ul``: ``ul_solve`` of the
    unit vectors e_c, the m columns in one pass (each column's operations the same, in
    the same order: the same numbers; the m independent sums share the loads of the
    factors). U^-1 e_c is nonzero in its first c + 1 entries only (U unit upper), so
    the bottom-up pass starts at row m - 1; ``ul_solve`` skips the zero entries the same
    way (x_j = 0 subtracts nothing)."""
    nr = ul.shape[1]
    kv = 2 * bw
    Y = np.zeros((nr, m))
    for c in range(m):
        Y[c, c] = 1.0
    for j in range(min(m, nr) - 1, -1, -1):  # z = U^-1 e_c, bottom up
        for c in range(m):
            xj = Y[j, c]
            if xj != 0.0:
                for i in range(max(0, j - bw), j):
                    Y[i, c] -= ul[kv + i - j, j] * xj
    acc = np.empty(m)
    for j in range(nr):  # L^-1 z, top down (known trip counts where the band is full)
        if bw == CHAIN_BANDWIDTH and m == 3 and j >= CHAIN_BANDWIDTH:
            _columns_down(ul, 2 * CHAIN_BANDWIDTH, Y, acc, j, CHAIN_BANDWIDTH, 3)
        else:
            _columns_down(ul, kv, Y, acc, j, j - max(0, j - bw), m)
    return Y


@njit(cache=True, inline="always")
def _columns_down(ul, kv, Y, acc, j, w, m):
    """Row j of L^-1 z for the m columns of ``_leading_columns`` (as ``_ul_down``)."""
    for c in range(m):
        acc[c] = Y[j, c]
    for k in range(j - w, j):
        f = ul[kv + j - k, k]
        for c in range(m):
            acc[c] -= f * Y[k, c]
    piv = ul[kv, j]
    for c in range(m):
        Y[j, c] = acc[c] / piv


@njit(cache=True)
def _solve_leading(d, ul, bw, G_s, S, Y, b, out):
    """The bordered solve with the factors of ``_factor_leading``:

        y_r = A_r^-1 b_r,  lambda = S^-1 (G_s D^-1 b_s + y_r[:m] - c),
        x_r = A_r^-1 (b_r - [lambda; 0]) = y_r - Y lambda,  x_s = D^-1 (b_s - G_s^T lambda);

    x_r by a second banded substitution when Y is empty (a single solve), else from
    Y = A_r^-1 [I_m; 0] (``_leading_columns``: repeated solves, one substitution each)."""
    ns = d.shape[0]
    nr = ul.shape[1]
    m = G_s.shape[0]
    y = np.empty(nr)
    for i in range(nr):
        y[i] = b[ns + i]
    ul_solve(ul, bw, y)
    g = np.empty(m)
    for r in range(m):
        acc = y[r] - b[ns + nr + r]
        for i in range(ns):
            acc += G_s[r, i] / d[i] * b[i]
        g[r] = acc
    lam = _solve_small(S, g)
    if Y.shape[0] == 0:
        for i in range(nr):
            y[i] = b[ns + i]
        for r in range(m):
            y[r] -= lam[r]
        ul_solve(ul, bw, y)
    else:
        for i in range(nr):
            acc = y[i]
            for c in range(m):
                acc -= Y[i, c] * lam[c]
            y[i] = acc
    _finish(d, G_s, b, y, lam, out)


@njit(cache=True)
def _finish(d, G_s, b, x_r, lam, out):
    """out = [D^-1 (b_s - G_s^T lambda); x_r; lambda]."""
    ns = d.shape[0]
    nr = x_r.shape[0]
    m = lam.shape[0]
    for i in range(ns):
        acc = b[i]
        for c in range(m):
            acc -= G_s[c, i] * lam[c]
        out[i] = acc / d[i]
    for i in range(nr):
        out[ns + i] = x_r[i]
    for c in range(m):
        out[ns + nr + c] = lam[c]


@njit(cache=True)
def _factor_lu(ab, bw, G_r, ipiv):
    """Pivoted LU of A_r in place (``band_lu``) and Y = A_r^-1 G_r^T (n_r, m), with
    S_r = G_r Y (m, m); (False, ...) if A_r is singular."""
    nr = ab.shape[1]
    m = G_r.shape[0]
    Y = np.empty((nr, m))
    S = np.zeros((m, m))
    if not band_lu(ab, bw, ipiv):
        return False, Y, S
    for i in range(nr):
        for c in range(m):
            Y[i, c] = G_r[c, i]
    band_lu_solve(ab, bw, ipiv, Y)
    for r in range(m):
        for i in range(nr):
            gr = G_r[r, i]
            if gr != 0.0:
                for c in range(m):
                    S[r, c] += gr * Y[i, c]
    return True, Y, S


@njit(cache=True)
def _solve_lu(d, ab, bw, ipiv, G_s, G_r, Y, S, b, out):
    """The bordered solve with the factors of ``_factor_lu`` (A_s = D, S including the
    structure's share): y = A_r^-1 b_r, lambda = S^-1 (G_s D^-1 b_s + G_r y - c),
    x_r = y - Y lambda, x_s = D^-1 (b_s - G_s^T lambda)."""
    ns = d.shape[0]
    nr = ab.shape[1]
    m = G_s.shape[0]
    y = np.empty((nr, 1))
    for i in range(nr):
        y[i, 0] = b[ns + i]
    band_lu_solve(ab, bw, ipiv, y)
    g = np.empty(m)
    for r in range(m):
        acc = -b[ns + nr + r]
        for i in range(ns):
            acc += G_s[r, i] / d[i] * b[i]
        for i in range(nr):
            acc += G_r[r, i] * y[i, 0]
        g[r] = acc
    lam = _solve_small(S, g)
    x = np.empty(nr)
    for i in range(nr):
        acc = y[i, 0]
        for c in range(m):
            acc -= Y[i, c] * lam[c]
        x[i] = acc
    _finish(d, G_s, b, x, lam, out)


_NO_COLUMNS = np.zeros((0, 0))


class BorderedBandedSolver:
    """Solver of the bordered block system above; ``solve(b)`` (b: (n_s + n_r + m,)).

    d (n_s,) the diagonal of A_s; U (n_s, k), W (k, n_s) its low-rank part or None;
    ab the band storage of A_r (``band_storage``; overwritten by the factorisation);
    G_s (m, n_s), G_r (m, n_r) dense constraint rows. Factorises on the first solve and
    keeps the factors, so that further solves (a modified Newton iteration that reuses
    the Jacobian) cost one banded substitution each.

    leading_rows=True declares G_r = [I_m, 0] (the constraint acts on the rope's first m
    coordinates, its top node): then, for a diagonal A_s, one UL factorisation without
    row exchanges gives the Schur complement directly (``_factor_leading``), with the
    pivoted LU as the fallback when a pivot fails the threshold test.
    """

    def __init__(
        self,
        d: np.ndarray,
        ab: np.ndarray,
        G_s: np.ndarray,
        G_r: np.ndarray,
        U: np.ndarray | None = None,
        W: np.ndarray | None = None,
        bw: int = CHAIN_BANDWIDTH,
        leading_rows: bool = False,
        compliance: float | None = None,
    ) -> None:
        self.d = np.asarray(d, float)
        # a compliant constraint (reeved crane, docs/hoisting.md): the block [[A, G^T],
        # [G, -c I]] has the Schur complement S + c I (c = compliance / beta' [m/N])
        self.compliance = compliance
        self.ab = ab
        self.G_s = G_s
        self.G_r = G_r
        self.leading_rows = leading_rows
        self.U, self.W = U, W
        self.bw = bw
        self.n_s = self.d.size
        self.n_r = ab.shape[1]
        self.m = G_s.shape[0]
        self._kind: str | None = None  # "ul", "lu" or "singular" once factorised
        self._cap: tuple | None = None  # (D^-1 U, LU of I + W D^-1 U) of the Woodbury solve

    def _solve_s(self, B):
        """A_s^{-1} B for B (n_s, k) (diagonal plus Woodbury for the low-rank part)."""
        Y = B / self.d[:, None]
        if self.U is not None and self.W is not None:
            if self._cap is None:  # factorised once per Jacobian: every solve reuses it
                DU = self.U / self.d[:, None]
                cap = np.eye(self.W.shape[0]) + self.W @ DU
                self._cap = (DU, sla.lu_factor(cap, check_finite=False))
            DU, lu = self._cap
            Y = Y - DU @ sla.lu_solve(lu, self.W @ Y, check_finite=False)
        return Y

    def _factorise(self):
        if self.leading_rows and self.U is None and self.m:
            ul = self.ab.copy(order="F")  # the LU fallback needs the matrix intact
            ok, S = _factor_leading(self.d, ul, self.bw, self.G_s, PIVOT_THRESHOLD)
            if ok:
                self._kind, self._ul, self._S, self._Y = "ul", ul, self._soft(S), _NO_COLUMNS
                return
        self._ipiv = np.empty(self.n_r, dtype=np.int64)
        G_r = np.ascontiguousarray(self.G_r)
        ok, self._Y, S = _factor_lu(self.ab, self.bw, G_r, self._ipiv)
        if not ok:
            self._kind = "singular"
            return
        self._G_r = G_r
        if self.U is None:
            _schur_structure(self.d, self.G_s, S)
        elif self.n_s:
            self._Ys = self._solve_s(self.G_s.T)  # A_s^-1 G_s^T (Woodbury)
            S = S + self.G_s @ self._Ys
        self._S = self._soft(S)
        self._kind = "lu"

    def _soft(self, S: np.ndarray) -> np.ndarray:
        """S + c I with a compliance c (the constraint's own block -c I), else S itself."""
        if self.compliance is None:
            return S
        return S + self.compliance * np.eye(S.shape[0])

    def solve(self, b: np.ndarray) -> np.ndarray:
        if self._kind is None:
            self._factorise()
            self._solves = 0
        b = np.asarray(b, float)
        out = np.empty_like(b)
        if self._kind == "singular":
            out[:] = np.nan  # Newton reports non-convergence
        elif self._kind == "ul":
            if self._Y is _NO_COLUMNS and self._solves:  # solved again: keep Y from now on
                self._Y = _leading_columns(self._ul, self.bw, self.m)
            _solve_leading(self.d, self._ul, self.bw, self.G_s, self._S, self._Y, b, out)
        elif self.U is None:
            _solve_lu(
                self.d, self.ab, self.bw, self._ipiv, self.G_s, self._G_r, self._Y, self._S, b, out
            )
        else:
            self._solve_woodbury(b, out)
        self._solves += 1
        return out

    def _solve_woodbury(self, b, out):
        """The bordered solve with a low-rank A_s (numpy; the trolley-mass case)."""
        ns, nr, m = self.n_s, self.n_r, self.m
        bs, br, c = b[:ns], b[ns : ns + nr], b[ns + nr :]
        yr = br.reshape(nr, 1).copy()
        band_lu_solve(self.ab, self.bw, self._ipiv, yr)
        yr = yr[:, 0]
        g = self._G_r @ yr - c
        ys = None
        if ns:
            ys = self._solve_s(bs.reshape(ns, 1))[:, 0]
            g = g + self.G_s @ ys
        lam = np.linalg.solve(self._S, g) if m else g
        out[ns + nr :] = lam
        out[ns : ns + nr] = yr - self._Y @ lam
        if ns:
            out[:ns] = ys - self._Ys @ lam


class DenseLU:
    """A dense LU of a step Jacobian A (a ``LinearSolver``): for the small coupled paths
    (the winch's rope + drum, the driven trolley's crane), a few tens of rope elements,
    where LAPACK's dense factorisation is cheaper than assembling a sparse matrix."""

    def __init__(self, A: np.ndarray):
        self.lu = sla.lu_factor(A)

    def solve(self, b: np.ndarray) -> np.ndarray:
        return sla.lu_solve(self.lu, np.asarray(b, float))
