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

import weakref
from dataclasses import dataclass

import numpy as np
from numba import njit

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


# The per-output stresses of a run (the recorder's and the plausibility limits'): moved
# here from io (rooms, issue 12); types' branch rewrites this part (StressRecovery).
class StressMap:
    """Peak von Mises stresses of the reduced structure, set up once per structure.

    ``structure.stress.von_mises`` computes, for a full displacement u, the local end
    forces f = k_local T u_e - f_sw and then the stresses at the recovery points.
    Everything but the last step is linear in eta and fixed for a run, so the map is
    precomputed: f = (k_local T) (Phi eta)[dofs] - f_sw with k_local T, the dof index
    and f_sw stored, and the section groups' point tables kept. The result is the
    same as ``ReducedStructure.stresses(eta)`` (to round-off).
    """

    def __init__(self, structure, self_weight: float = 1.0, g: float = G):
        model = structure.model
        self.Phi = np.ascontiguousarray(structure.Phi)
        _, _, T = element_geometry(model)
        kl, ml = local_matrices(model)
        self.kT = np.ascontiguousarray(np.matmul(kl, T))
        self.dofs = element_dofs(model)
        rz = np.zeros((model.n_elements, 12))
        rz[:, 2] = rz[:, 8] = 1.0
        self.f_sw = (
            self_weight * (-g) * np.einsum("eij,ej->ei", np.matmul(ml, T), rz)
            if self_weight
            else np.zeros((model.n_elements, 12))
        )
        # per-element section data, recovery points padded (by repeating the first
        # point) to a common count, so one vectorised expression covers all members
        secnames = np.array(model.element_section)
        e = model.n_elements
        kmax = max(len(sec.points) for sec in model.sections.values())
        self.y = np.zeros((e, kmax))
        self.z = np.zeros((e, kmax))
        cols = {k: np.zeros(e) for k in ("A", "Iy", "Iz", "Wt", "Avy", "Avz")}
        for name, sec in model.sections.items():
            idx = np.flatnonzero(secnames == name)
            if not len(idx):
                continue
            P = np.asarray(sec.points, float)
            P = np.concatenate([P, np.repeat(P[:1], kmax - len(P), axis=0)])
            self.y[idx], self.z[idx] = P[:, 0], P[:, 1]
            for k, v in (
                ("A", sec.A),
                ("Iy", sec.Iy),
                ("Iz", sec.Iz),
                ("Wt", sec.torsion_modulus),
                ("Avy", sec.Avy),
                ("Avz", sec.Avz),
            ):
                cols[k][idx] = v
        self.n_elements = e
        self._props = np.ascontiguousarray(
            np.column_stack([cols[k] for k in ("A", "Iy", "Iz", "Wt", "Avy", "Avz")])
        )
        self.dofs = np.ascontiguousarray(self.dofs, dtype=np.int64)
        self._yI = np.ascontiguousarray(self.y / cols["Iz"][:, None])
        self._zI = np.ascontiguousarray(self.z / cols["Iy"][:, None])

    def mode_seminorms(self) -> np.ndarray:
        """s_i (n,) [Pa per unit eta_i]: the peak von Mises stress over all members of
        mode i alone, without self-weight (the slopes of ``system.limits``' stress
        bound). ~30 ms for the T8063 model; computed once per map."""
        s = getattr(self, "_mode_seminorms", None)
        if s is None:
            s = np.max(self.von_mises_block(np.eye(self.Phi.shape[1]), self_weight=False), axis=1)
            s.flags.writeable = False
            self._mode_seminorms = s
        return s

    def end_forces(self, eta: np.ndarray) -> np.ndarray:
        """Local end forces (e, 12) [N, N m], as ``stress.element_end_forces``."""
        ue = (self.Phi @ np.asarray(eta, float))[self.dofs]
        return np.matmul(self.kT, ue[:, :, None])[:, :, 0] - self.f_sw

    def von_mises(self, eta: np.ndarray) -> np.ndarray:
        """Peak von Mises stress (e,) [Pa] of every member (``von_mises_block`` of one eta)."""
        return self.von_mises_block(np.asarray(eta, float)[None, :])[0]

    def von_mises_block(self, etas: np.ndarray, self_weight: bool = True) -> np.ndarray:
        """Peak von Mises stresses (k, e) [Pa] of every member for k modal states (k, n)
        (self_weight=False: without the members' own distributed weight, the stresses
        of the modal displacements alone: ``system.limits`` bounds with them).

        U = Phi [eta_1 ... eta_k] is one BLAS-3 product (Phi, 6.4 MB for the T8063
        model, is read once per block instead of once per state); the rest (gathering
        each member's dofs, its end forces and the stresses at its recovery points) is
        one compiled loop over the members (``_member_von_mises``), with the expressions
        of ``stress.von_mises`` (equal to round-off).
        """
        etas = np.asarray(etas, float)
        U = np.ascontiguousarray(self.Phi @ etas.T)  # (ndof, k): the states' columns
        out = np.empty((etas.shape[0], self.n_elements))
        f_sw = self.f_sw if self_weight else np.zeros_like(self.f_sw)
        _member_von_mises(U, self.dofs, self.kT, f_sw, self._props, self._yI, self._zI, out)
        return out


_STRESS_MAPS: list = []  # [(weakref to a structure, its StressMap)], the last few used


def stress_map(structure) -> StressMap:
    """The StressMap of ``structure``, built once and shared (the recorder and the
    plausibility limits of a run use the same one)."""
    for ref, sm in _STRESS_MAPS:
        if ref() is structure:
            return sm
    sm = StressMap(structure)
    try:
        ref = weakref.ref(structure)
    except TypeError:  # not weak-referenceable: not cached
        return sm
    _STRESS_MAPS[:] = [(r, m) for r, m in _STRESS_MAPS[-3:] if r() is not None] + [(ref, sm)]
    return sm


@njit(cache=True)
def _member_von_mises(U, dofs, kT, f_sw, props, yI, zI, out):
    """Peak von Mises stress out[c, el] of every member el for the displacement columns
    U[:, c] (c = 0 .. k-1).

    props (e, 6): A, Iy, Iz, torsion modulus, Avy, Avz; yI = y / Iz, zI = z / Iy (e, p)
    of the recovery points (y, z) (the bending stress M z / I as M (z / I): equal to
    round-off, and no division in the loop over the points).
    Member by member, for all columns at once (kT[el] and the member's rows of U are
    read once per block; the loops over the columns vectorise):
    end forces f = kT u_e - f_sw; end 1 carries -f[0:6], end 2 f[6:12] (section forces
    N, Vy, Vz, T, My, Mz); at a recovery point sigma = N/A + My z/Iy - Mz y/Iz,
    tau = |T|/W_t + hypot(Vy/Avy, Vz/Avz) and sigma_vm = sqrt(sigma^2 + 3 tau^2); a NaN
    stress at any point makes the member's peak NaN.
    """
    k = U.shape[1]
    e, npt = yI.shape
    f = np.empty((12, k))
    best = np.empty(k)  # peak of sigma^2 + 3 tau^2 (sqrt is monotonic: taken at the end)
    nan = np.empty(k, np.bool_)
    s_n = np.empty(k)
    t3 = np.empty(k)
    My = np.empty(k)
    Mz = np.empty(k)
    for el in range(e):
        f[:] = 0.0
        for i in range(12):
            for j in range(12):
                a = kT[el, i, j]
                row = dofs[el, j]
                for c in range(k):
                    f[i, c] += a * U[row, c]
            for c in range(k):
                f[i, c] -= f_sw[el, i]
        A, Wt, Avy, Avz = props[el, 0], props[el, 3], props[el, 4], props[el, 5]
        best[:] = -np.inf
        nan[:] = False
        for end in range(2):
            o = 6 * end
            sg = -1.0 if end == 0 else 1.0
            for c in range(k):
                tau = abs(sg * f[o + 3, c]) / Wt + np.hypot(
                    sg * f[o + 1, c] / Avy, sg * f[o + 2, c] / Avz
                )
                s_n[c] = sg * f[o, c] / A
                t3[c] = 3 * tau**2
                My[c] = sg * f[o + 4, c]
                Mz[c] = sg * f[o + 5, c]
            for p in range(npt):
                zp, yp = zI[el, p], yI[el, p]
                for c in range(k):
                    sig = s_n[c] + My[c] * zp - Mz[c] * yp
                    x = sig**2 + t3[c]
                    nan[c] |= x != x
                    best[c] = max(best[c], x)
        for c in range(k):
            out[c, el] = np.nan if nan[c] else np.sqrt(best[c])
