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
from functools import cached_property
from typing import Any, NamedTuple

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


def trolley_frame_acceleration(
    wd: float, wdd: float, rP: np.ndarray, vrel: np.ndarray
) -> np.ndarray:
    """The slewing frame's share of the trolley point's inertial acceleration [m/s^2]:
    with r_P = R_z(theta) w, r_P'' = R w'' + S (2 W v_rel + W' r_P + W^2 S r_P)
    (docs/crane.md §7.1, §7.7), W = wd [rad/s], W' = wdd [rad/s^2], r_P [m] and
    v_rel = R w' [m/s] in the inertial frame: Coriolis, Euler, centrifugal."""
    return E_Z_SKEW @ (2.0 * wd * vrel + wdd * rP + wd * wd * (E_Z_SKEW @ rP))


def trolley_frame_tangents(
    wd: float, wdd: float, J: np.ndarray, dJ: np.ndarray, xd: float
) -> tuple[np.ndarray, np.ndarray]:
    """(A_eta, A_etad) (3, n): the derivatives of ``trolley_frame_acceleration`` with
    respect to eta and eta' for r_P = X_P + J eta, v_rel = J eta' + (X_P' + J' eta) x_T'
    (J, dJ = J' turned to the inertial frame, xd = x_T' [m/s]); they do not depend on
    eta: A_eta = S (2 W x_T' J' + W' J + W^2 S J), A_etad = 2 W S J."""
    SJ = E_Z_SKEW @ J
    A_eta = (2.0 * wd * xd) * (E_Z_SKEW @ dJ) + wdd * SJ + (wd * wd) * (E_Z_SKEW @ SJ)
    return A_eta, 2.0 * wd * SJ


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

    @cached_property
    def gy_max(self) -> float:
        """max |G_y| [-]."""
        return float(np.max(np.abs(self.Gy))) if self.Gy.size else 0.0

    @cached_property
    def pm_max(self) -> float:
        """max |P| [-]."""
        return float(np.max(np.abs(self.Pm))) if self.Pm.size else 0.0

    def matrices(
        self, wd: float, wdd: float, loads_only: bool = False
    ) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray]:
        """(K_x, C_x, f_x): what slewing at the rate wd [rad/s] and acceleration wdd
        [rad/s^2] adds to the structure's stiffness, damping and forces:
        F_s += K_x eta + C_x eta' + f_x (``loads_only``: f_x alone, K_x = C_x = None)."""
        fx = wdd * self.b - wd * wd * self.c
        if loads_only:
            return None, None, fx
        return wdd * self.Gy - wd * wd * self.Pm, wd * self.G, fx

    def angular_momentum(self, wd: float, eta: np.ndarray, etad: np.ndarray) -> float:
        """H_s = dT/dOmega [kg m^2/s] of the structure about z."""
        return float(
            etad @ (self.Gy @ eta + self.b)
            + wd * (eta @ (self.Pm @ eta) + 2.0 * self.c @ eta + self.I_z)
        )

    def state_products(self, eta: np.ndarray, etad: np.ndarray) -> SlewProducts:
        """The products of the state (eta, eta') with the dense terms that the kinetic
        energy and the angular-momentum rate share (``SlewProducts``): three n x n
        matrix-vector products, formed once per state (the energy check and the
        recorder ask for the same state)."""
        Pm_eta = self.Pm @ eta
        return SlewProducts(
            Gy_eta_b=self.Gy @ eta + self.b,
            Gy_etad=self.Gy @ etad,
            Pm_eta=Pm_eta,
            inertia=float(eta @ Pm_eta + 2.0 * self.c @ eta + self.I_z),
        )

    def angular_momentum_rate(
        self,
        wd: float,
        wdd: float,
        eta: np.ndarray,
        etad: np.ndarray,
        etadd: np.ndarray,
        products: SlewProducts | None = None,
    ) -> float:
        """dH_s/dt [N m]: the torque the slewing drive puts into the structure;
        ``products``: ``state_products(eta, etad)`` when already formed.

        dH_s/dt = eta''^T (Gy eta + b) + eta'^T Gy eta'
                  + Omega' (eta^T Pm eta + 2 c^T eta + I_z) + 2 Omega eta'^T (Pm eta + c)."""
        p = self.state_products(eta, etad) if products is None else products
        return float(
            etadd @ p.Gy_eta_b
            + etad @ p.Gy_etad
            + wdd * p.inertia
            + wd * 2.0 * etad @ (p.Pm_eta + self.c)
        )

    def kinetic_extra(
        self, wd: float, eta: np.ndarray, etad: np.ndarray, products: SlewProducts | None = None
    ) -> float:
        """T - eta'^2 / 2 [J]: the kinetic energy that slewing adds,
        Omega eta'^T (Gy eta + b) + Omega^2 (eta^T Pm eta + 2 c^T eta + I_z) / 2;
        ``products``: ``state_products(eta, etad)`` when already formed."""
        p = self.state_products(eta, etad) if products is None else products
        return float(wd * etad @ p.Gy_eta_b + 0.5 * wd * wd * p.inertia)


class SlewProducts(NamedTuple):
    """What ``SlewTerms.kinetic_extra`` and ``angular_momentum_rate`` need of a state
    (eta, eta'): Gy eta + b, Gy eta', Pm eta [sqrt(kg) m, sqrt(kg) m/s] (n,) and
    eta^T Pm eta + 2 c^T eta + I_z [kg m^2] (the moment of inertia about z of the
    deformed structure)."""

    Gy_eta_b: np.ndarray
    Gy_etad: np.ndarray
    Pm_eta: np.ndarray
    inertia: float


def dof_fields(
    model: StructureModel, mask: np.ndarray | None = None, rotations: bool = False
) -> tuple[sp.csr_matrix, sp.csr_matrix, np.ndarray]:
    """(M, S, a) of a StructureModel: its consistent mass matrix (sparse), the skew of
    e_z on the translational DoFs (sparse) and the rigid rotation field a (ndof,); with a
    node mask, M is restricted to the elements and point masses of those nodes (for the
    measurement of one part's share, docs/crane.md); ``rotations``: S also on the
    nodal rotations (the second-order Omega x psi terms the formulation neglects)."""
    _, M = assemble(model)
    nn = model.n_nodes
    blocks = np.zeros((nn, NDOF_NODE, NDOF_NODE))
    blocks[:, :3, :3] = E_Z_SKEW
    if rotations:
        blocks[:, 3:, 3:] = E_Z_SKEW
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
    Phi: np.ndarray,
    model: StructureModel,
    mask: np.ndarray | None = None,
    rotations: bool = False,
) -> SlewTerms:
    """The ``SlewTerms`` of the basis Phi (ndof, n) on a StructureModel (``dof_fields``)."""
    M, S, a = dof_fields(model, mask, rotations)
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


def mast_nodes(model: StructureModel) -> np.ndarray:
    """Mask (n_nodes,) of the nodes that belong to the mast's elements only (element
    group "mast"): the part that, in the slewing frame, is wrongly turned with the jib."""
    grp = np.asarray(model.element_group)
    el = np.asarray(model.elements, int)
    in_mast = np.zeros(model.n_nodes, bool)
    in_other = np.zeros(model.n_nodes, bool)
    in_mast[el[grp == "mast"].ravel()] = True
    in_other[el[grp != "mast"].ravel()] = True
    return in_mast & ~in_other


def neglected_terms(structure: Any, wd: float, wdd: float) -> dict[str, float]:
    """The sizes of what the slewing-frame formulation neglects or gets wrong, at the
    slew rate wd [rad/s] and acceleration wdd [rad/s^2] (docs/crane.md §7.4):

    * ``mast_Iz_share``: the mast's share of I_z [-] (the mast stands still, the frame
      spins it: its inertia enters the slew torque wrongly);
    * ``mast_load_share``: |f_x(mast)| / |f_x(all)| [-], the mast's share of the
      rigid-body (Euler + centrifugal) modal loads;
    * ``freq_shift``: the largest relative change of the six lowest structural
      frequencies that the kept inertia terms (wd G, -wd^2 Pm) cause, from the
      quadratic eigenproblem (-w^2 + i w wd G + diag(omega^2) - wd^2 Pm) eta = 0 [-];
    * ``mast_freq_shift``: the same change caused by the mast's share of those terms
      alone (what the wrongly turned mast adds) [-];
    * ``rotary_freq_shift``: the change of those frequencies when the Omega x psi terms
      of the nodal rotations psi are added (neglected) [-];
    * ``mast_anisotropy``: (max - min) / mean of the mast top's horizontal static
      compliance over load directions 0, 22.5, 45, 67.5, 90 degrees [-] (full FE
      model): the lattice's departure from isotropy that the rotating frame ignores.
    """
    from ..structure.assembly import point_load
    from ..structure.solve import static_solve

    model = structure.model
    Phi = np.asarray(structure.Phi, float)
    full = slew_terms(structure)
    assert full is not None
    mast = compute_slew_terms(Phi, model, mast_nodes(model))
    fx_all = full.matrices(wd, wdd)[2]
    fx_mast = mast.matrices(wd, wdd)[2]
    om = np.asarray(structure.omega, float)
    zeta = np.asarray(structure.zeta, float)
    comp = []
    for ang in np.radians([0.0, 22.5, 45.0, 67.5, 90.0]):
        e = np.array([np.cos(ang), np.sin(ang), 0.0])
        f = point_load(model, "mast_top", 1e4 * e)
        u = static_solve(model, f).u
        nodes, w = model.point("mast_top")
        disp = sum(wk * u[NDOF_NODE * n : NDOF_NODE * n + 3] for n, wk in zip(nodes, w))
        comp.append(float(disp @ e) / 1e4)
    comp_a = np.array(comp)

    def lowest(G: np.ndarray | None, Pm: np.ndarray | None) -> np.ndarray:
        n = om.size
        K = np.diag(om**2) - (0.0 if Pm is None else wd * wd * Pm)
        C = np.zeros((n, n)) if G is None else wd * G
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-K, -C]])
        w = np.abs(np.linalg.eigvals(A).imag)
        return np.unique(np.round(w, 12))[:6]

    w0 = lowest(None, None)
    w_all = lowest(full.G, full.Pm)
    w_mast = lowest(mast.G, mast.Pm)
    rot = compute_slew_terms(Phi, model, rotations=True)
    w_rot = lowest(rot.G, rot.Pm)
    del zeta
    return {
        "mast_Iz_share": mast.I_z / full.I_z,
        "mast_load_share": float(np.linalg.norm(fx_mast) / np.linalg.norm(fx_all)),
        "freq_shift": float(np.max(np.abs(w_all / w0 - 1))),
        "mast_freq_shift": float(np.max(np.abs(w_mast / w0 - 1))),
        "rotary_freq_shift": float(np.max(np.abs(w_rot / w_all - 1))),
        "mast_anisotropy": float((comp_a.max() - comp_a.min()) / comp_a.mean()),
        "I_z": full.I_z,
    }
