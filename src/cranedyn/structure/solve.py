"""Linear static solve and the generalized eigenproblem K phi = omega^2 M phi (SI)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import eigh

from .assembly import assemble
from .model import StructureModel


@dataclass(frozen=True)
class StaticResult:
    """u (ndof,) displacements [m, rad]; reactions (ndof,) [N, N m], nonzero only at supports."""

    u: np.ndarray
    reactions: np.ndarray


def static_solve(
    model: StructureModel, loads: np.ndarray, K: sp.spmatrix | None = None
) -> StaticResult:
    """Solve K u = f with the supported DOFs fixed (u = 0 there).

    loads: (ndof,) global load vector [N, N m], or (ndof, m) for several load cases.
    Reactions R = K u - f at the fixed DOFs (the forces the supports exert).
    """
    if K is None:
        K, _ = assemble(model)
    f = np.asarray(loads, float)
    if f.shape[0] != model.ndof:
        raise ValueError(f"loads must have {model.ndof} rows (6 per node), got {f.shape}")
    free, fixed = model.free_dofs(), model.fixed_dofs()
    u = np.zeros_like(f)
    Kff = K[free][:, free].tocsc()
    u[free] = (
        spla.splu(Kff).solve(f[free])
        if f.ndim == 1
        else spla.splu(Kff).solve(np.ascontiguousarray(f[free]))
    )
    r = np.zeros_like(f)
    r[fixed] = (K @ u)[fixed] - f[fixed]
    return StaticResult(u, r)


def modes(
    model: StructureModel,
    n: int = 10,
    K: sp.spmatrix | None = None,
    M: sp.spmatrix | None = None,
    *,
    sigma: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The lowest n natural modes: omega (n,) [rad/s] ascending, Phi (ndof, n) with Phi^T M Phi = I.

    Shift-invert Lanczos (scipy eigsh) on the free DOFs around sigma [rad^2/s^2]
    (default: a small negative shift, so that K - sigma M is positive definite and a
    rigid-body mode of an unsupported model is still found).
    """
    if K is None or M is None:
        K, M = assemble(model)
    free = model.free_dofs()
    nf = len(free)
    if not 1 <= n <= nf:
        raise ValueError(f"modes: n must be in [1, {nf}] (the number of free DOFs), got {n}")
    Kff = K[free][:, free].tocsc()
    Mff = M[free][:, free].tocsc()
    if nf <= 300 or n >= nf - 1:
        # small problem: the dense solver is faster and has no k < n restriction
        w2, V = eigh(Kff.toarray(), Mff.toarray(), subset_by_index=[0, n - 1])
        return _finish(model, free, w2, V, Mff)
    if sigma is None:
        # scale-aware small negative shift: ~1e-6 of the mean diagonal ratio
        sigma = -1e-6 * float(np.mean(Kff.diagonal() / np.maximum(Mff.diagonal(), 1e-30)))
    lu = spla.splu((Kff - sigma * Mff).tocsc())
    op = spla.LinearOperator(Kff.shape, matvec=lu.solve, dtype=float)
    # a fixed start vector: ARPACK's own is random (and advances from call to call), so
    # the modes, and with them every run's last digits, would differ from one build of
    # the same model to the next (a degenerate pair's basis even by O(1)); seeded normal
    # entries, not ones, so that no symmetric structure's antisymmetric modes start at 0
    v0 = np.random.default_rng(20251103).standard_normal(nf)
    w2, V = spla.eigsh(Kff, k=n, M=Mff, sigma=sigma, which="LM", OPinv=op, tol=1e-12, v0=v0)
    return _finish(model, free, w2, V, Mff)


def _finish(model, free, w2, V, Mff):
    n = len(w2)
    order = np.argsort(w2)
    w2, V = w2[order], V[:, order]
    # normalise to unit modal mass (eigsh already does up to round-off) and fix the sign
    V /= np.sqrt(np.einsum("ij,ij->j", V, Mff @ V))
    V *= np.where(V[np.argmax(np.abs(V), axis=0), np.arange(n)] < 0, -1.0, 1.0)
    Phi = np.zeros((model.ndof, n))
    Phi[free] = V
    return np.sqrt(np.maximum(w2, 0.0)), Phi
