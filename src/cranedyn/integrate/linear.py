"""Structured linear algebra for the step Jacobian of the coupled crane.

The Newton matrix of a step (``dynamics.py``) of the crane, in the unknowns
[eta (n_s), q (n_r), lambda (m)], is

    [ A_s   0    G_s^T ]      A_s = D + U W          (D diagonal; U W of rank <= 3, optional:
    [ 0    A_r   G_r^T ]                              the trolley mass's m_T J^T J terms)
    [ G_s  G_r   0     ]      A_r banded             (chained 12x12 rope element blocks:
                                                     half bandwidth 11 in the 6-per-node order)

with m = 3 constraint rows. ``BorderedBandedSolver`` solves it without forming it:

    y = A^{-1} b,  Y = A^{-1} G^T       (A_s: diagonal + Woodbury; A_r: one banded LU, m + 1 rhs)
    S = G Y  (m x m Schur complement),  lambda = S^{-1} (G y - c),  x = y - Y lambda.

The cost is linear in the rope's nodes (banded LU, O(n_r bw^2)) and in the modes
(O(n_s m)), instead of a sparse LU of the whole saddle matrix. The rope's banded
matrix is summed straight from its element blocks (``add_chain_blocks``), with no
COO/CSR step. LAPACK's dgbsv does partial pivoting, so A_r need not be symmetric
(the ALE and damping terms are not).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy.linalg import lapack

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
def chain_matvec(blocks, x, out):
    """out += (chained element blocks) @ x."""
    ne = blocks.shape[0]
    for e in range(ne):
        o = 6 * e
        for i in range(12):
            acc = 0.0
            for j in range(12):
                acc += blocks[e, i, j] * x[o + j]
            out[o + i] += acc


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


@njit(cache=True)
def _bordered_solve(d, ab, bw, G_s, G_r, b, out):
    """``BorderedBandedSolver.solve`` for a diagonal A_s (no low-rank part)."""
    ns = d.shape[0]
    nr = ab.shape[1]
    m = G_s.shape[0]
    ipiv = np.empty(nr, dtype=np.int64)
    if not band_lu(ab, bw, ipiv):
        return False
    Y = np.empty((nr, m + 1))
    for i in range(nr):
        Y[i, 0] = b[ns + i]
        for c in range(m):
            Y[i, c + 1] = G_r[c, i]
    band_lu_solve(ab, bw, ipiv, Y)
    S = np.zeros((m, m))
    g = np.zeros(m)
    for r in range(m):
        acc = 0.0
        for i in range(ns):
            gi = G_s[r, i] / d[i]
            acc += gi * b[i]
            for c in range(m):
                S[r, c] += gi * G_s[c, i]
        for i in range(nr):
            gr = G_r[r, i]
            if gr != 0.0:
                acc += gr * Y[i, 0]
                for c in range(m):
                    S[r, c] += gr * Y[i, c + 1]
        g[r] = acc - b[ns + nr + r]
    lam = np.linalg.solve(S, g) if m else g
    for i in range(ns):
        acc = b[i]
        for c in range(m):
            acc -= G_s[c, i] * lam[c]
        out[i] = acc / d[i]
    for i in range(nr):
        acc = Y[i, 0]
        for c in range(m):
            acc -= Y[i, c + 1] * lam[c]
        out[ns + i] = acc
    for c in range(m):
        out[ns + nr + c] = lam[c]
    return True


class BorderedBandedSolver:
    """Solver of the bordered block system above; ``solve(b)`` (b: (n_s + n_r + m,)).

    d (n_s,) the diagonal of A_s; U (n_s, k), W (k, n_s) its low-rank part or None;
    ab the band storage of A_r (``band_storage``; overwritten by the factorisation);
    G_s (m, n_s), G_r (m, n_r) dense constraint rows. Factorises on the first solve.
    """

    def __init__(self, d, ab, G_s, G_r, U=None, W=None, bw: int = CHAIN_BANDWIDTH):
        self.d = np.asarray(d, float)
        self.ab = ab
        self.G_s = G_s
        self.G_r = G_r
        self.U, self.W = U, W
        self.bw = bw
        self.n_s = self.d.size
        self.n_r = ab.shape[1]
        self.m = G_s.shape[0]

    def _solve_s(self, B):
        """A_s^{-1} B for B (n_s, k) (diagonal plus Woodbury for the low-rank part)."""
        Y = B / self.d[:, None]
        if self.U is not None:
            DU = self.U / self.d[:, None]
            cap = np.eye(self.W.shape[0]) + self.W @ DU
            Y = Y - DU @ np.linalg.solve(cap, self.W @ Y)
        return Y

    def solve(self, b: np.ndarray) -> np.ndarray:
        ns, nr, m = self.n_s, self.n_r, self.m
        b = np.asarray(b, float)
        if self.U is None and m:
            out = np.empty_like(b)
            if not _bordered_solve(self.d, self.ab, self.bw, self.G_s, self.G_r, b, out):
                out[:] = np.nan  # singular: Newton reports non-convergence
            return out
        bs, br, c = b[:ns], b[ns:ns + nr], b[ns + nr:]
        # rope block: one banded LU with the residual and the m constraint columns
        rhs = np.empty((nr, m + 1), order="F")
        rhs[:, 0] = br
        rhs[:, 1:] = self.G_r.T
        _, _, yr, info = lapack.dgbsv(self.bw, self.bw, self.ab, rhs, overwrite_ab=1, overwrite_b=1)
        if info != 0:
            return np.full(b.shape, np.nan)  # singular: Newton reports non-convergence
        out = np.empty_like(b)
        if ns:
            ys = self._solve_s(np.column_stack([bs, self.G_s.T]))
            S = self.G_s @ ys[:, 1:] + self.G_r @ yr[:, 1:]
            g = self.G_s @ ys[:, 0] + self.G_r @ yr[:, 0] - c
        else:
            S = self.G_r @ yr[:, 1:]
            g = self.G_r @ yr[:, 0] - c
        if m:
            lam = np.linalg.solve(S, g)
            out[ns + nr:] = lam
            out[ns:ns + nr] = yr[:, 0] - yr[:, 1:] @ lam
            if ns:
                out[:ns] = ys[:, 0] - ys[:, 1:] @ lam
        else:
            out[ns:ns + nr] = yr[:, 0]
            if ns:
                out[:ns] = ys[:, 0]
        return out
