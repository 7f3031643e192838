"""A rope hoisted by the winch drum: the drum angle as a coordinate of the rope's DAE.

The rope hangs from a fixed sheave point X_S (its top node Q tied to it by three
Lagrange multipliers, as the crane ties it to the trolley), the hook mass on its bottom
node. With the prescribed hoist of today (``system/rope.py``) the top node's material
coordinate is a known s_top(t). Here it is the drum's:

    s_top = s_top,0 + (r / n) phi,   s_top' = (r / n) phi',   s_top'' = (r / n) phi''  (C1)

(n falls: the drum reels in r phi of rope, each fall shortens by r phi / n; the modelled
rope is then the bundle of the n falls, n EA and n rhoA, and the line tension at the
drum is its top force / n). The coordinates are x = [q (6 per node), phi] (on the crane
[eta, q, phi]); the equations are the rope's (``cable.element.chain_forces_kernel``:
elastic + ALE + gravity, with the material state (C1)) and the drum's (W1) of
``system/winch.py``,

    J phi'' - tau(t, phi, phi') + tau_brake(t, phi') + r T(q, s_top) = 0,

T = N(eps) / n with N the axial force at the top of the rope (xi = 0 of the top element,
the rope's one axial law ``cable.element.axial_force``). Both are solved together in each
Newton iteration of generalized-alpha (``integrate.dynamics``), with the exact
Jacobian in (q'', phi'', lambda) (docs/winch.md).

Tangent of the rope's forces in the material state. Only the top element [s_top, s_1]
depends on s_top (node 1 and below are Lagrangian). Its residual is

    R_0 = rhoA (M(l) ⊗ I) q0'' + rhoA [2 G1(l) s' q0' + (H11(l) s'^2 + G1(l) s'') q0]
          + Q_el(q0; l) - rhoA f(l) ⊗ g,          l = s_1 - s_top,

so dR_0/ds'' = rhoA G1 q0, dR_0/ds' = rhoA (2 G1 q0' + 2 H11 s' q0), dR_0/ds_top =
-dR_0/dl. Every table is homogeneous in l: N_k (k = 1, 3) is dimensionless, N_k
(k = 2, 4, the gradient slots) is a length, each d/ds divides by a length and dp = l dxi
multiplies by one, so an entry of M, G1, H11, f has the degree 1 + e_k + e_j - n_s
(e = [0, 1, 0, 1], n_s the number of s-derivatives; the generated polynomials are
monomials, ``cable/_generated.py``) and dX/dl = deg X / l exactly. For the elastic forces,
N_p,k = (e_k - 1) N_p,k / l and N_pp,k = (e_k - 2) N_pp,k / l under d/dl at fixed xi,
so (``_top_length_derivative``)

    dQ_el,k/dl = sum_g w [N_p,k g_a + N_pp,k g_b]
               + sum_g w l [dN_p,k g_a + dN_pp,k g_b + N_p,k (H_aa da + H_ab db)
                            + N_pp,k (H_ab^T da + H_bb db)],

g_a = dW/da, g_b = dW/db, H the Hessian blocks of W (``element._point_hessian``),
da = sum dN_p,j q_j, db = sum dN_pp,j q_j. The same for T: dT/dl = N'(eps) a/|a| . da
at xi = 0. Finite differences check every block (tests/winch/test_tangent.py).

This is a path of its own, not the crane's: the step operator (``integrate.system.
StepOperator``) assembles the Jacobian densely and factorises it with LAPACK (the crane's
banded, bordered solver of ``system/crane.py`` does not take the drum's row and column
yet); off the crane the sheave is fixed, on it the trolley point on the deforming jib
(with a reeving the crane's compliant constraint r_Q - r_C - c lambda = 0, the runs'
stretch and pull on the jib). Sheave friction makes the line tension rho_w(omega) N
(``WinchRope.line_ratio``, docs/winch.md). With a ``RemeshRule`` the top element is split and
merged after each step as the crane's rope is (``rope.split_top`` / ``merge_top``);
within a step it must stay longer than zero (an error says so). docs/winch.md states what is left.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numba import njit

from ..cable import _generated as gen
from ..cable.assembly import gather, kron_i3, scatter
from ..cable.element import (
    LengthTables,
    PointRule,
    Quadrature,
    _point_hessian,
    _point_partials,
    axial_force,
)
from ..cable.model import Cable, _energy_sums
from ..cable.section import CableSection
from ..constants import GRAVITY_VECTOR
from ..integrate.dynamics import State, StepStats
from ..integrate.linear import DenseLU, chain_kron_matvec
from ..integrate.newton import NewtonOptions
from ..integrate.residual import saddle_residual
from ..integrate.scheme import AlphaScheme
from ..integrate.system import ConvergenceError, Prescribed
from .crane import (
    CraneModel,
    CraneParts,
    _hoist_power,
    structure_forces,
)
from .drive_run import observed_outputs
from .reeving import Reeving, SheaveFriction
from .rope import RemeshRule, RopeMesh, remesh_top_block
from .simulation import static_start
from .winch import DrumTorques, WinchDrive

_E = np.array([0.0, 1.0, 0.0, 1.0])  # 1 for the gradient slots of an element's 4 nodal vectors
# degrees in l of the tables (module docstring): M: 1 + e_k + e_j, G1: e_k + e_j,
# H11: e_k + e_j - 1, f: 1 + e_k
_DEG_M = 1.0 + _E[:, None] + _E[None, :]
_DEG_G = _E[:, None] + _E[None, :]
_DEG_H = _DEG_G - 1.0
_DEG_F = 1.0 + _E
_TOP = PointRule(np.zeros(1))
_EMPTY = np.zeros(0)
_NONE = Prescribed(np.zeros(0, dtype=int), np.zeros(0), np.zeros(0), np.zeros(0))


@njit(cache=True)
def _top_length_derivative(q0, Na, Nb, wl, EA, EI, m, slack, out):
    """out (4, 3) += l dQ_el/dl [N] of one element at fixed nodal vectors q0 (4, 3) for
    one Gauss rule (Na, Nb (ng, 4) = N_p, N_pp at the points, wl (ng,) = weights x l),
    from the homogeneity of the shape functions in l (module docstring)."""
    ng = wl.shape[0]
    a = np.empty(3)
    b = np.empty(3)
    da = np.empty(3)
    db = np.empty(3)
    ga = np.empty(3)
    gb = np.empty(3)
    Haa = np.empty((3, 3))
    Hab = np.empty((3, 3))
    Hbb = np.empty((3, 3))
    dNa = np.empty(4)
    dNb = np.empty(4)
    for g in range(ng):
        # l dN/dl at fixed xi (homogeneity); every term below is l x its d/dl, the caller
        # divides by l once
        for k in range(4):
            dNa[k] = Na[g, k] * (k % 2 - 1.0)
            dNb[k] = Nb[g, k] * (k % 2 - 2.0)
        for i in range(3):
            a[i] = b[i] = da[i] = db[i] = 0.0
            for k in range(4):
                a[i] += Na[g, k] * q0[k, i]
                b[i] += Nb[g, k] * q0[k, i]
                da[i] += dNa[k] * q0[k, i]
                db[i] += dNb[k] * q0[k, i]
        c = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
        d = b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
        e = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
        _, Wc, Wd, We, Wcc, Wcd, Wce, Wee = _point_partials(c, d, e, EA, EI, m, slack)
        _point_hessian(a, b, Wc, Wd, We, Wcc, Wcd, Wce, Wee, Haa, Hab, Hbb)
        for i in range(3):
            ga[i] = 2.0 * Wc * a[i] + We * b[i]
            gb[i] = 2.0 * Wd * b[i] + We * a[i]
        w = wl[g]
        for k in range(4):
            for i in range(3):
                dga = 0.0
                dgb = 0.0
                for j in range(3):
                    dga += Haa[i, j] * da[j] + Hab[i, j] * db[j]
                    dgb += Hab[j, i] * da[j] + Hbb[i, j] * db[j]
                # l d(w l)/dl = w l: the first term
                out[k, i] += w * (Na[g, k] * ga[i] + Nb[g, k] * gb[i]) + w * (
                    dNa[k] * ga[i] + dNb[k] * gb[i] + Na[g, k] * dga + Nb[g, k] * dgb
                )


def elastic_length_derivative(
    tables: LengthTables, q0: np.ndarray, section: CableSection, curvature: str
) -> np.ndarray:
    """dQ_el/dl (4, 3) [N/m] of element 0 of ``tables`` at its nodal vectors q0 (4, 3),
    both Gauss rules (axial with EA, bending with EI)."""
    law = tables.law(section.EA, section.EI, curvature, section.slack)
    l = float(tables.l[0])
    out = np.zeros((4, 3))
    q0 = np.ascontiguousarray(q0, dtype=float)
    for Na, Nb, wl, EA, EI in (
        (tables.Na_a[0], tables.Nb_a[0], tables.wl_a[0], law.EA, 0.0),
        (tables.Na_b[0], tables.Nb_b[0], tables.wl_b[0], 0.0, law.EI),
    ):
        if EA == 0.0 and EI == 0.0:
            continue
        _top_length_derivative(
            q0,
            np.ascontiguousarray(Na),
            np.ascontiguousarray(Nb),
            np.ascontiguousarray(wl),
            EA,
            EI,
            law.m,
            law.slack,
            out,
        )
    # every term of the loop is l dX/dl (w = wl / l times l): one division here
    return out / l


@dataclass(frozen=True)
class WinchRope:
    """The rope on a fixed sheave, hoisted by a winch drum (SI; module docstring).

    mesh: the rope's Lagrangian nodes (``RopeMesh``; s_top = 0 at phi = 0); sheave (3,)
    [m] the rope's top point; hook_mass [kg] on the bottom node (all of it); falls n: the
    rope is the bundle of n parallel falls (section: n EA, n EI, n rhoA, as
    ``Reeving.bundle_section``), its material coordinate per fall (C1), the line tension
    its top force / n (on the crane n is the reeving's, ``on_crane``); rule:
    the top element's split/merge rule (``RemeshRule``, as the crane's rope: ``run``
    splits or merges after a step), None: no remeshing; friction: the sheaves'
    efficiency (``reeving.SheaveFriction``) on the rope's way from the dead end over the
    n - 1 sheaves between the falls and the lead sheave to the drum, so that the drum
    feels the line pull rho_w(u) N of ``line_ratio`` (docs/winch.md, "Sheave friction");
    None: frictionless (T = N / n, the same operations as before)."""

    mesh: RopeMesh
    section: CableSection
    winch: WinchDrive
    hook_mass: float
    sheave: tuple[float, float, float] = (0.0, 0.0, 0.0)
    falls: int = 1
    gravity: tuple[float, float, float] = GRAVITY_VECTOR
    curvature: str = "paper"
    quadrature: Quadrature = Quadrature()
    rule: RemeshRule | None = None
    crane: CraneParts | None = None
    friction: SheaveFriction | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.falls, int) and self.falls >= 1):
            raise ValueError(f"falls = {self.falls!r}: must be an integer >= 1")
        rv = None if self.crane is None else self.crane.reeving
        if self.crane is not None and self.falls != (1 if rv is None else rv.falls):
            # on the crane the reeved falls load the jib through the runs' compliant
            # constraint of the reeving (system/reeving.py): the falls are its
            raise ValueError(
                f"falls = {self.falls}: on the crane the falls are the reeving's "
                f"({1 if rv is None else rv.falls}): n > 1 needs the reeving ([hoist] "
                "reeving, docs/winch.md)"
            )
        if rv is not None and self.friction is not None:
            raise ValueError(
                "winch on the reeved crane: the sheave friction is the reeving's "
                "(hoist.sheave_efficiency), not a friction of its own"
            )
        if not (np.isfinite(self.hook_mass) and self.hook_mass >= 0):
            raise ValueError(f"hook_mass = {self.hook_mass!r}: must be >= 0 [kg]")
        if self.section.damping != 0:
            raise ValueError("winch: rope Kelvin-Voigt damping is not in the winch's path yet")
        p = self.crane
        if p is None:
            return
        missing = [
            name
            for name, on in (
                ("a trolley mass", p.trolley_mass > 0),
                ("slewing", p.slew_law is not None),
                ("wind on the rope", p.aero is not None),
                ("wind on the structure", p.structure_wind is not None),
            )
            if on
        ]
        if missing:
            raise ValueError(
                f"winch on the crane: {', '.join(missing)} is not in the winch's path yet "
                "(docs/winch.md)"
            )
        L0 = float(p.rope_length(0.0)[0])
        if abs(L0 - self.mesh.s_end) > 1e-9 * max(1.0, L0):
            raise ValueError(
                f"winch on the crane: the rope length law starts at {L0:g} m but the mesh is "
                f"{self.mesh.s_end:g} m long (s_top = 0 at the start)"
            )

    @classmethod
    def on_crane(
        cls, parts: CraneParts, mesh: RopeMesh, winch: WinchDrive, falls: int | None = None
    ) -> WinchRope:
        """The winch driving the crane's rope (its section, hook, gravity, element rules
        and remeshing from ``parts``); the trolley and the structure as in ``parts``,
        the rope length law only for the static start (at rest). With a reeving
        (``parts.reeving``) the rope is the falls' bundle, the falls n are the reeving's,
        its runs are the compliant trolley constraint of the crane
        (``CraneWorkspace.constraint_track`` / ``constraint_compliance``) and its sheave
        efficiency shapes the line pull at the drum (docs/winch.md)."""
        if falls is None:
            falls = 1 if parts.reeving is None else parts.reeving.falls
        return cls(
            mesh,
            parts.section,
            winch,
            parts.hook_mass,
            falls=falls,
            gravity=parts.gravity,
            curvature=parts.curvature,
            quadrature=parts.quadrature,
            rule=parts.rule,
            crane=parts,
        )

    @property
    def n_nodes(self) -> int:
        return self.mesh.n_elements + 1

    @property
    def ns(self) -> int:
        """The structure's modal coordinates in front of the rope's (0: fixed sheave)."""
        return 0 if self.crane is None else int(self.crane.structure.n)

    @property
    def ndof(self) -> int:
        """The structure's modes, 6 per rope node, the drum angle."""
        return self.ns + 6 * self.n_nodes + 1

    @property
    def ratio(self) -> float:
        """ds_top / dphi = r / n [m/rad]."""
        return self.winch.drum_radius / self.falls

    @property
    def reeving(self) -> Reeving | None:
        return None if self.crane is None else self.crane.reeving

    @property
    def frictionless(self) -> bool:
        rv = self.reeving
        if rv is not None:
            return rv.efficiency == 1.0
        return self.friction is None or self.friction.frictionless

    def sheave_speeds(self, omega: float) -> np.ndarray:
        """The rope's speeds over the n sheaves [m/s] (positive towards the drum) at the
        drum speed omega [rad/s]: the falls shorten at u = (r/n) omega, so the sheave after
        fall k passes k u (k = 1..n; k = n: the lead sheave to the drum)."""
        return np.arange(1, self.falls + 1) * (self.ratio * omega)

    def line_ratio(self, omega: float, trolley_rate: float = 0.0) -> tuple[float, float]:
        """(rho_w, d rho_w / d omega [s/rad]): the line pull at the drum over the bundle's
        top force N, at the drum speed omega [rad/s]: the last segment's ratio of the sheave
        chain (``SheaveFriction.chain``, the n falls summing to N). Steady hoisting:
        rho_w = 1 / sum_{i=1}^n eta^i; frictionless 1/n. On the reeved crane the chain is
        the reeving's (``Reeving.tension_ratios``: the dead-end sheave, the falls' sheaves,
        the trolley's first sheave and the root sheave; trolley_rate x_T' [m/s]), steady
        hoisting with the trolley standing rho_w = 1 / (eta sum_{i=1}^n eta^i)."""
        n = self.falls
        if self.frictionless:
            return 1.0 / n, 0.0
        rv = self.reeving
        if rv is not None:
            rho_, drho_du, _ = rv.tension_ratios(self.ratio * omega, trolley_rate)
            return float(rho_[-1]), float(drho_du[-1]) * self.ratio
        assert self.friction is not None
        rho, drho = self.friction.chain(self.sheave_speeds(omega), slice(0, n))
        # d w_k / d omega = k r / n
        dw = np.arange(1, n + 1) * self.ratio
        return float(rho[-1]), float(drho[-1] @ dw)

    def friction_power(self, N: float, omega: float, trolley_rate: float = 0.0) -> float:
        """P_f = sum_k (T_{k+1} - T_k) w_k [W] of the sheave chain at the bundle's top
        force N [N] and drum speed omega [rad/s] (>= 0; equal to r omega (T_w - N/n) with
        the trolley standing, ``Reeving.friction_power`` on the reeved crane)."""
        if self.frictionless:
            return 0.0
        rv = self.reeving
        if rv is not None:
            return rv.friction_power(N, -self.ratio * omega, trolley_rate)
        assert self.friction is not None
        w = self.sheave_speeds(omega)
        rho = self.friction.chain(w, slice(0, self.falls))[0]
        return float(N * (np.diff(rho) @ w))

    def material(self, phi: float, omega: float, alpha: float) -> tuple[np.ndarray, ...]:
        """(s, s', s'', l) of the nodes [m, m/s, m/s^2] and element lengths [m] at the
        drum's angle, speed and acceleration (C1)."""
        s = np.concatenate([[self.ratio * phi], np.asarray(self.mesh.s_fixed, float)])
        sd = np.zeros_like(s)
        sdd = np.zeros_like(s)
        sd[0], sdd[0] = self.ratio * omega, self.ratio * alpha
        return s, sd, sdd, np.diff(s)

    def system(self) -> WinchRopeSystem:
        """A fresh system (the per-run data) of this model."""
        return WinchRopeSystem(self)

    def static_state(
        self, crane_state: State | None = None, options: NewtonOptions = NewtonOptions()
    ) -> tuple[State, WinchRopeSystem]:
        """The hung rope at rest with the drum held (phi = 0) by the motor's holding
        torque tau_0 = r T_0 (bumpless start): (state, system). On the crane: the crane's
        static start (``simulation.static_start`` with ``options``, or ``crane_state``
        when given: that start) with the drum appended."""
        if self.crane is not None:
            st = crane_state
            if st is None:
                st = static_start(CraneModel(self.crane, self.mesh), options=options)
            sys_ = self.system()
            x = np.concatenate([st.q, [0.0]])
            zero = np.zeros_like(x)
            op = sys_.step_operator(0.0)
            op.evaluate(zero, x, zero, st.lam, 1.0, tangent=False)
            sys_.tau0 = self.winch.drum_radius * op.last_tension
            qdd = np.concatenate([st.qdd, [0.0]])
            return State(0.0, x, zero.copy(), qdd, qdd.copy(), st.lam.copy()), sys_
        nn = self.n_nodes
        s = np.concatenate([[0.0], np.asarray(self.mesh.s_fixed, float)])
        X = np.asarray(self.sheave, float)
        down = np.asarray(self.gravity, float) / np.linalg.norm(self.gravity)
        pos = X[None, :] + s[:, None] * down[None, :]
        cab = Cable(pos, np.repeat(down[None, :], nn, axis=0), s, self.section, self.curvature)
        cab.quadrature = self.quadrature
        cab.fix(0, position=True).add_point_mass(-1, self.hook_mass).set_gravity(self.gravity)
        q = cab.build().static_equilibrium()
        sys_ = self.system()
        x = np.concatenate([q, [0.0]])
        zero = np.zeros_like(x)
        op = sys_.step_operator(0.0)
        R = op.evaluate(zero, x, zero, np.zeros(3), 1.0, tangent=False)[0]
        lam = -R[:3]
        sys_.tau0 = self.winch.drum_radius * op.last_tension
        return State(0.0, x, zero.copy(), zero.copy(), zero.copy(), lam), sys_


class WinchRopeSystem:
    """The ``MechanicalSystem`` / ``StructuredSystem`` the integrator steps (the per-run
    data of a ``WinchRope``): the rope's length tables and the speed loop's reference
    (phi_0, Theta_0 [rad], tau_0 [N m], system/winch.py (W2))."""

    def __init__(self, model: WinchRope):
        self.model = model
        self.ndof = model.ndof
        self.tables = LengthTables(model.quadrature)
        self.phi0 = 0.0  # the speed loop's reference (W2): drum angle [rad],
        self.theta0 = 0.0  # commanded angle [rad] and torque [N m]
        self.tau0 = 0.0
        # the anti-windup's integral at the last step's end [N m] (None: not yet)
        self.integral_held: float | None = None
        # the crane's trolley point, track Jacobian and structure terms (memoised per t)
        self.crane = (
            None if model.crane is None else CraneModel(model.crane, model.mesh).workspace()
        )

    def prescribed(self, t: float) -> Prescribed:
        return _NONE

    def step_operator(self, t: float) -> WinchStepOperator:
        return WinchStepOperator(self, t)


@dataclass
class WinchTangent:
    """What ``WinchStepOperator.jacobian`` needs of one evaluation (``Tangent``)."""

    K: np.ndarray  # (ne, 12, 12) rope dF/dq
    C: np.ndarray  # (ne, 12, 12) rope dF/dq'
    M: np.ndarray  # (ne, 12, 12) rope element mass blocks (the hook mass apart)
    dR_ds: np.ndarray  # (12,) top element's residual in s_top, s_top', s_top''
    dR_dsd: np.ndarray
    dR_dsdd: np.ndarray
    dT_dq: np.ndarray  # (12,) line tension in the top element's coordinates [N/m]
    dT_ds: float  # [N/m]
    dT_domega: float  # [N s/rad]: sheave friction's dependence on the drum speed
    torques: DrumTorques
    G: np.ndarray  # (3, ndof) constraint Jacobian

    def absmax(self) -> float:
        return float(np.max(np.abs(self.K))) if self.K.size else 0.0


class WinchStepOperator:
    """The coupled rope + drum equations at the end time t of a step (``StepOperator``)."""

    def __init__(self, system: WinchRopeSystem, t: float):
        self.sys, self.t = system, t
        m = system.model
        self.m = m
        self.nr = 6 * m.n_nodes
        self.ns = ns = m.ns
        G = np.zeros((3, m.ndof))
        G[:, ns : ns + 3] = np.eye(3)
        self.X0 = np.asarray(m.sheave, float)
        self.J = np.zeros((3, 0))
        self.track: tuple | None = None
        self.comp = 0.0  # [m/N]: the runs' series compliance (reeved crane), 0: rigid
        self.trolley_rate = 0.0
        if system.crane is not None:
            ws = system.crane
            self.track = ws.track_at(t)
            self.trolley_rate = float(self.track[4][1])
            # reeved: r_C = X0 + (J + e_z a) eta and r_Q - r_C - c lambda = 0 (the runs'
            # stretch and their pull on the jib, docs/hoisting.md §2-3); else J, 0
            self.X0, self.J = ws.constraint_track(t)
            self.comp = ws.constraint_compliance(t)
            G[:, :ns] = -self.J
            self.k, self.c, _, _ = ws.structure_terms()
            self.fs = ws.structure_load(t)
        self.G = G
        self.pm = np.zeros(self.nr)
        self.pm.reshape(-1, 6)[-1, :3] = m.hook_mass
        self.last_tension = 0.0
        self.last_bundle = 0.0  # N [N], the bundle's top force of the last ``tension``

    # the protocol's composed path is not used: ``saddle_residual`` always answers
    def mass_times(self, qdd: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def forces(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, WinchTangent]:
        raise NotImplementedError

    def residual_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def constraints(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ns = self.ns
        return q[ns : ns + 3] - (self.X0 + self.J @ q[:ns]), self.G

    def tension(
        self, q: np.ndarray, l0: float, omega: float = 0.0
    ) -> tuple[float, float, np.ndarray, float, float]:
        """(T, N'(eps) / n, dT/dq0 (12,), dT/dl, dT/domega) of the line tension at the
        drum: the axial force N at the top of the rope (the modelled rope is the bundle of
        the n falls, reeve's convention: n EA, n rhoA, the hook whole at its end) over the
        falls, N / n, or with sheave friction rho_w(omega) N (``WinchRope.line_ratio``)."""
        sec = self.m.section
        n = float(self.m.falls)
        Np = _TOP.shapes(gen.shape_N_p_1, l0)[0]
        q0 = q[:12].reshape(4, 3)
        a = Np @ q0
        na = float(np.linalg.norm(a))
        N, dN = axial_force(na - 1.0, sec.EA, sec.slack)
        self.last_bundle = float(N)
        dT_domega = 0.0
        if self.m.frictionless:
            N, dN = N / n, dN / n
        else:
            rho, drho = self.m.line_ratio(omega, self.trolley_rate)
            N, dN, dT_domega = rho * N, rho * dN, drho * N
        u = a / na
        dT_dq = dN * np.outer(Np, u).ravel()
        dT_dl = dN * float(u @ (((_E - 1.0) * Np / l0) @ q0))
        return float(N), float(dN), dT_dq, dT_dl, float(dT_domega)

    def evaluate(
        self,
        qdd: np.ndarray,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, WinchTangent | None]:
        """R = [M q'' + F + Phi_q^T lambda; drum (W1); Phi / bp] at the iterate, the
        scales of ``residual.saddle_residual`` and (with ``tangent``) the tangents."""
        m, nr, sys_, ns = self.m, self.nr, self.sys, self.ns
        sec = m.section
        q, qd, qdd_r = x[ns : ns + nr], v[ns : ns + nr], qdd[ns : ns + nr]
        phi, omega, alpha = float(x[ns + nr]), float(v[ns + nr]), float(qdd[ns + nr])
        _s, sd, sdd, l = m.material(phi, omega, alpha)
        if not l[0] > 0.0:
            raise ConvergenceError(
                f"winch: the top rope element's length is {l[0]:.4g} m at t = {self.t:.6g} s "
                "(reeled in past node 1 within one step: a shorter step or a remesh rule)",
                t=self.t,
            )
        tab = sys_.tables.update(l)
        g = np.asarray(m.gravity, float)
        fext = scatter(sec.rhoA * tab.load[:, :, None] * g[None, None, :], m.n_nodes)
        fext.reshape(-1, 6)[:, :3] += self.pm.reshape(-1, 6)[:, :3] * g[None, :]
        data = tab.chain_data(
            sec,
            m.curvature,
            act=np.zeros(1, dtype=np.int64),
            sd=sd,
            sdd=sdd,
            fext=fext,
            load_factor=1.0,
        )
        Fr, K, C = LengthTables.chain_forces(
            np.ascontiguousarray(q), np.ascontiguousarray(qd), data, tangent
        )
        Mm = sec.rhoA * tab.mass4
        Mq_r = chain_kron_matvec(Mm, self.pm, np.ascontiguousarray(qdd_r))
        T, _dN, dT_dq, dT_dl, dT_dw = self.tension(q, float(l[0]), omega)
        self.last_tension = T
        w = m.winch
        tq = w.torques(self.t, phi, omega, sys_.phi0, sys_.tau0, sys_.theta0)
        J = w.inertia
        Fs = _EMPTY
        if self.track is not None:
            assert sys_.crane is not None
            Fs = structure_forces(sys_.crane, self.track, x[:ns], v[:ns], 1.0, None, self.fs)
        F = np.concatenate([Fs, Fr, [-tq.tau + tq.tau_brake + w.drum_radius * T]])
        Mq = np.concatenate([qdd[:ns], Mq_r, [J * alpha]])
        R = np.empty(m.ndof + 3)
        phi_c = self.constraints(x, v)[0]
        if self.comp:
            phi_c = phi_c - self.comp * np.asarray(lam, float)
        fmax, qmax = saddle_residual(Mq, F, self.G, np.asarray(lam, float), phi_c, bp, x, R)
        if not tangent:
            return R, fmax, qmax, None
        assert K is not None and C is not None
        # the top element's residual in the material state (module docstring)
        l0 = float(l[0])
        q0, qd0, qdd0 = q[:12].reshape(4, 3), qd[:12].reshape(4, 3), qdd_r[:12].reshape(4, 3)
        s1d, s1dd = float(sd[0]), float(sdd[0])
        M0, G1, H11, f0 = tab.mass4[0], tab.G1[0], tab.H11[0], tab.load[0]
        dR_dl = sec.rhoA * (
            (_DEG_M * M0 / l0) @ qdd0
            + 2.0 * s1d * (_DEG_G * G1 / l0) @ qd0
            + (s1d * s1d * (_DEG_H * H11 / l0) + s1dd * (_DEG_G * G1 / l0)) @ q0
            - np.outer(_DEG_F * f0 / l0, g)
        ) + elastic_length_derivative(tab, q0, sec, m.curvature)
        dR_dsd = sec.rhoA * (2.0 * G1 @ qd0 + 2.0 * s1d * H11 @ q0)
        dR_dsdd = sec.rhoA * (G1 @ q0)
        tan = WinchTangent(
            K=K,
            C=C,
            M=kron_i3(Mm),
            dR_ds=-dR_dl.ravel(),
            dR_dsd=dR_dsd.ravel(),
            dR_dsdd=dR_dsdd.ravel(),
            dT_dq=dT_dq,
            dT_ds=-dT_dl,
            dT_domega=dT_dw,
            torques=tq,
            G=self.G,
        )
        return R, fmax, qmax, tan

    def saddle_residual(
        self,
        qdd: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, WinchTangent | None]:
        return self.evaluate(qdd, q, v, lam, bp, tangent)

    def jacobian_matrix(self, tan: WinchTangent, gp: float, bp: float) -> np.ndarray:
        """d(R)/d(eta'', q'', phi'', lambda) (dense; the modes' rows, when on the crane,
        1 + gp 2 zeta omega + bp omega^2 on the diagonal): [[M + gp C + bp K, c_phi, G^T],
        [r bp dT/dq, j, 0], [G, 0, 0]] with the drum column c_phi = (r/n) (dR/ds''
        + gp dR/ds' + bp dR/ds) on the top element's rows and j = J + gp (dtau_b/domega
        - dtau/domega + r dT/domega) + bp (r (r/n) dT/ds - dtau/dphi)."""
        m, nr, ns = self.m, self.nr, self.ns
        w = m.winch
        n = m.ndof
        A = np.zeros((n + 3, n + 3))
        if ns:  # the modes: unit mass, diag(2 zeta omega), diag(omega^2)
            A[np.arange(ns), np.arange(ns)] = 1.0 + gp * self.c + bp * self.k
        blocks = tan.M + gp * tan.C + bp * tan.K
        for e in range(blocks.shape[0]):
            o = ns + 6 * e
            A[o : o + 12, o : o + 12] += blocks[e]
        A[ns + np.arange(nr), ns + np.arange(nr)] += self.pm
        d = ns + nr  # the drum's row and column
        A[ns : ns + 12, d] = m.ratio * (tan.dR_dsdd + gp * tan.dR_dsd + bp * tan.dR_ds)
        A[d, ns : ns + 12] = w.drum_radius * bp * tan.dT_dq
        tq = tan.torques
        A[d, d] = (
            w.inertia
            + gp * (tq.dbrake_domega - tq.dtau_domega + w.drum_radius * tan.dT_domega)
            + bp * (w.drum_radius * m.ratio * tan.dT_ds - tq.dtau_dphi)
        )
        A[:n, n:] = tan.G.T
        A[n:, :n] = tan.G
        if self.comp:  # the rows Phi / bp with Phi = ... - c lambda
            A[n + np.arange(3), n + np.arange(3)] = -self.comp / bp
        return A

    def jacobian(self, tan: WinchTangent, gp: float, bp: float) -> DenseLU:
        return DenseLU(self.jacobian_matrix(tan, gp, bp))


@dataclass(frozen=True)
class WinchRecord:
    """The winch's outputs at the output times (SI): t [s]; phi [rad], omega [rad/s]
    (drum angle and speed, + hoists), motor_speed [rad/s], motor_torque [N m] (motor
    side, tau / G), drum_torque [N m] (tau), motor_power [W] (tau omega), brake_torque
    [N m], brake (engaged), tension [N] (line tension at the top), hook_x, hook_z [m]
    (the hook node's x, z), trolley_power [W] (the trolley drive's power on the crane),
    structure_damping [W] (the modes' damping loss), energy [J] (rope kinetic + gravity
    + strain + drum kinetic), kinetic [J] (its kinetic part), hoist_flux [W]
    (the rope's energy inflow across the sheave minus r omega N/n, docs/winch.md),
    friction_power [W] (the sheaves' loss r omega (T - N/n), 0 frictionless),
    bundle_tension [N] (N, the bundle's top force),
    rope_length [m] (free length s_end - s_top), n_elements (the rope's); remeshes: the
    splits and merges of the run."""

    t: np.ndarray
    phi: np.ndarray
    omega: np.ndarray
    motor_speed: np.ndarray
    motor_torque: np.ndarray
    drum_torque: np.ndarray
    motor_power: np.ndarray
    brake_torque: np.ndarray
    brake: np.ndarray
    tension: np.ndarray
    hook_x: np.ndarray
    hook_z: np.ndarray
    trolley_power: np.ndarray
    structure_damping: np.ndarray
    energy: np.ndarray
    kinetic: np.ndarray
    hoist_flux: np.ndarray
    friction_power: np.ndarray
    bundle_tension: np.ndarray
    rope_length: np.ndarray
    n_elements: np.ndarray
    stats: StepStats
    remeshes: int = 0


def observe(system: WinchRopeSystem, s: State) -> dict[str, float]:
    """The winch's outputs (``WinchRecord``'s fields) of state s."""
    m = system.model
    nr, ns = 6 * m.n_nodes, m.ns
    sec = m.section
    w = m.winch
    q, qd = s.q[ns : ns + nr], s.v[ns : ns + nr]
    d = ns + nr
    phi, omega, alpha = float(s.q[d]), float(s.v[d]), float(s.qdd[d])
    _s, sd, _sdd, l = m.material(phi, omega, alpha)
    tab = LengthTables(m.quadrature).update(l)
    op = WinchStepOperator(system, s.t)
    T = op.tension(q, float(l[0]), omega)[0]
    N_top = op.last_bundle
    # the frictionless line tension N/n: the rope's flux is counted against it, the rest
    # of the drum's load r (T - N/n) omega is the sheaves' loss (docs/winch.md)
    T0 = T if m.frictionless else N_top / m.falls
    tq = w.torques(s.t, phi, omega, system.phi0, system.tau0, system.theta0)
    g = np.asarray(m.gravity, float)
    pm = np.zeros(m.n_nodes)
    pm[-1] = m.hook_mass
    act = np.zeros(1, dtype=np.int64)
    P11, P12, P22 = tab.kinetic_matrices()
    Tk, Vg = _energy_sums(q, qd, tab.mass4, tab.load, g, act, sd, tab.G1, tab.G2, P11, P12, P22, pm)
    U = tab.strain_energy(
        gather(q, m.mesh.n_elements), sec.EA, sec.EI, m.curvature, slack=sec.slack
    )
    kinetic = 0.5 * sec.rhoA * Tk[0] + 0.5 * Tk[1] + 0.5 * w.inertia * omega * omega
    energy = (
        0.5 * sec.rhoA * Tk[0]
        + 0.5 * Tk[1]
        - sec.rhoA * Vg[0]
        - Vg[1]
        + float(U.sum())
        + 0.5 * w.inertia * omega * omega
    )
    F = -np.asarray(s.lam, float)  # the trolley's (sheave's) force on the rope [N]
    p_trolley = damping = 0.0
    if system.crane is not None:  # the structure's energy, the trolley's work, damping
        ws = system.crane
        eta, etad = s.q[:ns], s.v[:ns]
        omega2, c2, f_g, _ = ws.structure_terms()
        energy += 0.5 * float(etad @ etad) + float(0.5 * eta @ (omega2 * eta) - f_g @ eta)
        kinetic += 0.5 * float(etad @ etad)
        _, _J, dJ, dX, (_x, xd, _xdd) = ws.track_at(s.t)
        p_trolley = float(F @ (dX + dJ @ eta)) * xd
        damping = float(etad @ (c2 * etad))
        if op.comp:  # reeved: the runs' strain |r_Q - r_C|^2 / (2 c) = c |lambda|^2 / 2
            dQ = q[:3] - (op.X0 + op.J @ eta)
            energy += float(dQ @ dQ) / (2.0 * op.comp)
    Na = _TOP.shapes(gen.shape_N_p_1, float(l[0]))[0]
    Nb = _TOP.shapes(gen.shape_N_pp_1, float(l[0]))[0]
    law = tab.law(sec.EA, sec.EI, m.curvature, sec.slack)
    p_hoist = _hoist_power(
        np.ascontiguousarray(q), np.ascontiguousarray(qd), F,
        float(sd[0]), Na, Nb, law.EA, law.EI, sec.rhoA, g, law.m, law.slack,
    )  # fmt: skip
    return {
        "t": s.t,
        "phi": phi,
        "omega": omega,
        "motor_speed": w.gear_ratio * omega,
        "motor_torque": tq.tau / w.gear_ratio,
        "drum_torque": tq.tau,
        "motor_power": tq.tau * omega,
        "brake_torque": tq.tau_brake,
        "brake": float(tq.brake),
        "tension": T,
        "hook_x": float(q[-6]),
        "hook_z": float(q[-6 + 2]),
        "trolley_power": p_trolley,
        "structure_damping": damping,
        "energy": energy,
        "kinetic": kinetic,
        "hoist_flux": float(p_hoist) - w.drum_radius * T0 * omega,
        "friction_power": w.drum_radius * (T - T0) * omega,
        "bundle_tension": N_top,
        "rope_length": float(m.mesh.s_end - m.ratio * phi),
        "n_elements": float(m.mesh.n_elements),
    }


def remesh(system: WinchRopeSystem, state: State) -> tuple[WinchRopeSystem, State, int]:
    """Split or merge the top element when it leaves the rule's range (``rope.split_top``
    / ``rope.merge_top``, at the material state of the drum's phi, phi', phi''): the
    system of the new mesh (same phi_0, tau_0), the state mapped onto it, and the number
    of operations (0: unchanged)."""
    count = 0
    while True:
        m = system.model
        rule = m.rule
        if rule is None:
            return system, state, count
        nr, ns = 6 * m.n_nodes, m.ns
        d = ns + nr
        s, sd, sdd, l = m.material(float(state.q[d]), float(state.v[d]), float(state.qdd[d]))
        arrays = (state.q, state.v, state.qdd, state.a)
        done = remesh_top_block(m.mesh, rule, arrays, ns, d, (s[0], sd[0], sdd[0], l[0]))
        if done is None:  # the drum's coordinates (after d) are kept as they are
            return system, state, count
        mesh, (q, v, qdd, a) = done
        new_system = replace(m, mesh=mesh).system()
        new_system.phi0, new_system.tau0 = system.phi0, system.tau0
        new_system.theta0 = system.theta0
        new_system.integral_held = system.integral_held
        system, state = new_system, replace(state, q=q, v=v, qdd=qdd, a=a)
        count += 1


def reset_at_brake(system: WinchRopeSystem, s: State, dt: float) -> bool:
    """Reset the speed loop (system/winch.py (W2)) at the state s when the brake releases
    within the next step of dt [s]: phi_0 = phi, Theta_0 = Theta_cmd(t), tau_0 = r T (the
    load's torque). The drum is held there (it creeps at most), so the torque's change
    does almost no work. Returns whether it did."""
    w = system.model.winch
    if not (w.brake_engaged(s.t) and not w.brake_engaged(s.t + dt)):
        return False
    m = system.model
    d = m.ns + 6 * m.n_nodes
    l0 = m.mesh.s_fixed[0] - m.ratio * float(s.q[d])
    T = WinchStepOperator(system, s.t).tension(s.q[m.ns : d], l0, float(s.v[d]))[0]
    system.phi0, system.theta0 = float(s.q[d]), w.command(s.t)[1]
    system.tau0 = w.drum_radius * T
    system.integral_held = None
    return True


def unwind(system: WinchRopeSystem, s: State) -> bool:
    """The speed loop's anti-windup after a step (``WinchDrive.unwound_reference``):
    where the loop is clipped at the state s and the step grew its integral towards the
    clip, the integral is put back to its value at the step's start (clamping). Returns
    whether it moved Theta_0."""
    m = system.model
    w = m.winch
    if not w.anti_windup:
        return False
    d = m.ns + 6 * m.n_nodes
    phi = float(s.q[d])
    held = system.integral_held
    if held is None:  # the first step, or after the brake's reset: nothing held yet
        system.integral_held = w.integral(s.t, phi, system.phi0, system.theta0)
        return False
    th = w.unwound_reference(s.t, phi, float(s.v[d]), system.phi0, system.tau0, system.theta0, held)
    if th is not None:
        system.theta0 = th
    system.integral_held = w.integral(s.t, phi, system.phi0, system.theta0)
    return th is not None


def run(
    model: WinchRope,
    t_end: float,
    dt: float,
    scheme: AlphaScheme | None = None,
    options: NewtonOptions = NewtonOptions(),
    output_every: int = 1,
    on_state: Callable[[State], object] | None = None,
) -> WinchRecord:
    """From the static start (``WinchRope.static_state``) to t_end [s] with step dt [s];
    the winch's outputs at every ``output_every``-th step."""
    state, system = model.static_state(options=options)
    stats, remeshes, cols = observed_outputs(
        system,
        state,
        observe=observe,
        remesh=remesh,
        resets=(lambda m, s: reset_at_brake(m, s, dt), unwind),
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        options=options,
        output_every=output_every,
        on_state=on_state,
    )
    return WinchRecord(stats=stats, remeshes=remeshes, **cols)
