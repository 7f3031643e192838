"""Element matrices in global axes and sparse assembly of K and M; load vectors (SI)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from ..constants import G
from . import beam
from .model import NDOF_NODE, PointRef, StructureModel


def element_dofs(model: StructureModel) -> np.ndarray:
    """(e,12) global DOF indices of each element."""
    n = model.elements
    k = np.arange(NDOF_NODE)
    return np.concatenate([NDOF_NODE * n[:, :1] + k, NDOF_NODE * n[:, 1:2] + k], axis=1)


def element_geometry(model: StructureModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lengths L (e,) [m], rotations R (e,3,3) (rows = local x, y, z) and T (e,12,12)."""
    X = model.nodes
    L, R = beam.local_axes(X[model.elements[:, 0]], X[model.elements[:, 1]], model.vecxz)
    return L, R, beam.transformation(R)


def local_matrices(model: StructureModel) -> tuple[np.ndarray, np.ndarray]:
    """Local stiffness and mass (e,12,12) of every element."""
    s = model.section_arrays()
    mat = model.material
    L = model.element_lengths()
    k = beam.local_stiffness(mat.E, mat.G, s["A"], s["Iy"], s["Iz"], s["J"], s["Avy"], s["Avz"], L)
    m = beam.local_mass(mat.rho, mat.E, mat.G, s["A"], s["Iy"], s["Iz"], s["Avy"], s["Avz"], L)
    return k, m


def _scatter(model: StructureModel, ke: np.ndarray) -> sp.csr_matrix:
    dofs = element_dofs(model)
    rows = np.repeat(dofs, 12, axis=1).ravel()
    cols = np.tile(dofs, (1, 12)).ravel()
    n = model.ndof
    return sp.csr_matrix((ke.ravel(), (rows, cols)), shape=(n, n))


def assemble(
    model: StructureModel, point_masses: bool = True
) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Global stiffness K [N/m, ...] and consistent mass M [kg, ...] (ndof x ndof, CSR).

    Supports are *not* applied here (see solve.py); point masses are added to the three
    translational DOFs of their node when ``point_masses``.
    """
    _, _, T = element_geometry(model)
    kl, ml = local_matrices(model)
    K = _scatter(model, beam.to_global(kl, T))
    M = _scatter(model, beam.to_global(ml, T))
    if point_masses and model.point_masses:
        d = np.zeros(model.ndof)
        for node, m in model.point_masses:
            d[NDOF_NODE * node : NDOF_NODE * node + 3] += m
        M = (M + sp.diags(d)).tocsr()
    # symmetrise the round-off of the triple products
    K = ((K + K.T) * 0.5).tocsr()
    M = ((M + M.T) * 0.5).tocsr()
    return K, M


def rigid_translation(model: StructureModel, direction: ArrayLike) -> np.ndarray:
    """The global DOF vector of a unit rigid translation along ``direction`` (3,)."""
    r = np.zeros((model.n_nodes, NDOF_NODE))
    r[:, :3] = np.asarray(direction, float)
    return r.ravel()


def gravity_load(
    model: StructureModel,
    g: float = G,
    *,
    M: sp.spmatrix | None = None,
    point_masses: bool = True,
) -> np.ndarray:
    """Consistent gravity load f = -g M r_z [N, N m] (self-weight and point masses).

    For a consistent mass matrix M r_z is exactly the work-equivalent nodal load of a
    uniform body force, end moments rho A g L^2/12 included, because the element's
    interpolation reproduces rigid translations.
    """
    if M is None:
        _, M = assemble(model, point_masses=point_masses)
    return -g * (M @ rigid_translation(model, (0.0, 0.0, 1.0)))


def nodal_load(
    model: StructureModel,
    node: int,
    *,
    force: ArrayLike = (0.0, 0.0, 0.0),
    moment: ArrayLike = (0.0, 0.0, 0.0),
    f: np.ndarray | None = None,
) -> np.ndarray:
    """Add a nodal force [N] and moment [N m] (global axes) to f (new zero vector if None)."""
    f = np.zeros(model.ndof) if f is None else f
    if not 0 <= node < model.n_nodes:
        raise ValueError(f"node {node} outside [0, {model.n_nodes})")
    f[NDOF_NODE * node : NDOF_NODE * node + 3] += np.asarray(force, float)
    f[NDOF_NODE * node + 3 : NDOF_NODE * node + 6] += np.asarray(moment, float)
    return f


def point_load(
    model: StructureModel, name_or_index: PointRef, force: ArrayLike, *, f: np.ndarray | None = None
) -> np.ndarray:
    """Add a force [N] at a (named, weighted) point: node k receives w_k * force."""
    f = np.zeros(model.ndof) if f is None else f
    nodes, w = model.point(name_or_index)
    for n, wk in zip(nodes, w):
        nodal_load(model, n, force=wk * np.asarray(force, float), f=f)
    return f


def distributed_load(
    model: StructureModel, elements: ArrayLike, w: ArrayLike, *, f: np.ndarray | None = None
) -> np.ndarray:
    """Add the consistent nodal loads of a uniform load w (3,) [N/m, global axes] on elements.

    Work-equivalent for the Timoshenko interpolation (same as Euler-Bernoulli for a
    uniform load): forces w L/2 at each end; end moments from the local transverse
    components, Mz = +-wy L^2/12 and My = -+wz L^2/12 (node 1 / node 2).
    """
    f = np.zeros(model.ndof) if f is None else f
    el = np.atleast_1d(np.asarray(elements, int))
    L, R, _ = element_geometry(model)
    L, R = L[el], R[el]
    wl = np.einsum("eij,j->ei", R, np.asarray(w, float))  # local components
    fe = np.zeros((len(el), 12))
    fe[:, 0:3] = wl * L[:, None] / 2
    fe[:, 6:9] = wl * L[:, None] / 2
    fe[:, 5] = wl[:, 1] * L**2 / 12
    fe[:, 11] = -wl[:, 1] * L**2 / 12
    fe[:, 4] = -wl[:, 2] * L**2 / 12
    fe[:, 10] = wl[:, 2] * L**2 / 12
    fg = np.einsum("eji,ej->ei", beam.transformation(R), fe)
    np.add.at(f, element_dofs(model)[el], fg)
    return f
