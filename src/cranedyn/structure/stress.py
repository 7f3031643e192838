"""Element end forces and von Mises stresses from a displacement field (SI: N, N m, Pa).

Section forces at each element end, in local axes, with the usual internal-force sign
(tension N > 0; the forces the part on the +x side exerts on the part on the -x side):
at end 1 they are minus the element's end forces, at end 2 the end forces themselves.
The element end forces are f = k_local T u_e - f0, where f0 is the consistent nodal load
of the member's own weight (only when ``self_weight`` > 0, i.e. when u includes gravity;
without it the end moments of a member under its own weight would be off by w L^2/12).

Stress recovery, at every point (y, z) of the section's recovery points (sections.py):

    sigma = N/A + My z / Iy - Mz y / Iz                 (exact for linear bending in principal axes)
    tau   = |T| / W_t + sqrt((Vy/Avy)^2 + (Vz/Avz)^2)     (peak torsion + mean transverse shear)
    sigma_vM = sqrt(sigma^2 + 3 tau^2)

Points: tubes and solid bars 8 points round the outer circle (W_t = 2J/D or pi D^3/16),
boxes the 4 corners and 4 mid-sides (W_t = 2 Am t_min, Bredt), angles the 6 outline
corners (heel, toes, re-entrant corner; W_t = J/t). Adding the peak shear stresses to
the peak normal stress at the same point is conservative (in a tube or box the
transverse shear peaks at the neutral axis, where the bending stress is zero); in
lattice members the axial term dominates, so the bound is tight where it matters.
The stress is evaluated at the two element ends, where end-load moments peak; a
member's own weight adds at most w L^2/24 at mid-span, negligible for 1-3 m lattice
members.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import G
from .assembly import element_dofs, element_geometry, local_matrices
from .model import StructureModel


@dataclass(frozen=True)
class StressResult:
    """forces (e,2,6): [N, Vy, Vz, T, My, Mz] at ends 1, 2 [N, N m];
    sigma_vm (e,) the peak von Mises stress of each element [Pa];
    sigma_axial (e,) N/A at the more loaded end [Pa] (sign kept)."""

    forces: np.ndarray
    sigma_vm: np.ndarray
    sigma_axial: np.ndarray

    def peak(self) -> tuple[float, int]:
        i = int(np.argmax(self.sigma_vm))
        return float(self.sigma_vm[i]), i


def element_end_forces(
    model: StructureModel, u: np.ndarray, self_weight: float = 0.0, g: float = G
) -> np.ndarray:
    """Local end forces (e,12) [N, N m] from the global displacement u (ndof,).

    self_weight: the factor of the member weight included in u (1 if u is the response
    to gravity or gravity + other loads, 0 for any other load case).
    """
    u = np.asarray(u, float)
    if u.shape != (model.ndof,):
        raise ValueError(f"u must have shape ({model.ndof},), got {u.shape}")
    _, _R, T = element_geometry(model)
    kl, ml = local_matrices(model)
    ue = u[element_dofs(model)]
    f = np.einsum("eij,ejk,ek->ei", kl, T, ue)
    if self_weight:
        # consistent load of the member weight: m_local (T r_z) (-g), cf. assembly.gravity_load
        rz = np.zeros((model.n_elements, 12))
        rz[:, 2] = rz[:, 8] = 1.0
        f -= self_weight * (-g) * np.einsum("eij,ejk,ek->ei", ml, T, rz)
    return f


def section_forces(model: StructureModel, u: np.ndarray, self_weight: float = 0.0) -> np.ndarray:
    """Internal forces (e,2,6) [N, Vy, Vz, T, My, Mz] at element ends 1 and 2."""
    f = element_end_forces(model, u, self_weight)
    return np.stack([-f[:, :6], f[:, 6:]], axis=1)


def von_mises(model: StructureModel, u: np.ndarray, self_weight: float = 0.0) -> StressResult:
    """Peak von Mises stress of every member (see the module docstring for the points)."""
    F = section_forces(model, u, self_weight)
    e = model.n_elements
    vm = np.zeros(e)
    sax = np.zeros(e)
    secnames = np.array(model.element_section)
    for name, s in model.sections.items():
        idx = np.flatnonzero(secnames == name)
        if not len(idx):
            continue
        P = np.asarray(s.points, float)  # (k,2)
        N, Vy, Vz, Tq, My, Mz = (F[idx, :, c] for c in range(6))  # (m,2)
        sig = N[..., None] / s.A + My[..., None] * P[:, 1] / s.Iy - Mz[..., None] * P[:, 0] / s.Iz
        tau = np.abs(Tq) / s.torsion_modulus + np.hypot(Vy / s.Avy, Vz / s.Avz)
        v = np.sqrt(sig**2 + 3 * tau[..., None] ** 2)  # (m,2,k)
        vm[idx] = v.max(axis=(1, 2))
        end = np.argmax(np.abs(N), axis=1)
        sax[idx] = N[np.arange(len(idx)), end] / s.A
    return StressResult(F, vm, sax)
