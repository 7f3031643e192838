"""Slewing: the upper structure turns about the mast's z axis by theta(t) (docs/crane.md §7).

The reduced structure is described in the slewing frame (its modes computed once at
theta = 0). A point with slewing-frame DoF vector w = a_X + u (u = Phi eta; a_X the
undeformed positions on the translational DoFs) has the inertial velocity
R_z(theta) (u' + Omega (S u + a)), with S the skew matrix of e_z on the translational
DoFs of every node and a = S X + e_rot the rigid rotation field per unit Omega (S X on
the translations, e_z on the nodal rotations: a rotation theta e_z of the frame turns
each node's triad by theta e_z). The kinetic energy is then, exactly for a structure
whose mass matrix is invariant under the rotation (every node turning with the frame),

    T = 1/2 (u' + Omega (S u + a))^T M (u' + Omega (S u + a))
      = 1/2 eta'^2 + Omega eta'^T (Gy eta + b) + 1/2 Omega^2 (eta^T Pm eta + 2 c^T eta + I_z)

with Gy = Phi^T M S Phi, b = Phi^T M a, Pm = Phi^T S^T M S Phi, c = Phi^T S^T M a and
I_z = a^T M a (the structure's moment of inertia about z [kg m^2]). Lagrange's equations
for eta add to the structure's forces

    (Gy - Gy^T) Omega eta'           gyroscopic (Coriolis), skew
    + (Omega' Gy - Omega^2 Pm) eta   Euler and centrifugal softening
    + Omega' b - Omega^2 c           the rigid-body (Euler, centrifugal) loads

and the torque the slewing drive puts on the structure is tau_s = dH_s/dt with
H_s = dT/dOmega = eta'^T (Gy eta + b) + Omega (eta^T Pm eta + 2 c^T eta + I_z).
"""

from __future__ import annotations

import contextlib
import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from ..structure.assembly import assemble
from ..structure.model import NDOF_NODE, StructureModel


def rotation_z(theta: float) -> np.ndarray:
    """R_z(theta) (3, 3): the rotation by theta [rad] about z, counter-clockwise from above."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# S e = e_z x e (3, 3)
E_Z_SKEW = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
E_Z_SKEW.flags.writeable = False


@dataclass(frozen=True, eq=False)
class SlewTerms:
    """The slewing-frame inertia terms of a reduced structure (module docstring; SI).

    Gy (n, n) Phi^T M S Phi [-]; G = Gy - Gy^T (skew); Pm (n, n) Phi^T S^T M S Phi [-];
    b, c (n,) Phi^T M a, Phi^T S^T M a [sqrt(kg) m]; I_z [kg m^2] = a^T M a.
    """

    Gy: np.ndarray
    G: np.ndarray
    Pm: np.ndarray
    b: np.ndarray
    c: np.ndarray
    I_z: float

    def matrices(self, wd: float, wdd: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(K_x, C_x, f_x): what slewing at the rate wd [rad/s] and acceleration wdd
        [rad/s^2] adds to the structure's stiffness, damping and forces:
        F_s += K_x eta + C_x eta' + f_x."""
        return (
            wdd * self.Gy - wd * wd * self.Pm,
            wd * self.G,
            wdd * self.b - wd * wd * self.c,
        )

    def angular_momentum(self, wd: float, eta: np.ndarray, etad: np.ndarray) -> float:
        """H_s = dT/dOmega [kg m^2/s] of the structure about z."""
        return float(
            etad @ (self.Gy @ eta + self.b)
            + wd * (eta @ (self.Pm @ eta) + 2.0 * self.c @ eta + self.I_z)
        )

    def angular_momentum_rate(
        self, wd: float, wdd: float, eta: np.ndarray, etad: np.ndarray, etadd: np.ndarray
    ) -> float:
        """dH_s/dt [N m]: the torque the slewing drive puts into the structure."""
        return float(
            etadd @ (self.Gy @ eta + self.b)
            + etad @ (self.Gy @ etad)
            + wdd * (eta @ (self.Pm @ eta) + 2.0 * self.c @ eta + self.I_z)
            + wd * 2.0 * etad @ (self.Pm @ eta + self.c)
        )

    def kinetic_extra(self, wd: float, eta: np.ndarray, etad: np.ndarray) -> float:
        """T - eta'^2 / 2 [J]: the kinetic energy that slewing adds."""
        return float(
            wd * etad @ (self.Gy @ eta + self.b)
            + 0.5 * wd * wd * (eta @ (self.Pm @ eta) + 2.0 * self.c @ eta + self.I_z)
        )


def dof_fields(
    model: StructureModel, mask: np.ndarray | None = None
) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """(M, S, a) of a StructureModel: its consistent mass matrix (sparse), the skew of
    e_z on the translational DoFs (sparse) and the rigid rotation field a (ndof,); with a
    node mask, M is restricted to the elements and point masses of those nodes (for the
    measurement of one part's share, docs/crane.md)."""
    _, M = assemble(model)
    nn = model.n_nodes
    blocks = np.zeros((nn, NDOF_NODE, NDOF_NODE))
    blocks[:, :3, :3] = E_Z_SKEW
    S = sp.block_diag(list(blocks), format="csr")
    field = np.zeros((nn, NDOF_NODE))
    X = np.asarray(model.nodes, float)
    field[:, :3] = X @ E_Z_SKEW.T
    field[:, 5] = 1.0
    a = field.ravel()
    if mask is not None:
        keep = np.repeat(np.asarray(mask, bool), NDOF_NODE).astype(float)
        D = sp.diags(keep)
        M = (D @ M @ D).tocsr()
    return M, S, a


def compute_slew_terms(
    Phi: np.ndarray, model: StructureModel, mask: np.ndarray | None = None
) -> SlewTerms:
    """The ``SlewTerms`` of the basis Phi (ndof, n) on a StructureModel."""
    M, S, a = dof_fields(model, mask)
    MPhi = M @ Phi
    SPhi = S @ Phi
    Gy = MPhi.T @ SPhi
    Ma = M @ a
    terms = SlewTerms(
        Gy=Gy,
        G=Gy - Gy.T,
        Pm=SPhi.T @ (M @ SPhi),
        b=Phi.T @ Ma,
        c=SPhi.T @ Ma,
        I_z=float(a @ Ma),
    )
    for x in (terms.Gy, terms.G, terms.Pm, terms.b, terms.c):
        x.flags.writeable = False
    return terms


_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def slew_terms(structure: Any) -> SlewTerms | None:
    """The structure's ``SlewTerms`` (None without modes), computed once per structure
    object (a remesh makes a new CraneModel on the same structure)."""
    if int(structure.n) == 0:
        return None
    try:
        return _CACHE[structure]
    except (KeyError, TypeError):
        pass
    terms = compute_slew_terms(np.asarray(structure.Phi, float), structure.model)
    with contextlib.suppress(TypeError):  # an object that takes no weak reference
        _CACHE[structure] = terms
    return terms
