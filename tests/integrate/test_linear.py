"""The structured linear solvers of the step Jacobian (``integrate.linear``) against
dense numpy solves of the same matrices."""

import numpy as np
import pytest

from cranedyn.integrate import linear as L

BW = L.CHAIN_BANDWIDTH
# dense LAPACK and the banded factorisations order their operations differently; on
# these well-conditioned matrices (cond ~ 1e2-1e4) the solutions agree to ~cond eps
TOL = 1e-10


def chain_matrix(rng, ne, dominance=5.0):
    """A non-symmetric matrix of chained 12x12 element blocks (offset 6), made
    diagonally dominant by ``dominance`` (0: no dominance at all), as band storage
    and dense."""
    blocks = rng.normal(size=(ne, 12, 12))
    n = 6 * ne + 6
    ab = L.band_storage(n)
    L.add_chain_blocks(ab, blocks, 1.0, BW)
    A = np.zeros((n, n))
    for e in range(ne):
        A[6 * e : 6 * e + 12, 6 * e : 6 * e + 12] += blocks[e]
    diag = dominance * np.abs(A).sum(axis=1)
    L.add_band_diagonal(ab, diag, 1.0, BW)
    return ab, A + np.diag(diag)


def dense_saddle(d, A_r, G_s, G_r, U=None, W=None):
    ns, nr, m = d.size, A_r.shape[0], G_s.shape[0]
    A_s = np.diag(d) + (U @ W if U is not None else 0.0)
    K = np.zeros((ns + nr + m, ns + nr + m))
    K[:ns, :ns] = A_s
    K[ns : ns + nr, ns : ns + nr] = A_r
    K[:ns, ns + nr :] = G_s.T
    K[ns : ns + nr, ns + nr :] = G_r.T
    K[ns + nr :, :ns] = G_s
    K[ns + nr :, ns : ns + nr] = G_r
    return K


@pytest.mark.parametrize("ne", [1, 2, 10])
def test_ul_factorisation_solves_and_gives_the_leading_block_of_the_inverse(ne):
    rng = np.random.default_rng(ne)
    ab, A = chain_matrix(rng, ne)
    assert L.band_ul(ab, BW, L.PIVOT_THRESHOLD)
    b = rng.normal(size=A.shape[0])
    x = b.copy()
    L.ul_solve(ab, BW, x)
    ref = np.linalg.solve(A, b)
    assert np.abs(x - ref).max() <= TOL * np.abs(ref).max()
    inv = np.linalg.inv(A)[:3, :3]
    assert np.abs(L.ul_leading_inverse(ab, BW, 3) - inv).max() <= TOL * np.abs(inv).max()


def test_ul_refuses_a_pivot_that_fails_the_threshold():
    rng = np.random.default_rng(7)
    ab, _ = chain_matrix(rng, 3, dominance=0.0)
    ab[2 * BW, -1] = 1e-6  # the last pivot, tiny against its column
    assert not L.band_ul(ab, BW, L.PIVOT_THRESHOLD)


# low_rank (the trolley mass's U W) belongs to the structure block: only with ns > 0
@pytest.mark.parametrize("ns,low_rank", [(0, False), (5, False), (5, True)])
@pytest.mark.parametrize("dominance", [5.0, 0.0])  # 0: the UL path falls back to the LU
def test_bordered_solver_matches_the_dense_saddle_solve(ns, dominance, low_rank):
    rng = np.random.default_rng(11 + ns)
    ab, A_r = chain_matrix(rng, 8, dominance)
    if dominance == 0.0:
        ab[2 * BW, -1] = A_r[-1, -1] = 1e-3  # a pivot the threshold test refuses
    nr, m = A_r.shape[0], 3
    d = rng.uniform(1.0, 2.0, ns)
    G_s = rng.normal(size=(m, ns))
    G_r = np.zeros((m, nr))
    G_r[:, :m] = np.eye(m)
    U = W = None
    if low_rank:
        U, W = rng.normal(size=(ns, m)) * 0.1, rng.normal(size=(m, ns)) * 0.1
    K = dense_saddle(d, A_r, G_s, G_r, U, W)
    bound = 100 * np.finfo(float).eps * np.linalg.cond(K)  # backward stable: growth * eps * cond
    for leading in (False, True):
        solver = L.BorderedBandedSolver(d, ab.copy(order="F"), G_s, G_r, U, W, leading_rows=leading)
        for _ in range(2):  # the factors are kept: a second right-hand side (modified Newton)
            b = rng.normal(size=K.shape[0])
            ref = np.linalg.solve(K, b)
            x = solver.solve(b)
            assert np.abs(x - ref).max() <= bound * np.abs(ref).max()
