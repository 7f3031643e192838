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
trolley's full inertia.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numba import njit

from ..cable import _generated as gen
from ..cable.element import PointRule, Quadrature, chain_forces_kernel, energy_density
from ..cable.model import CableModel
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
)
from ..integrate.system import Constraints, Forces, Prescribed
from .rope import RemeshRule, RopeMesh, rope_model

_TOP_POINT = PointRule([0.0])  # xi = 0: the top node of the top element
_NO_BLOCKS = np.zeros((0, 12, 12))  # no blocks (no damping matrix, or no tangent)
_EMPTY = np.zeros(0)
_EMPTY.flags.writeable = False
_NONE_PRESCRIBED = Prescribed(np.zeros(0, dtype=int), _EMPTY, _EMPTY, _EMPTY)  # nothing is
_NONE_PRESCRIBED.index.flags.writeable = False  # prescribed in the crane (at any t)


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


@dataclass(frozen=True)
class CraneParts:
    """Everything that does not change when the rope is remeshed (SI units).

    structure: ReducedStructure or RigidTrack; trolley_law(t) -> (x, xd, xdd) [m];
    rope_length(t) -> (L, Ld, Ldd) free rope length [m]; hook_mass: hook + payload [kg]
    at the rope's bottom node; trolley_mass [kg]; sheave_offset (3,) [m] from the track
    point to the rope's top point.
    """

    structure: object
    section: CableSection
    trolley_law: object
    rope_length: object
    hook_mass: float
    trolley_mass: float = 0.0
    gravity: tuple = GRAVITY_VECTOR
    sheave_offset: tuple = (0.0, 0.0, 0.0)
    rule: RemeshRule = RemeshRule()
    curvature: str = "paper"
    quadrature: Quadrature = Quadrature()


@dataclass(frozen=True)
class CraneModel:
    """The coupled crane on one rope mesh; a constrained ``MechanicalSystem``."""

    parts: CraneParts
    mesh: RopeMesh
    rope: CableModel = field(init=False, repr=False)

    def __post_init__(self):
        p = self.parts
        object.__setattr__(self, "_track_cache", [None, None])
        object.__setattr__(self, "_length_cache", [None, None])
        object.__setattr__(self, "_top_shape_cache", [None, None])
        object.__setattr__(self, "_mass_band_cache", [None, None])
        object.__setattr__(self, "_rigid_G", [None])  # Phi_x without structure modes
        object.__setattr__(self, "_struct_terms", [None])
        object.__setattr__(
            self,
            "rope",
            rope_model(
                self.mesh,
                p.section,
                self.rope_length_at,
                p.hook_mass,
                p.gravity,
                p.curvature,
                p.quadrature,
            ),
        )
        # the rope's per-step state (element tables, mass blocks of the current lengths)
        object.__setattr__(self, "_rope_ws", self.rope.workspace())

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

    # ------------------------------------------------------------- kinematics
    def track_at(self, t: float):
        """(X_P + sheave offset, J, dJ/dx, X_P', (x, xd, xdd)) at t: everything of the
        trolley point that depends on t only (memoised for the last t; read-only)."""
        cache = self._track_cache
        if cache[0] == t:
            return cache[1]
        x, xd, xdd = self.parts.trolley_law(t)
        st = self.parts.structure
        if hasattr(st, "track_frame"):  # all four in one go (fewer track look-ups)
            X, J, dJ, dX = st.track_frame(float(x))
        else:
            X, J, dJ = st.track_jacobian(float(x))
            dX = st.track_tangent(float(x))
        out = (X + np.asarray(self.parts.sheave_offset), J, dJ, dX, (x, xd, xdd))
        cache[0], cache[1] = t, out
        return out

    def rope_length_at(self, t: float):
        """The free-length law (L, Ld, Ldd) at t (memoised for the last t: a step, its
        remeshing check, work meter and recorder all evaluate it at the same t)."""
        cache = self._length_cache
        if cache[0] != t:
            cache[1] = self.parts.rope_length(t)
            cache[0] = t
        return cache[1]

    def trolley_point(self, t: float, eta: np.ndarray):
        """r_P [m], J (3, n_s), dJ/dx, X_P' and the trolley law (x, xd, xdd) at t."""
        X0, J, dJ, dX, law = self.track_at(t)
        return X0 + J @ eta, J, dJ, dX, law

    def rope_mass_band(self, t: float):
        """(mass blocks, point-mass diagonal, their sum in band storage) of the rope at t;
        the band matrix is re-summed only when ``mass_blocks`` hands out new arrays
        (the element lengths changed). Read-only."""
        Mb, pm = self._rope_ws.mass_blocks(t)
        cache = self._mass_band_cache
        if cache[0] is not Mb:
            abM = band_storage(self.rope.ndof)
            add_chain_blocks(abM, Mb, 1.0, CHAIN_BANDWIDTH)
            add_band_diagonal(abM, pm, 1.0, CHAIN_BANDWIDTH)
            abM.flags.writeable = False
            cache[0], cache[1] = Mb, abM
        return Mb, pm, cache[1]

    def structure_terms(self):
        """(omega^2, 2 zeta omega, f_gravity) of the modes and the gravity vector g, as
        float arrays (made once per model; read-only)."""
        if self._struct_terms[0] is None:
            st = self.parts.structure
            terms = (
                np.asarray(st.omega, float) ** 2,
                2.0 * np.asarray(st.zeta, float) * np.asarray(st.omega, float),
                np.array(st.f_gravity, float),
                np.array(self.parts.gravity, float),
            )
            for x in terms:
                x.flags.writeable = False
            self._struct_terms[0] = terms
        return self._struct_terms[0]

    def constraint_jacobian(self, J: np.ndarray) -> np.ndarray:
        """Phi_x = [-J, I_Q] (3, ndof) dense, of the track Jacobian J (3, n_s); without
        structure modes (J empty) the same array every time (read-only)."""
        n = self.n_struct
        if n == 0 and self._rigid_G[0] is not None:
            return self._rigid_G[0]
        G = np.zeros((3, self.ndof))
        G[:, :n] = -J
        G[:, n : n + 3] = np.eye(3)
        if n == 0:
            G.flags.writeable = False
            self._rigid_G[0] = G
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
        return sp.csr_matrix(sp.block_diag([Ms, self._rope_ws.mass(t)]))

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        eta, q = self.split(x)
        etad, qd = self.split(v)
        st = self.parts.structure
        n = self.n_struct
        fr = self._rope_ws.forces(t, q, qd, load_factor)
        k = st.omega**2
        c = 2.0 * st.zeta * st.omega
        Fs = k * eta + c * etad - load_factor * st.f_gravity
        Ks = sp.diags(k) if n else sp.csr_matrix((0, 0))
        Cs = sp.diags(c) if n else sp.csr_matrix((0, 0))
        mT = self.parts.trolley_mass
        if mT > 0 and n:
            _, J, dJ, dX, (_xT, xd, xdd) = self.trolley_point(t, eta)
            g = np.asarray(self.parts.gravity)
            Fs = Fs + mT * J.T @ (2 * dJ @ etad * xd + (dX + dJ @ eta) * xdd - load_factor * g)
            Ks = Ks + sp.csr_matrix(mT * xdd * J.T @ dJ)
            Cs = Cs + sp.csr_matrix(2 * mT * xd * J.T @ dJ)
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
        jac[:, :n] = -J
        jac[:, n : n + 3] = np.eye(3)
        gamma = (dX + dJ @ eta) * xdd + 2.0 * xd * dJ @ etad
        return Constraints(q[:3] - rP, sp.csr_matrix(jac), gamma)

    # ------------------------------------------------------------- quantities
    def _top_shape(self, l0: float):
        """N_p, N_pp (1, 1, 4) at xi = 0 of a top element of length l0 (memoised for
        the last l0: the work meter asks at every step)."""
        cache = self._top_shape_cache
        if cache[0] != l0:
            l0 = float(l0)
            cache[1] = tuple(
                _TOP_POINT.shapes(f, l0).reshape(1, 1, 4)
                for f in (gen.shape_N_p_1, gen.shape_N_pp_1)
            )
            cache[0] = l0
        return cache[1]

    def energies(self, t: float, x: np.ndarray, v: np.ndarray) -> dict:
        """Energies [J]: rope (kinetic, gravity, strain incl. hook), structure (kinetic,
        strain + gravity potential in modal form), trolley kinetic and gravity."""
        eta, q = self.split(x)
        etad, qd = self.split(v)
        st = self.parts.structure
        e = self._rope_ws.energies(t, q, qd)
        out = {
            "rope_kinetic": e["kinetic"],
            "rope_gravity": e["gravity"],
            "rope_strain": e["strain"],
        }
        out["structure_kinetic"] = 0.5 * float(etad @ etad)
        out["structure_potential"] = float(0.5 * eta @ (st.omega**2 * eta) - st.f_gravity @ eta)
        mT = self.parts.trolley_mass
        rP, J, dJ, dX, (_xT, xd, _xdd) = self.trolley_point(t, eta)
        vP = J @ etad + (dX + dJ @ eta) * xd
        out["trolley_kinetic"] = 0.5 * mT * float(vP @ vP)
        out["trolley_gravity"] = -mT * float(np.asarray(self.parts.gravity) @ rP)
        out["total"] = sum(out.values())
        return out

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
        eta, q = self.split(x)
        etad, qd = self.split(v)
        st = self.parts.structure
        _, J, dJ, dX, (_xT, xd, xdd_T) = self.trolley_point(t, eta)
        F = -np.asarray(lam, float)
        tangent = dX + dJ @ eta
        p_trolley = float(F @ tangent) * xd
        mT = self.parts.trolley_mass
        if mT > 0:
            etadd = np.zeros_like(eta) if xdd is None else self.split(xdd)[0]
            aP = J @ etadd + 2 * xd * dJ @ etad + tangent * xdd_T
            p_trolley += mT * float((aP - np.asarray(self.parts.gravity)) @ tangent) * xd
        s, sd, _, _ = self._rope_ws.material_state(t)
        sec = self.rope.section
        Na, Nb = self._top_shape(s[1] - s[0])
        p_hoist = _hoist_power(
            q,
            qd,
            F,
            float(sd[0]),
            Na[0, 0],
            Nb[0, 0],
            sec.EA,
            sec.EI,
            sec.rhoA,
            self.structure_terms()[3],
            2.0 if self.parts.curvature == "paper" else 3.0,
            sec.slack,
        )
        damping = float(etad @ (2.0 * st.zeta * st.omega * etad)) if self.n_struct else 0.0
        return {"trolley": p_trolley, "hoist": p_hoist, "structure_damping": damping}

    def energy_account(self, s) -> tuple[float, float, dict]:
        """(E, E_moving, P) of state s: the total mechanical energy [J], the energy in
        motion and rope strain [J] (kinetic + rope strain, gravity excluded: its level is
        arbitrary) and the drives' powers [W] (``drive_power``), for
        ``step_energy_excess`` and the work meter."""
        e = self.energies(s.t, s.q, s.v)
        p = self.drive_power(s.t, s.q, s.v, s.lam, s.qdd)
        moving = (
            e["rope_kinetic"] + e["structure_kinetic"] + e["trolley_kinetic"] + e["rope_strain"]
        )
        return e["total"], moving, p

    @staticmethod
    def step_energy_excess(a0, a1, h: float) -> tuple[float, float]:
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

        def net(p):
            return p["trolley"] + p["hoist"] - p["structure_damping"]

        W = 0.5 * h * (net(a0[2]) + net(a1[2]))
        return a1[0] - a0[0] - W, ENERGY_CHECK_TOL * (a0[1] + a1[1] + abs(W)) + 1.0

    def step_energy_check(self, s0, s1) -> tuple[float, float]:
        """(excess, bound) [J] of the step from state s0 to s1 (``step_energy_excess``)."""
        return self.step_energy_excess(
            self.energy_account(s0), self.energy_account(s1), s1.t - s0.t
        )


# relative tolerance of CraneModel.step_energy_check. Measured on the 8 flexible
# random-action episodes (7434 checked steps): the spurious roots are 1e5-4e5 J against
# bounds of 1e3-4e3 J (~100x), so the check separates them with a wide margin; in
# slack phases some steps also gain 10-100 J, near the bound, at every step size down to
# 0.05/64 s (the stiff slack-taut switching of docs/crane.md): the check does not cure
# those, it only ends such a run with a clear error instead of a diverged one.
ENERGY_CHECK_TOL = 1e-2


@njit(cache=True)
def _saddle_residual_fused(rope, Mm, pm, k, c, fg, X0, J, qdd, q, v, lam, bp, R, K, C):
    """``CraneStepOperator.saddle_residual`` without a trolley mass, in one compiled call:

        R = [M qdd + F + Phi_q^T lambda; Phi / beta'],   Phi_q = [-J, I_Q],
        F = [omega^2 eta + 2 zeta omega eta' - f_g;  F_rope(q, q')],
        Phi = r_Q - (X_P + J eta)

    (the rope's forces by ``chain_forces_kernel`` into K, C when they are not empty; its
    M qdd from the scalar mass blocks Mm ⊗ I3 plus the point masses pm). Returns
    max(max |F|, max |M qdd|) and max |x| (the inputs of ``newton.force_scale``), as
    ``dynamics._saddle_residual`` does."""
    ns = k.shape[0]
    nr = pm.shape[0]
    n = ns + nr
    Fr = np.empty(nr)
    chain_forces_kernel(q[ns:], v[ns:], rope, Fr, K, C)
    Mr = chain_kron_matvec(Mm, pm, qdd[ns:])
    fmax = 0.0
    qmax = 0.0
    for i in range(ns):
        F = k[i] * q[i] + c[i] * v[i] - fg[i]
        acc = 0.0
        for r in range(3):
            acc += -J[r, i] * lam[r]
        R[i] = qdd[i] + F + acc
        fmax = max(fmax, abs(F), abs(qdd[i]))
        qmax = max(qmax, abs(q[i]))
    for i in range(nr):
        acc = lam[i] if i < 3 else 0.0
        R[ns + i] = Mr[i] + Fr[i] + acc
        fmax = max(fmax, abs(Fr[i]), abs(Mr[i]))
        qmax = max(qmax, abs(q[ns + i]))
    for r in range(3):
        rP = X0[r]
        for i in range(ns):
            rP += J[r, i] * q[i]
        R[n + r] = (q[ns + r] - rP) / bp
    return fmax, qmax


class CraneStepOperator:
    """The crane's equations at the end time t of a step, for Newton (``StepOperator``).

    Same residual and Jacobian as ``CraneModel.mass`` / ``forces`` / ``constraints``,
    kept in structured form: the rope's tangents as element blocks (banded), the
    structure's as diagonals (plus the trolley mass's rank-3 terms), the constraint as
    3 dense rows; ``jacobian`` hands them to ``integrate.linear.BorderedBandedSolver``.
    What depends on t only (rope mass, trolley point and its Jacobian) is computed once.
    """

    def __init__(self, model: CraneModel, t: float):
        self.model, self.t = model, t
        rope = model.rope
        self.ns, self.nr = model.n_struct, rope.ndof
        _, self.pm, self.abM = model.rope_mass_band(t)
        self.Mm = model._rope_ws.mass_scalar_blocks(t)
        self.X0, self.J, self.dJ, self.dX, (self.xT, self.xd, self.xdd) = model.track_at(t)
        self.k, self.c, self.fg, self.g = model.structure_terms()
        self.mT = float(model.parts.trolley_mass) if self.ns else 0.0
        self.G = model.constraint_jacobian(self.J)
        self._rope_forces = model._rope_ws.forces_at(t)
        self._K = self._C = None

    def mass_times(self, qdd):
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

    def _structure_forces(self, eta, etad):
        Fs = self.k * eta + self.c * etad - self.fg
        if self.mT > 0:
            J, dJ, mT = self.J, self.dJ, self.mT
            Fs = Fs + mT * J.T @ (
                2 * dJ @ etad * self.xd + (self.dX + dJ @ eta) * self.xdd - self.g
            )
        return Fs

    def forces(self, x, v):
        ns = self.ns
        eta, q = x[:ns], x[ns:]
        etad, qd = v[:ns], v[ns:]
        Fr, Kb, Cb = self._rope_forces(q, qd)
        abK = band_storage(self.nr)
        add_chain_blocks(abK, Kb, 1.0, CHAIN_BANDWIDTH)
        self._K, self._C = abK, Cb

        def kmax():  # max |K|, for the round-off floor: only the convergence test needs it
            return max(self._structure_absmax(), float(chain_absmax(abK, CHAIN_BANDWIDTH)))

        return self._with_structure(eta, etad, Fr), kmax

    def _structure_absmax(self) -> float:
        """max |K_s| of the structure's tangent (diag omega^2, plus the trolley mass's
        m_T x_T'' J^T J' when there is one)."""
        if self.mT > 0:
            J, dJ, mT = self.J, self.dJ, self.mT
            return float(np.max(np.abs(np.diag(self.k) + mT * self.xdd * J.T @ dJ)))
        return float(np.max(np.abs(self.k))) if self.ns else 0.0

    def saddle_residual(self, qdd, x, v, lam, bp, tangent):
        """The step residual R = [M qdd + F + Phi_q^T lambda; Phi / beta'] at the iterate
        (qdd, x, v, lam) in one compiled call, with (as ``dynamics._saddle_residual``)
        max(max |F|, max |M qdd|), max |x| and, with the tangent, the function giving
        max |K| (``forces``); None where only the general path applies (a trolley mass,
        rope damping), and ``dynamics`` then composes ``mass_times`` / ``forces`` /
        ``constraints``."""
        rf = self._rope_forces
        if self.mT > 0 or not rf.valid:
            return None
        ne = self.Mm.shape[0]
        moving = rf.data.act.size > 0
        K = np.zeros((ne, 12, 12)) if tangent else _NO_BLOCKS
        C = np.zeros((ne, 12, 12)) if tangent and moving else _NO_BLOCKS
        R = np.empty(x.shape[0] + 3)
        fmax, qmax = _saddle_residual_fused(
            rf.data,
            self.Mm,
            self.pm,
            self.k,
            self.c,
            self.fg,
            self.X0,
            self.J,
            qdd,
            x,
            v,
            lam,
            bp,
            R,
            K,
            C,
        )
        if not tangent:
            return R, fmax, qmax, None
        abK = band_storage(self.nr)
        add_chain_blocks(abK, K, 1.0, CHAIN_BANDWIDTH)
        self._K, self._C = abK, (C if moving else None)

        def kmax():  # max |K|, for the round-off floor: only the convergence test needs it
            return max(self._structure_absmax(), float(chain_absmax(abK, CHAIN_BANDWIDTH)))

        return R, fmax, qmax, kmax

    def residual_forces(self, x, v):
        """F of ``forces`` without the tangents (a residual check; the tangents of the
        last ``forces`` call are kept)."""
        ns = self.ns
        eta, q = x[:ns], x[ns:]
        etad, qd = v[:ns], v[ns:]
        Fr, _, _ = self._rope_forces(q, qd, False)
        return self._with_structure(eta, etad, Fr)

    def _with_structure(self, eta, etad, Fr):
        """[F_s; F_r]: the rope's forces Fr behind the structure's (Fr itself when there
        are no structure modes)."""
        if self.ns == 0:
            return Fr
        return np.concatenate([self._structure_forces(eta, etad), Fr])

    def constraints(self, x, v):
        rP = self.X0 + self.J @ x[: self.ns] if self.ns else self.X0  # rigid track: X0
        return x[self.ns : self.ns + 3] - rP, self.G

    def jacobian(self, gp, bp):
        ab = np.empty(self.abM.shape, order="F")
        band_newton_matrix(
            self.abM,
            self._K,
            bp,
            _NO_BLOCKS if self._C is None else self._C,
            gp,
            CHAIN_BANDWIDTH,
            ab,
        )
        d = 1.0 + gp * self.c + bp * self.k
        U = W = None
        if self.mT > 0:
            U = self.J.T
            W = self.mT * (self.J + (2.0 * gp * self.xd + bp * self.xdd) * self.dJ)
        return BorderedBandedSolver(
            d,
            np.asfortranarray(ab),
            self.G[:, : self.ns],
            self.G[:, self.ns :],
            U,
            W,
            leading_rows=True,
        )
