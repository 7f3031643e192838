"""``linear._leading_columns`` (Y = A^-1 [I_m; 0] in one pass over the m columns) gives
``ul_solve``'s numbers for each unit vector, bit for bit, and is A^-1's leading columns
(to the round-off of a well-conditioned banded solve)."""

import numpy as np
import pytest

from cranedyn.integrate.linear import (
    CHAIN_BANDWIDTH,
    _leading_columns,
    band_storage,
    band_ul,
    ul_solve,
)


@pytest.mark.parametrize("n,m", [(294, 3), (366, 3), (12, 3), (5, 1), (3, 3)])
def test_leading_columns_equal_unit_vector_solves(n, m):
    bw = CHAIN_BANDWIDTH
    rng = np.random.default_rng(n)
    A = np.zeros((n, n))
    ab = band_storage(n, bw)
    for j in range(n):
        for i in range(max(0, j - bw), min(n, j + bw + 1)):
            A[i, j] = rng.standard_normal() + (4.0 * bw if i == j else 0.0)
            ab[2 * bw + i - j, j] = A[i, j]
    assert band_ul(ab, bw, 0.1)
    Y = _leading_columns(ab, bw, m)
    for c in range(m):
        e = np.zeros(n)
        e[c] = 1.0
        ul_solve(ab, bw, e)
        assert np.array_equal(Y[:, c], e)
    # diagonally dominant: cond(A) = O(1), so the solve is good to ~1e-15 relative
    assert np.allclose(Y, np.linalg.inv(A)[:, :m], rtol=0.0, atol=1e-13)
