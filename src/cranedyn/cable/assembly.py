"""Assembly of chain-connected cable elements: element e joins nodes e and e+1.

Global coordinates: 6 per node, [r (3), r' (3)]. The 12 coordinates of element e are
the contiguous slice 6e .. 6e+11, in the element's own order [r_1, r_1', r_2, r_2'],
so gathering and scattering are reshapes and one overlapping add.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numba import njit


@njit(cache=True)
def _gather(x, out):
    """out[e, k, i] = x[6 e + 3 k + i]: element e's coordinates are the slice 6e .. 6e+11."""
    ne = out.shape[0]
    for e in range(ne):
        for k in range(4):
            for i in range(3):
                out[e, k, i] = x[6 * e + 3 * k + i]


@njit(cache=True)
def _scatter(fe, out):
    """out = 0; out[6e .. 6e+5] += fe[e, :6]; then out[6e+6 .. 6e+11] += fe[e, 6:]
    (the element's first node for all elements, then its second node)."""
    ne = fe.shape[0]
    out[:] = 0.0
    for e in range(ne):
        for k in range(6):
            out[6 * e + k] += fe[e, k]
    for e in range(ne):
        for k in range(6):
            out[6 * e + 6 + k] += fe[e, 6 + k]


def gather(x: np.ndarray, n_elements: int) -> np.ndarray:
    """Global vector (6 n_nodes,) -> element nodal vectors (ne, 4, 3)."""
    if x.size % 6 or x.size < 6 * (n_elements + 1):
        raise ValueError(
            f"vector of size {x.size}: needs 6 (n_elements + 1) = {6 * (n_elements + 1)}"
        )
    out = np.empty((n_elements, 4, 3))
    _gather(np.ascontiguousarray(x, dtype=float), out)
    return out


def scatter(fe: np.ndarray, n_nodes: int) -> np.ndarray:
    """Element vectors (ne, 12) or (ne, 4, 3) -> summed global vector (6 n_nodes,)."""
    fe = np.ascontiguousarray(fe, dtype=float).reshape(-1, 12)
    if 6 * (fe.shape[0] + 1) > 6 * n_nodes:
        raise ValueError(f"{fe.shape[0]} elements do not fit {n_nodes} nodes")
    out = np.empty(6 * n_nodes)
    _scatter(fe, out)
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
