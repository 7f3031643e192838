"""Standalone cable problems: a chain of ALE-ANCF elements with supports, loads and masses.

``Cable`` is the mutable builder a user scripts; ``build()`` freezes it into a
``CableModel`` (the MuJoCo-style immutable model description), which is a
``MechanicalSystem`` the integrators step: positions and velocities live in the
integrator's ``State``, never in the model.

Global coordinates: 6 per node, [r (3) m, r' (3) -]; node i's material coordinate
s_i(t) [m] (unstretched arc length) is constant or a prescribed function of time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from numba import njit
from numpy.typing import ArrayLike

from ..constants import GRAVITY_VECTOR
from ..integrate.dynamics import State, StepStats, consistent_state, simulate
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from ..integrate.static import solve_static
from ..integrate.system import Forces, Prescribed
from .assembly import ChainPattern, _gather, gather, scatter
from .drag import DragShapes, RopeAero, hook_drag, rope_drag
from .element import (
    ChainForceData,
    LengthTables,
    Quadrature,
    _energy_rule,
    axial_forces,
    axial_strain,
    damping_forces,
    kernel_tuple,
)
from .section import CableSection

_NO_LOAD = np.zeros(0)
_NO_LOAD.flags.writeable = False  # as the external forces (one array type for the kernels)

# A motion law: t [s] -> (value, rate, second rate), each array-like of the right shape.
Motion = Callable[[float], tuple]

GRAVITY = GRAVITY_VECTOR


def constant_motion(value: ArrayLike) -> Motion:
    """A motion law holding ``value`` fixed."""
    x = np.array(value, dtype=float)
    z = np.zeros_like(x)
    return lambda t: (x, z, z)


_NO_TABLE = np.zeros((0, 4, 4))


@njit(cache=True)
def _energy_sums(q, v, mass4, load, g, act, sd, G1, G2, P11, P12, P22, pm):
    """The sums of ``CableModel.energies`` (6 coordinates per node; element e's nodal
    vectors are q[6e + 3k + i], k = 0..3):

        T = (sum_e ve^T M4 ve + sum_(e in act) [2 ve^T G qe + qe^T P qe],  sum_n m_n |v_n|^2)
        V = (sum_e sum_k f_k g . q_ek,  sum_n m_n g . r_n)

    with G = G1 s1' + G2 s2', P = P11 s1'^2 + (P12 + P12^T) s1' s2' + P22 s2'^2 (per unit
    rhoA; T, V before the factors rhoA/2 and -rhoA)."""
    ne = mass4.shape[0]
    Te = 0.0
    Ve = 0.0
    for e in range(ne):
        o = 6 * e
        for k in range(4):
            gk = 0.0
            for i in range(3):
                gk += g[i] * q[o + 3 * k + i]
            Ve += load[e, k] * gk
            for j in range(4):
                vv = 0.0
                for i in range(3):
                    vv += v[o + 3 * k + i] * v[o + 3 * j + i]
                Te += mass4[e, k, j] * vv
    for e in act:
        o = 6 * e
        s1d, s2d = sd[e], sd[e + 1]
        for k in range(4):
            for j in range(4):
                Gkj = G1[e, k, j] * s1d + G2[e, k, j] * s2d
                Pkj = (
                    P11[e, k, j] * s1d * s1d
                    + (P12[e, k, j] + P12[e, j, k]) * s1d * s2d
                    + P22[e, k, j] * s2d * s2d
                )
                vq = 0.0
                qq = 0.0
                for i in range(3):
                    vq += v[o + 3 * k + i] * q[o + 3 * j + i]
                    qq += q[o + 3 * k + i] * q[o + 3 * j + i]
                Te += 2.0 * Gkj * vq + Pkj * qq
    Tp = 0.0
    Vp = 0.0
    for n in range(pm.shape[0]):
        vv = 0.0
        gq = 0.0
        for i in range(3):
            vv += v[6 * n + i] * v[6 * n + i]
            gq += g[i] * q[6 * n + i]
        Tp += pm[n] * vv
        Vp += pm[n] * gq
    return (Te, Tp), (Ve, Vp)


@njit(cache=True)
def _pairwise_block(a, lo, n):
    """numpy's ``pairwise_sum`` of a[lo:lo + n] for n <= 128: a plain sum below 8
    numbers, else 8 accumulators, combined as ((r0 + r1) + (r2 + r3)) + ((r4 + r5) +
    (r6 + r7)), then the rest."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    while i < n - n % 8:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def _pairwise_sum(a, lo, n):
    """a[lo:lo + n].sum() as numpy adds it (``pairwise_sum`` of numpy's loops: blocks
    of at most 128 numbers, ``_pairwise_block``; above, the sum of the two halves, the
    first a multiple of 8 long), so that a compiled pass hands out the bits of
    ``float(U.sum())`` (tests/cable/test_energy_fast.py checks it against numpy). The
    halving runs on an explicit stack: numba's on-disk cache of a recursive function
    crashed the process when loaded (numba 0.68)."""
    if n <= 128:
        return _pairwise_block(a, lo, n)
    f_lo = np.empty(64, np.int64)  # a frame per halving: 64 cover any int64 n
    f_n = np.empty(64, np.int64)
    f_stage = np.empty(64, np.int64)  # 0: not split yet, 1: left half running, 2: right
    f_left = np.empty(64)
    d = 0
    f_lo[0], f_n[0], f_stage[0] = lo, n, 0
    ret = 0.0
    while True:
        stage = f_stage[d]
        if stage == 0 and f_n[d] <= 128:
            ret = _pairwise_block(a, f_lo[d], f_n[d])
            d -= 1
            if d < 0:
                return ret
            continue
        n2 = f_n[d] // 2
        n2 -= n2 % 8
        if stage == 0:
            f_stage[d] = 1
            f_lo[d + 1], f_n[d + 1], f_stage[d + 1] = f_lo[d], n2, 0
            d += 1
        elif stage == 1:
            f_left[d] = ret
            f_stage[d] = 2
            f_lo[d + 1], f_n[d + 1], f_stage[d + 1] = f_lo[d] + n2, f_n[d] - n2, 0
            d += 1
        else:
            ret = f_left[d] + ret
            d -= 1
            if d < 0:
                return ret


def array_sum(a: np.ndarray) -> float:
    """``_pairwise_sum`` of a whole 1-d float array [its unit] (what the tests compare
    with numpy's ``a.sum()``)."""
    a = np.ascontiguousarray(a, dtype=float)
    return float(0.0 + _pairwise_sum(a, 0, a.size))


@njit(cache=True)
def _rope_energies(q, v, c):
    """(kinetic, gravity, strain) [J] of ``CableWorkspace.energies`` in one compiled pass:
    ``_energy_sums`` and the strain energy of the two rules (``_energy_rule``, the
    generated energy density of the forces) with their sum as numpy's ``U.sum()``. The
    same operations in the same order as the numpy path they replace (the same bits).
    c = (mass4, load, g, act, sd, G1, G2, P11, P12, P22, pm, rhoA, rules, law), what
    depends on the material state alone (``CableWorkspace._energy_args``), with rules =
    (Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b) and law = (EA, EI, m, slack): plain tuples,
    which numba types in C."""
    mass4, load, g, act, sd, G1, G2, P11, P12, P22, pm, rhoA, rules, law = c
    T, Vg = _energy_sums(q, v, mass4, load, g, act, sd, G1, G2, P11, P12, P22, pm)
    ne = mass4.shape[0]
    qe = np.empty((ne, 4, 3))
    _gather(q, qe)
    U = np.zeros(ne)
    Na_a, Nb_a, wl_a, Na_b, Nb_b, wl_b = rules
    EA, EI, m, slack = law
    _energy_rule(qe, Na_a, Nb_a, wl_a, EA, 0.0, m, slack, U)
    _energy_rule(qe, Na_b, Nb_b, wl_b, 0.0, EI, m, slack, U)
    strain = 0.0 + _pairwise_sum(U, 0, ne)
    return 0.5 * rhoA * T[0] + 0.5 * T[1], -rhoA * Vg[0] - Vg[1], strain


class ForcesAt:
    """``CableWorkspace.element_forces`` at a fixed t: call it as (q, v, tangent) ->
    (F, K, C).

    The length tables, material rates, moving elements and loads of t are looked up
    once, into ``data`` (``ChainForceData``; None with Kelvin-Voigt damping or drag, which
    take the general path). If the workspace's tables have moved on to another t meanwhile
    (``valid`` false), a call goes through ``CableWorkspace.element_forces``.
    """

    __slots__ = ("_tables", "_version", "args", "data", "load_factor", "t", "workspace")

    def __init__(self, workspace: CableWorkspace, t: float, load_factor: float = 1.0):
        self.workspace, self.t, self.load_factor = workspace, t, load_factor
        model = workspace.model
        self._tables = tab = workspace.length_tables(t)
        self._version = tab.version
        self.data: ChainForceData | None = None
        self.args: tuple | None = None  # data as the kernels take it (``kernel_tuple``)
        if model.section.damping == 0 and model.aero is None:
            self.data, self.args = workspace._chain_memo(t, load_factor)

    @property
    def valid(self) -> bool:
        """True while ``data`` holds the tables of t."""
        return self.data is not None and self._tables.version == self._version

    def __call__(
        self, q: np.ndarray, v: np.ndarray, tangent: bool = True
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        if (
            self.data is not None
            and self.valid
            and _compiled_path_vectors(q, v, self.workspace.model.ndof)
        ):
            return LengthTables.chain_forces(q, v, self.data, tangent)
        return self.workspace.element_forces(self.t, q, v, self.load_factor, tangent)


def _compiled_path_vectors(q, v, ndof: int) -> bool:
    """q, v are what the compiled force kernel takes: contiguous float vectors of ndof."""
    return (
        q.dtype == v.dtype == np.float64
        and q.flags.c_contiguous
        and v.flags.c_contiguous
        and q.size == v.size == ndof
    )


@njit(cache=True)
def _gravity_nodes(F, load, rhoA, g, pm, elements):
    """F's entries at the nodes of ``elements`` recomputed as ``external_forces`` sums
    them: the scattered element loads (rhoA load_e) g (``assembly._scatter``'s order: the
    element starting at the node, then the one ending there), plus the node's point
    mass m g."""
    ne = load.shape[0]
    for k in range(elements.shape[0]):
        for n in range(elements[k], elements[k] + 2):
            for c in range(6):
                v = 0.0
                if n < ne:
                    v += (rhoA * load[n, c // 3]) * g[c % 3]
                if n >= 1:
                    v += (rhoA * load[n - 1, 2 + c // 3]) * g[c % 3]
                if c < 3:
                    v += pm[n] * g[c]
                F[6 * n + c] = v


@njit(cache=True)
def _element_lengths(s):
    """l_e = s_{e+1} - s_e (as np.diff) and the first e with l_e <= 0 (-1 if none)."""
    l = np.empty(s.shape[0] - 1)
    bad = -1
    for e in range(l.shape[0]):
        l[e] = s[e + 1] - s[e]
        if bad < 0 and l[e] <= 0.0:
            bad = e
    return l, bad


@njit(cache=True)
def _same_bits(x, y):
    """x and y hold the same floats bit for bit (the same size; -0.0 is not 0.0, a NaN is
    never the same)."""
    if x.shape[0] != y.shape[0]:
        return False
    for i in range(x.shape[0]):
        if x[i] != y[i] or (x[i] == 0.0 and np.signbit(x[i]) != np.signbit(y[i])):
            return False
    return True


@njit(cache=True)
def _same_material(s, sd, sdd, s0, sd0, sdd0):
    """(s, sd, sdd) and (s0, sd0, sdd0) the same bit for bit (``_same_bits``)."""
    return _same_bits(s, s0) and _same_bits(sd, sd0) and _same_bits(sdd, sdd0)


@njit(cache=True)
def _moving_elements(sd, sdd):
    """Indices e with s' or s'' nonzero at node e or e + 1 (the elements with a moving end)."""
    ne = sd.shape[0] - 1
    out = np.empty(ne, dtype=np.int64)
    n = 0
    for e in range(ne):
        if sd[e] != 0 or sd[e + 1] != 0 or sdd[e] != 0 or sdd[e + 1] != 0:
            out[n] = e
            n += 1
    return out[:n].copy()


@dataclass
class _Prescription:
    node: int
    part: str  # "position" or "gradient"
    motion: Motion


class Cable:
    """Builder of a standalone cable problem (all quantities SI).

    Example::

        sec = CableSection.circular(radius=0.01, E=50e9, rho=7850)
        cab = Cable.straight((0, 0, 0), (0, 0, -60), n_elements=20, section=sec)
        cab.fix(0, position=True)                 # pinned top
        cab.add_point_mass(-1, 3103.0)            # hook [kg]
        cab.set_gravity()                         # (0, 0, -9.81) m/s^2
        model = cab.build()
        q = model.static_equilibrium()
        result = model.simulate(model.state(q), t_end=10.0, dt=0.01)
    """

    def __init__(
        self,
        positions: ArrayLike,
        gradients: ArrayLike,
        material: ArrayLike | Motion,
        section: CableSection,
        curvature: str = "paper",
        quadrature: Quadrature = Quadrature(),
    ):
        self.positions = np.array(positions, dtype=float)
        self.gradients = np.array(gradients, dtype=float)
        nn = self.positions.shape[0]
        if self.positions.shape != (nn, 3) or nn < 2:
            raise ValueError("positions must have shape (n_nodes >= 2, 3) [m]")
        if self.gradients.shape != (nn, 3):
            raise ValueError(f"gradients must have shape ({nn}, 3)")
        if callable(material):
            self.material: Motion = material
        else:
            s0 = np.array(material, dtype=float)
            if s0.shape != (nn,):
                raise ValueError(f"material coordinates must have shape ({nn},) [m]")
            self.material = constant_motion(s0)
        s, _, _ = self.material(0.0)
        if np.any(np.diff(np.asarray(s)) <= 0):
            raise ValueError("material coordinates must increase strictly along the cable")
        if curvature not in ("paper", "exact"):
            raise ValueError(f"curvature = {curvature!r}: must be 'paper' or 'exact'")
        self.section = section
        self.curvature = curvature
        self.quadrature = quadrature
        self.point_masses = np.zeros(nn)
        self.point_loads: list[tuple[int, Callable[[float], np.ndarray]]] = []
        self.gravity = np.zeros(3)
        self.prescriptions: list[_Prescription] = []
        self.aero: RopeAero | None = None

    @property
    def n_nodes(self) -> int:
        return self.positions.shape[0]

    def set_aero(self, aero: RopeAero | None) -> Cable:
        """Aerodynamic drag on the rope and the hook in a wind (``cable.drag``)."""
        self.aero = aero
        return self

    @classmethod
    def straight(
        cls, start: ArrayLike, end: ArrayLike, n_elements: int, section: CableSection, **kw: Any
    ) -> Cable:
        """A stress-free straight cable from ``start`` to ``end`` [m] with n equal elements."""
        if not (isinstance(n_elements, int) and n_elements >= 1):
            raise ValueError(f"n_elements = {n_elements!r}: must be an integer >= 1")
        a, b = np.array(start, float), np.array(end, float)
        L = float(np.linalg.norm(b - a))
        if L <= 0:
            raise ValueError("start and end must differ (cable length > 0)")
        xi = np.linspace(0.0, 1.0, n_elements + 1)
        pos = a[None, :] + xi[:, None] * (b - a)[None, :]
        grad = np.repeat(((b - a) / L)[None, :], n_elements + 1, axis=0)
        return cls(pos, grad, xi * L, section, **kw)

    def _node(self, node: int) -> int:
        n = node + self.n_nodes if node < 0 else node
        if not (0 <= n < self.n_nodes):
            raise ValueError(f"node = {node}: must be in [-{self.n_nodes}, {self.n_nodes - 1}]")
        return n

    def fix(self, node: int, position: bool = True, gradient: bool = False) -> Cable:
        """Hold the node's position and/or gradient at their initial values."""
        n = self._node(node)
        if position:
            self.prescribe(n, position=constant_motion(self.positions[n]))
        if gradient:
            self.prescribe(n, gradient=constant_motion(self.gradients[n]))
        return self

    def prescribe(
        self, node: int, position: Motion | None = None, gradient: Motion | None = None
    ) -> Cable:
        """Prescribe the node's position [m] and/or gradient [-] as t -> (x, xd, xdd)."""
        n = self._node(node)
        for part, motion in (("position", position), ("gradient", gradient)):
            if motion is None:
                continue
            if any(p.node == n and p.part == part for p in self.prescriptions):
                raise ValueError(f"node {n} {part} is already prescribed")
            self.prescriptions.append(_Prescription(n, part, motion))
        return self

    def add_point_mass(self, node: int, mass: float) -> Cable:
        """A point mass [kg] on the node (translational inertia and weight)."""
        if not (np.isfinite(mass) and mass >= 0):
            raise ValueError(f"point mass = {mass!r}: must be >= 0 [kg]")
        self.point_masses[self._node(node)] += mass
        return self

    def add_point_load(self, node: int, force: ArrayLike | Callable[[float], np.ndarray]) -> Cable:
        """A dead load on the node: a (3,) force [N] or a function t -> (3,) force."""
        if callable(force):
            f = force
        else:
            F = np.array(force, float)

            def f(t: float) -> np.ndarray:
                return F

        if np.shape(f(0.0)) != (3,):
            raise ValueError("point load must be a 3-vector [N]")
        self.point_loads.append((self._node(node), f))
        return self

    def set_gravity(self, g: Sequence[float] = GRAVITY) -> Cable:
        """Uniform gravitational acceleration [m/s^2] on the cable and point masses."""
        self.gravity = np.array(g, dtype=float)
        return self

    def set_material_motion(self, motion: Motion) -> Cable:
        """Prescribe all nodes' material coordinates: t -> (s, sd, sdd), each (n_nodes,) [m]."""
        s, _sd, _sdd = motion(0.0)
        if np.shape(s) != (self.n_nodes,):
            raise ValueError(f"material motion must return arrays of shape ({self.n_nodes},)")
        self.material = motion
        return self

    def build(self) -> CableModel:
        q0 = np.concatenate([self.positions, self.gradients], axis=1).ravel()
        return CableModel(
            q0=q0,
            material=self.material,
            section=self.section,
            curvature=self.curvature,
            quadrature=self.quadrature,
            point_masses=self.point_masses.copy(),
            point_loads=tuple(self.point_loads),
            gravity=self.gravity.copy(),
            prescriptions=tuple(self.prescriptions),
            aero=self.aero,
        )


@dataclass(frozen=True)
class CableModel:
    """Immutable description of a cable problem; implements ``MechanicalSystem``.

    The model holds only what never changes. What changes from step to step (the
    element tables of the current lengths, the material state and loads of the current
    t) lives in a ``CableWorkspace`` (``workspace()``), owned by whoever loops over
    time: ``simulate``, ``static_equilibrium`` and ``state`` make one and hand it to the
    integrator. The model's own ``mass`` / ``forces`` / ``energies`` ... are the same
    functions of their arguments, evaluated in a fresh workspace (nothing is kept).
    """

    q0: np.ndarray  # (6 n_nodes,) reference coordinates [m, -]
    material: Motion  # t -> (s, sd, sdd) (n_nodes,) [m, m/s, m/s^2]
    section: CableSection
    curvature: str
    quadrature: Quadrature
    point_masses: np.ndarray  # (n_nodes,) [kg]
    point_loads: tuple
    gravity: np.ndarray  # (3,) [m/s^2]
    prescriptions: tuple
    aero: RopeAero | None = None  # drag on rope and hook (None: no air)
    pattern: ChainPattern = field(init=False, repr=False)
    prescribed_index: np.ndarray = field(init=False, repr=False)  # (n_prescribed,) int

    def __post_init__(self) -> None:
        # derived once from the fields, never changed (frozen: set through object)
        object.__setattr__(self, "pattern", ChainPattern(self.n_elements))
        idx = []
        for p in self.prescriptions:
            off = 0 if p.part == "position" else 3
            idx.extend(6 * p.node + off + np.arange(3))
        index = np.array(idx, dtype=int)
        index.flags.writeable = False
        object.__setattr__(self, "prescribed_index", index)

    def workspace(self) -> CableWorkspace:
        """A fresh ``CableWorkspace`` of this model (the per-step state of a time loop)."""
        return CableWorkspace(self)

    # ------------------------------------------------------------------ sizes
    @property
    def n_nodes(self) -> int:
        return self.q0.size // 6

    @property
    def n_elements(self) -> int:
        return self.n_nodes - 1

    @property
    def ndof(self) -> int:
        return self.q0.size

    # --------------------------------------------------------------- material
    def material_state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(s, sd, sdd) of every node and the element lengths l = s2 - s1 [m]."""
        s, sd, sdd = (np.asarray(x, dtype=float) for x in self.material(t))
        l, bad = _element_lengths(np.ascontiguousarray(s))
        if bad >= 0:
            bad = int(np.argmin(l))
            raise ValueError(
                f"element {bad} has non-positive length {l[bad]:.3g} m at t = {t:.6g} s"
            )
        return s, sd, sdd, l

    def length_tables(self, t: float) -> LengthTables:
        """The element tables of the lengths at t (new ones; a workspace keeps its own)."""
        return LengthTables(self.quadrature).update(self.material_state(t)[3])

    def moving_elements(self, t: float) -> np.ndarray:
        """Indices of the elements with a moving end (s' or s'' nonzero at either node):
        the ALE terms vanish for the others."""
        _, sd, sdd, _ = self.material_state(t)
        return _moving_elements(np.ascontiguousarray(sd), np.ascontiguousarray(sdd))

    # ----------------------------------------------------- MechanicalSystem API
    # (one-off evaluations; a time loop uses a CableWorkspace, which keeps the tables)
    def mass(self, t: float) -> sp.csr_matrix:
        """Consistent mass matrix [kg, kg m, kg m^2] including point masses."""
        return self.workspace().mass(t)

    def external_forces(self, t: float) -> np.ndarray:
        """Gravity on cable and point masses plus point loads [N], global vector."""
        return self.workspace().external_forces(t)

    def element_forces(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        load_factor: float = 1.0,
        tangent: bool = True,
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        """``CableWorkspace.element_forces``."""
        return self.workspace().element_forces(t, q, v, load_factor, tangent)

    def forces(self, t: float, q: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        """F = Q_el + Q_AG + Q_damp - lambda Q_ext [N] and tangents K = dF/dq, C = dF/dv."""
        return self.workspace().forces(t, q, v, load_factor)

    def prescribed(self, t: float) -> Prescribed:
        vals = [p.motion(t) for p in self.prescriptions]
        if not vals:
            e = np.zeros(0)
            return Prescribed(self.prescribed_index, e, e, e)
        return Prescribed(
            self.prescribed_index,
            np.concatenate([np.asarray(x[0], float) for x in vals]),
            np.concatenate([np.asarray(x[1], float) for x in vals]),
            np.concatenate([np.asarray(x[2], float) for x in vals]),
        )

    # ------------------------------------------------------------- quantities
    def positions(self, q: np.ndarray) -> np.ndarray:
        """Node positions (..., n_nodes, 3) [m] of coordinates q (..., ndof)."""
        return np.asarray(q).reshape(q.shape[:-1] + (self.n_nodes, 6))[..., :3]

    def gradients(self, q: np.ndarray) -> np.ndarray:
        """Node gradients r' (..., n_nodes, 3) [-]."""
        return np.asarray(q).reshape(q.shape[:-1] + (self.n_nodes, 6))[..., 3:]

    def tension(self, t: float, q: np.ndarray, xi: Sequence[float] = (0.5,)) -> np.ndarray:
        """Axial force N(eps) (n_elements, len(xi)) [N] at local points xi of each element:
        the section's axial law (``axial_forces``; EA eps for the linear one, zero where
        a tension-only rope is slack)."""
        _, _, _, l = self.material_state(t)
        sec = self.section
        return axial_forces(axial_strain(gather(q, self.n_elements), l, xi), sec.EA, sec.slack)

    def energies(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """``CableWorkspace.energies``."""
        return self.workspace().energies(t, q, v)

    def total_mass(self, t: float = 0.0) -> float:
        """Cable mass between the first and last material coordinates plus point masses [kg]."""
        s, _, _, _ = self.material_state(t)
        return float(self.section.rhoA * (s[-1] - s[0]) + self.point_masses.sum())

    # ------------------------------------------------------------ conveniences
    def state(
        self, q: np.ndarray | None = None, v: np.ndarray | None = None, t: float = 0.0
    ) -> State:
        """A consistent integrator state (accelerations from the equations of motion)."""
        q = self.q0 if q is None else q
        v = np.zeros(self.ndof) if v is None else v
        return consistent_state(self.workspace(), t, q, v)

    def static_equilibrium(
        self,
        t: float = 0.0,
        load_steps: int = 1,
        q0: np.ndarray | None = None,
        options: NewtonOptions = NewtonOptions(),
    ) -> np.ndarray:
        """Equilibrium coordinates under the loads at t (Newton with load stepping)."""
        return solve_static(self.workspace(), self.q0 if q0 is None else q0, t, load_steps, options)

    def simulate(
        self,
        state: State,
        t_end: float,
        dt: float,
        scheme: AlphaScheme | None = None,
        output_every: int = 1,
        options: NewtonOptions = NewtonOptions(),
    ) -> CableResult:
        """Integrate to t_end [s] with fixed step dt [s]; returns the stored outputs."""
        outs, _, stats = simulate(self.workspace(), state, t_end, dt, scheme, options, output_every)
        return CableResult.from_states(self, outs, stats)


class CableWorkspace:
    """The per-step state of a ``CableModel`` (MuJoCo's mjData to its mjModel).

    Holds the element tables of the current lengths (``LengthTables``, updated element
    by element as the lengths change) and the material state, moving elements,
    external forces and mass blocks of the last t asked for: a Newton step evaluates
    them at one t many times, and the next step changes only the hoisted element.
    Implements ``MechanicalSystem`` (the integrators step a workspace); every value is
    a function of (model, t, q, v) alone (the model's one-off methods evaluate it in a
    fresh workspace). Arrays handed out are read-only or must not be
    modified. One workspace per time loop (not shared between threads).
    """

    __slots__ = (
        "_chain",
        "_drag",
        "_drag_t",
        "_energy",
        "_external",
        "_external_key",
        "_mass",
        "_mass_change",
        "_mass_scalar",
        "_mass_version",
        "_material",
        "_material_t",
        "_moving",
        "_moving_of",
        "_tables_of",
        "model",
        "ndof",
        "tables",
    )

    def __init__(self, model: CableModel):
        self.model = model
        self.ndof = model.ndof  # (6 n_nodes,) coordinates, as the model's
        self.tables = LengthTables(model.quadrature)
        self._material_t: float | None = None
        self._material: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        # the material state (its tuple object) the tables and the moving elements
        # were last brought to
        self._tables_of: tuple | None = None
        self._moving_of: tuple | None = None
        self._moving = np.zeros(0, dtype=np.int64)
        # (key, (ChainForceData, its kernel_tuple)) of the last ``chain_data``
        self._chain: tuple = (None, None)
        # (key, args) of the last ``_energy_args``
        self._energy: tuple = (None, None)
        self._external_key: object = None
        self._external = _NO_LOAD
        self._mass_version = -1
        # (the blocks before, elements changed) of the last mass update (None: all)
        self._mass_change: tuple[np.ndarray | None, np.ndarray | None] = (None, None)
        self._mass: tuple[np.ndarray, np.ndarray] = (np.zeros((0, 12, 12)), _NO_LOAD)
        self._mass_scalar = np.zeros((0, 4, 4))
        self._drag_t: float | None = None
        self._drag: DragShapes | None = None

    # --------------------------------------------------------------- material
    def material_state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``CableModel.material_state`` (memoised for the last t: the material law is
        a pure function of t, evaluated several times per Newton step). At a new t whose
        (s, sd, sdd) are the same bits as the last ones (a rope of constant length), the
        last tuple itself: what is derived from it (the tables, the moving elements, the
        chain data) is then not looked at again."""
        material = self._material
        if material is None or self._material_t != t:
            new = self.model.material_state(t)
            if material is None or not _same_material(*new[:3], *material[:3]):
                self._material = material = new
            self._material_t = t
        return material

    def length_tables(self, t: float) -> LengthTables:
        """The element tables of the lengths at t (``LengthTables.update`` of the
        workspace's tables: only the elements whose length changed are recomputed)."""
        material = self.material_state(t)
        if self._tables_of is not material:
            self.tables.update(material[3])
            self._tables_of = material
        return self.tables

    def moving_elements(self, t: float) -> np.ndarray:
        """``CableModel.moving_elements`` (memoised for the material state; do not modify)."""
        material = self.material_state(t)
        if self._moving_of is not material:
            _, sd, sdd, _ = material
            self._moving = _moving_elements(np.ascontiguousarray(sd), np.ascontiguousarray(sdd))
            self._moving_of = material
        return self._moving

    def chain_data(self, t: float, load_factor: float = 1.0) -> ChainForceData:
        """The ``ChainForceData`` of t (``LengthTables.chain_data``; no damping, no drag),
        memoised while the material state, the tables and the loads are the same objects
        (a rope of constant length: one for the whole run)."""
        return self._chain_memo(t, load_factor)[0]

    def _chain_memo(self, t: float, load_factor: float) -> tuple[ChainForceData, tuple]:
        """(``chain_data``, its ``kernel_tuple``)."""
        material = self.material_state(t)
        tab = self.length_tables(t)
        model = self.model
        fext = self.external_forces(t) if load_factor != 0.0 else _NO_LOAD
        key = (material, tab.version, fext, load_factor)
        old, memo = self._chain
        if (
            old is not None
            and old[0] is key[0]
            and old[1] == key[1]
            and old[2] is key[2]
            and old[3] == key[3]
        ):
            return memo
        _, sd, sdd, _ = material
        data = tab.chain_data(
            model.section,
            model.curvature,
            act=self.moving_elements(t),
            sd=np.ascontiguousarray(sd),
            sdd=np.ascontiguousarray(sdd),
            fext=fext,
            load_factor=load_factor,
        )
        memo = (data, kernel_tuple(data))
        self._chain = (key, memo)
        return memo

    def mass_blocks(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Element mass blocks (ne, 12, 12) [kg, kg m, kg m^2] and the nodal point-mass
        diagonal (6 n_nodes,): M = sum of chained blocks + diag (read-only arrays, the
        same objects while the element lengths do not change)."""
        tab = self.length_tables(t)
        if self._mass_version != tab.version:
            model = self.model
            rhoA = model.section.rhoA
            since, changed = tab.last_change
            if since == self._mass_version and changed is not None:
                # one update since these blocks (the hoisted top element, typically):
                # new arrays with those rows only recomputed (the same products)
                old, diag = self._mass
                blocks, scalar = old.copy(), self._mass_scalar.copy()
                blocks[changed] = rhoA * tab.mass12[changed]
                scalar[changed] = rhoA * tab.mass4[changed]
                self._mass_change = (old, changed)
            else:
                diag = np.zeros(model.ndof)
                diag.reshape(-1, 6)[:, :3] = model.point_masses[:, None]
                blocks = rhoA * tab.mass12
                scalar = rhoA * tab.mass4
                self._mass_change = (None, None)
            for x in (blocks, scalar, diag):
                x.flags.writeable = False
            self._mass_version, self._mass, self._mass_scalar = tab.version, (blocks, diag), scalar
        return self._mass

    def mass_change(self) -> tuple[np.ndarray | None, np.ndarray | None]:
        """(the mass blocks before, the elements whose blocks changed) of the last change
        of ``mass_blocks`` ((None, None): all of them): what a matrix summed from the
        blocks needs to update just their columns."""
        return self._mass_change

    def mass_scalar_blocks(self, t: float) -> np.ndarray:
        """The element mass blocks of ``mass_blocks`` as their scalar factors m (ne, 4, 4)
        [kg, kg m, kg m^2]: a block is m ⊗ I3 (read-only; 3x fewer products in M x)."""
        self.mass_blocks(t)
        return self._mass_scalar

    def external_forces(self, t: float) -> np.ndarray:
        """Gravity on cable and point masses plus point loads [N], global vector
        (memoised: for the last t, or without point loads for the current lengths;
        read-only)."""
        model = self.model
        tab = self.length_tables(t)
        # without point loads (functions of t) the forces depend on the lengths only
        key = ("lengths", tab.version) if not model.point_loads else t
        if self._external_key == key:
            return self._external
        since, changed = tab.last_change
        old = self._external_key
        if (
            not model.point_loads
            and changed is not None
            and isinstance(old, tuple)
            and old[1] == since
            and self._external.size == model.ndof
        ):  # one update since: the nodes of the changed elements only (the same sums)
            F = self._external.copy()
            _gravity_nodes(
                F, tab.load, model.section.rhoA, model.gravity, model.point_masses, changed
            )
        else:
            fe = model.section.rhoA * tab.load[:, :, None] * model.gravity[None, None, :]
            F = scatter(fe, model.n_nodes)
            nodes = F.reshape(-1, 6)
            nodes[:, :3] += model.point_masses[:, None] * model.gravity[None, :]
            for node, f in model.point_loads:
                nodes[node, :3] += f(t)
        F.flags.writeable = False
        self._external_key, self._external = key, F
        return F

    # ----------------------------------------------------------------- forces
    def forces_at(self, t: float, load_factor: float = 1.0) -> ForcesAt:
        """``element_forces`` at a fixed t (``ForcesAt``), with what depends on t alone
        looked up once: a time step evaluates it at every Newton iterate."""
        return ForcesAt(self, t, load_factor)

    def element_forces(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        load_factor: float = 1.0,
        tangent: bool = True,
    ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
        """F (global vector) [N] with the element tangent blocks K, C (ne, 12, 12); C is
        None when it is zero. ``forces`` assembles the blocks into sparse matrices.
        tangent=False: F alone (K = C = None), for a residual check."""
        model = self.model
        sec = model.section
        if sec.damping == 0 and model.aero is None and _compiled_path_vectors(q, v, model.ndof):
            return ForcesAt(self, t, load_factor)(q, v, tangent)  # one compiled call
        _s, sd, sdd, l = self.material_state(t)
        ne = model.n_elements
        tab = self.length_tables(t)
        qe, ve = gather(q, ne), gather(v, ne)
        K: np.ndarray | None
        if tangent:
            Q, K = tab.elastic(qe, sec.EA, sec.EI, model.curvature, slack=sec.slack)
        else:
            Q, K = (
                tab.elastic_forces_only(qe, sec.EA, sec.EI, model.curvature, slack=sec.slack),
                None,
            )
        C = None
        act = self.moving_elements(t)  # ALE terms vanish for elements with fixed ends
        if act.size:
            C = np.zeros_like(K) if K is not None else None
            tab.add_ale(qe, ve, Q, K, C, act=act, rhoA=sec.rhoA, sd=sd, sdd=sdd)
        if sec.damping > 0:
            Qd, Kd, Cd = damping_forces(
                qe, ve, l, np.full(ne, sec.damping), sd[:-1], sd[1:], slack=sec.slack
            )
            Q = Q + Qd
            if K is not None:
                K = K + Kd
                C = Cd if C is None else C + Cd
        if model.aero is not None and load_factor != 0.0:
            if K is not None and C is None:
                C = np.zeros_like(K)
            Q = np.array(Q, dtype=float)  # own copy: the drag adds into it
            self.add_drag(t, qe, ve, load_factor, Q, K, C)
        F = scatter(Q, model.n_nodes)
        if load_factor != 0.0:
            F -= load_factor * self.external_forces(t)
        return F, K, C

    # ------------------------------------------------------------------ drag
    def drag_shapes(self, t: float) -> DragShapes:
        """The drag's Gauss-point shapes of the lengths and material rates at t (memoised)."""
        if self._drag is None or self._drag_t != t:
            aero = self.model.aero
            assert aero is not None
            _s, sd, _sdd, l = self.material_state(t)
            self._drag = DragShapes.of(l, sd[:-1], sd[1:], aero.n_gauss)
            self._drag_t = t
        return self._drag

    def add_drag(
        self,
        t: float,
        qe: np.ndarray,
        ve: np.ndarray,
        load_factor: float,
        Q: np.ndarray,
        K: np.ndarray | None,
        C: np.ndarray | None,
    ) -> tuple[float, float, np.ndarray]:
        """Add -load_factor x the drag on rope and hook (``cable.drag``) to the element
        forces Q (ne, 4, 3) [N] and, when given, the tangents K, C (ne, 12, 12). Returns
        the drag's power on the rope and on the hook [W] and the hook's drag force (3,)
        [N] (at load factor 1)."""
        aero = self.model.aero
        assert aero is not None
        P_rope = rope_drag(aero, t, qe, ve, self.drag_shapes(t), load_factor, Q, K, C)
        P_hook, f_hook = 0.0, np.zeros(3)
        if aero.hook_node is not None and aero.cA > 0:
            node = aero.hook_node % self.model.n_nodes
            el, off = (0, 0) if node == 0 else (node - 1, 2)
            Fh, Kh, Ch, P_hook = hook_drag(aero, t, qe[el, off], ve[el, off], load_factor)
            Q[el, off] += Fh
            f_hook = -Fh / load_factor
            if K is not None and C is not None:
                K[el, 3 * off : 3 * off + 3, 3 * off : 3 * off + 3] += Kh
                C[el, 3 * off : 3 * off + 3, 3 * off : 3 * off + 3] += Ch
        return P_rope, P_hook, f_hook

    def drag(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray | float]:
        """The drag at (t, q, v): ``rope_force`` (3,) [N] (the resultant on the rope),
        ``hook_force`` (3,) [N], ``rope_power``, ``hook_power`` [W] (the drag's power on
        the material: the wind's work rate on the cable, negative when it damps)."""
        ne = self.model.n_elements
        qe, ve = gather(q, ne), gather(v, ne)
        Q = np.zeros((ne, 4, 3))
        Pr, Ph, fh = self.add_drag(t, qe, ve, 1.0, Q, None, None)
        # node-position entries of -Q carry the force (gradient entries are moments)
        F = -scatter(Q, self.model.n_nodes).reshape(-1, 6)[:, :3].sum(axis=0) - fh
        return {"rope_force": F, "hook_force": fh, "rope_power": Pr, "hook_power": Ph}

    # ----------------------------------------------------- MechanicalSystem API
    def mass(self, t: float) -> sp.csr_matrix:
        """Consistent mass matrix [kg, kg m, kg m^2] including point masses."""
        blocks, diag = self.mass_blocks(t)
        return self.model.pattern.matrix(blocks) + sp.diags(diag)

    def forces(self, t: float, q: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        """F = Q_el + Q_AG + Q_damp - lambda Q_ext [N] and tangents K = dF/dq, C = dF/dv."""
        F, K, C = self.element_forces(t, q, v, load_factor)
        assert K is not None
        pattern = self.model.pattern
        Cm = pattern.matrix(np.zeros_like(K) if C is None else C)
        return Forces(F, pattern.matrix(K), Cm)

    def prescribed(self, t: float) -> Prescribed:
        return self.model.prescribed(t)

    # ------------------------------------------------------------- quantities
    def energies(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """Kinetic, gravitational potential and strain energy [J] of the cable and point masses.

        The kinetic energy includes the convective velocity of sliding material
        (docs/model.md §1); the potential energy of gravity is -f_g . q, exact because the
        consistent gravity load is linear in q; point loads are not included (their
        work is the user's to account for).
        """
        model = self.model
        ne = model.n_elements
        if q.size % 6 or q.size < 6 * (ne + 1):  # as ``gather``, which this pass replaces
            raise ValueError(f"vector of size {q.size}: needs 6 (n_elements + 1) = {6 * (ne + 1)}")
        q = np.ascontiguousarray(q, dtype=float)
        v = np.ascontiguousarray(v, dtype=float)
        kinetic, gravity, strain = _rope_energies(q, v, self._energy_args(t))
        return {"kinetic": kinetic, "gravity": gravity, "strain": strain}

    def _energy_args(self, t: float) -> tuple:
        """``_rope_energies``'s c at t, kept while the material state is the same tuple
        and the tables the same version (a rope of constant length: one for the run)."""
        material = self.material_state(t)
        tab = self.length_tables(t)  # the generated matrices of these lengths, cached
        key, args = self._energy
        if key is not None and key[0] is material and key[1] == tab.version:
            return args
        model = self.model
        sec = model.section
        # the convective terms: only elements with a moving end (G = P = 0 elsewhere)
        act = self.moving_elements(t)
        P11, P12, P22 = tab.kinetic_matrices() if act.size else (_NO_TABLE,) * 3
        law = tab.law(sec.EA, sec.EI, model.curvature, sec.slack)
        args = (
            tab.mass4,
            tab.load,
            model.gravity,
            act,
            np.ascontiguousarray(material[1]),
            tab.G1,
            tab.G2,
            P11,
            P12,
            P22,
            model.point_masses,
            float(sec.rhoA),
            (tab.Na_a, tab.Nb_a, tab.wl_a, tab.Na_b, tab.Nb_b, tab.wl_b),
            (law.EA, law.EI, law.m, law.slack),
        )
        self._energy = ((material, tab.version), args)
        return args


@dataclass(frozen=True)
class CableResult:
    """Outputs of a cable simulation.

    t (nt,) [s]; q, v (nt, ndof); s (nt, n_nodes) material coordinates [m];
    positions / velocities (nt, n_nodes, 3) are those of the mesh nodes [m, m/s]
    (for a node with moving s this is the node's velocity, not the material's).
    """

    model: CableModel
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    s: np.ndarray
    stats: StepStats

    @classmethod
    def from_states(
        cls, model: CableModel, states: Sequence[State], stats: StepStats
    ) -> CableResult:
        t = np.array([st.t for st in states])
        return cls(
            model,
            t,
            np.array([st.q for st in states]),
            np.array([st.v for st in states]),
            np.array([model.material(tt)[0] for tt in t], dtype=float),
            stats,
        )

    @property
    def positions(self) -> np.ndarray:
        return self.model.positions(self.q)

    @property
    def velocities(self) -> np.ndarray:
        return self.model.positions(self.v)

    def energies(self) -> dict[str, np.ndarray]:
        """Energies [J] at every output time, arrays (nt,)."""
        ws = self.model.workspace()
        rows = [ws.energies(t, q, v) for t, q, v in zip(self.t, self.q, self.v)]
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}
