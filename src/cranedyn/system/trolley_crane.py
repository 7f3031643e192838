"""The crane with a driven trolley: the trolley's position s_T along the jib is a
coordinate of the coupled DAE (docs/trolley.md).

Coordinates x = [eta (n_s modes), q (6 per rope node), s_T], multipliers lambda (3).
The trolley point is the track point at s_T on the (rigid or deforming) jib,

    r_P(eta, s_T) = X_P(s_T) + d + J(s_T) eta,   t_P = dr_P/ds_T = X_P' + J' eta,

with X_P, J interpolated linearly along each track segment (``protocols.track_frame``:
X_P'' = J'' = 0 inside a segment). The trolley constraint is the crane's,
Phi = r_Q - r_P(eta, s_T) = 0, now with Phi_x = [-J, I_Q, -t_P], so Phi_x^T lambda puts
-J^T lambda on the modes (the rope's pull on the jib, as before) and -t_P . lambda on
s_T: the rope's pull along the track pushes the trolley (the cart-pendulum coupling).
The trolley mass m_T rides at r_P; for a holonomic r_P(x) Lagrange's equations give its
inertia and weight as the generalized force m_T (dr_P/dx)^T (a_P - g), with

    a_P = J eta'' + t_P s_T'' + 2 s_T' J' eta'                                   (T1)

(d^2 r_P / ds_T^2 = 0 inside a segment). The equations are those of ``system/crane.py``
(the rope's elastic + ALE + gravity forces, the modes' unit mass, damping, stiffness and
gravity load, the prescribed hoist s_top(t)) and

    eta:  ... + m_T J^T (a_P - g) - J^T lambda = 0
    s_T:  m_drive s_T'' + m_T t_P . (a_P - g) - t_P . lambda - Q_drive + F_rr = 0   (T2)

with Q_drive, m_drive, F_rr of ``system/trolley_drive.py``. The drive reacts on the jib
through the relative coordinate s_T (no term in the modes' equations: an internal pair of
forces between trolley and jib along the track does the virtual work Q_drive ds_T).

Exact tangent (docs/trolley.md §3; P = [J, t_P], w = m_T (a_P - g), y = (eta, s_T)):
d/dy'' = m_T P^T P (+ m_drive at s_T); d/deta' = 2 s_T' m_T P^T J';
d/ds_T' = 2 m_T P^T J' eta'; d/deta = m_T s_T'' P^T J' + e_s (w - lambda)^T J';
d/ds_T = m_T P^T J' eta'' + J'^T (w - lambda) on the modes' rows; the drive's and rolling
resistance's derivatives on the s_T row, and dF_rr/dlambda_z in the lambda_z column.
The step operator assembles it densely and factorises it with LAPACK (as the winch's
path, ``system/winch_rope.py``); central differences check it (tests/trolley).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..integrate.dynamics import State, StepStats
from ..integrate.linear import DenseLU, chain_kron_matvec
from ..integrate.newton import NewtonOptions
from ..integrate.residual import saddle_residual
from ..integrate.scheme import AlphaScheme
from ..integrate.system import ConvergenceError, Prescribed
from ..motion.profiles import Constant
from .crane import CraneModel, CraneParts, CraneWorkspace, structure_forces
from .drive_run import observed_outputs
from .protocols import track_frame
from .rope import RopeMesh, remesh_top_block
from .simulation import static_start
from .trolley_drive import DriveForce, RopeForces, TrolleyDrive

__all__ = [
    "TrolleyCrane",
    "TrolleyCraneSystem",
    "TrolleyRecord",
    "observe",
    "remesh",
    "run",
]

_NONE = Prescribed(np.zeros(0, dtype=int), np.zeros(0), np.zeros(0), np.zeros(0))


def refusals(parts: CraneParts) -> list[str]:
    """What the driven trolley's path does not carry (names; empty: all carried)."""
    return [
        name
        for name, on in (
            ("slewing", parts.slew_law is not None),
            ("reeving", parts.reeving is not None),
            ("wind on the rope", parts.aero is not None),
            ("wind on the structure", parts.structure_wind is not None),
            ("rope damping", parts.section.damping != 0),
        )
        if on
    ]


@dataclass(frozen=True)
class TrolleyCrane:
    """The crane of ``parts`` with its trolley driven by ``drive`` (module docstring).

    parts: the crane (structure, rope, hook, hoist law, remesh rule; trolley_mass is the
    trolley's m_T [kg]); its trolley law is the reference: only its position at t = 0,
    where the static start places the trolley, is used. mesh: the rope's mesh."""

    parts: CraneParts
    mesh: RopeMesh
    drive: TrolleyDrive

    def __post_init__(self) -> None:
        missing = refusals(self.parts)
        if missing:
            raise ValueError(
                f"trolley drive: {', '.join(missing)} is not in the driven trolley's path "
                "yet (docs/trolley.md)"
            )
        if not (np.isfinite(self.parts.trolley_mass) and self.parts.trolley_mass >= 0):
            raise ValueError("trolley drive: trolley_mass must be >= 0 [kg]")
        if self.parts.trolley_mass + self.drive.mass <= 0:
            raise ValueError("trolley drive: trolley mass + J / r^2 must be > 0 [kg]")
        rope = self.drive.rope
        if rope is not None:
            if self.ns:
                raise ValueError(
                    "trolley drive: transmission 'rope' on the flexible jib is not in the "
                    "driven trolley's path yet (the rigid track only; docs/trolley.md §9)"
                )
            if self.parts.trolley_mass <= 0 or self.drive.motor.inertia <= 0:
                raise ValueError(
                    "trolley drive: transmission 'rope' needs trolley_mass > 0 and a drum + "
                    "motor inertia > 0 (two masses on the rope)"
                )
            if min(rope.lengths(self.s_start)) <= 0:
                raise ValueError(
                    f"trolley drive: the trolley's start {self.s_start:g} m is outside the "
                    f"rope's drum {rope.drum_position:g} m .. head {rope.head_position:g} m"
                )

    @property
    def s_start(self) -> float:
        """s_T at t = 0 [m] (the reference law's position; phi = 0 there)."""
        return float(self.parts.trolley_law(0.0)[0])

    @property
    def crane(self) -> CraneModel:
        """The rope + structure without the trolley mass (it is this path's, at s_T)."""
        return CraneModel(replace(self.parts, trolley_mass=0.0), self.mesh)

    @property
    def ns(self) -> int:
        return int(self.parts.structure.n)

    @property
    def ntail(self) -> int:
        """The drive's coordinates after the rope's: s_T (wheel), s_T and theta (rope)."""
        return 1 if self.drive.rope is None else 2

    @property
    def i_s(self) -> int:
        """The index of s_T in the state vector (the drum angle theta follows it)."""
        return self.ns + 6 * (self.mesh.n_elements + 1)

    @property
    def ndof(self) -> int:
        """The modes, 6 per rope node, s_T (and the drum angle theta with the rope)."""
        return self.ns + 6 * (self.mesh.n_elements + 1) + self.ntail

    def system(self) -> TrolleyCraneSystem:
        return TrolleyCraneSystem(self)

    def static_state(
        self, options: NewtonOptions = NewtonOptions(), crane_state: State | None = None
    ) -> tuple[State, TrolleyCraneSystem]:
        """The crane at rest with the trolley at ``s_start`` (the crane's static start,
        trolley mass included, or ``crane_state`` when given: that start) and the drive
        holding it: tau_0 = r times the along-track load there (bumpless start)."""
        s0 = self.s_start
        st = crane_state
        if st is None:
            parts = replace(self.parts, trolley_law=Constant(s0))
            st = static_start(CraneModel(parts, self.mesh), options=options)
        sys_ = self.system()
        rope = self.drive.rope
        if rope is None:
            x = np.concatenate([st.q, [s0]])
            zero = np.zeros_like(x)
            sys_.tau0 = self.drive.radius * sys_.step_operator(0.0).load_along_track(
                x, zero, st.lam
            )
        else:  # the drum angle where the runs hold the trolley, the motor the drum
            x = np.concatenate([st.q, [s0, 0.0]])
            zero = np.zeros_like(x)
            load = sys_.step_operator(0.0).load_along_track(x, zero, st.lam)
            r, th = self.drive.radius, 0.0
            for _ in range(50):  # dV/ds_T(s0, theta) = -load: V is quadratic in theta
                f = rope.forces(s0, th, 0.0, 0.0, s0, r)
                res = f.grad[0] + load
                if abs(res) <= 1e-13 * max(1.0, abs(load), rope.pretension):
                    break
                th -= res / f.hess[0, 1]
            x[-1] = th
            f = rope.forces(s0, th, 0.0, 0.0, s0, r)
            sys_.phi0, sys_.tau0 = th, float(f.grad[1])
        qdd = np.concatenate([st.qdd, np.zeros(self.ntail)])
        return State(0.0, x, zero.copy(), qdd, qdd.copy(), st.lam.copy()), sys_


class TrolleyCraneSystem:
    """The ``StructuredSystem`` the integrator steps (the per-run data of a
    ``TrolleyCrane``): the crane workspace of the mesh and the speed loop's reference
    (phi_0, Theta_0 [rad], tau_0 [N m], system/winch.py (W2))."""

    def __init__(self, model: TrolleyCrane):
        self.model = model
        self.ndof = model.ndof
        self.ws: CraneWorkspace = model.crane.workspace()
        self.phi0 = 0.0
        self.theta0 = 0.0
        self.tau0 = 0.0

    @property
    def loop(self) -> tuple[float, float, float]:
        return (self.phi0, self.tau0, self.theta0)

    def prescribed(self, t: float) -> Prescribed:
        return _NONE

    def step_operator(self, t: float) -> TrolleyStepOperator:
        return TrolleyStepOperator(self, t)


@dataclass
class TrolleyTangent:
    """What ``TrolleyStepOperator.jacobian`` needs of one evaluation (``Tangent``)."""

    K: np.ndarray  # (ne, 12, 12) rope dF/dq
    C: np.ndarray | None  # (ne, 12, 12) rope dF/dq' (None: zero)
    M: np.ndarray  # (ne, 12, 12) rope mass blocks
    pm: np.ndarray  # (6 nn,) rope point masses
    G: np.ndarray  # (3, ndof) Phi_x at the iterate
    J: np.ndarray  # (3, ns)
    dJ: np.ndarray  # (3, ns)
    tP: np.ndarray  # (3,)
    w: np.ndarray  # (3,) m_T (a_P - g)
    lam: np.ndarray  # (3,)
    etad: np.ndarray
    etadd: np.ndarray
    sd: float
    sdd: float
    drive: DriveForce
    rope: RopeForces | None = None

    def absmax(self) -> float:
        return float(np.max(np.abs(self.K))) if self.K.size else 0.0


class TrolleyStepOperator:
    """The coupled crane + trolley equations at the end time t of a step (``StepOperator``)."""

    def __init__(self, system: TrolleyCraneSystem, t: float):
        self.sys, self.t = system, t
        m = system.model
        self.m = m
        self.ns = m.ns
        self.nr = 6 * (m.mesh.n_elements + 1)
        ws = system.ws
        self.k, self.c, _, g = ws.structure_terms()
        self.g = np.asarray(g, float)
        self.fs = ws.structure_load(t)
        self.mT = float(m.parts.trolley_mass)
        self.offset = np.asarray(m.parts.sheave_offset, float)

    # the protocol's composed path is not used: ``saddle_residual`` always answers
    def mass_times(self, qdd: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def forces(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, TrolleyTangent]:
        raise NotImplementedError

    def residual_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def track(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(r_P [m], J, J' [1/m], t_P [-]) at the iterate's s_T and eta (J per unit modal
        coordinate)."""
        ns = self.ns
        try:
            X, J, dJ, dX = track_frame(self.m.parts.structure, float(x[self.m.i_s]))
        except ValueError as err:  # off the track: this step's iterate (or the run) left it
            raise ConvergenceError(f"trolley drive: {err}", t=self.t) from None
        eta = x[:ns]
        rP = X + self.offset + (J @ eta if ns else 0.0)
        tP = dX + (dJ @ eta if ns else 0.0)
        return rP, J, dJ, np.asarray(tP, float)

    def constraints(self, x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Phi = r_Q - r_P, Phi_x = [-J, I_Q, -t_P]) at the iterate."""
        ns = self.ns
        rP, J, _dJ, tP = self.track(x)
        G = np.zeros((3, self.m.ndof))
        G[:, :ns] = -J
        G[:, ns : ns + 3] = np.eye(3)
        G[:, self.m.i_s] = -tP
        return x[ns : ns + 3] - rP, G

    def load_along_track(self, x: np.ndarray, v: np.ndarray, lam: np.ndarray) -> float:
        """t_P . (lambda + m_T g) [N] at rest: the force of rope and weight along the
        track that the drive holds (the static start's tau_0 / r)."""
        _rP, _J, _dJ, tP = self.track(x)
        return -float(tP @ (np.asarray(lam, float) + self.mT * self.g))

    def evaluate(
        self,
        qdd: np.ndarray,
        x: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, TrolleyTangent | None]:
        """R = [M x'' + F + Phi_x^T lambda; Phi / bp] at the iterate, the scales of
        ``residual.saddle_residual`` and (with ``tangent``) the tangents."""
        m, ns, nr, t = self.m, self.ns, self.nr, self.t
        ws = self.sys.ws
        lam = np.asarray(lam, float)
        i = ns + nr
        eta, q, s = x[:ns], x[ns : ns + nr], float(x[i])
        etad, qd, sd = v[:ns], v[ns : ns + nr], float(v[i])
        etadd, qdd_r, sdd = qdd[:ns], qdd[ns : ns + nr], float(qdd[i])
        rp = ws.rope_ws
        Fr, K, C = rp.element_forces(
            t, np.ascontiguousarray(q), np.ascontiguousarray(qd), 1.0, tangent
        )
        Mb, pm = rp.mass_blocks(t)
        Mq_r = chain_kron_matvec(rp.mass_scalar_blocks(t), pm, np.ascontiguousarray(qdd_r))
        phi_c, G = self.constraints(x, v)
        _rP, J, dJ, tP = self.track(x)
        aP = tP * sdd
        if ns:
            aP = aP + J @ etadd + 2.0 * sd * (dJ @ etad)
        w = self.mT * (aP - self.g)
        Fs = np.zeros(0)
        if ns:
            Fs = structure_forces(ws, (None,) * 5, eta, etad, 1.0, None, self.fs) + J.T @ w
        dr = m.drive
        rope = None
        if dr.rope is None:
            df = dr.forces(
                t, s, sd, float(lam[2]), self.mT, float(np.linalg.norm(self.g)), m.s_start,
                self.sys.loop,
            )  # fmt: skip
            F_s = dr.mass * sdd + float(tP @ w) - df.q + df.rolling
            F = np.concatenate([Fs, Fr, [F_s]])
            Mq = np.concatenate([etadd, Mq_r, [0.0]])
        else:  # (T10): the runs' forces on s_T and theta, the motor's on theta
            df, rope = self.rope_terms(x, v, lam)
            F_s = float(tP @ w) + rope.grad[0] + df.rolling
            F_th = dr.motor.inertia * float(qdd[i + 1]) + rope.grad[1] - df.q
            F = np.concatenate([Fs, Fr, [F_s, F_th]])
            Mq = np.concatenate([etadd, Mq_r, [0.0, 0.0]])
        R = np.empty(m.ndof + 3)
        fmax, qmax = saddle_residual(Mq, F, G, lam, phi_c, bp, x, R)
        if not tangent:
            return R, fmax, qmax, None
        assert K is not None
        tan = TrolleyTangent(
            K=K, C=C, M=Mb, pm=pm, G=G, J=J, dJ=dJ, tP=tP, w=w, lam=lam,
            etad=np.array(etad), etadd=np.array(etadd), sd=sd, sdd=sdd, drive=df, rope=rope,
        )  # fmt: skip
        return R, fmax, qmax, tan

    def rope_terms(
        self, x: np.ndarray, v: np.ndarray, lam: np.ndarray
    ) -> tuple[DriveForce, RopeForces]:
        """The drum's and the trolley's drive terms with the rope transmission: the
        motor's drum-side torques at (theta, theta') as a ``DriveForce`` whose q, dq_ds,
        dq_dsd are tau - tau_b [N m] and its derivatives in theta, theta' (the speed
        loop's angle is theta), the rolling resistance on s_T, and the runs' forces."""
        m = self.m
        dr, rope = m.drive, m.drive.rope
        assert rope is not None
        i = m.i_s
        s, th, sd, thd = float(x[i]), float(x[i + 1]), float(v[i]), float(v[i + 1])
        phi0, tau0, theta0 = self.sys.loop
        tq = dr.motor.torques(self.t, th, thd, phi0, tau0, theta0)
        rr, drr_dsd, drr_dlz, N = dr.rolling_force(
            sd, float(lam[2]), self.mT, float(np.linalg.norm(self.g))
        )
        df = DriveForce(
            tq.tau - tq.tau_brake, tq.dtau_dphi, tq.dtau_domega - tq.dbrake_domega,
            rr, drr_dsd, drr_dlz, N, tq,
        )  # fmt: skip
        try:
            rf = rope.forces(s, th, sd, thd, m.s_start, dr.radius)
        except ValueError as err:
            raise ConvergenceError(f"trolley drive: {err}", t=self.t) from None
        return df, rf

    def saddle_residual(
        self,
        qdd: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, TrolleyTangent | None]:
        return self.evaluate(qdd, q, v, lam, bp, tangent)

    def jacobian_matrix(self, tan: TrolleyTangent, gp: float, bp: float) -> np.ndarray:
        """d(R)/d(eta'', q'', s_T'', lambda) (dense; module docstring)."""
        m, ns, nr = self.m, self.ns, self.nr
        n = m.ndof
        A = np.zeros((n + 3, n + 3))
        if ns:  # the modes: unit mass, diag(2 zeta omega), diag(omega^2)
            A[np.arange(ns), np.arange(ns)] = 1.0 + gp * self.c + bp * self.k
        blocks = tan.M + bp * tan.K
        if tan.C is not None:
            blocks = blocks + gp * tan.C
        for e in range(blocks.shape[0]):
            o = ns + 6 * e
            A[o : o + 12, o : o + 12] += blocks[e]
        A[ns + np.arange(nr), ns + np.arange(nr)] += tan.pm
        i_s = m.i_s
        y = np.r_[np.arange(ns), i_s]  # the trolley's coordinates (eta, s_T)
        P = np.column_stack([tan.J, tan.tP])  # dr_P/dy (3, ns + 1)
        mT = self.mT
        Ay = mT * P.T @ P  # d/dy''
        if ns:
            Ay[:, :ns] += gp * 2.0 * tan.sd * mT * (P.T @ tan.dJ)  # d/deta'
            Ay[:, ns] += gp * 2.0 * mT * (P.T @ (tan.dJ @ tan.etad))  # d/ds_T'
            Ay[:, :ns] += bp * mT * tan.sdd * (P.T @ tan.dJ)  # d/deta through t_P s_T''
            Ay[ns, :ns] += bp * ((tan.w - tan.lam) @ tan.dJ)  # d(t_P . (w - lambda))/deta
            Ay[:, ns] += bp * mT * (P.T @ (tan.dJ @ tan.etadd))  # d/ds_T through J eta''
            Ay[:ns, ns] += bp * (tan.dJ.T @ (tan.w - tan.lam))  # d(J^T (w - lambda))/ds_T
        df = tan.drive
        rf = tan.rope
        if rf is None:
            Ay[ns, ns] += m.drive.mass + gp * (df.drr_dsd - df.dq_dsd) - bp * df.dq_ds
        else:  # (s_T, theta): the runs' Hessian and damping, the drum's inertia and torque
            Ay[ns, ns] += gp * df.drr_dsd
            z = np.array([i_s, i_s + 1])
            A[np.ix_(z, z)] += bp * rf.hess + gp * rf.dgrad_dv
            A[i_s + 1, i_s + 1] += m.drive.motor.inertia - gp * df.dq_dsd - bp * df.dq_ds
        A[np.ix_(y, y)] += Ay
        A[:n, n:] = tan.G.T
        A[i_s, n + 2] += df.drr_dlz
        A[n:, :n] = tan.G
        return A

    def jacobian(self, tan: TrolleyTangent, gp: float, bp: float) -> DenseLU:
        return DenseLU(self.jacobian_matrix(tan, gp, bp))


@dataclass(frozen=True)
class TrolleyRecord:
    """The driven trolley's outputs at the output times (SI): t [s]; s, v [m, m/s]
    (trolley position along the track and speed), a [m/s^2]; motor_speed [rad/s],
    motor_torque [N m] (motor side, tau / G), drum_torque [N m] (tau), motor_power [W]
    (tau omega), brake_torque [N m], brake (engaged), drive_force [N] ((tau - tau_b) / r),
    rolling_force [N] (F_rr), rope_force [N] (t_P . lambda: the rope's pull along the
    track), hook_x, hook_z [m], energy [J] (rope + hook + structure + trolley + drive),
    kinetic [J], hoist_power [W] (the rope's inflow across the sheave, ``drive_power``),
    structure_damping [W], rolling_power [W] (F_rr s_T', dissipated), n_elements;
    drum_angle [rad], drum_speed [rad/s] (wheel: (s_T - s0) / r, s_T' / r; rope: theta,
    theta'), tension_in, tension_out [N] (the trolley rope's runs, NaN with the wheel),
    rope_damping_power [W] (the runs' axial damping, dissipated; 0 with the wheel).
    With the rope, drive_force is the runs' net pull on the trolley along the track."""

    t: np.ndarray
    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    motor_speed: np.ndarray
    motor_torque: np.ndarray
    drum_torque: np.ndarray
    motor_power: np.ndarray
    brake_torque: np.ndarray
    brake: np.ndarray
    drive_force: np.ndarray
    rolling_force: np.ndarray
    rope_force: np.ndarray
    hook_x: np.ndarray
    hook_z: np.ndarray
    energy: np.ndarray
    kinetic: np.ndarray
    hoist_power: np.ndarray
    structure_damping: np.ndarray
    rolling_power: np.ndarray
    n_elements: np.ndarray
    drum_angle: np.ndarray
    drum_speed: np.ndarray
    tension_in: np.ndarray
    tension_out: np.ndarray
    rope_damping_power: np.ndarray
    stats: StepStats
    remeshes: int = 0


def observe(system: TrolleyCraneSystem, st: State) -> dict[str, float]:
    """The driven trolley's outputs (``TrolleyRecord``'s fields) of the state st."""
    m = system.model
    ws = system.ws
    ns = m.ns
    x, v = st.q, st.v
    i = m.i_s
    s, sd, sdd = float(x[i]), float(v[i]), float(st.qdd[i])
    op = TrolleyStepOperator(system, st.t)
    rP, J, _dJ, tP = op.track(x)
    lam = np.asarray(st.lam, float)
    dr = m.drive
    r = dr.radius
    e = ws.energies(st.t, x[:i], v[:i])  # rope + structure (the crane's, m_T = 0 there)
    vP = tP * sd + (J @ v[:ns] if ns else 0.0)
    if dr.rope is None:
        df = dr.forces(
            st.t, s, sd, float(lam[2]), op.mT, float(np.linalg.norm(op.g)), m.s_start,
            system.loop,
        )  # fmt: skip
        t_kin = 0.5 * op.mT * float(vP @ vP) + 0.5 * dr.mass * sd * sd
        energy = float(e["total"]) + t_kin - op.mT * float(op.g @ rP)
        drum = ((s - m.s_start) / r, sd / r)
        rope = (float("nan"), float("nan"), 0.0)
        drive_force = df.q
    else:  # the drum's kinetic energy and the runs' strain energy (T11)
        df, rf = op.rope_terms(x, v, lam)
        drum = (float(x[i + 1]), float(v[i + 1]))
        t_kin = 0.5 * op.mT * float(vP @ vP) + 0.5 * dr.motor.inertia * drum[1] ** 2
        energy = float(e["total"]) + t_kin - op.mT * float(op.g @ rP) + rf.energy
        rope = (rf.tension_in, rf.tension_out, rf.damping_power)
        drive_force = -float(rf.grad[0])
    tq = df.torques
    kinetic = float(e["rope_kinetic"] + e["structure_kinetic"]) + t_kin
    p = ws.drive_power(st.t, x[:i], v[:i], lam)
    q = x[ns:i]
    return {
        "t": st.t,
        "s": s,
        "v": sd,
        "a": sdd,
        "motor_speed": (
            dr.motor.gear_ratio * sd / r if dr.rope is None else dr.motor.gear_ratio * drum[1]
        ),
        "motor_torque": tq.tau / dr.motor.gear_ratio,
        "drum_torque": tq.tau,
        "motor_power": tq.tau * sd / r if dr.rope is None else tq.tau * drum[1],
        "brake_torque": tq.tau_brake,
        "brake": float(tq.brake),
        "drive_force": drive_force,
        "rolling_force": df.rolling,
        "rope_force": float(tP @ lam),
        "hook_x": float(q[-6]),
        "hook_z": float(q[-4]),
        "energy": energy,
        "kinetic": kinetic,
        "hoist_power": float(p["hoist"]),
        "structure_damping": float(p["structure_damping"]),
        "rolling_power": df.rolling * sd,
        "n_elements": float(m.mesh.n_elements),
        "drum_angle": drum[0],
        "drum_speed": drum[1],
        "tension_in": rope[0],
        "tension_out": rope[1],
        "rope_damping_power": rope[2],
    }


def remesh(system: TrolleyCraneSystem, state: State) -> tuple[TrolleyCraneSystem, State, int]:
    """Split or merge the rope's top element when it leaves the rule's range (as the
    crane's ``simulation.Remesher``, at the prescribed hoist's material state): the system
    of the new mesh (same speed-loop reference), the state mapped onto it, and the number
    of operations (0: unchanged)."""
    count = 0
    while True:
        m = system.model
        rule = m.parts.rule
        ns, d = m.ns, m.i_s
        s, sd, sdd, l = system.ws.material_state(state.t)
        arrays = (state.q, state.v, state.qdd, state.a)
        done = remesh_top_block(m.mesh, rule, arrays, ns, d, (s[0], sd[0], sdd[0], l[0]))
        if done is None:
            return system, state, count
        mesh, (q, v, qdd, a) = done
        new_system = replace(m, mesh=mesh).system()
        new_system.phi0, new_system.tau0 = system.phi0, system.tau0
        new_system.theta0 = system.theta0
        system, state = new_system, replace(state, q=q, v=v, qdd=qdd, a=a)
        count += 1


def reset_at_brake(system: TrolleyCraneSystem, st: State, dt: float) -> bool:
    """Reset the speed loop (system/winch.py (W2)) when the brake releases within the
    next step of dt [s]: phi_0 = phi, Theta_0 = Theta_cmd(t), tau_0 = r times the
    along-track load there (the drive takes the trolley over from the brake)."""
    m = system.model
    w = m.drive.motor
    if not (w.brake_engaged(st.t) and not w.brake_engaged(st.t + dt)):
        return False
    op = TrolleyStepOperator(system, st.t)
    system.theta0 = w.command(st.t)[1]
    if m.drive.rope is None:
        system.phi0 = m.drive.angle(float(st.q[-1]), m.s_start)
        system.tau0 = m.drive.radius * op.load_along_track(st.q, st.v, st.lam)
    else:  # the drum's angle, and the runs' torque on it that the brake was holding
        i = m.i_s
        system.phi0 = float(st.q[i + 1])
        _df, rf = op.rope_terms(st.q, np.zeros_like(st.v), st.lam)
        system.tau0 = float(rf.grad[1])
    return True


def run(
    model: TrolleyCrane,
    t_end: float,
    dt: float,
    scheme: AlphaScheme | None = None,
    options: NewtonOptions = NewtonOptions(),
    output_every: int = 1,
    on_state: Callable[[State], object] | None = None,
    start: tuple[State, TrolleyCraneSystem] | None = None,
) -> TrolleyRecord:
    """From the static start (``TrolleyCrane.static_state``; or ``start``, a state and
    the system of ``model`` it belongs to) to t_end [s] with step dt [s]; the outputs
    at every ``output_every``-th step."""
    state, system = model.static_state(options=options) if start is None else start
    stats, remeshes, cols = observed_outputs(
        system,
        state,
        observe=observe,
        remesh=remesh,
        resets=(lambda m, s: reset_at_brake(m, s, dt),),
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        options=options,
        output_every=output_every,
        on_state=on_state,
    )
    return TrolleyRecord(stats=stats, remeshes=remeshes, **cols)
