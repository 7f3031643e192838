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

The formulas are written once, in the compiled member loop ``_member_von_mises``;
``StressRecovery`` holds what it needs of a model (k_local T, the element dofs, the
member-weight end loads, the section constants and recovery points per element),
``von_mises`` applies it to one full displacement and ``StressMap`` to modal states
u = Phi eta (the recorder's and the plausibility limits' per-output stresses).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from ..constants import G
from .assembly import element_dofs, element_geometry, local_matrices
from .model import StructureModel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class StressResult:
    """forces (e,2,6): [N, Vy, Vz, T, My, Mz] at ends 1, 2 [N, N m];
    sigma_vm (e,) the peak von Mises stress of each element [Pa];
    sigma_axial (e,) N/A at the more loaded end [Pa] (sign kept)."""

    forces: FloatArray
    sigma_vm: FloatArray
    sigma_axial: FloatArray

    def peak(self) -> tuple[float, int]:
        """The largest von Mises stress [Pa] and the index of its element."""
        i = int(np.argmax(self.sigma_vm))
        return float(self.sigma_vm[i]), i


@dataclass(frozen=True, eq=False)
class StressRecovery:
    """What the stress recovery needs of a model, per element (e elements, p points):

    kT     (e,12,12) k_local T: local end forces per global element displacement
    dofs   (e,12)    the element's global DOF indices (int64)
    f_sw   (e,12)    consistent end load of the member's own weight, m_local (T r_z) (-g)
                     [N, N m], for self_weight = 1 (f = kT u_e - self_weight f_sw)
    props  (e,6)     A, Iy, Iz, W_t, Avy, Avz of the element's section [SI]
    yI, zI (e,p)     y / Iz and z / Iy of the recovery points [1/m^3]; sections with
                     fewer points repeat their first one (so one loop covers all)
    """

    kT: FloatArray
    dofs: NDArray[np.int64]
    f_sw: FloatArray
    props: FloatArray
    yI: FloatArray
    zI: FloatArray

    @classmethod
    def of(cls, model: StructureModel, *, g: float = G) -> StressRecovery:
        """The tables of ``model`` (gravity g [m/s^2] for the member-weight load)."""
        _, _, T = element_geometry(model)
        kl, ml = local_matrices(model)
        e = model.n_elements
        rz = np.zeros((e, 12))
        rz[:, 2] = rz[:, 8] = 1.0
        f_sw = (-g) * np.einsum("eij,ej->ei", np.matmul(ml, T), rz)
        secnames = np.array(model.element_section)
        kmax = max(len(sec.points) for sec in model.sections.values())
        y = np.zeros((e, kmax))
        z = np.zeros((e, kmax))
        props = np.zeros((e, 6))
        for name, sec in model.sections.items():
            idx = np.flatnonzero(secnames == name)
            if not len(idx):
                continue
            P = np.asarray(sec.points, float)
            P = np.concatenate([P, np.repeat(P[:1], kmax - len(P), axis=0)])
            y[idx], z[idx] = P[:, 0], P[:, 1]
            props[idx] = [sec.A, sec.Iy, sec.Iz, sec.torsion_modulus, sec.Avy, sec.Avz]
        return cls(
            kT=np.ascontiguousarray(np.matmul(kl, T)),
            dofs=np.ascontiguousarray(element_dofs(model), dtype=np.int64),
            f_sw=f_sw,
            props=np.ascontiguousarray(props),
            yI=np.ascontiguousarray(y / props[:, 2:3]),
            zI=np.ascontiguousarray(z / props[:, 1:2]),
        )

    @property
    def n_elements(self) -> int:
        return int(self.kT.shape[0])

    def end_forces(self, u: FloatArray, self_weight: float = 0.0) -> FloatArray:
        """Local end forces (e,12) [N, N m] of the global displacement u (ndof,)."""
        f = np.matmul(self.kT, u[self.dofs][:, :, None])[:, :, 0]
        return f - self_weight * self.f_sw if self_weight else f

    @cached_property
    def kT_rows(self) -> tuple[NDArray[np.int64], NDArray[np.int64], FloatArray]:
        """kT's nonzero entries, row by row (CSR over the e * 12 rows, j ascending in
        each): (ptr (12 e + 1,), the global DOF of each entry's column, its value).

        Most members lie along the lattice's axes, so their kT = k_local T has 40 of
        its 144 entries nonzero (T a signed permutation): the member loop of
        ``peak_von_mises`` skips the zeros. Derived from kT itself, so a
        ``dataclasses.replace(rec, kT=...)`` (the second-order check) gets its own."""
        nz = self.kT != 0
        el, _, j = np.nonzero(nz)  # C order: member, row i, column j ascending
        ptr = np.zeros(nz.shape[0] * 12 + 1, np.int64)
        np.cumsum(nz.sum(axis=2).reshape(-1), out=ptr[1:])
        out = (ptr, np.ascontiguousarray(self.dofs[el, j]), np.ascontiguousarray(self.kT[nz]))
        for a in out:
            a.flags.writeable = False
        return out

    def peak_von_mises(self, U: FloatArray, self_weight: float = 0.0) -> FloatArray:
        """Peak von Mises stress (k, e) [Pa] of every member for the k displacement
        columns of U (ndof, k) (self_weight: see ``element_end_forces``)."""
        U = np.ascontiguousarray(U, dtype=float)
        out = np.empty((U.shape[1], self.n_elements))
        f_sw = np.ascontiguousarray(self_weight * self.f_sw)
        ptr, cols, vals = self.kT_rows
        _member_von_mises(U, ptr, cols, vals, f_sw, self.props, self.yI, self.zI, out)
        return out


def _displacement(model: StructureModel, u: ArrayLike) -> FloatArray:
    u = np.asarray(u, float)
    if u.shape != (model.ndof,):
        raise ValueError(f"u must have shape ({model.ndof},), got {u.shape}")
    return u


def element_end_forces(
    model: StructureModel, u: ArrayLike, self_weight: float = 0.0, *, g: float = G
) -> FloatArray:
    """Local end forces (e,12) [N, N m] from the global displacement u (ndof,).

    self_weight: the factor of the member weight included in u (1 if u is the response
    to gravity or gravity + other loads, 0 for any other load case).
    """
    return StressRecovery.of(model, g=g).end_forces(_displacement(model, u), self_weight)


def _section_forces(f: FloatArray) -> FloatArray:
    return np.stack([-f[:, :6], f[:, 6:]], axis=1)


def section_forces(
    model: StructureModel, u: ArrayLike, self_weight: float = 0.0, *, g: float = G
) -> FloatArray:
    """Internal forces (e,2,6) [N, Vy, Vz, T, My, Mz] at element ends 1 and 2."""
    return _section_forces(element_end_forces(model, u, self_weight, g=g))


def von_mises(
    model: StructureModel, u: ArrayLike, self_weight: float = 0.0, *, g: float = G
) -> StressResult:
    """Peak von Mises stress of every member (see the module docstring for the points)."""
    u = _displacement(model, u)
    rec = StressRecovery.of(model, g=g)
    F = _section_forces(rec.end_forces(u, self_weight))
    vm = rec.peak_von_mises(u[:, None], self_weight)[0]
    N = F[:, :, 0]
    end = np.argmax(np.abs(N), axis=1)
    sax = N[np.arange(len(N)), end] / rec.props[:, 0]
    return StressResult(F, vm, sax)


class ModalBasis(Protocol):
    """A reduced structure u = Phi eta (``modal.ReducedStructure`` is one)."""

    @property
    def model(self) -> StructureModel: ...

    @property
    def Phi(self) -> FloatArray: ...  # (ndof, n)


class StressMap:
    """Peak von Mises stresses of a reduced structure, set up once per structure.

    ``von_mises`` computes, for a full displacement u, the local end forces
    f = k_local T u_e - f_sw and then the stresses at the recovery points. Everything
    but the last step is linear in eta and fixed for a run, so the map is precomputed:
    f = (k_local T) (Phi eta)[dofs] - f_sw with the ``StressRecovery`` tables kept. The
    result is the same as ``ReducedStructure.stresses(eta)`` (to round-off).
    """

    def __init__(self, structure: ModalBasis, *, self_weight: float = 1.0, g: float = G) -> None:
        self.Phi = np.ascontiguousarray(structure.Phi)
        self.recovery = StressRecovery.of(structure.model, g=g)
        self.self_weight = float(self_weight)
        self.n_elements = self.recovery.n_elements
        self._mode_seminorms: FloatArray | None = None

    def mode_seminorms(self) -> FloatArray:
        """s_i (n,) [Pa per unit eta_i]: the peak von Mises stress over all members of
        mode i alone, without self-weight (the slopes of ``system.limits``' stress
        bound). ~30 ms for the T8063 model; computed once per map."""
        if self._mode_seminorms is None:
            s = np.max(self.von_mises_block(np.eye(self.Phi.shape[1]), self_weight=False), axis=1)
            s.flags.writeable = False
            self._mode_seminorms = s
        return self._mode_seminorms

    def end_forces(self, eta: ArrayLike) -> FloatArray:
        """Local end forces (e, 12) [N, N m], as ``element_end_forces``."""
        return self.recovery.end_forces(self.Phi @ np.asarray(eta, float), self.self_weight)

    def von_mises(self, eta: ArrayLike) -> FloatArray:
        """Peak von Mises stress (e,) [Pa] of every member for one modal state (n,): its
        Phi eta as one matrix-vector product (a block's padded product would cost 32 of
        them; the two agree to round-off)."""
        u = self.Phi @ np.asarray(eta, float)
        return self.recovery.peak_von_mises(u[:, None], self.self_weight)[0]

    def von_mises_block(self, etas: ArrayLike, *, self_weight: bool = True) -> FloatArray:
        """Peak von Mises stresses (k, e) [Pa] of every member for k modal states (k, n)
        (self_weight=False: without the members' own distributed weight, the stresses
        of the modal displacements alone: ``system.limits`` bounds with them).

        U = Phi [eta_1 ... eta_k] is one BLAS-3 product (Phi, 6.4 MB for the T8063
        model, is read once per block instead of once per state); the rest (gathering
        each member's dofs, its end forces and the stresses at its recovery points) is
        one compiled loop over the members (``_member_von_mises``).
        """
        etas = np.asarray(etas, float)
        k = etas.shape[0]
        # the product's width padded with zero states to a multiple of GEMM_COLUMNS:
        # OpenBLAS computes the columns of a partial last micro-tile with other kernels,
        # which round differently, so a state's stresses would depend on how many states
        # share its block (the recorder's blocks end at flush_every rows, or earlier at
        # its wall-clock flush: the results of a run would depend on the machine's
        # speed). Every column of a padded product is a full tile's, the same bits in any
        # block (tests/structure/test_stress.py); the member loop is column by column.
        width = -(-k // GEMM_COLUMNS) * GEMM_COLUMNS
        if width != k:
            etas = np.concatenate([etas, np.zeros((width - k, etas.shape[1]))])
        U = self.Phi @ etas.T  # (ndof, width): the states' columns
        if width != k:
            U = np.ascontiguousarray(U[:, :k])
        return self.recovery.peak_von_mises(U, self.self_weight if self_weight else 0.0)


# von_mises_block's product width is a multiple of this (its comment): larger than any
# OpenBLAS kernel's column unroll (4 or 8 for double on x86-64)
GEMM_COLUMNS = 32

# [(weakref to a structure, its StressMap)], the last few used
_STRESS_MAPS: list[tuple[weakref.ref[ModalBasis], StressMap]] = []


def stress_map(structure: ModalBasis) -> StressMap:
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
def _member_von_mises(U, ptr, cols, vals, f_sw, props, yI, zI, out):
    """Peak von Mises stress out[c, el] of every member el for the displacement columns
    U[:, c] (c = 0 .. k-1).

    ptr, cols, vals: the nonzero entries of the members' kT (``StressRecovery.kT_rows``):
    row i of member el is entries ptr[12 el + i] .. ptr[12 el + i + 1] - 1, with the
    global DOF cols[p] and the value vals[p]. The sum over them, in the order of the
    columns, is the dense row's sum without its exact-zero terms: the same number
    (x + 0 u = x for a finite displacement u).

    props (e, 6): A, Iy, Iz, torsion modulus, Avy, Avz; yI = y / Iz, zI = z / Iy (e, p)
    of the recovery points (y, z) (the bending stress M z / I as M (z / I): equal to
    round-off, and no division in the loop over the points).
    Member by member, for all columns at once (kT[el] and the member's rows of U are
    read once per block; the loops over the columns vectorise):
    end forces f = kT u_e - f_sw; end 1 carries -f[0:6], end 2 f[6:12] (section forces
    N, Vy, Vz, T, My, Mz); at a recovery point sigma = N/A + My z/Iy - Mz y/Iz,
    tau = |T|/W_t + sqrt((Vy/Avy)^2 + (Vz/Avz)^2) and sigma_vm = sqrt(sigma^2 + 3 tau^2);
    a NaN stress at any point makes the member's peak NaN. (The shear's sqrt of a sum of
    squares instead of ``np.hypot``: hypot is a library call per column that the loop
    cannot vectorise, and it took half of the member loop's time; the two differ by an ulp,
    and the squares overflow only beyond 1e154 Pa.)

    tau is one number per end, so the end's peak of sigma^2 + 3 tau^2 over the points is
    (max |sigma|)^2 + 3 tau^2: the same number (rounding is monotonic, so the largest
    |sigma| gives the largest sum). The peaks are taken with ``np.maximum``, which
    propagates a NaN (the NaN rule above, with no flag to keep) and, unlike ``max``,
    vectorises: the member loop 0.053 -> 0.037 ms per output row (T8063, 256 rows).
    """
    k = U.shape[1]
    e, npt = yI.shape
    f = np.empty((12, k))
    best = np.empty(k)  # peak of sigma^2 + 3 tau^2 (sqrt is monotonic: taken at the end)
    top = np.empty(k)  # an end's peak of |sigma| over the points
    s_n = np.empty(k)
    t3 = np.empty(k)
    My = np.empty(k)
    Mz = np.empty(k)
    for el in range(e):
        f[:] = 0.0
        for i in range(12):
            r = 12 * el + i
            for p in range(ptr[r], ptr[r + 1]):
                a = vals[p]
                row = cols[p]
                for c in range(k):
                    f[i, c] += a * U[row, c]
            for c in range(k):
                f[i, c] -= f_sw[el, i]
        A, Wt, Avy, Avz = props[el, 0], props[el, 3], props[el, 4], props[el, 5]
        best[:] = -np.inf
        for end in range(2):
            o = 6 * end
            sg = -1.0 if end == 0 else 1.0
            for c in range(k):
                vy = f[o + 1, c] / Avy
                vz = f[o + 2, c] / Avz
                tau = abs(f[o + 3, c]) / Wt + np.sqrt(vy * vy + vz * vz)
                s_n[c] = sg * f[o, c] / A
                t3[c] = 3 * tau**2
                My[c] = sg * f[o + 4, c]
                Mz[c] = sg * f[o + 5, c]
                top[c] = 0.0
            for p in range(npt):
                zp, yp = zI[el, p], yI[el, p]
                for c in range(k):
                    top[c] = np.maximum(top[c], abs(s_n[c] + My[c] * zp - Mz[c] * yp))
            for c in range(k):
                best[c] = np.maximum(best[c], top[c] ** 2 + t3[c])
        for c in range(k):
            out[c, el] = np.sqrt(best[c])
