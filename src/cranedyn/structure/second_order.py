"""Second-order (P-Delta) statics and linear buckling of the beam model (SI: N, m, Pa).

The members' axial forces N under a reference load f_ref (self-weight, the hung load)
make the structure softer where N < 0 (compression) and stiffer where N > 0: the
second-order stiffness is K + K_G(N), with K_G assembled from the element geometric
stiffness of ``beam.local_geometric_stiffness`` (docs/structure.md, "Geometric
stiffness"). Here:

* ``axial_forces``: the mean axial force N = (N_1 + N_2)/2 of every element for a
  displacement u (end forces k_local T u_e minus the member-weight end load);
* ``geometric_stiffness``: the global K_G(N) (ndof x ndof, CSR);
* ``second_order_static``: (K + K_G(N(u))) u = f, the axial forces taken from the
  solution itself (fixed-point iteration on one factorisation of K, starting from the
  linear solution); this is the state OpenSees' P-Delta analysis converges to with
  Newton iterations;
* ``buckling``: the load factors lambda of K phi = -lambda K_G(N_ref) phi (linear
  buckling; the structure buckles at lambda f_ref); the amplification of a first-order
  deflection along the first mode is 1 / (1 - 1/lambda_1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike

from ..constants import G
from . import beam
from .assembly import _scatter, assemble, element_geometry
from .model import StructureModel
from .stress import StressRecovery

KINDS = ("consistent", "pdelta")


class GeometricStiffness:
    """K_G(N) of one model, set up once: k_G is linear in N, so the per-element global
    matrices of a unit axial force, T^T k_G(1) T (e,12,12), are kept and K_G(N) is their
    N-weighted scatter; ``axial_forces`` reuses one ``StressRecovery``."""

    def __init__(self, model: StructureModel, *, kind: str = "consistent", g: float = G) -> None:
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        s = model.section_arrays()
        mat = model.material
        L, _, T = element_geometry(model)
        one = np.ones(model.n_elements)
        kg1 = beam.local_geometric_stiffness(
            one, mat.E, mat.G, s["A"], s["Iy"], s["Iz"], s["Avy"], s["Avz"], L, kind=kind
        )
        self.model = model
        self.kind = kind
        self.unit_local_T = np.matmul(kg1, T)  # k_G(1) T: local end forces per unit N
        self.unit_global = beam.to_global(kg1, T)
        self.recovery = StressRecovery.of(model, g=g)

    def axial_forces(self, u: ArrayLike, self_weight: float = 0.0) -> np.ndarray:
        """Mean axial force (e,) [N] (tension > 0): (N_1 + N_2) / 2 of the end forces."""
        f = self.recovery.end_forces(np.asarray(u, float), self_weight)
        return 0.5 * (f[:, 6] - f[:, 0])

    def matrix(self, N: ArrayLike) -> sp.csr_matrix:
        """Global K_G (ndof x ndof, CSR) for element axial forces N (e,) [N]."""
        N = np.asarray(N, float)
        if N.shape != (self.model.n_elements,):
            raise ValueError(f"N must have shape ({self.model.n_elements},), got {N.shape}")
        KG = _scatter(self.model, N[:, None, None] * self.unit_global)
        return ((KG + KG.T) * 0.5).tocsr()


def axial_forces(
    model: StructureModel, u: ArrayLike, self_weight: float = 0.0, *, g: float = G
) -> np.ndarray:
    """Mean axial force (e,) [N] (tension > 0) of every element for displacement u (ndof,).

    self_weight: the factor of the member weight in u (as in ``stress.von_mises``).
    """
    f = StressRecovery.of(model, g=g).end_forces(np.asarray(u, float), self_weight)
    return 0.5 * (f[:, 6] - f[:, 0])


def geometric_stiffness(
    model: StructureModel, N: ArrayLike, *, kind: str = "consistent"
) -> sp.csr_matrix:
    """Global geometric stiffness K_G (ndof x ndof, CSR) for element axial forces N (e,) [N]."""
    N = np.asarray(N, float)
    if N.shape != (model.n_elements,):
        raise ValueError(f"N must have shape ({model.n_elements},), got {N.shape}")
    s = model.section_arrays()
    mat = model.material
    L, _, T = element_geometry(model)
    kg = beam.local_geometric_stiffness(
        N, mat.E, mat.G, s["A"], s["Iy"], s["Iz"], s["Avy"], s["Avz"], L, kind=kind
    )
    KG = _scatter(model, beam.to_global(kg, T))
    return ((KG + KG.T) * 0.5).tocsr()


@dataclass(frozen=True)
class SecondOrderResult:
    """u (ndof,) [m, rad] and reactions (ndof,) [N, N m] of the second-order state,
    N (e,) [N] its axial forces, u_linear (ndof,) the first-order solution, iterations
    the fixed-point passes, K_G the geometric stiffness of N."""

    u: np.ndarray
    reactions: np.ndarray
    N: np.ndarray
    u_linear: np.ndarray
    iterations: int
    K_G: sp.csr_matrix


def second_order_static(
    model: StructureModel,
    f: ArrayLike,
    *,
    self_weight: float = 0.0,
    K: sp.spmatrix | None = None,
    kind: str = "consistent",
    tol: float = 1e-10,
    max_iter: int = 60,
    g: float = G,
    geometric: GeometricStiffness | None = None,
    lu: spla.SuperLU | None = None,
) -> SecondOrderResult:
    """Solve (K + K_G(N(u))) u = f (see the module docstring); tol: on max|du| / max|u|.

    Iteration u_{k+1} = K^-1 (f - K_G(N(u_k)) u_k) on the free DOFs, with the one
    factorisation of K (``lu``: of K's free block, shared by many load cases): it
    contracts by about 1/lambda_1 per pass (the lowest buckling factor of the load), so
    it converges exactly when the structure is stable under f, and fails when not.
    self_weight: the factor of the member weight contained in f (1 if f includes
    ``gravity_load``), so that the axial forces are those of the loads in f.
    geometric: a prepared ``GeometricStiffness`` of the model (its kind wins over ``kind``).
    Raises RuntimeError if the iteration does not converge (load beyond buckling).
    """
    gs = geometric if geometric is not None else GeometricStiffness(model, kind=kind, g=g)
    if K is None:
        K, _ = assemble(model)
    f = np.asarray(f, float)
    if f.shape != (model.ndof,):
        raise ValueError(f"f must have shape ({model.ndof},), got {f.shape}")
    free, fixed = model.free_dofs(), model.fixed_dofs()
    if lu is None:
        lu = spla.splu(K[free][:, free].tocsc())
    u_lin = np.zeros(model.ndof)
    u_lin[free] = lu.solve(f[free])
    u = u_lin
    for it in range(1, max_iter + 1):
        N = gs.axial_forces(u, self_weight)
        KG = gs.matrix(N)
        new = np.zeros(model.ndof)
        new[free] = lu.solve(f[free] - (KG @ u)[free])
        du = np.max(np.abs(new - u))
        u = new
        if not np.all(np.isfinite(u)) or du > 1e6 * max(np.max(np.abs(u_lin)), 1e-300):
            break
        if du <= tol * max(np.max(np.abs(u)), 1e-300):
            N = gs.axial_forces(u, self_weight)
            KG = gs.matrix(N)
            r = np.zeros(model.ndof)
            r[fixed] = ((K + KG) @ u)[fixed] - f[fixed]
            return SecondOrderResult(u, r, N, u_lin, it, KG)
    raise RuntimeError(
        f"second-order static solve did not converge in {max_iter} passes "
        "(the load may be at or beyond the buckling load)"
    )


def buckling(
    model: StructureModel,
    N_ref: ArrayLike,
    n: int = 3,
    *,
    K: sp.spmatrix | None = None,
    kind: str = "consistent",
) -> tuple[np.ndarray, np.ndarray]:
    """The lowest n positive buckling load factors lambda (n,) and modes Phi (ndof, n).

    K phi = -lambda K_G(N_ref) phi on the free DOFs: the structure buckles when the
    axial forces N_ref (e,) [N] are multiplied by lambda. Solved as the largest
    eigenvalues mu = 1/lambda of -K_G phi = mu K phi (K positive definite on the free
    DOFs), modes K-normalised (phi^T K phi = 1).
    """
    if K is None:
        K, _ = assemble(model)
    KG = geometric_stiffness(model, N_ref, kind=kind)
    free = model.free_dofs()
    Kff = K[free][:, free].tocsc()
    Gff = (-KG[free][:, free]).tocsc()
    lu = spla.splu(Kff)
    Minv = spla.LinearOperator(Kff.shape, matvec=lu.solve, dtype=float)
    mu, V = spla.eigsh(Gff, k=n, M=Kff, Minv=Minv, which="LA", tol=1e-12)
    order = np.argsort(-mu)
    mu, V = mu[order], V[:, order]
    if np.any(mu <= 0):
        raise ValueError("fewer than n positive buckling factors (no compression to buckle)")
    V /= np.sqrt(np.einsum("ij,ij->j", V, Kff @ V))
    Phi = np.zeros((model.ndof, n))
    Phi[free] = V
    return 1.0 / mu, Phi
