"""Reduced (modal + static-correction) model of the structure, in diagonal form (SI).

The full model K u'' ... is reduced with u = Phi eta, where the basis is

1. the lowest ``n_modes`` eigenmodes (mass-normalised), and optionally
2. static-correction (Ritz) vectors: the static responses K^-1 f to unit vertical loads
   at every trolley-track station (and, optionally, to other directions and to gravity),
   made M-orthonormal to the modes and to each other by Gram-Schmidt in the M inner
   product (Psi = U - Phi (Phi^T M U) - ..., twice), a vector being dropped when less
   than ``rank_tol`` of its M-norm is left (it is then in the span already).

The small eigenproblem (B^T K B) q = lambda (B^T M B) q in the span of B = [Phi, Psi]
puts the basis in diagonal form: Phi_red^T M Phi_red = I and Phi_red^T K Phi_red =
diag(omega^2). By Rayleigh-Ritz, since the exact modes lie in the span, the lowest
``n_modes`` Ritz values are exactly the full model's; the correction vectors are
M-orthogonal to them, so they become "pseudo-modes" above omega_{n_modes+1}. A static
load anywhere in the span of the correction loads (any vertical load on the track:
it is a linear combination of station loads) is then reproduced exactly by
eta = diag(omega^-2) Phi^T f.

Modal damping: C_red = diag(2 zeta omega), zeta = ``damping_ratio`` for every column.

Second order (``geometric_load``): K is replaced by K + K_G, K_G of the second-order
axial forces under self-weight + that load (second_order.py), before the eigen-solve
and the static corrections, so the modes, the pseudo-modes and the static responses
(gravity's included) are those of the P-Delta stiffness (docs/structure.md sec. 10).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..constants import G
from .assembly import assemble, gravity_load
from .model import NDOF_NODE, PointRef, StructureModel, Track
from .second_order import second_order_static
from .solve import modes
from .stress import StressResult, von_mises

_DIRS = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True, eq=False)
class ReducedStructure:
    """The structure in modal coordinates eta (nm,): M = I, K = diag(omega^2), C = diag(2 zeta omega).

    model      the full StructureModel
    Phi        (ndof, nm) basis, mass-normalised [m/sqrt(kg), rad/sqrt(kg)]
    omega      (nm,) circular frequencies [rad/s], ascending
    zeta       (nm,) modal damping ratios [-]
    f_gravity  (nm,) modal gravity load Phi^T f_g [N sqrt(kg)... i.e. N m / (m sqrt(kg))]
               (self-weight + point masses, counterweight included; g = ``g``)
    n_modes    number of true eigenmodes (the first columns); the rest are pseudo-modes
    g          gravity [m/s^2] used for f_gravity
    """

    model: StructureModel
    Phi: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray
    f_gravity: np.ndarray
    n_modes: int
    g: float = G

    @property
    def n(self) -> int:
        """Number of reduced coordinates (modes + pseudo-modes)."""
        return self.Phi.shape[1]

    @property
    def n_static(self) -> int:
        return self.n - self.n_modes

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.omega / (2 * np.pi)

    def stiffness(self) -> np.ndarray:
        """diag(omega^2) (nm,) [1/s^2]."""
        return self.omega**2

    def damping(self) -> np.ndarray:
        """diag(2 zeta omega) (nm,) [1/s]."""
        return 2 * self.zeta * self.omega

    # --- loads and static responses -----------------------------------------------------------
    def modal_force(self, f_full: np.ndarray) -> np.ndarray:
        """Phi^T f (nm,) of a full load vector (ndof,) [N, N m]."""
        return self.Phi.T @ np.asarray(f_full, float)

    def static_response(self, f_modal: np.ndarray) -> np.ndarray:
        """eta = f / omega^2 (the reduced static solution) (nm,)."""
        return np.asarray(f_modal, float) / self.omega**2

    @property
    def eta_gravity(self) -> np.ndarray:
        """Static modal response to gravity (nm,)."""
        return self.static_response(self.f_gravity)

    def full_displacement(self, eta: np.ndarray) -> np.ndarray:
        """u = Phi eta (ndof,) [m, rad]."""
        return self.Phi @ np.asarray(eta, float)

    # --- kinematics of points -------------------------------------------------------------------
    def _rows(self, nodes: Sequence[int], weights: Sequence[float]) -> np.ndarray:
        """Weighted translational rows sum_k w_k Phi[node_k, 0:3] -> (3, nm)."""
        P = self.Phi.reshape(self.model.n_nodes, NDOF_NODE, -1)
        return np.einsum("k,kij->ij", np.asarray(weights, float), P[np.asarray(nodes, int), :3])

    def point_jacobian(self, name_or_index: PointRef) -> tuple[np.ndarray, np.ndarray]:
        """Undeformed position X (3,) [m] and modal Jacobian J (3, nm): u_P = J eta."""
        nodes, w = self.model.point(name_or_index)
        return self.model.point_position(name_or_index), self._rows(nodes, w)

    def node_displacement(self, name_or_index: PointRef, eta: np.ndarray) -> np.ndarray:
        """Translation (3,) [m] of a node (index) or named point for the modal state eta."""
        return self.point_jacobian(name_or_index)[1] @ np.asarray(eta, float)

    @property
    def _track(self) -> Track:
        if self.model.track is None:
            raise ValueError("this model has no trolley track")
        return self.model.track

    @cached_property
    def _track_stations(self) -> tuple[np.ndarray, np.ndarray]:
        """Per track station k: its undeformed position X_k (n_st, 3) [m] and modal rows
        J_k (n_st, 3, nm) (the station's weighted nodes), computed once: the trolley
        point interpolates them linearly (``track_jacobian``)."""
        tr = self._track
        X = np.array(
            [
                np.asarray(w, float) @ self.model.nodes[np.asarray(n, int)]
                for n, w in zip(tr.nodes, tr.weights)
            ]
        )
        J = np.array([self._rows(n, w) for n, w in zip(tr.nodes, tr.weights)])
        return X, J

    def track_jacobian(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Trolley point on the track at coordinate x [m] (docs/model.md sec. 4).

        Returns X_P (3,) [m] the undeformed position, J (3, nm) with u_P = J eta, and
        dJ/dx (3, nm) [1/m] (piecewise constant: (Phi_b - Phi_a)/l_ab on segment a-b).
        The deformed position is r_P = X_P + J eta; its velocity for a moving trolley is
        r_P_dot = J eta_dot + (dX_P/dx + dJ/dx eta) x_dot. The point's weights are
        linear in x between stations a, b, so X_P and J interpolate the stations':
        J = (1 - xi) J_a + xi J_b (``_track_stations``).
        """
        return self.track_frame(x)[:3]

    def track_frame(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(X_P, J, dJ/dx, dX_P/dx) at x: ``track_jacobian`` and ``track_tangent`` from
        one station look-up (the trolley point asks for all four at each time step)."""
        X, J = self._track_stations
        a, xi, l_ab = self._track.locate(x)
        Xa, Xb, Ja, Jb = X[a], X[a + 1], J[a], J[a + 1]
        return (
            (1.0 - xi) * Xa + xi * Xb,
            (1.0 - xi) * Ja + xi * Jb,
            (Jb - Ja) / l_ab,
            (Xb - Xa) / l_ab,
        )

    def track_tangent(self, x: float) -> np.ndarray:
        """dX_P/dx (3,) of the undeformed track at x (unit x for a straight jib)."""
        X, _ = self._track_stations
        a, _, l_ab = self._track.locate(x)
        return (X[a + 1] - X[a]) / l_ab

    # --- stresses -------------------------------------------------------------------------------
    def stresses(self, eta: np.ndarray, self_weight: float = 1.0) -> StressResult:
        """Element forces and von Mises stresses for the modal state eta.

        self_weight: 1 when eta includes the response to gravity (the coupled model's
        state, measured from the unloaded geometry), 0 for a gravity-free load case.
        """
        return von_mises(self.model, self.full_displacement(eta), self_weight)

    def von_mises(self, u_full: np.ndarray, self_weight: float = 1.0) -> StressResult:
        """As ``stresses`` for a full displacement vector (ndof,)."""
        return von_mises(self.model, u_full, self_weight)


def static_correction_loads(
    model: StructureModel, directions: Sequence[str] = ("z",), stride: int = 1
) -> np.ndarray:
    """Unit loads (ndof, s) at the track stations (every ``stride``-th, ends kept), one per direction."""
    tr = model.track
    if tr is None:
        raise ValueError("static correction needs a model with a trolley track")
    idx = list(range(0, len(tr.x), max(1, int(stride))))
    if idx[-1] != len(tr.x) - 1:
        idx.append(len(tr.x) - 1)
    cols = []
    for d in directions:
        if d not in _DIRS:
            raise ValueError(f"correction direction must be one of {sorted(_DIRS)}, got {d!r}")
        for i in idx:
            f = np.zeros(model.ndof)
            for n, w in zip(tr.nodes[i], tr.weights[i]):
                f[NDOF_NODE * n + _DIRS[d]] += w
            cols.append(f)
    return np.array(cols).T


def _m_orthonormal_complement(
    U: np.ndarray, M: sp.spmatrix, Phi: np.ndarray, tol: float
) -> np.ndarray:
    """M-orthonormal basis of span(U) minus span(Phi), by Gram-Schmidt in the M inner product.

    Each vector is orthogonalised twice ("twice is enough", Parlett) against the modes
    and the vectors accepted so far; it is dropped when what is left of it is below
    ``tol`` of its own M-norm (then it lies in the span already, to that accuracy: a
    static load it represents is still reproduced to ~tol). Per-vector relative
    tolerances keep the smooth, nearly parallel responses of neighbouring track stations,
    which a Gram-matrix eigen-decomposition (condition squared) would lose.
    """
    MPhi = M @ Phi
    ndof, s = U.shape
    Q = np.zeros((ndof, s))
    MQ = np.zeros((ndof, s))
    k = 0
    for j in range(s):
        v = U[:, j].copy()
        n0 = np.sqrt(v @ (M @ v))
        if n0 == 0:
            continue
        for _ in range(2):
            v -= Phi @ (MPhi.T @ v)
            v -= Q[:, :k] @ (MQ[:, :k].T @ v)
        Mv = M @ v
        nv = np.sqrt(max(v @ Mv, 0.0))
        if nv > tol * n0:
            Q[:, k] = v / nv
            MQ[:, k] = Mv / nv
            k += 1
    return Q[:, :k]


def with_static_responses(
    model: StructureModel,
    Phi: np.ndarray,
    loads: np.ndarray,
    K: sp.spmatrix,
    M: sp.spmatrix,
    rank_tol: float = 1e-9,
) -> tuple[np.ndarray, np.ndarray]:
    """(Phi', omega') [-, rad/s]: the basis Phi (ndof, n) enriched with the static
    responses K^-1 F of ``loads`` F (ndof, s) [N] (their M-orthonormal part not yet in
    Phi), then re-diagonalised on it, so that the reduced model's static response to any
    combination of those loads equals the full model's."""
    free = model.free_dofs()
    lu = spla.splu(K[free][:, free].tocsc())
    U = np.zeros_like(loads)
    U[free] = lu.solve(np.ascontiguousarray(loads[free]))
    Psi = _m_orthonormal_complement(U, M, Phi, rank_tol)
    B = np.hstack([Phi, Psi])
    Kr = B.T @ (K @ B)
    Mr = B.T @ (M @ B)
    w2, Q = sla.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
    Phi_r = B @ Q
    # keep the sign convention of the true modes (largest component positive)
    big = np.argmax(np.abs(Phi_r), axis=0)
    Phi_r *= np.where(Phi_r[big, np.arange(Phi_r.shape[1])] < 0, -1.0, 1.0)
    return Phi_r, np.sqrt(np.maximum(w2, 0.0))


def reduce(
    model: StructureModel,
    n_modes: int = 100,
    *,
    static_correction: bool = True,
    damping_ratio: float = 0.01,
    directions: Sequence[str] = ("z",),
    gravity_correction: bool = True,
    stride: int = 1,
    g: float = G,
    rank_tol: float = 1e-9,
    K: sp.spmatrix | None = None,
    M: sp.spmatrix | None = None,
    eig: tuple[np.ndarray, np.ndarray] | None = None,
    geometric_load: np.ndarray | None = None,
    geometric_kind: str = "consistent",
) -> ReducedStructure:
    """Build the ReducedStructure (see the module docstring).

    n_modes            number of eigenmodes kept (paper: 100)
    static_correction  add the static responses to unit loads at the track stations
    directions         load directions of the correction vectors ('z' = vertical; 'x', 'y' allowed)
    gravity_correction also add the static response to gravity (so that the reduced
                       static deflection under self-weight is exact)
    stride             use every stride-th track station (1 = all)
    damping_ratio      modal damping ratio for every column
    K, M, eig          optional precomputed assemble(model) and modes(model, n_modes)
                       (omega, Phi), to share work between several reductions; with
                       ``geometric_load``, K is the first-order stiffness and eig, if
                       given, must be the modes of K + K_G
    geometric_load     second order (P-Delta): a load vector (ndof,) [N, N m] *without*
                       self-weight (e.g. the hung load at a reference trolley radius);
                       the axial forces N of gravity + this load, from the second-order
                       static solution (``second_order.second_order_static``), give K_G,
                       and the modes and static corrections are those of K + K_G. Pass a
                       zero vector for self-weight alone; None: first order.
    geometric_kind     'consistent' or 'pdelta' (``beam.local_geometric_stiffness``)
    """
    if not 0 <= damping_ratio < 1:
        raise ValueError(f"damping_ratio must be in [0, 1), got {damping_ratio}")
    if K is None or M is None:
        K, M = assemble(model)
    if geometric_load is not None:
        f_ref = gravity_load(model, g, M=M) + np.asarray(geometric_load, float)
        K = (
            K
            + second_order_static(model, f_ref, self_weight=1.0, K=K, kind=geometric_kind, g=g).K_G
        ).tocsr()
    if eig is None:
        omega, Phi = modes(model, n_modes, K, M)
    else:
        omega, Phi = eig
        if Phi.shape != (model.ndof, n_modes):
            raise ValueError(f"eig: Phi must be ({model.ndof}, {n_modes}), got {Phi.shape}")
        omega, Phi = np.array(omega, float), np.array(Phi, float)
    fg = gravity_load(model, g, M=M)
    if static_correction or gravity_correction:
        loads = []
        if static_correction:
            loads.append(static_correction_loads(model, directions, stride))
        if gravity_correction:
            loads.append(fg[:, None])
        Phi, omega = with_static_responses(model, Phi, np.hstack(loads), K, M, rank_tol)
    zeta = np.full(len(omega), float(damping_ratio))
    Phi.setflags(write=False)
    return ReducedStructure(model, Phi, omega, zeta, Phi.T @ fg, n_modes, g)
