"""The banded UL kernels (``linear.band_ul``, ``ul_solve``, ``_leading_columns``) take
loops of a known trip count where the band is full (bw = CHAIN_BANDWIDTH): the same
operations in the same order as the loops over run-time bounds, so the same numbers,
bit for bit. Checked against those loops written out in Python (IEEE double, as the
compiled code: the results must be equal, not close)."""

import numpy as np
import pytest

from cranedyn.integrate.linear import (
    CHAIN_BANDWIDTH,
    _leading_columns,
    band_storage,
    band_ul,
    ul_solve,
)

BW = CHAIN_BANDWIDTH
KV = 2 * BW


def _ul_reference(ab, bw):
    n = ab.shape[1]
    for j in range(n - 1, -1, -1):
        i0 = max(0, j - bw)
        piv = ab[KV, j]
        for i in range(i0, j):
            ab[KV + i - j, j] /= piv
        for c in range(i0, j):
            f = ab[KV + j - c, c]
            if f != 0.0:
                for i in range(i0, j):
                    ab[KV + i - c, c] -= ab[KV + i - j, j] * f


def _solve_reference(ab, bw, x):
    n = ab.shape[1]
    for j in range(n - 1, -1, -1):
        xj = x[j]
        if xj != 0.0:
            for i in range(max(0, j - bw), j):
                x[i] -= ab[KV + i - j, j] * xj
    for j in range(n):
        acc = x[j]
        for c in range(max(0, j - bw), j):
            acc -= ab[KV + j - c, c] * x[c]
        x[j] = acc / ab[KV, j]


def _chained_band(n, rng):
    """A chained-block band matrix (12 x 12 blocks every 6 rows), entries spread over
    many magnitudes so that any change in the order of the operations would show."""
    ab = band_storage(n)
    for o in range(0, n - 11, 6):
        B = rng.standard_normal((12, 12)) * 10.0 ** rng.integers(-4, 5, (12, 12))
        for j in range(12):
            for i in range(12):
                ab[KV + i - j, o + j] += B[i, j]
    for j in range(n):
        ab[KV, j] += 1e5 * (1.0 + rng.random())
    return ab


@pytest.mark.parametrize("n", [12, 18, 60, 102])
def test_full_width_kernels_equal_the_loops_written_out(n):
    rng = np.random.default_rng(n)
    ab = _chained_band(n, rng)
    ref = ab.copy(order="F")
    assert band_ul(ab, BW, 0.1)
    _ul_reference(ref, BW)
    assert ab.tobytes() == ref.tobytes()
    b = rng.standard_normal(n)
    x, xr = b.copy(), b.copy()
    ul_solve(ab, BW, x)
    _solve_reference(ab, BW, xr)
    assert x.tobytes() == xr.tobytes()
    Y = _leading_columns(ab, BW, 3)
    for c in range(3):  # Y's columns are the solves of the unit vectors
        e = np.zeros(n)
        e[c] = 1.0
        _solve_reference(ab, BW, e)
        assert Y[:, c].tobytes() == e.tobytes()
