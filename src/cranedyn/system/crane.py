"""The coupled crane: reduced structure + hoisting rope + trolley constraint (docs/model.md §4).

Coordinates x = [eta (n_s), q (6 n_nodes)]: the structure's modal coordinates and the
rope's nodal coordinates. The trolley point on the deformed track,

    r_P(eta, t) = X_P(x_T) + d + J(x_T) eta           (x_T(t): trolley law, d: sheave offset)

(``ReducedStructure.track_jacobian``), is tied to the rope's top node Q by

    Phi = r_Q - r_P = 0,   Phi_x = [-J, I_Q],   gamma = (X_P' + J' eta) x_T'' + 2 J' x_T' eta'

(J'' = 0: J is piecewise linear in x_T), with Lagrange multipliers lambda: the force the
rope's top node receives from the trolley is -lambda, and the structure receives
J^T lambda. J(x_T) is re-evaluated at every Newton iterate, since x_T(t) moves the point
across track elements and eta changes.

Structure: eta'' + 2 zeta omega eta' + omega^2 eta = f_gravity + J^T lambda (+ trolley).
An optional trolley mass m_T rides at r_P: its kinetic energy m_T |r_P'|^2 / 2 adds
m_T J^T J to the modal mass and the forces m_T J^T (2 J' x_T' eta' + (X_P' + J' eta) x_T''
- g); the drive force that accelerates it along the track acts on the jib at P (the
drive is taken as mounted on the trolley's track), so the structure feels the
trolley's full inertia. Slewing adds the frame's Coriolis, Euler and centrifugal terms
m_T J^T S (2 W v_rel + W' r_P + W^2 S r_P) and the trolley's dH_T/dt to the slew torque
(docs/crane.md §7.7).

Code layout: ``CraneModel`` is the immutable model (parts, rope mesh, the rope's
``CableModel``); ``CraneWorkspace`` holds what changes per step and is the system the
integrator steps; ``CraneStepOperator`` gives the integrator forces, tangents (``CraneTangent``),
mass and constraint of one step in structured form, and the integrator forms the step
residual (``integrate.residual.saddle_residual``) and Jacobian from them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np
import scipy.sparse as sp
from numba import njit
from numpy.typing import ArrayLike

from ..cable import _generated as gen
from ..cable.drag import RopeAero
from ..cable.element import PointRule, Quadrature, chain_forces_kernel, energy_density
from ..cable.model import CableModel, _rope_energies
from ..cable.section import CableSection
from ..constants import GRAVITY_VECTOR
from ..integrate.linear import (
    CHAIN_BANDWIDTH,
    BorderedBandedSolver,
    add_band_diagonal,
    add_chain_blocks,
    band_newton_matrix,
    band_storage,
    chain_absmax,
    chain_kron_matvec,
    refresh_chain_columns,
)
from ..integrate.residual import saddle_residual
from ..integrate.system import Constraints, Forces, Prescribed
from .protocols import DriveLaw, TrackStructure, track_frame
from .reeving import Reeving, winch_line_row
from .rope import RemeshRule, RopeMesh, rope_model
from .slewing import (
    SlewProducts,
    SlewTerms,
    rotation_z,
    slew_terms,
    trolley_frame_acceleration,
    trolley_frame_tangents,
)


class StructureWindLoad(Protocol):
    """The structure's wind load (``structure.wind.StructureWind``): the modal force
    (n,) and the resultant (3,) [N] (inertial frame) at t [s], slew angle theta [rad]."""

    def modal_force(self, t: float, theta: float = 0.0) -> np.ndarray: ...

    def resultant(self, t: float, theta: float = 0.0) -> np.ndarray: ...


if TYPE_CHECKING:
    from ..integrate.dynamics import State

# xi = 0: the top node of the top element; read-only as the Gauss rules' points are, so
# the compiled shape functions (``gen.shape_N_p_1`` ...) serve both with one signature
# (a writable xi compiled each of them a second time on a cold start, ~0.7 s)
_TOP_XI = np.zeros(1)
_TOP_XI.flags.writeable = False
_TOP_POINT = PointRule(_TOP_XI)
_NO_BLOCKS = np.zeros((0, 12, 12))  # no blocks (no damping matrix, or no tangent)
# no slewing terms: writable as the slewing terms' own arrays, so that one compiled
# specialisation of ``_crane_residual`` serves both
_NO_SLEW = (np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros(0), np.zeros(2))
_EMPTY = np.zeros(0)
_EMPTY.flags.writeable = False
_NONE_PRESCRIBED = Prescribed(np.zeros(0, dtype=int), _EMPTY, _EMPTY, _EMPTY)  # nothing is
_NONE_PRESCRIBED.index.flags.writeable = False  # prescribed in the crane (at any t)
# no pull on the trolley point (the energies read no powers); writable as the pull
# -lambda, so that one compiled specialisation of ``_frame_terms`` serves both
_ZERO3 = np.zeros(3)
_E_Z = np.array([0.0, 0.0, 1.0])
_E_Z.flags.writeable = False


def _runs_row(reeving: Reeving | None, structure: TrackStructure) -> np.ndarray | None:
    """a (n_s,) = e . (J_head - J_root) / n: the runs' length along the deformed jib
    changes by n a eta (e: the unit vector from root sheave to jib head on the undeformed
    track), and each fall by -a eta (docs/hoisting.md §3). None without reeving, without
    structure modes, or for the demonstration path with both runs to the jib head."""
    if reeving is None or not int(structure.n) or reeving.path.both_runs_to_head:
        return None
    Xr, Jr = structure.track_jacobian(reeving.path.root_sheave_x)[:2]
    Xh, Jh = structure.track_jacobian(reeving.path.jib_head_x)[:2]
    e = (Xh - Xr) / np.linalg.norm(Xh - Xr)
    a = e @ (Jh - Jr) / reeving.falls
    if reeving.path.winch_line_load:  # the winch line's pull on tower head / counter-jib
        a = a + winch_line_row(reeving.path, structure) / reeving.falls
    a.flags.writeable = False
    return a


@njit(cache=True)
def _hoist_power(q, qd, F, sd0, Na, Nb, EA, EI, rhoA, g, m, slack):
    """P_hoist = -s_top' (F . r_Q' + e_top) (``CraneModel.drive_power``), with
    e_top = rhoA |v_mat|^2 / 2 - rhoA g . r_Q + W at xi = 0 of the top element,
    v_mat = r_Q' - (dr/ds)_Q s_top', W = W_axial(c) + EI/2 (c d - e^2) / c^m
    (a = r_p = sum N_p,k q_k, b = r_pp; c = a.a, d = b.b, e = a.b; m = 2 paper, 3 exact;
    W: the element's energy density, ``cable.element.energy_density``).
    q, qd: the rope's coordinates and rates; Na, Nb (4,): N_p, N_pp at xi = 0."""
    a0 = a1 = a2 = b0 = b1 = b2 = 0.0
    for k in range(4):
        a0 += Na[k] * q[3 * k]
        a1 += Na[k] * q[3 * k + 1]
        a2 += Na[k] * q[3 * k + 2]
        b0 += Nb[k] * q[3 * k]
        b1 += Nb[k] * q[3 * k + 1]
        b2 += Nb[k] * q[3 * k + 2]
    c = a0 * a0 + a1 * a1 + a2 * a2
    d = b0 * b0 + b1 * b1 + b2 * b2
    e = a0 * b0 + a1 * b1 + a2 * b2
    w_strain = energy_density(c, d, e, EA, EI, m, slack)
    vv = 0.0
    gr = 0.0
    fd = 0.0
    for i in range(3):
        vm = qd[i] - q[3 + i] * sd0
        vv += vm * vm
        gr += g[i] * q[i]
        fd += F[i] * q[3 + i]
    e_top = 0.5 * rhoA * vv - rhoA * gr + w_strain
    return -sd0 * (fd + e_top)


@njit(cache=True)
def _frame_terms(eta, etad, omega2, fg, X0, J, dJ, dX, xd, wd, mT, g, F, two_zeta_omega, fw, rP):
    """The structure's and the trolley's energy and power terms, and r_P into rP (3,):

        T_s = eta'^T eta' / 2 (unit modal masses; slewing's share: ``SlewTerms.kinetic_extra``)
        V_s = eta^T diag(omega^2) eta / 2 - f_g^T eta (strain + gravity, modal form)
        r_P = X_P + J eta,  v_P = J eta' + (X_P' + J' eta) x_T' + Omega e_z x r_P
        T_T = m_T |v_P|^2 / 2,  V_T = -m_T g . r_P                                  [J]
        P_T = F . (X_P' + J' eta) x_T'  (the trolley drive on the rope's pull F [N],
              without the trolley mass's share),  D = eta'^T diag(2 zeta omega) eta',
        P_w = f_w . eta' (the structure's wind; fw empty: 0.0)                      [W]

    returned as (T_s, V_s, T_T, V_T, P_T, D, P_w) (Omega = wd [rad/s], 0 without
    slewing; J, dJ (3, n_s) in the inertial frame; n_s = 0: r_P = X_P, v_P = X_P' x_T').
    One compiled pass for ``CraneWorkspace._energies`` and ``drive_power`` (which read
    the energies or the powers): the energy check's crane part outside the rope and the
    slew drive was ~15 small numpy operations, and one kernel, not two, keeps a cold
    start's compile bill (~0.1-0.4 s per kernel) as small as it can."""
    n = eta.shape[0]
    kin = 0.0
    strain = 0.0
    grav = 0.0
    damp = 0.0
    for i in range(n):
        kin += etad[i] * etad[i]
        strain += eta[i] * (omega2[i] * eta[i])
        grav += fg[i] * eta[i]
        damp += etad[i] * (two_zeta_omega[i] * etad[i])
    wind = 0.0
    for i in range(fw.shape[0]):
        wind += fw[i] * etad[i]
    vP = np.empty(3)
    p = 0.0
    for r in range(3):
        x = X0[r]
        u = dX[r]
        w = 0.0
        for i in range(n):
            x += J[r, i] * eta[i]
            u += dJ[r, i] * eta[i]
            w += J[r, i] * etad[i]
        rP[r] = x
        vP[r] = w + u * xd
        p += F[r] * u
    vP[0] -= wd * rP[1]  # Omega e_z x r_P = Omega (-y, x, 0)
    vP[1] += wd * rP[0]
    vv = vP[0] * vP[0] + vP[1] * vP[1] + vP[2] * vP[2]
    gr = g[0] * rP[0] + g[1] * rP[1] + g[2] * rP[2]
    return 0.5 * kin, 0.5 * strain - grav, 0.5 * mT * vv, -mT * gr, p * xd, damp, wind


@dataclass(frozen=True)
class CraneParts:
    """Everything that does not change when the rope is remeshed (SI units).

    structure: ReducedStructure or RigidTrack; trolley_law(t) -> (x, xd, xdd) [m];
    rope_length(t) -> (L, Ld, Ldd) free rope length [m]; hook_mass: hook + payload [kg]
    at the rope's bottom node; trolley_mass [kg]; sheave_offset (3,) [m] from the track
    point to the rope's top point; slew_law(t) -> (theta, theta', theta'') [rad, rad/s,
    rad/s^2] the slew angle about z (None: no slewing, today's planar crane;
    docs/crane.md §7).
    """

    structure: TrackStructure
    section: CableSection
    trolley_law: DriveLaw
    rope_length: DriveLaw
    hook_mass: float
    trolley_mass: float = 0.0
    gravity: tuple[float, float, float] = GRAVITY_VECTOR
    sheave_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rule: RemeshRule = RemeshRule()
    curvature: str = "paper"
    quadrature: Quadrature = Quadrature()
    slew_law: DriveLaw | None = None
    aero: RopeAero | None = None  # wind drag on rope and hook (cable.drag; None: no air)
    # the structure's member wind load (structure.wind.StructureWind: modal_force(t, theta),
    # resultant(t, theta)); None: no wind on the structure
    structure_wind: StructureWindLoad | None = None
    # n falls (system/reeving.py, docs/hoisting.md): section is then the falls' bundle
    # (reeving.bundle_section()), rope_length the fall length, and the runs' stretch is the
    # compliance c of the trolley constraint r_Q - r_C - c lambda = 0; None: one fall
    reeving: Reeving | None = None


@dataclass(frozen=True)
class CraneModel:
    """The coupled crane on one rope mesh: immutable (MuJoCo's model). Everything that
    changes with t or from step to step lives in a ``CraneWorkspace`` (``workspace()``),
    which the run loop owns and steps; it is the constrained ``MechanicalSystem`` and
    ``StructuredSystem`` the integrator sees. The model's own ``mass`` / ``forces`` /
    ``energies`` ... are one-off conveniences through a fresh workspace (each call
    rebuilds the rope's tables: use a workspace in a loop).

    terms: (omega^2, 2 zeta omega, f_gravity, g) of the structure as read-only float arrays;
    rigid_G: Phi_x = [-J, I_Q] without structure modes (the same at every t), else None.
    """

    parts: CraneParts
    mesh: RopeMesh
    rope: CableModel = field(init=False, repr=False)
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = field(
        init=False, repr=False, compare=False
    )
    rigid_G: np.ndarray | None = field(init=False, repr=False, compare=False)
    slew: SlewTerms | None = field(init=False, repr=False, compare=False)
    # reeved on a flexible structure: the row a (n_s,) with a eta = the change of the runs'
    # length along the deformed jib / n (docs/hoisting.md §3); None: no such term
    runs_row: np.ndarray | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        p = self.parts
        st = p.structure
        slew = None
        if p.slew_law is not None and int(st.n):
            slew = slew_terms(st)
        object.__setattr__(self, "slew", slew)
        rope = rope_model(
            self.mesh,
            p.section,
            p.rope_length,
            p.hook_mass,
            p.gravity,
            p.curvature,
            p.quadrature,
            aero=p.aero,
        )
        object.__setattr__(self, "rope", rope)
        terms = (
            np.asarray(st.omega, float) ** 2,
            2.0 * np.asarray(st.zeta, float) * np.asarray(st.omega, float),
            np.array(st.f_gravity, float),
            np.array(p.gravity, float),
        )
        for x in terms:
            x.flags.writeable = False
        object.__setattr__(self, "terms", terms)
        G = None
        if int(st.n) == 0:
            G = np.zeros((3, rope.ndof))
            G[:, :3] = np.eye(3)
            G.flags.writeable = False
        object.__setattr__(self, "rigid_G", G)
        object.__setattr__(self, "runs_row", _runs_row(p.reeving, st))

    # ------------------------------------------------------------------ layout
    @property
    def n_struct(self) -> int:
        return int(self.parts.structure.n)

    @property
    def ndof(self) -> int:
        return self.n_struct + self.rope.ndof

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(eta, rope coordinates) views of a system vector."""
        return x[: self.n_struct], x[self.n_struct :]

    def with_mesh(self, mesh: RopeMesh) -> CraneModel:
        return CraneModel(self.parts, mesh)

    def workspace(self) -> CraneWorkspace:
        """A fresh workspace of this model (what a time loop owns)."""
        return CraneWorkspace(self)

    def structure_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(omega^2, 2 zeta omega, f_gravity) of the modes and the gravity vector g (read-only)."""
        return self.terms

    # ------------------------------------- one-off conveniences (fresh workspace)
    def track_at(self, t: float) -> tuple:
        return self.workspace().track_at(t)

    def rope_length_at(self, t: float) -> tuple[float, float, float]:
        return self.parts.rope_length(t)

    def material_state(self, t: float) -> tuple:
        """The rope's material state (s, sd, sdd, l) at t (``CableModel.material_state``)."""
        return self.rope.material_state(t)

    def trolley_point(self, t: float, eta: np.ndarray) -> tuple:
        return self.workspace().trolley_point(t, eta)

    def slew_at(self, t: float) -> tuple | None:
        return self.workspace().slew_at(t)

    def slew_torque(
        self, t: float, x: np.ndarray, v: np.ndarray, lam: np.ndarray, xdd: np.ndarray | None = None
    ) -> float:
        return self.workspace().slew_torque(t, x, v, lam, xdd)

    def step_operator(self, t: float) -> CraneStepOperator:
        return self.workspace().step_operator(t)

    def mass(self, t: float) -> sp.csr_matrix:
        return self.workspace().mass(t)

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        return self.workspace().forces(t, x, v, load_factor)

    def prescribed(self, t: float) -> Prescribed:
        return _NONE_PRESCRIBED

    def constraints(self, t: float, x: np.ndarray, v: np.ndarray) -> Constraints:
        return self.workspace().constraints(t, x, v)

    def energies(self, t: float, x: np.ndarray, v: np.ndarray) -> dict:
        return self.workspace().energies(t, x, v)

    def drive_power(
        self, t: float, x: np.ndarray, v: np.ndarray, lam: np.ndarray, xdd: np.ndarray | None = None
    ) -> dict:
        return self.workspace().drive_power(t, x, v, lam, xdd)

    def energy_account(self, s: State) -> tuple[float, float, dict]:
        return self.workspace().energy_account(s)

    def step_energy_check(self, s0: State, s1: State) -> tuple[float, float]:
        return self.workspace().step_energy_check(s0, s1)

    @staticmethod
    def step_energy_excess(a0: tuple, a1: tuple, h: float) -> tuple[float, float]:
        """``crane.step_energy_excess``."""
        return step_energy_excess(a0, a1, h)


class CraneWorkspace:
    """The crane's per-step data (MuJoCo's data to ``CraneModel``'s model): the rope's
    ``CableWorkspace`` and the memos of what depends on t only (the trolley point and
    track Jacobian, the mass band of the current element lengths, the top element's
    shape functions). The run loop owns it; a remesh makes a new one
    (``with_mesh``). It is the ``MechanicalSystem`` / ``StructuredSystem`` the integrator
    sees, and reads the model's layout through explicit members."""

    def __init__(self, model: CraneModel):
        self.model = model
        self.rope_ws = model.rope.workspace()
        self._track: tuple = (None, None)  # (t, track_at(t))
        self._mass_band: tuple = (None, None)  # (mass blocks, their band matrix)
        self._top_shape_memo: tuple = (None, None)  # (l0, (N_p, N_pp))
        self._energies_memo: tuple | None = None  # (t, x, v, energies) of the last state
        self._length: tuple = (None, None)  # (t, rope_length(t))
        self._slew: tuple = (None, None)  # (t, slew_at(t))
        self._wind: tuple = (None, None, None)  # (t, f_wind(t), f_gravity + f_wind(t))
        self._ctrack: tuple = (None, None)  # (J of track_at, J_C of constraint_track)
        self._torque_memo: tuple | None = None  # ((t, x, v, lam, xdd), slew torque)
        self._products_memo: tuple | None = None  # (eta, eta', SlewProducts)

    # ------------------------------------------------- the model's layout (read-only)
    @property
    def parts(self) -> CraneParts:
        return self.model.parts

    @property
    def mesh(self) -> RopeMesh:
        return self.model.mesh

    @property
    def rope(self) -> CableModel:
        return self.model.rope

    @property
    def n_struct(self) -> int:
        return self.model.n_struct

    @property
    def ndof(self) -> int:
        return self.model.ndof

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(eta, rope coordinates) views of a system vector."""
        return self.model.split(x)

    def structure_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        return self.model.terms

    def with_mesh(self, mesh: RopeMesh) -> CraneWorkspace:
        """The workspace of the model on a new rope mesh (a remesh)."""
        return CraneWorkspace(self.model.with_mesh(mesh))

    def rope_length_at(self, t: float) -> tuple[float, float, float]:
        """The free-length law (L, Ld, Ldd) at t [m, m/s, m/s^2] (memoised for the last t:
        a law is a pure function of t, and the recorder asks at the step's end time)."""
        if self._length[0] == t:
            return self._length[1]
        out = self.parts.rope_length(t)
        self._length = (t, out)
        return out

    def material_state(self, t: float) -> tuple:
        """The rope's material state (s, sd, sdd, l) at t: the rope workspace's, memoised
        for the last t (the step operator of the step ending at t already asked)."""
        return self.rope_ws.material_state(t)

    # ------------------------------------------------------------- kinematics
    def track_at(self, t: float) -> tuple:
        """(X_P + sheave offset, J, dJ/dx, X_P', (x, xd, xdd)) at t: everything of the
        trolley point that depends on t only (memoised for the last t; read-only)."""
        if self._track[0] == t:
            return self._track[1]
        x, xd, xdd = self.parts.trolley_law(t)
        X, J, dJ, dX = track_frame(self.parts.structure, float(x))
        X = X + np.asarray(self.parts.sheave_offset)
        sl = self.slew_at(t)
        if sl is not None:  # the slewing-frame point and Jacobians turned to the inertial frame
            R = sl[3]
            X, J, dJ, dX = R @ X, R @ J, R @ dJ, R @ dX
        out = (X, J, dJ, dX, (x, xd, xdd))
        self._track = (t, out)
        return out

    def slew_at(self, t: float) -> tuple | None:
        """(theta, theta', theta'', R_z(theta)) at t [rad, rad/s, rad/s^2, -], None
        without a slewing law (memoised for the last t)."""
        law = self.parts.slew_law
        if law is None:
            return None
        if self._slew[0] == t:
            return self._slew[1]
        th, thd, thdd = law(t)
        out = (float(th), float(thd), float(thdd), rotation_z(float(th)))
        self._slew = (t, out)
        return out

    def slew_structure(self, t: float) -> tuple[np.ndarray, ...] | None:
        """(G_y, G, P, f_x, [W, W']) of the slewing-frame inertia terms at t: the
        structure's forces gain K_x eta + C_x eta' + f_x with K_x = W' G_y - W^2 P,
        C_x = W G (``SlewTerms.matrices``; ``_slew_forces`` forms the products without
        the dense K_x, C_x); None without slewing, without structure modes, or when the
        slew is at rest at t (W = W' = 0: the terms are zero, the planar step applies)."""
        terms = self.model.slew
        if terms is None:
            return None
        sl = self.slew_at(t)
        assert sl is not None  # terms exist only with a slew law
        if sl[1] == 0.0 and sl[2] == 0.0:  # at rest: the terms vanish, the planar path applies
            return None
        fx = terms.matrices(sl[1], sl[2], loads_only=True)[2]
        return terms.Gy, terms.G, terms.Pm, fx, np.array([sl[1], sl[2]])

    def structure_wind(self, t: float) -> np.ndarray | None:
        """f_wind(t) (n_s,): the modal force of the structure's wind load at t (in the
        structure's frame at the slew angle theta(t)); None without one (memoised for
        the last t; read-only)."""
        return self._structure_wind(t)[0]

    def structure_load(self, t: float) -> np.ndarray:
        """The structure's external modal load f_g + f_wind(t) (the load factor scales
        both, as the rope's gravity and drag); without wind the model's f_g itself (the
        same array: every number as before). Read-only."""
        return self._structure_wind(t)[1]

    def _structure_wind(self, t: float) -> tuple:
        sw = self.parts.structure_wind
        fg = self.model.terms[2]
        if sw is None or not self.n_struct:
            return None, fg
        if self._wind[0] != t:
            sl = self.slew_at(t)
            fw = np.asarray(sw.modal_force(t, 0.0 if sl is None else sl[0]), float)
            fe = fg + fw
            fw.flags.writeable = fe.flags.writeable = False
            self._wind = (t, fw, fe)
        return self._wind[1], self._wind[2]

    def trolley_point(self, t: float, eta: np.ndarray) -> tuple:
        """r_P [m], J (3, n_s), dJ/dx, X_P' and the trolley law (x, xd, xdd) at t."""
        X0, J, dJ, dX, law = self.track_at(t)
        return X0 + J @ eta, J, dJ, dX, law

    def rope_mass_band(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(mass blocks, point-mass diagonal, their sum in band storage) of the rope at t;
        the band matrix is re-summed only when ``mass_blocks`` hands out new arrays
        (the element lengths changed). Read-only."""
        Mb, pm = self.rope_ws.mass_blocks(t)
        if self._mass_band[0] is not Mb:
            before, changed = self.rope_ws.mass_change()
            if changed is not None and before is self._mass_band[0]:
                # the blocks of a few elements changed since (the hoisted top element):
                # their columns summed anew, the same numbers as summing the whole band
                abM = self._mass_band[1].copy(order="F")
                refresh_chain_columns(abM, Mb, pm, changed, CHAIN_BANDWIDTH)
            else:
                abM = band_storage(self.rope.ndof)
                add_chain_blocks(abM, Mb, 1.0, CHAIN_BANDWIDTH)
                add_band_diagonal(abM, pm, 1.0, CHAIN_BANDWIDTH)
            abM.flags.writeable = False
            self._mass_band = (Mb, abM)
        return Mb, pm, self._mass_band[1]

    def constraint_compliance(self, t: float) -> float:
        """c [m/N] of the trolley constraint r_Q - r_P - c lambda = 0: the runs' stretch
        per newton of bundle tension (``Reeving.compliance``; docs/hoisting.md §2); 0.0
        without reeving (the rigid attachment, the same numbers as before)."""
        rv = self.parts.reeving
        if rv is None:
            return 0.0
        return rv.compliance(float(self.track_at(t)[4][0]))

    def constraint_track(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(X_C, J_C): the constraint point r_C = X_C + J_C eta the rope's top node is tied
        to (r_Q - r_C - c lambda = 0). Without reeving (or on the rigid track) the trolley
        point's own (X_P + d, J) of ``track_at``; reeved, J_C = J + e_z a: the runs' length
        along the deformed jib, a eta = e . (u_head - u_root) / n, changes the rope in the
        falls, and through the multiplier the runs' tension loads root sheave and jib
        head (docs/hoisting.md §3; e_z a is the same in the slewing frame and the
        inertial one)."""
        X0, J = self.track_at(t)[:2]
        a = self.model.runs_row
        if a is None:
            return X0, J
        if self._ctrack[0] is not J:
            Jc = J + np.outer(_E_Z, a)
            Jc.flags.writeable = False
            self._ctrack = (J, Jc)
        return X0, self._ctrack[1]

    def constraint_jacobian(self, J: np.ndarray) -> np.ndarray:
        """Phi_x = [-J, I_Q] (3, ndof) dense, of the track Jacobian J (3, n_s); without
        structure modes (J empty) the same array every time (read-only)."""
        n = self.n_struct
        if n == 0:
            assert self.model.rigid_G is not None  # made with the model when n_struct == 0
            return self.model.rigid_G
        # (written into the zeroed rows: a temporary -J and np.eye(3) cost more than the
        # 3 x ndof values themselves, once per step)
        G = np.zeros((3, self.ndof))
        np.negative(J, out=G[:, :n])
        G[0, n] = G[1, n + 1] = G[2, n + 2] = 1.0
        return G

    def step_operator(self, t: float) -> CraneStepOperator:
        """The structured Newton operator of a step ending at t (``integrate.system.StepOperator``)."""
        return CraneStepOperator(self, t)

    # ----------------------------------------------------- MechanicalSystem API
    def mass(self, t: float) -> sp.csr_matrix:
        n = self.n_struct
        Ms = sp.identity(n, format="csr")
        mT = self.parts.trolley_mass
        if mT > 0 and n:
            J = self.track_at(t)[1]
            Ms = sp.csr_matrix(np.eye(n) + mT * J.T @ J)
        return sp.csr_matrix(sp.block_diag([Ms, self.rope_ws.mass(t)]))

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        eta, q = self.split(x)
        etad, qd = self.split(v)
        n = self.n_struct
        fr = self.rope_ws.forces(t, q, qd, load_factor)
        track = self.track_at(t)
        Fs = structure_forces(
            self, track, eta, etad, load_factor, self.slew_structure(t), self.structure_load(t)
        )
        k, c, _, _ = self.structure_terms()
        Ks = sp.diags(k) if n else sp.csr_matrix((0, 0))
        Cs = sp.diags(c) if n else sp.csr_matrix((0, 0))
        sx = self.slew_structure(t)
        if sx is not None:
            assert self.model.slew is not None
            Kx, Cx, _ = self.model.slew.matrices(float(sx[4][0]), float(sx[4][1]))
            assert Kx is not None and Cx is not None
            Ks = Ks + sp.csr_matrix(Kx)
            Cs = Cs + sp.csr_matrix(Cx)
        mT = self.parts.trolley_mass
        if mT > 0 and n:
            _, J, dJ, _, (_xT, xd, xdd) = track
            Ks = Ks + sp.csr_matrix(mT * xdd * J.T @ dJ)
            Cs = Cs + sp.csr_matrix(2 * mT * xd * J.T @ dJ)
            if sx is not None:  # the trolley's Coriolis, Euler, centrifugal terms (§7.7)
                wd, wdd = float(sx[4][0]), float(sx[4][1])
                A_eta, A_etad = trolley_frame_tangents(wd, wdd, J, dJ, xd)
                Ks = Ks + sp.csr_matrix(mT * J.T @ A_eta)
                Cs = Cs + sp.csr_matrix(mT * J.T @ A_etad)
        return Forces(
            np.concatenate([Fs, fr.F]),
            sp.block_diag([Ks, fr.K], format="csr"),
            sp.block_diag([Cs, fr.C], format="csr"),
        )

    def prescribed(self, t: float) -> Prescribed:
        return _NONE_PRESCRIBED

    def constraints(self, t: float, x: np.ndarray, v: np.ndarray) -> Constraints:
        eta, q = self.split(x)
        etad, _ = self.split(v)
        rP, J, dJ, dX, (_xT, xd, xdd) = self.trolley_point(t, eta)
        n = self.n_struct
        jac = np.zeros((3, self.ndof))
        X0, Jc = self.constraint_track(t)
        jac[:, :n] = -Jc
        jac[:, n : n + 3] = np.eye(3)
        rC = rP if Jc is J else X0 + Jc @ eta  # reeved: the runs' term (gamma: none)
        gamma = (dX + dJ @ eta) * xdd + 2.0 * xd * dJ @ etad
        sl = self.slew_at(t)
        if sl is not None:  # r_P = R w: r_P'' = R w'' + 2 w' S R w' + w'' S r_P + w'^2 S S r_P
            _, wd, wdd, _ = sl
            vrel = J @ etad + (dX + dJ @ eta) * xd
            gamma = gamma + trolley_frame_acceleration(wd, wdd, rP, vrel)
        return Constraints(q[:3] - rC, sp.csr_matrix(jac), gamma)

    # ------------------------------------------------------------- quantities
    def _top_shape(self, l0: float):
        """N_p, N_pp (1, 1, 4) at xi = 0 of a top element of length l0 (memoised for
        the last l0: the work meter asks at every step)."""
        if self._top_shape_memo[0] != l0:
            l0 = float(l0)
            shapes = tuple(
                _TOP_POINT.shapes(f, l0).reshape(1, 1, 4)
                for f in (gen.shape_N_p_1, gen.shape_N_pp_1)
            )
            self._top_shape_memo = (l0, shapes)
        return self._top_shape_memo[1]

    def energies(self, t: float, x: np.ndarray, v: np.ndarray) -> dict:
        """Energies [J]: rope (kinetic, gravity, strain incl. hook), structure (kinetic,
        strain + gravity potential in modal form), trolley kinetic and gravity.

        Kept for the last (t, x, v) (compared by value): a step's energy check, the work
        meter and the recorder ask for the same state's energies, and pay once."""
        m = self._energies_memo
        if m is not None and m[0] == t and _same_bits(m[1], x) and _same_bits(m[2], v):
            return dict(m[3])
        out = self._energies(t, x, v)
        self._energies_memo = (t, np.array(x), np.array(v), out)
        return dict(out)

    def _energies(self, t: float, x: np.ndarray, v: np.ndarray, frame: tuple | None = None) -> dict:
        # once per step (the energy check): the structure's and trolley's terms in one
        # compiled pass (``_frame_terms``) with the model's read-only terms; frame: that
        # pass's (terms, r_P) and the rope's (kinetic, gravity, strain) when the caller
        # has made them (``energy_account``: T_s, V_s, T_T, V_T and r_P do not depend on
        # the pull F it was made with)
        n = self.n_struct
        eta, q = x[:n], x[n:]
        etad, qd = v[:n], v[n:]
        sl = self.slew_at(t)
        if frame is None:
            rP = np.empty(3)
            e = self.rope_ws.energies(t, q, qd)
            rope_e = (e["kinetic"], e["gravity"], e["strain"])
            frame = (self._frame_terms(t, eta, etad, _ZERO3, sl, rP), rP, rope_e)
        (Ts, Vs, Tt, Vt), rP, rope_e = frame[0][:4], frame[1], frame[2]
        if sl is not None and self.model.slew is not None:  # the frame's turning (slewing.py)
            Ts += self.model.slew.kinetic_extra(sl[1], eta, etad, self._slew_products(eta, etad))
        out = {
            "rope_kinetic": rope_e[0],
            "rope_gravity": rope_e[1],
            "rope_strain": rope_e[2],
            "structure_kinetic": Ts,
            "structure_potential": Vs,
            "trolley_kinetic": Tt,
            "trolley_gravity": Vt,
        }
        comp = self.constraint_compliance(t)
        if comp > 0.0:  # the runs' strain energy: |r_Q - r_C|^2 / (2 c) = c |lambda|^2 / 2
            X0c, Jc = self.constraint_track(t)
            dQ = q[:3] - (X0c + Jc @ eta if n else rP)
            out["runs_strain"] = float(dQ @ dQ) / (2.0 * comp)
        out["total"] = sum(out.values())
        return out

    def _frame_terms(
        self,
        t: float,
        eta: np.ndarray,
        etad: np.ndarray,
        F: np.ndarray,
        sl: tuple | None,
        rP: np.ndarray,
    ) -> tuple[float, ...]:
        """``_frame_terms`` of the state (eta, eta') at t with the rope's pull F [N]
        on the trolley point and the slew state sl (``slew_at``); r_P into rP."""
        omega2, fg, X0, J, dJ, dX, xd, wd, mT, g, two_zeta_omega, fw = self._frame_args(t, sl)
        return _frame_terms(
            eta, etad, omega2, fg, X0, J, dJ, dX, xd, wd, mT, g, F, two_zeta_omega, fw, rP
        )

    def _frame_args(self, t: float, sl: tuple | None) -> tuple:
        """``_frame_terms``'s arguments but the state, F and rP: (omega^2, f_g, X_P, J,
        dJ, dX_P, x_T', Omega, m_T, g, 2 zeta omega, f_wind or empty) at t."""
        omega2, two_zeta_omega, f_gravity, g = self.model.terms
        X0, J, dJ, dX, (_xT, xd, _xdd) = self.track_at(t)
        fw = self.structure_wind(t)
        return (
            omega2,
            f_gravity,
            X0,
            J,
            dJ,
            dX,
            float(xd),
            0.0 if sl is None else sl[1],
            float(self.parts.trolley_mass),
            g,
            two_zeta_omega,
            _EMPTY if fw is None else fw,
        )

    def drive_power(
        self, t: float, x: np.ndarray, v: np.ndarray, lam: np.ndarray, xdd: np.ndarray | None = None
    ) -> dict:
        """Power [W] the drives put into the system, and the structure's damping loss.

        From the energy balance of the rope between the sheave and the hook (material
        coordinates, Leibniz's rule for the moving upper limit s_top) and of the
        structure, with F = -lambda the force of the trolley on the rope's top node:

            dE/dt = P_trolley + P_hoist - D,
            P_trolley = F . (X_P' + J' eta) x_T'  (+ the trolley mass's share)
            P_hoist   = -s_top' (F . r_Q' + e_top)
            D         = eta'^T diag(2 zeta omega) eta'

        with e_top = rhoA |v_mat|^2 / 2 - rhoA g . r_Q + strain energy density at the top
        node and v_mat = r_Q' - r_Q' s_top' the material velocity there: rope paid out
        brings its energy in, rope reeled in takes it out. Rope Kelvin-Voigt damping is
        not included in D.
        """
        n = self.n_struct
        F = -np.asarray(lam, float)
        sl = self.slew_at(t)
        terms = self._frame_terms(t, x[:n], v[:n], F, sl, np.empty(3))
        return self._drive_power(t, x, v, lam, xdd, F, sl, terms, self._hoist_power(t, x, v, F))

    def _hoist_args(self, t: float) -> tuple:
        """``_hoist_power``'s arguments after (q, q', F): (s_top', N_p, N_pp at xi = 0 of
        the top element, EA, EI, rhoA, g, m, slack) at t."""
        s, sd, _, _ = self.rope_ws.material_state(t)
        sec = self.rope.section
        Na, Nb = self._top_shape(s[1] - s[0])
        return (
            float(sd[0]),
            Na[0, 0],
            Nb[0, 0],
            sec.EA,
            sec.EI,
            sec.rhoA,
            self.model.terms[3],
            2.0 if self.parts.curvature == "paper" else 3.0,
            sec.slack,
        )

    def _hoist_power(self, t: float, x: np.ndarray, v: np.ndarray, F: np.ndarray) -> float:
        """P_hoist [W] of ``drive_power`` (``_hoist_power``) with the pull F [N]."""
        n = self.n_struct
        return _hoist_power(x[n:], v[n:], F, *self._hoist_args(t))

    def _drive_power(
        self,
        t: float,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        xdd: np.ndarray | None,
        F: np.ndarray,
        sl: tuple | None,
        terms: tuple,
        p_hoist: float,
    ) -> dict:
        """``drive_power`` from the frame pass ``terms`` (``_frame_terms`` with the pull
        F = -lambda [N] and the slew state sl of t) and P_hoist [W]: once per step (the
        energy check)."""
        n = self.n_struct
        eta, q = x[:n], x[n:]
        qd = v[n:]
        _, _, dJ, dX, (_, xd, _) = self.track_at(t)
        fw = self.structure_wind(t)
        p_trolley, damping, p_wind_s = terms[4:]
        mT = self.parts.trolley_mass
        if mT > 0:
            tangent = dX + dJ @ eta if n else dX
            aP = self.trolley_acceleration(t, x, v, xdd)[1]
            p_trolley += mT * float((aP - np.asarray(self.parts.gravity)) @ tangent) * xd
        out = {"trolley": p_trolley, "hoist": p_hoist, "structure_damping": damping}
        if sl is not None:
            out["slew"] = sl[1] * self.slew_torque(t, x, v, lam, xdd)
        if self.rope.aero is not None:  # the wind's power on rope and hook (cable.drag)
            d = self.rope_ws.drag(t, q, qd)
            out["wind"] = float(d["rope_power"]) + float(d["hook_power"])
        if fw is not None:  # on the structure: f_wind . eta' (docs/wind.md; in "wind" too)
            out["wind_structure"] = p_wind_s
            out["wind"] = out.get("wind", 0.0) + out["wind_structure"]
        return out

    def slew_torque(
        self, t: float, x: np.ndarray, v: np.ndarray, lam: np.ndarray, xdd: np.ndarray | None = None
    ) -> float:
        """The slewing drive's torque about z [N m] (docs/crane.md §7): what turns the
        rope's pull on the trolley point, (r_P x F)_z with F = -lambda the force on the
        rope, plus the rate of the structure's angular momentum dH_s/dt (``SlewTerms``;
        needs the accelerations xdd, taken as 0 when None). 0 without a slewing law."""
        sl = self.slew_at(t)
        if sl is None:
            return 0.0
        # kept for the last state (compared by value): the energy check's drive_power
        # and the recorder's slew-drive output ask for the same state's torque
        key = (t, x, v, lam, xdd)
        m = self._torque_memo
        if m is not None and _same_state(m[0], key):
            return m[1]
        tau = self._slew_torque(t, x, v, lam, xdd, sl)
        self._torque_memo = (tuple(None if a is None else np.array(a) for a in key), tau)
        return tau

    def _slew_torque(
        self,
        t: float,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        xdd: np.ndarray | None,
        sl: tuple,
    ) -> float:
        n = self.n_struct
        eta, etad = x[:n], v[:n]
        X0, J, _, _, _ = self.track_at(t)
        rP = X0 + J @ eta if n else X0
        F = -np.asarray(lam, float)
        tau = float(rP[0] * F[1] - rP[1] * F[0])
        terms = self.model.slew
        if terms is not None:
            etadd = np.zeros(n) if xdd is None else xdd[:n]
            tau += terms.angular_momentum_rate(
                sl[1], sl[2], eta, etad, etadd, self._slew_products(eta, etad)
            )
        mT = self.parts.trolley_mass
        if mT > 0:  # the trolley's dH_T/dt = m_T (r_P x r_P'')_z (gravity has no z moment)
            aP = self.trolley_acceleration(t, x, v, xdd)[1]
            tau += mT * float(rP[0] * aP[1] - rP[1] * aP[0])
        return tau

    def _slew_products(self, eta: np.ndarray, etad: np.ndarray) -> SlewProducts:
        """``SlewTerms.state_products`` of (eta, eta'), kept for the last state (compared
        by value): the kinetic energy and the drive torque of a state share them."""
        m = self._products_memo
        if m is not None and _same_bits(m[0], eta) and _same_bits(m[1], etad):
            return m[2]
        terms = self.model.slew
        assert terms is not None
        p = terms.state_products(eta, etad)
        self._products_memo = (np.array(eta), np.array(etad), p)
        return p

    def trolley_acceleration(
        self, t: float, x: np.ndarray, v: np.ndarray, xdd: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(r_P [m], r_P'' [m/s^2]): the trolley point and its inertial acceleration
        J eta'' + (X_P' + J' eta) x_T'' + 2 x_T' J' eta' (+ the slewing frame's
        Coriolis, Euler and centrifugal terms, ``trolley_frame_acceleration``); eta'' = 0
        when xdd is None."""
        n = self.n_struct
        eta, etad = x[:n], v[:n]
        X0, J, dJ, dX, (_xT, xd, xdd_T) = self.track_at(t)
        etadd = np.zeros_like(eta) if xdd is None else xdd[:n]
        tangent = dX + dJ @ eta if n else dX
        aP = J @ etadd + 2 * xd * dJ @ etad + tangent * xdd_T
        rP = X0 + J @ eta if n else X0
        sl = self.slew_at(t)
        if sl is not None:
            vrel = J @ etad + tangent * xd if n else tangent * xd
            aP = aP + trolley_frame_acceleration(sl[1], sl[2], rP, vrel)
        return rP, aP

    def energy_account(self, s: State) -> tuple[float, float, dict]:
        """(E, E_moving, P) of state s: the total mechanical energy [J], the energy in
        motion and rope strain [J] (kinetic + rope strain, gravity excluded: its level is
        arbitrary) and the drives' powers [W] (``drive_power``), for
        ``step_energy_excess`` and the work meter."""
        t, x, v = s.t, s.q, s.v
        m = self._energies_memo
        if m is not None and m[0] == t and _same_bits(m[1], x) and _same_bits(m[2], v):
            e, p = m[3], self.drive_power(t, x, v, s.lam, s.qdd)
        else:
            # one frame pass for both: the energies' terms and r_P do not depend on the
            # pull F; the energies are kept as ``energies`` keeps them (the recorder's
            # output of this state reads them)
            n = self.n_struct
            F = -np.asarray(s.lam, float)
            sl = self.slew_at(t)
            rP = np.empty(3)
            # three compiled calls, not one kernel calling the three: a compiled caller
            # generates its callees' code again (measured +1.5-3.5 s of a cold start for
            # ≈ 4 µs a step; docs/performance.md, "energy helper")
            rope_e = _rope_energies(
                np.ascontiguousarray(x[n:], dtype=float),
                np.ascontiguousarray(v[n:], dtype=float),
                self.rope_ws._energy_args(t),
            )
            terms = self._frame_terms(t, x[:n], v[:n], F, sl, rP)
            p_hoist = self._hoist_power(t, x, v, F)
            e = self._energies(t, x, v, (terms, rP, rope_e))
            self._energies_memo = (t, np.array(x), np.array(v), e)
            p = self._drive_power(t, x, v, s.lam, s.qdd, F, sl, terms, p_hoist)
        moving = (
            e["rope_kinetic"] + e["structure_kinetic"] + e["trolley_kinetic"] + e["rope_strain"]
        )
        if "runs_strain" in e:  # reeved: the runs' stretch is rope strain too
            moving += e["runs_strain"]
        return e["total"], moving, p

    @staticmethod
    def step_energy_excess(a0: tuple, a1: tuple, h: float) -> tuple[float, float]:
        """``crane.step_energy_excess``."""
        return step_energy_excess(a0, a1, h)

    def step_energy_check(self, s0: State, s1: State) -> tuple[float, float]:
        """(excess, bound) [J] of the step from state s0 to s1 (``step_energy_excess``)."""
        return step_energy_excess(self.energy_account(s0), self.energy_account(s1), s1.t - s0.t)


def _same_bits(a: ArrayLike, b: ArrayLike) -> bool:
    """Whether two arrays hold the same numbers, bit for bit (the memos' key: equal
    inputs give equal outputs; a NaN matches itself, -0.0 does not match 0.0, which
    only costs a recomputation). A byte compare: ~10 times cheaper than
    ``np.array_equal`` for the state vectors (~500 numbers)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def _same_state(a: tuple, b: tuple) -> bool:
    """Whether two (t, arrays or None ...) keys hold the same values (``_same_bits``)."""
    if a[0] != b[0]:
        return False
    for x, y in zip(a[1:], b[1:]):
        if x is None or y is None:
            if x is not y:
                return False
        elif not _same_bits(x, y):
            return False
    return True


def step_energy_excess(a0: tuple, a1: tuple, h: float) -> tuple[float, float]:
    """(excess, bound) [J] of a time step of h [s] between states with the energy
    accounts a0 and a1 (``energy_account``), for ``dynamics.simulate``'s step check.

    excess = E1 - E0 - W, with W the drives' net work over the step (trolley + hoist
    - structural damping) by the trapezoidal rule (as ``simulation.WorkMeter``). A
    physical step of generalized-alpha dissipates (excess <= 0) up to the metering
    error of W; bound = ENERGY_CHECK_TOL times the energy in motion and rope strain
    of both states plus |W|, plus 1 J. A converged step beyond it is a spurious root
    of the step equations: measured on the flexible random-action episode, seed 1,
    t = 19.15 -> 19.20 s, slack rope: two steps of 0.025 s converge to a folded rope
    (strain -0.85) with +1.1e5 J against 28 J of drive work, while 1, 4, 8, 16 or 64
    steps over the same 0.05 s give |excess| <= 1.5 J (docs/crane.md, "Random
    actions: root cause").
    """

    def net(p):  # with wind (drive_power's "wind"), its work counts as an input
        return (
            p["trolley"]
            + p["hoist"]
            + p.get("slew", 0.0)
            - p["structure_damping"]
            - p.get("sling_damping", 0.0)  # [payload]'s slings (system.payload)
            + p.get("wind", 0.0)
        )

    W = 0.5 * h * (net(a0[2]) + net(a1[2]))
    return a1[0] - a0[0] - W, ENERGY_CHECK_TOL * (a0[1] + a1[1] + abs(W)) + 1.0


# relative tolerance of CraneModel.step_energy_check. Measured on the 8 flexible
# random-action episodes (7434 checked steps): the spurious roots are 1e5-4e5 J against
# bounds of 1e3-4e3 J (~100x), so the check separates them with a wide margin; in
# slack phases some steps also gain 10-100 J, near the bound, at every step size down to
# 0.05/64 s (the stiff slack-taut switching of docs/crane.md): the check does not cure
# those, it only ends such a run with a clear error instead of a diverged one.
ENERGY_CHECK_TOL = 1e-2


@njit(cache=True)
def _modal_forces(k, c, fg, load_factor, eta, etad, out):
    """out = omega^2 eta + 2 zeta omega eta' - load_factor f_g: the modal forces of the
    structure (k = omega^2, c = 2 zeta omega)."""
    for i in range(k.shape[0]):
        out[i] = k[i] * eta[i] + c[i] * etad[i] - load_factor * fg[i]


@njit(cache=True)
def _slew_forces(Gy, G, P, fx, w, eta, etad, out):
    """out += K_x eta + C_x eta' + f_x with K_x = W' G_y - W^2 P, C_x = W G (w = [W, W']):
    the slewing frame's inertia terms on the modal coordinates (``SlewTerms.matrices``);
    nothing when fx is empty (no slewing)."""
    n = fx.shape[0]
    if n == 0:
        return
    wd, wdd = w[0], w[1]
    w2 = wd * wd
    # four rows at a time: each row's three sums run over j in the same order as one
    # row alone (the same numbers), and the twelve independent sums keep the floating
    # point units busy (one row's three dependent sums wait on the adder's latency)
    i = 0
    while i + 4 <= n:
        a0 = a1 = a2 = a3 = 0.0  # (G_y eta)_i ... _(i+3)
        b0 = b1 = b2 = b3 = 0.0  # (P eta)_i ...
        c0 = c1 = c2 = c3 = 0.0  # (G eta')_i ...
        for j in range(n):
            e, ed = eta[j], etad[j]
            a0 += Gy[i, j] * e
            a1 += Gy[i + 1, j] * e
            a2 += Gy[i + 2, j] * e
            a3 += Gy[i + 3, j] * e
            b0 += P[i, j] * e
            b1 += P[i + 1, j] * e
            b2 += P[i + 2, j] * e
            b3 += P[i + 3, j] * e
            c0 += G[i, j] * ed
            c1 += G[i + 1, j] * ed
            c2 += G[i + 2, j] * ed
            c3 += G[i + 3, j] * ed
        out[i] += fx[i] + wdd * a0 - w2 * b0 + wd * c0
        out[i + 1] += fx[i + 1] + wdd * a1 - w2 * b1 + wd * c1
        out[i + 2] += fx[i + 2] + wdd * a2 - w2 * b2 + wd * c2
        out[i + 3] += fx[i + 3] + wdd * a3 - w2 * b3 + wd * c3
        i += 4
    for r in range(i, n):
        ky = 0.0
        kp = 0.0
        cg = 0.0
        for j in range(n):
            ky += Gy[r, j] * eta[j]
            kp += P[r, j] * eta[j]
            cg += G[r, j] * etad[j]
        out[r] += fx[r] + wdd * ky - w2 * kp + wd * cg


@njit(cache=True)
def _crane_residual(
    rope, Mm, pm, k, c, fg, Gy, Gs, P, fx, w, X0, J, G, comp, qdd, q, v, lam, bp, R, K, C
):
    """``CraneStepOperator.saddle_residual`` without a trolley mass, in one compiled call:
    the forces F = [omega^2 eta + 2 zeta omega eta' - f_g (``_modal_forces``) + the
    slewing terms K_x eta + C_x eta' + f_x (``_slew_forces``; empty arrays: none);
    F_rope(q, q') (``chain_forces_kernel``, its tangents into K, C when they are not
    empty)], M qdd = [eta''; (Mm ⊗ I3 + diag pm) q''] and Phi = r_Q - (X_P + J eta),
    handed to the one step residual ``residual.saddle_residual`` (G = Phi_q = [-J, I_Q]);
    reeved, J is the constraint point's J_C (``CraneWorkspace.constraint_track``) and
    comp > 0: Phi = r_Q - r_C - comp lambda, the runs' series compliance.
    rope: the rope's ``ChainForceData`` as ``cable.element.kernel_tuple`` hands it over.
    Returns its max(max |F|, max |M qdd|) and max |x|."""
    ns = k.shape[0]
    nr = pm.shape[0]
    F = np.empty(ns + nr)
    _modal_forces(k, c, fg, 1.0, q, v, F)
    _slew_forces(Gy, Gs, P, fx, w, q, v, F)
    Fr = np.empty(nr)
    chain_forces_kernel(q[ns:], v[ns:], rope, Fr, K, C)
    Mr = chain_kron_matvec(Mm, pm, qdd[ns:])
    Mq = np.empty(ns + nr)
    for i in range(ns):
        Mq[i] = qdd[i]
    for i in range(nr):
        F[ns + i] = Fr[i]
        Mq[ns + i] = Mr[i]
    phi = np.empty(3)
    for r in range(3):
        rP = X0[r]
        for i in range(ns):
            rP += J[r, i] * q[i]
        phi[r] = q[ns + r] - rP
        if comp != 0.0:
            phi[r] -= comp * lam[r]
    return saddle_residual(Mq, F, G, lam, phi, bp, q, R)


def structure_forces(
    model: CraneModel | CraneWorkspace,
    track: tuple,
    eta: np.ndarray,
    etad: np.ndarray,
    load_factor: float = 1.0,
    slew: tuple[np.ndarray, ...] | None = None,
    load: np.ndarray | None = None,
) -> np.ndarray:
    """The structure's forces [N] (modal): omega^2 eta + 2 zeta omega eta' - lf f_g
    (``_modal_forces``), the slewing frame's terms K_x eta + C_x eta' + f_x (``slew``:
    ``CraneWorkspace.slew_structure``, None: none), plus, with a trolley mass m_T riding at r_P,
    m_T J^T (2 J' x_T' eta' + (X_P' + J' eta) x_T'' - lf g) and, slewing, the frame's
    m_T J^T S (2 W v_rel + W' r_P + W^2 S r_P) (docs/crane.md §7.7); track: ``model.track_at(t)``,
    lf: the load factor (statics); load: the external modal load in place of f_g
    (``CraneWorkspace.structure_load``: f_g + f_wind(t); None: f_g)."""
    k, c, fg, g = model.structure_terms()
    if load is not None:
        fg = load
    Fs = np.empty(k.shape[0])
    _modal_forces(k, c, fg, load_factor, eta, etad, Fs)
    if slew is not None:
        _slew_forces(slew[0], slew[1], slew[2], slew[3], slew[4], eta, etad, Fs)
    mT = model.parts.trolley_mass
    if mT > 0 and Fs.size:
        X0, J, dJ, dX, (_xT, xd, xdd) = track
        Fs += mT * J.T @ (2 * dJ @ etad * xd + (dX + dJ @ eta) * xdd - load_factor * g)
        if slew is not None:  # m_T J^T S (2 W v_rel + W' r_P + W^2 S r_P) (§7.7)
            vrel = J @ etad + (dX + dJ @ eta) * xd
            wd, wdd = float(slew[4][0]), float(slew[4][1])
            Fs += mT * J.T @ trolley_frame_acceleration(wd, wdd, X0 + J @ eta, vrel)
    return Fs


class CraneTangent:
    """The tangents of one evaluation of the crane's forces, as ``CraneStepOperator.jacobian``
    takes them (``integrate.system.Tangent``): the rope's K in band storage, its C as
    element blocks (None: no moving element, C = 0), and the structure's max |K_s|."""

    __slots__ = ("C", "_op", "abK")

    def __init__(self, abK: np.ndarray, C: np.ndarray | None, op: CraneStepOperator):
        self.abK, self.C, self._op = abK, C, op

    def absmax(self) -> float:
        """max |K| [N/m] (the round-off floor of the residual test)."""
        return max(self._op.structure_absmax(), float(chain_absmax(self.abK, CHAIN_BANDWIDTH)))


class CraneStepOperator:
    """The crane's equations at the end time t of a step, for Newton (``StepOperator``).

    The residual and Jacobian of ``CraneModel.mass`` / ``forces`` / ``constraints``, kept
    in structured form: the rope's tangents as element blocks (banded), the structure's
    as diagonals (plus the trolley mass's rank-3 terms), the constraint as 3 dense rows;
    ``jacobian`` hands them to ``integrate.linear.BorderedBandedSolver``. What depends
    on t only (rope mass, trolley point and its Jacobian) is computed once.
    """

    def __init__(self, model: CraneWorkspace, t: float):
        self.model, self.t = model, t
        rope = model.rope
        self.ns, self.nr = model.n_struct, rope.ndof
        _, self.pm, self.abM = model.rope_mass_band(t)
        self.Mm = model.rope_ws.mass_scalar_blocks(t)
        self.track = track = model.track_at(t)
        self.X0, self.J, self.dJ, self.dX, (self.xT, self.xd, self.xdd) = track
        self.k, self.c, _, self.g = model.structure_terms()
        self.fg = model.structure_load(t)  # f_g (+ f_wind(t) with wind on the structure)
        self.mT = float(model.parts.trolley_mass) if self.ns else 0.0
        # the constraint point's Jacobian: the trolley's J, reeved plus the runs' term
        self.Jc = model.constraint_track(t)[1] if self.ns else self.J
        self.G = model.constraint_jacobian(self.Jc)
        self.comp = model.constraint_compliance(t)  # [m/N]; 0.0: rigid attachment
        self._rope_forces = model.rope_ws.forces_at(t)
        self._ks_max: float | None = None
        self.slew = model.slew_structure(t)  # (G_y, G, P, f_x, [W, W']) or None
        self._slew_args: tuple[np.ndarray, ...] = _NO_SLEW if self.slew is None else self.slew
        # the trolley mass's slewing-frame tangents m_T J^T A_eta, m_T J^T A_etad: they
        # depend on t only (``trolley_frame_tangents``)
        self._trolley_slew = None
        if self.mT > 0 and self.slew is not None:
            wd, wdd = self.slew[4]
            self._trolley_slew = trolley_frame_tangents(wd, wdd, self.J, self.dJ, self.xd)

    def structure_absmax(self) -> float:
        """max |K_s| of the structure's tangent (diag omega^2, plus the trolley mass's
        m_T x_T'' J^T J' when there is one); formed once, when a convergence test asks."""
        if self._ks_max is None:
            if self.mT > 0:
                J, dJ, mT = self.J, self.dJ, self.mT
                Ks = np.diag(self.k) + mT * self.xdd * J.T @ dJ
                extra = 0.0
                if self._trolley_slew is not None:  # + the frame's terms (a bound, below)
                    terms = self.model.model.slew
                    assert terms is not None and self.slew is not None
                    wd, wdd = self.slew[4]
                    Ks = Ks + mT * J.T @ self._trolley_slew[0]
                    extra = abs(wdd) * terms.gy_max + wd * wd * terms.pm_max
                self._ks_max = float(np.max(np.abs(Ks))) + extra
            elif self.slew is not None:  # a bound: the scale of the round-off floor
                terms = self.model.model.slew
                assert terms is not None
                wd, wdd = self.slew[4]
                self._ks_max = float(
                    np.max(np.abs(self.k)) + abs(wdd) * terms.gy_max + wd * wd * terms.pm_max
                )
            else:
                self._ks_max = float(np.max(np.abs(self.k))) if self.ns else 0.0
        return self._ks_max

    def mass_times(self, qdd: np.ndarray) -> np.ndarray:
        """M(t) qdd."""
        ns = self.ns
        if ns == 0:  # the rope alone: pm qdd + chained blocks
            return chain_kron_matvec(self.Mm, self.pm, qdd)
        out = np.empty(ns + self.nr)
        es = qdd[:ns]
        out[:ns] = es
        if self.mT > 0:
            out[:ns] += self.mT * (self.J.T @ (self.J @ es))
        out[ns:] = chain_kron_matvec(self.Mm, self.pm, qdd[ns:])
        return out

    def forces(self, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, CraneTangent]:
        """F(t, x, v) and its tangents."""
        ns = self.ns
        Fr, Kb, Cb = self._rope_forces(x[ns:], v[ns:])
        abK = band_storage(self.nr)
        add_chain_blocks(abK, Kb, 1.0, CHAIN_BANDWIDTH)
        return self._with_structure(x, v, Fr), CraneTangent(abK, Cb, self)

    def saddle_residual(
        self,
        qdd: np.ndarray,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, CraneTangent | None] | None:
        """The step residual R = [M qdd + F + Phi_q^T lambda; Phi / beta'] at the iterate
        (qdd, x, v, lam) in one compiled call (``_crane_residual``), with
        max(max |F|, max |M qdd|), max |x| and, with ``tangent``, the tangents; None
        where only the composed path applies (a trolley mass, rope damping)."""
        rf = self._rope_forces
        if self.mT > 0 or not rf.valid or rf.data is None:
            if self.comp == 0.0:
                return None
            return self._compliant_composed(qdd, x, v, lam, bp, tangent)
        ne = self.Mm.shape[0]
        moving = rf.data.act.size > 0
        K = np.zeros((ne, 12, 12)) if tangent else _NO_BLOCKS
        C = np.zeros((ne, 12, 12)) if tangent and moving else _NO_BLOCKS
        R = np.empty(x.shape[0] + 3)
        Gy, Gs, P, fx, w = self._slew_args
        fmax, qmax = _crane_residual(
            rf.args, self.Mm, self.pm, self.k, self.c, self.fg, Gy, Gs, P, fx, w,
            self.X0, self.Jc, self.G, self.comp, qdd, x, v, lam, bp, R, K, C,
        )  # fmt: skip
        if not tangent:
            return R, fmax, qmax, None
        abK = band_storage(self.nr)
        add_chain_blocks(abK, K, 1.0, CHAIN_BANDWIDTH)
        return R, fmax, qmax, CraneTangent(abK, C if moving else None, self)

    def _compliant_composed(
        self,
        qdd: np.ndarray,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, CraneTangent | None]:
        """The composed path's residual (``dynamics``: mass_times, forces, constraints) with
        the compliant constraint Phi = r_Q - r_C - c lambda (reeved, with a trolley mass or
        rope damping/drag; docs/hoisting.md §2)."""
        Mq = self.mass_times(qdd)
        if tangent:
            F, tan = self.forces(x, v)
        else:
            F, tan = self.residual_forces(x, v), None
        phi, G = self.constraints(x, v)
        phi = phi - self.comp * lam
        R = np.empty(x.shape[0] + 3)
        fmax, qmax = saddle_residual(Mq, F, G, lam, phi, bp, x, R)
        return R, fmax, qmax, tan

    def residual_forces(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """F of ``forces`` without the tangents (a residual check)."""
        ns = self.ns
        Fr, _, _ = self._rope_forces(x[ns:], v[ns:], False)
        return self._with_structure(x, v, Fr)

    def _with_structure(self, x: np.ndarray, v: np.ndarray, Fr: np.ndarray) -> np.ndarray:
        """[F_s; F_r]: the rope's forces Fr behind the structure's (``structure_forces``;
        Fr itself when there are no structure modes)."""
        ns = self.ns
        if ns == 0:
            return Fr
        Fs = structure_forces(self.model, self.track, x[:ns], v[:ns], slew=self.slew, load=self.fg)
        return np.concatenate([Fs, Fr])

    def constraints(self, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Phi_q): the trolley constraint r_Q - r_C and its (dense) Jacobian (r_C the
        trolley point r_P, reeved plus the runs' term: ``constraint_track``)."""
        rP = self.X0 + self.Jc @ x[: self.ns] if self.ns else self.X0  # rigid track: X0
        return x[self.ns : self.ns + 3] - rP, self.G

    def jacobian(self, tangent: CraneTangent, gp: float, bp: float) -> BorderedBandedSolver:
        """The step Jacobian [[M + gp C + bp K, Phi_q^T], [Phi_q, -c/bp I]] of the tangents
        of one force evaluation, as a structured solver (c: the compliance, 0 unreeved)."""
        ab = np.empty(self.abM.shape, order="F")
        band_newton_matrix(
            self.abM,
            tangent.abK,
            bp,
            _NO_BLOCKS if tangent.C is None else tangent.C,
            gp,
            CHAIN_BANDWIDTH,
            ab,
        )
        d = 1.0 + gp * self.c + bp * self.k
        U = W = None
        if self.mT > 0:
            U = self.J.T
            W = self.mT * (self.J + (2.0 * gp * self.xd + bp * self.xdd) * self.dJ)
            if self._trolley_slew is not None:  # exact: still rank 3 (U = J^T)
                A_eta, A_etad = self._trolley_slew
                W = W + self.mT * (gp * A_etad + bp * A_eta)
        # the slewing terms (K_x, C_x: dense) are left out of the iteration matrix: their
        # share of it, gp |C_x| + bp |K_x| = gamma h W |G| + beta h^2 (|W'| |G_y| + W^2 |P|),
        # is ~3e-3 of the unit modal mass at 0.8 rpm and h = 0.05 s, so Newton's contraction
        # barely changes (measured: 2.09 iterations per step on pick-and-place with and
        # without them) while the diagonal structure keeps the fast factorisation; the
        # residual carries them exactly, so the converged step is the same
        # G_s contiguous (a copy of 3 x n_s): the solver's kernels then index it as a
        # C array, not through the strides of a column slice of G (~1.5 us per solve)
        return BorderedBandedSolver(
            d,
            np.asfortranarray(ab),
            np.ascontiguousarray(self.G[:, : self.ns]),
            self.G[:, self.ns :],
            U,
            W,
            leading_rows=True,
            compliance=self.comp / bp if self.comp else None,
        )
