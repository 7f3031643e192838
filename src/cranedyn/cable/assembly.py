"""Assembly of chain-connected cable elements: element e joins nodes e and e+1.

Global coordinates: 6 per node, [r (3), r' (3)]. The 12 coordinates of element e are
the contiguous slice 6e .. 6e+11, in the element's own order [r_1, r_1', r_2, r_2'],
so gathering and scattering are reshapes and one overlapping add.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def gather(x: np.ndarray, n_elements: int) -> np.ndarray:
    """Global vector (6 n_nodes,) -> element nodal vectors (ne, 4, 3)."""
    nodes = x.reshape(-1, 6)
    return np.concatenate([nodes[:n_elements], nodes[1 : n_elements + 1]], axis=1).reshape(
        n_elements, 4, 3
    )


def scatter(fe: np.ndarray, n_nodes: int) -> np.ndarray:
    """Element vectors (ne, 12) or (ne, 4, 3) -> summed global vector (6 n_nodes,)."""
    fe = fe.reshape(-1, 12)
    ne = fe.shape[0]
    out = np.zeros(6 * n_nodes)
    out[: 6 * ne] += fe[:, :6].ravel()
    out[6 : 6 * (ne + 1)] += fe[:, 6:].ravel()
    return out


class ChainPattern:
    """Precomputed sparse pattern of ne chained 12x12 element blocks."""

    def __init__(self, n_elements: int):
        self.n_elements = n_elements
        self.n = 6 * (n_elements + 1)
        base = 6 * np.arange(n_elements)[:, None, None]
        loc = np.arange(12)
        self.rows = (base + loc[None, :, None] + 0 * loc[None, None, :]).ravel()
        self.cols = (base + 0 * loc[None, :, None] + loc[None, None, :]).ravel()

    def matrix(self, blocks: np.ndarray) -> sp.csr_matrix:
        """Sum element blocks (ne, 12, 12) into a sparse (n, n) matrix."""
        return sp.csr_matrix(
            sp.coo_matrix((blocks.ravel(), (self.rows, self.cols)), shape=(self.n, self.n))
        )


def kron_i3(scalar: np.ndarray) -> np.ndarray:
    """(…, 4, 4) scalar element matrices -> (…, 12, 12) matrices (scalar ⊗ I3)."""
    return np.einsum("...kj,ab->...kajb", scalar, np.eye(3)).reshape(scalar.shape[:-2] + (12, 12))
