"""The rope block of the Newton matrix summed straight from the element blocks
(``linear.band_newton_matrix``) against the band K summed first (``add_chain_blocks``)
and then combined as abM + bp K_band + gp C: the same numbers, bit for bit."""

import numpy as np
import pytest

from cranedyn.integrate.linear import (
    CHAIN_BANDWIDTH,
    add_band_diagonal,
    add_chain_blocks,
    band_newton_matrix,
    band_storage,
)


def _two_pass(abM, K, bp, C, gp):
    abK = band_storage(abM.shape[1])
    add_chain_blocks(abK, K, 1.0, CHAIN_BANDWIDTH)
    out = abM + bp * abK
    add_chain_blocks(out, C, gp, CHAIN_BANDWIDTH)
    return out


@pytest.mark.parametrize("ne", [1, 2, 7, 48])
@pytest.mark.parametrize("with_c", [False, True])
def test_band_newton_matrix_equals_the_band_sum(ne, with_c):
    rng = np.random.default_rng(ne)
    n = 6 * (ne + 1)
    M = rng.standard_normal((ne, 12, 12))
    abM = band_storage(n)
    add_chain_blocks(abM, M, 1.0, CHAIN_BANDWIDTH)
    add_band_diagonal(abM, rng.random(n), 1.0, CHAIN_BANDWIDTH)
    # magnitudes far apart, so that a sum taken in another order would show
    K = rng.standard_normal((ne, 12, 12)) * 10.0 ** rng.integers(-8, 9, (ne, 12, 12))
    C = rng.standard_normal((ne, 12, 12)) if with_c else np.zeros((0, 12, 12))
    bp, gp = 7.3e-4, 2.9e-2
    out = np.empty(abM.shape, order="F")
    band_newton_matrix(abM, K, bp, C, gp, CHAIN_BANDWIDTH, out)
    assert out.tobytes() == np.asfortranarray(_two_pass(abM, K, bp, C, gp)).tobytes()
