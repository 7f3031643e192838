"""The hook block and the payload as rigid bodies on slings (docs/hoisting.md, "Hook block
and payload").

**Rigid bodies without rotation parameters.** A rigid body of mass m and central inertia
tensor J (body axes) is carried by four point masses m/4 at body-fixed offsets a_i from
its centre of mass, chosen so that the point set has the body's mass, centre and second
moment E = integral rho x x^T dV = tr(J)/2 I - J:

    a_i = V diag(sqrt(e_k / m)) t_i,   E = V diag(e) V^T,   t_i = tetrahedron (+-1, +-1, +-1)
    sum_i t_i = 0,  sum_i t_i t_i^T = 4 I  =>  sum m/4 a_i = 0,  sum m/4 a_i a_i^T = E

(an equimomental system: the kinetic energy of any rigid motion, and the potential of
gravity, are those of the body, exactly). Six axial bars along the tetrahedron's edges,
of stiffness k = (m/4) (2 pi f_r)^2 with f_r the rigidity frequency, keep the four
points rigid; bodies on them have no rotation parameters at all, so turns of any size
(a payload yawing through several revolutions) need no chart switching, the mass matrix
is constant and diagonal, and every force is an axial element with an exact tangent.
This is the penalty form of natural coordinates (Garcia de Jalon): the distance
constraints of a rigid tetrahedron replaced by stiff bars, because the integrator's
constraints must be linear in q (``integrate.system.Constraints``). The price is a
deformation of order (f/f_r)^2 of the motion at frequency f, and bar modes at f_r that
generalized-alpha damps (rho_inf < 1). Orientation is recovered from the points by the
least-squares (Kabsch) fit of the rigid offsets (``scipy.spatial.transform.Rotation``).
A body point p (offset from the centre) is the affine combination sum w_i x_i with the
barycentric weights of p in the tetrahedron (sum w_i = 1), exact under any rigid motion.

**Slings** are tension-only axial elements of axial stiffness EA [N] and unstretched
length L0 [m] from a hook point to an attachment point on the payload: the rope's own
axial law (``cable.element.axial_force``, the smoothed max(EA eps, 0) with the slack
strain delta), with strain eps = |d| / L0 - 1 and energy L0 W(c), c = |d|^2 / L0^2:

    f = dU/dd = 2 W_c d / L0,   K_dd = 2 W_c / L0 I + 4 W_cc / L0^3 d d^T.

Real slings are wire rope or chain: they go slack when the load swings up, which a stiff
link would not (a stiff link would push), and their EA is a catalogue value.

**Hook.** ``hook = None``: today's point-mass hook, the rope's bottom node (with the
crane's ``hook_mass`` on it) is the hook point. A ``HookBlock``: a rigid body pinned to
the rope's bottom node at its ``rope_point`` by a stiff zero-length spring (k = m_h (2 pi
f_r)^2, no moment: a swivel), with the slings hanging from its ``hook_points``; then the
crane's hook_mass must be 0 (the block carries its own mass).

The coupled system is ``PayloadSystem``: the crane's coordinates followed by 12 per body,
a plain ``MechanicalSystem`` (sparse mass, forces, constraints) for the integrator's
generic sparse path; ``StructuredPayloadSystem`` solves the same equations with the
crane's own structured step and a rank-3 coupling update (``PayloadStepOperator``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.spatial.transform import Rotation

from ..cable.drag import hook_drag
from ..cable.element import _axial_partials, axial_force
from ..integrate.dynamics import State, StepStats, consistent_state, simulate
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme
from ..integrate.static import solve_static
from ..integrate.system import Constraints, ConvergenceError, Forces, Prescribed
from .crane import CraneModel, CraneWorkspace, step_energy_excess
from .simulation import EnergyAccounts, Remesher, straight_rope_guess

# the four tetrahedron vertices of the equimomental point set (sum 0, sum t t^T = 4 I)
TETRAHEDRON = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]])
_EDGES = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))
# the reeved statics' fixed point on the runs' stretch (``simulation._compliant_static``'s
# values: it contracts by ~c times the rope's geometric stiffness, ~1e-6 per iteration)
_COMPLIANT_TOL = 1e-12  # [m]
_COMPLIANT_MAX_ITER = 20


def _vec3(x: object, name: str) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} = {x!r}: must be 3 finite numbers [m]")
    return a


@dataclass(frozen=True)
class RigidBody:
    """A rigid body: mass [kg] and central inertia tensor [kg m^2] in body axes.

    The inertia must be that of a body with volume: positive definite with its principal
    values in strict triangle inequality (J_1 < J_2 + J_3 ...; a flat plate or a line is
    the limit), since the equimomental tetrahedron is then non-degenerate.
    """

    mass: float
    inertia: tuple[tuple[float, ...], ...]
    offsets: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass = {self.mass!r}: must be a finite number > 0 [kg]")
        J = np.asarray(self.inertia, dtype=float)
        if J.shape != (3, 3) or not np.all(np.isfinite(J)) or not np.allclose(J, J.T):
            raise ValueError(f"inertia = {self.inertia!r}: must be a symmetric 3 x 3 [kg m^2]")
        E = 0.5 * np.trace(J) * np.eye(3) - J  # second moment of the mass distribution
        e, V = np.linalg.eigh(E)
        if not e.min() > 1e-9 * max(e.max(), 0.0):
            raise ValueError(
                f"inertia principal values {np.linalg.eigvalsh(J)!r} kg m^2: each must be "
                "smaller than the sum of the other two (a body with volume)"
            )
        a = (V @ np.diag(np.sqrt(e / self.mass)) @ TETRAHEDRON.T).T
        a.flags.writeable = False
        object.__setattr__(self, "offsets", a)

    @classmethod
    def box(cls, mass: float, dims: tuple[float, float, float]) -> RigidBody:
        """A homogeneous box of edges dims = (a, b, c) [m] along the body axes x, y, z:
        J = m/12 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2)."""
        a, b, c = (float(d) for d in dims)
        if not all(math.isfinite(d) and d > 0 for d in (a, b, c)):
            raise ValueError(f"box dims = {dims!r}: must be 3 finite lengths > 0 [m]")
        J = mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        return cls(mass, tuple(tuple(float(x) for x in row) for row in J))

    def bar_stiffness(self, frequency: float) -> float:
        """The edges' common stiffness k [N/m] that puts the lowest deformation mode of the
        four points m/4 on the six bars at ``frequency`` [Hz] (a slender body's
        tetrahedron bends at a far lower frequency than m/4 k would say: its bars are
        nearly parallel). The unit-stiffness bars' K = sum u u^T (unit edge directions u)
        has six rigid modes (eigenvalue 0) and six deformation modes; k = (2 pi f)^2 / the
        least nonzero eigenvalue of K against the mass m/4."""
        K = np.zeros((12, 12))
        for i, j in _EDGES:
            u = self.offsets[j] - self.offsets[i]
            uu = np.outer(u, u) / float(u @ u)
            for a, b, sg in ((i, i, 1.0), (j, j, 1.0), (i, j, -1.0), (j, i, -1.0)):
                K[3 * a : 3 * a + 3, 3 * b : 3 * b + 3] += sg * uu
        lam = np.sort(np.linalg.eigvalsh(K))[6] / (0.25 * self.mass)
        return float((2.0 * math.pi * frequency) ** 2 / lam)

    @property
    def inertia_matrix(self) -> np.ndarray:
        return np.asarray(self.inertia, dtype=float)

    @property
    def corners(self) -> np.ndarray:
        """The eight corners (8, 3) [m] (body axes, offsets from the centre of mass) of
        the body's equimomental box: the homogeneous box of the same mass, centre and
        inertia (edges sqrt(12 e_k / m) along the principal axes of E; for a ``box``
        body the box itself). The four points a_i are four of its corners scaled by
        1/sqrt(3), so the corners are sqrt(3) V diag(sqrt(e / m)) s, s in {-1, 1}^3.
        Used for the body's lowest point (the ground checks, docs/payload.md §5)."""
        J = self.inertia_matrix
        e, V = np.linalg.eigh(0.5 * np.trace(J) * np.eye(3) - J)
        s = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
        return (V @ np.diag(np.sqrt(3.0 * e / self.mass)) @ s.T).T

    def weights(self, p: np.ndarray) -> np.ndarray:
        """Barycentric weights w (4,) of the body point p (3,) [m] (offset from the centre
        of mass, body axes): p = sum w_i a_i, sum w_i = 1."""
        A = np.vstack([self.offsets.T, np.ones(4)])
        return np.linalg.solve(A, np.append(np.asarray(p, float), 1.0))


@dataclass(frozen=True)
class HookBlock:
    """The hook block as a rigid body, pinned (no moment) to the rope's bottom node at
    ``rope_point`` and carrying the slings at ``hook_points`` (body axes, offsets from
    its centre of mass [m]; one point: a hook, two or more: a lifting beam)."""

    body: RigidBody
    rope_point: tuple[float, float, float] = (0.0, 0.0, 0.5)
    hook_points: tuple[tuple[float, float, float], ...] = ((0.0, 0.0, -0.5),)


@dataclass(frozen=True)
class Sling:
    """A tension-only sling of unstretched length [m] and axial stiffness EA [N] from a
    hook point (index into ``HookBlock.hook_points``; 0 with the point-mass hook) to the
    payload point ``attach`` (body axes, offset from its centre of mass [m]).
    breaking_load [N]: the tension at which it breaks (the plausibility limit
    ``sling-overloaded``, ``payload_loop.PayloadLimitChecker``); None: not checked.
    working_load_limit [N]: the largest tension it may carry in service (the breaking
    load over the design factor); above it the run warns and goes on
    (``limits.SlingWatch``); None: not watched."""

    attach: tuple[float, float, float]
    length: float
    EA: float
    hook_point: int = 0
    breaking_load: float | None = None
    working_load_limit: float | None = None

    def __post_init__(self) -> None:
        _vec3(self.attach, "sling attach")
        if not (math.isfinite(self.length) and self.length > 0):
            raise ValueError(f"sling length = {self.length!r}: must be > 0 [m]")
        if not (math.isfinite(self.EA) and self.EA > 0):
            raise ValueError(f"sling EA = {self.EA!r}: must be > 0 [N]")
        b = self.breaking_load
        if b is not None and not (math.isfinite(b) and b > 0):
            raise ValueError(f"sling breaking_load = {b!r}: must be > 0 [N] (or None)")
        w = self.working_load_limit
        if w is not None and not (math.isfinite(w) and 0 < w <= (math.inf if b is None else b)):
            raise ValueError(
                f"sling working_load_limit = {w!r}: must be > 0 [N] and at most the "
                f"breaking_load ({b!r} N)"
            )


@dataclass(frozen=True)
class PayloadSpec:
    """The payload on its slings below the hook (hook None: the rope's bottom node with
    its point mass). yaw [rad]: the payload's initial turn about z; rigidity_frequency
    [Hz]: the bars' frequency f_r that keeps the bodies rigid; slack_strain [-]: the
    slings' tension-only blend delta (as the rope's); payload_CdA, hook_CdA [m^2]: the
    bodies' drag areas in the crane's wind (``PayloadSystem`` "Drag")."""

    body: RigidBody
    slings: tuple[Sling, ...]
    hook: HookBlock | None = None
    yaw: float = 0.0
    rigidity_frequency: float = 100.0
    slack_strain: float = 1e-4
    # drag areas Cd A [m^2] of the payload and of the hook block (its points share it;
    # the crane's wind, ``CraneParts.aero``; 0: no drag on that body)
    payload_CdA: float = 0.0
    hook_CdA: float = 0.0
    # the slings' Kelvin-Voigt damping time tau [s] (``PayloadSystem.sling_damping``;
    # 0: elastic slings)
    sling_damping_time: float = 0.0
    # what a sling above its breaking load does (``payload_loop.SlingBreaker``): "stop"
    # ends the run (``sling-overloaded``), "drop" breaks it and the run goes on
    sling_break: str = "stop"
    # the indices of the slings that have broken (they carry nothing; a run's breaks)
    broken: frozenset[int] = frozenset()

    def __post_init__(self) -> None:
        if self.sling_break not in ("stop", "drop"):
            raise ValueError(f"sling_break = {self.sling_break!r}: must be 'stop' or 'drop'")
        if not all(isinstance(k, int) and 0 <= k < len(self.slings) for k in self.broken):
            raise ValueError(
                f"broken = {sorted(self.broken)!r}: must be sling indices in "
                f"[0, {len(self.slings) - 1}]"
            )
        if not (math.isfinite(self.sling_damping_time) and self.sling_damping_time >= 0):
            raise ValueError(
                f"sling_damping_time = {self.sling_damping_time!r}: must be a finite number "
                ">= 0 [s]"
            )
        for name in ("payload_CdA", "hook_CdA"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} = {v!r}: must be a finite number >= 0 [m^2]")
        if self.hook is None and self.hook_CdA != 0.0:
            raise ValueError("hook_CdA: a drag area of the hook block without a hook block")
        if not self.slings:
            raise ValueError("payload: at least one sling is needed")
        n_hp = 1 if self.hook is None else len(self.hook.hook_points)
        for k, s in enumerate(self.slings):
            if not (isinstance(s.hook_point, int) and 0 <= s.hook_point < n_hp):
                raise ValueError(
                    f"sling {k}: hook_point = {s.hook_point!r}: must be an index in [0, {n_hp - 1}]"
                )
        if not (math.isfinite(self.rigidity_frequency) and self.rigidity_frequency > 0):
            raise ValueError(f"rigidity_frequency = {self.rigidity_frequency!r}: must be > 0 [Hz]")
        if not (0 < self.slack_strain <= 1e-2):
            raise ValueError(f"slack_strain = {self.slack_strain!r}: must be in (0, 1e-2] [-]")


def hang(spec: PayloadSpec, node: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
    """(hook block's four points (12,) or None, payload's four points (12,)) [m] hung
    from the rope's bottom node at ``node`` (3,) [m]: the hook block (if any) upright,
    it and the payload turned by the spec's yaw, the payload centred under its hook
    points at the height where the tightest sling is just at its length (unstretched;
    the others not longer)."""
    node = np.asarray(node, float)
    R0 = Rotation.from_euler("z", spec.yaw).as_matrix()
    block = None
    if spec.hook is None:
        hook_pts = node[None, :]
    else:  # the block upright, turned with the payload (a lifting beam over it)
        c_h = node - R0 @ np.asarray(spec.hook.rope_point, float)
        block = (c_h + spec.hook.body.offsets @ R0.T).ravel()
        hook_pts = c_h + np.asarray(spec.hook.hook_points, float) @ R0.T
    att = np.array([R0 @ np.asarray(s.attach, float) for s in spec.slings])
    top = np.array([hook_pts[s.hook_point] for s in spec.slings])
    c_xy = (top[:, :2] - att[:, :2]).mean(axis=0)
    dxy = top[:, :2] - (c_xy + att[:, :2])
    L = np.array([s.length for s in spec.slings])
    if np.any(np.hypot(dxy[:, 0], dxy[:, 1]) >= L):
        raise ValueError("payload: a sling is shorter than the horizontal distance it spans")
    c_z = np.max(top[:, 2] - np.sqrt(L**2 - np.sum(dxy**2, axis=1)) - att[:, 2])
    c = np.array([c_xy[0], c_xy[1], c_z])
    return block, (c + spec.body.offsets @ R0.T).ravel()


def rigging_drop(spec: PayloadSpec) -> float:
    """The depth [m] of the payload's centre of mass below the rope's bottom node in the
    unstretched hang of ``hang`` (block upright, slings at their lengths): the offset of
    the payload's ideal path below the rope end's (docs/payload.md §5). Exact for a
    payload whose rigging is symmetric about its centre; an unsymmetric one tilts at rest
    until its centre is under the hook, which moves the centre's depth by the tilt."""
    return -float(hang(spec, np.zeros(3))[1].reshape(4, 3)[:, 2].mean())


def lowest_depth(spec: PayloadSpec) -> float:
    """The depth [m] of the payload's lowest point below the rope's bottom node in the
    unstretched hang of ``hang``: ``rigging_drop(spec)`` plus the extent of its
    equimomental box (``RigidBody.corners``) below its centre, the payload upright (the
    yaw turns it about z, which leaves the extent unchanged). The scenario check of the
    planned payload against the ground (``scenario.payload.check_payload_ground``)."""
    return rigging_drop(spec) + float(-spec.body.corners[:, 2].min())


def _point_blocks(B: np.ndarray) -> sp.csr_matrix:
    """The block-diagonal matrix of the 3 x 3 blocks stacked in B (3 m, 3)."""
    return sp.block_diag([B[k : k + 3] for k in range(0, B.shape[0], 3)], format="csr")


# element kinds (a broken sling carries nothing: no force, stiffness or energy)
_BAR, _SLING, _PIN, _BROKEN = 0, 1, 2, 3


def _element_laws(
    kind: np.ndarray, L0: np.ndarray, k: np.ndarray, slack: np.ndarray, d: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(f = dU/dd (ne, 3) [N], K_dd (ne, 3, 3) [N/m], U (ne,) [J], tension (ne,) [N]) of
    the elements at their end-to-end vectors d (ne, 3): bars and slings by the axial law
    (``cable.element``; slack 0: linear), pins as zero-length springs of stiffness k."""
    ne = d.shape[0]
    a = np.empty(ne)  # K_dd = a I + b d d^T, f = a d
    b = np.zeros(ne)
    U = np.empty(ne)
    N = np.empty(ne)
    dd = np.einsum("ij,ij->i", d, d)
    for e in range(ne):
        if kind[e] == _PIN:
            a[e], U[e], N[e] = k[e], 0.5 * k[e] * dd[e], k[e] * math.sqrt(dd[e])
            continue
        if kind[e] == _BROKEN:
            a[e], U[e], N[e] = 0.0, 0.0, 0.0
            continue
        c = dd[e] / (L0[e] * L0[e])
        W, Wc, Wcc = _axial_partials(c, k[e], slack[e])
        a[e] = 2.0 * Wc / L0[e]
        b[e] = 4.0 * Wcc / L0[e] ** 3
        U[e] = L0[e] * W
        N[e] = axial_force(math.sqrt(c) - 1.0, k[e], slack[e])[0]
    K = a[:, None, None] * np.eye(3) + b[:, None, None] * np.einsum("ei,ej->eij", d, d)
    return a[:, None] * d, K, U, N


class PayloadSystem:
    """The crane with the hook block and payload bodies: coordinates [crane (n_c),
    bodies (12 each: the four points' positions)] (a ``MechanicalSystem`` with the
    crane's trolley constraint; the generic sparse path of ``integrate.dynamics``)."""

    def __init__(self, crane: CraneWorkspace | CraneModel, spec: PayloadSpec):
        ws = crane.workspace() if isinstance(crane, CraneModel) else crane
        if spec.hook is not None and ws.parts.hook_mass != 0.0:
            raise ValueError(
                f"hook_mass = {ws.parts.hook_mass:g} kg on the rope's bottom node with a "
                "rigid hook block: must be 0 (the block carries its own mass)"
            )
        self.crane, self.spec = ws, spec
        self.n_c = ws.ndof
        self.i_node = self.n_c - 6  # the rope's bottom node position (top node first)
        bodies = ([] if spec.hook is None else [spec.hook.body]) + [spec.body]
        self.bodies = tuple(bodies)
        self.start = tuple(self.n_c + 12 * b for b in range(len(bodies)))
        pm = np.concatenate([np.full(12, b.mass / 4.0) for b in bodies])
        self.point_mass = pm  # per coordinate [kg]
        wr = 2.0 * math.pi * spec.rigidity_frequency
        # local points: 0 the rope's bottom node, then 4 per body; an element's end-to-end
        # vector is d_e = sum_p W[e, p] X_p (rows of W: -weights at end a, +weights at b)
        npts = 1 + 4 * len(bodies)
        self.point_index = np.concatenate([[self.i_node], self.n_c + 3 * np.arange(npts - 1)])
        rows: list[np.ndarray] = []
        kind: list[int] = []
        L0: list[float] = []
        kk: list[float] = []
        slack: list[float] = []

        def element(pa, wa, pb, wb, kd, l0, stiff, sl):
            w = np.zeros(npts)
            np.add.at(w, pa, -np.asarray(wa, float))
            np.add.at(w, pb, np.asarray(wb, float))
            rows.append(w)
            kind.append(kd)
            L0.append(l0)
            kk.append(stiff)
            slack.append(sl)

        for ib, bd in enumerate(bodies):
            pts = 1 + 4 * ib + np.arange(4)
            k_bar = bd.bar_stiffness(spec.rigidity_frequency)
            for i, j in _EDGES:
                l0 = float(np.linalg.norm(bd.offsets[i] - bd.offsets[j]))
                element([pts[i]], [1.0], [pts[j]], [1.0], _BAR, l0, k_bar * l0, 0.0)
        pay = 1 + 4 * (len(bodies) - 1) + np.arange(4)
        if spec.hook is None:
            hook_ends = [(np.array([0]), np.ones(1))]
        else:
            hb, ph = spec.hook.body, 1 + np.arange(4)
            w_rope = hb.weights(_vec3(spec.hook.rope_point, "hook rope_point"))
            element([0], [1.0], ph, w_rope, _PIN, 0.0, hb.mass * wr * wr, 0.0)
            hook_ends = [(ph, hb.weights(_vec3(p, "hook point"))) for p in spec.hook.hook_points]
        self.n_bars_pins = len(rows)
        for ks, sg in enumerate(spec.slings):
            pa, wa = hook_ends[sg.hook_point]
            wb = spec.body.weights(np.asarray(sg.attach, float))
            kd = _BROKEN if ks in spec.broken else _SLING
            element(pa, wa, pay, wb, kd, sg.length, sg.EA, spec.slack_strain)
        self.W = np.array(rows)
        self.kind, self.L0 = np.array(kind), np.array(L0)
        self.k, self.slack = np.array(kk), np.array(slack)
        self.gravity = np.asarray(ws.parts.gravity, float)
        # drag: the rope's point law (cable.drag.hook_drag) at each of a body's four
        # points with a quarter of its drag area, in the crane's wind (None: still air)
        aero = ws.parts.aero
        areas = ([] if spec.hook is None else [spec.hook_CdA]) + [spec.payload_CdA]
        self._aero = tuple(
            None if aero is None or a == 0.0 else replace(aero, hook_CdA=a / 4.0) for a in areas
        )
        # each body's box corners as affine combinations of its points (the ground check)
        self._corner_w = tuple(np.array([b.weights(c) for c in b.corners]) for b in bodies)
        # the global coordinates of the local points, and the COO pattern of their block
        idx = (self.point_index[:, None] + np.arange(3)).ravel()
        self._local = idx
        self._rows = np.repeat(idx, idx.size)
        self._cols = np.tile(idx, idx.size)

    # ------------------------------------------------------------------ layout
    @property
    def ndof(self) -> int:
        return self.n_c + 12 * len(self.bodies)

    def with_crane(self, crane: CraneWorkspace) -> PayloadSystem:
        """The same bodies on another crane workspace (a remeshed rope)."""
        return type(self)(crane, self.spec)

    @property
    def n_slings(self) -> int:
        return len(self.spec.slings)

    def points(self, x: np.ndarray, body: int) -> np.ndarray:
        """The four points (4, 3) [m] of body ``body`` (0: the payload with the point
        hook; with a hook block 0: the block, 1: the payload)."""
        i0 = self.start[body]
        return np.asarray(x[i0 : i0 + 12]).reshape(4, 3)

    def lowest_heights(self, x: np.ndarray) -> np.ndarray:
        """The height z [m] of each body's lowest point at x (``self.bodies`` order): the
        lowest corner of its equimomental box (``RigidBody.corners``), exact under any
        rigid motion of the four points (the corners are affine combinations of them)."""
        return np.array(
            [float((w @ self.points(x, b)[:, 2]).min()) for b, w in enumerate(self._corner_w)]
        )

    def _laws(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``_element_laws`` of every element at x."""
        X = x[self._local].reshape(-1, 3)
        return _element_laws(self.kind, self.L0, self.k, self.slack, self.W @ X)

    def local_forces(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The elements' dU/dx at the local points' coordinates (the rope's bottom node,
        then the bodies; ``_local``) (n_loc,) [N] and their tangent (n_loc, n_loc) [N/m]
        (dense: the bodies' block), without gravity."""
        f, Kd, _, _ = self._laws(x)
        W = self.W
        # K = sum_e (W_e W_e^T) (x) K_dd,e over the local points
        Kl = np.einsum("ep,eq,eij->piqj", W, W, Kd).reshape(self._local.size, -1)
        return (W.T @ f).ravel(), Kl

    def body_weights(self, load_factor: float = 1.0) -> np.ndarray:
        """The bodies' gravity forces on their coordinates (12 per body) [N]."""
        return load_factor * self.point_mass * np.tile(self.gravity, len(self.bodies) * 4)

    def drag(
        self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """The wind's drag on the bodies' points: (F (n_b,) = -load_factor f [N] on the
        bodies' coordinates, K (n_b, 3) and C (n_b, 3) the 3 x 3 diagonal blocks of
        dF/dx [N/m] and dF/dv [N s/m] stacked per point, the drag's power sum f . v [W]
        at load factor 1). Each point i of a body carries f_i = c |w_i| w_i, c = rho
        (Cd A) / 8 (a quarter of the body's rho Cd A / 2), w_i = V(t, x_i) - v_i: the
        relative velocity of the point, so a turning body's points see different air
        and the drag also damps its rotation (``cable.drag.hook_drag``, the hook's law)."""
        nb = self.ndof - self.n_c
        F = np.zeros(nb)
        K = np.zeros((nb, 3))
        C = np.zeros((nb, 3))
        P = 0.0
        for b, aero in enumerate(self._aero):
            if aero is None:
                continue
            i0 = self.start[b]
            for i in range(4):
                j = i0 + 3 * i
                Fi, Ki, Ci, Pi = hook_drag(aero, t, x[j : j + 3], v[j : j + 3], load_factor)
                k = j - self.n_c
                F[k : k + 3] = Fi
                K[k : k + 3] = Ki
                C[k : k + 3] = Ci
                P += Pi
        return F, K, C, P

    @property
    def has_sling_damping(self) -> bool:
        """Whether the slings carry material damping (``sling_damping_time`` > 0)."""
        return self.spec.sling_damping_time > 0.0

    def sling_damping(
        self, x: np.ndarray, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """The slings' Kelvin-Voigt damping at the local points (``_local``): (f (n_loc,)
        [N], K = df/dx and C = df/dv (n_loc, n_loc) [N/m, N s/m], the dissipated power
        D >= 0 [W]). A sling of end-to-end vector d (length l, strain eps = l/L0 - 1,
        rate eps' = d.d' / (l L0)) carries the damping force

            N_d = tau EA s(eps) eps',   s = N'(eps) / EA  (the axial law's slope:
                                        1 taut, 0 slack, the C1 blend between),

        so a slack sling does not damp; on d it acts as f_d = N_d d / l = g d with
        g = tau EA s (d.d') / (l^2 L0) (the gradient of the dissipation function
        R = tau EA s L0 eps'^2 / 2 in d'), and it takes D = f_d . d' = N_d eps' L0 >= 0.
        Exact tangents: df_d/dd' = tau EA s / (l^2 L0) d d^T and
        df_d/dd = g I + d (dg/dd)^T, dg/dd = tau EA / L0 [s' (d.d') / (l^3 L0) d +
        s (d' / l^2 - 2 (d.d') d / l^4)] (s' = N''/EA: 1/(2 delta) in the blend)."""
        tau = self.spec.sling_damping_time
        n_loc = self._local.size
        W = self.W[self.n_bars_pins :]
        X = x[self._local].reshape(-1, 3)
        V = v[self._local].reshape(-1, 3)
        D, Dd = W @ X, W @ V
        fe = np.zeros_like(D)
        Ke = np.zeros((D.shape[0], 3, 3))
        Ce = np.zeros((D.shape[0], 3, 3))
        power = 0.0
        for e, sg in enumerate(self.spec.slings):
            if e in self.spec.broken:
                continue
            d, dd = D[e], Dd[e]
            L0, EA, delta = sg.length, sg.EA, self.spec.slack_strain
            l2 = float(d @ d)
            l = math.sqrt(l2)
            eps = l / L0 - 1.0
            slope = axial_force(eps, EA, delta)[1] / EA
            curv = 1.0 / (2.0 * delta) if abs(eps) < delta else 0.0
            dv = float(d @ dd)
            c = tau * EA / L0
            g = c * slope * dv / l2
            fe[e] = g * d
            power += g * dv
            Ce[e] = c * slope / l2 * np.outer(d, d)
            dg = c * (curv * dv / (l2 * l * L0) * d + slope * (dd / l2 - 2.0 * dv * d / (l2 * l2)))
            Ke[e] = g * np.eye(3) + np.outer(d, dg)
        f = (W.T @ fe).ravel()
        K = np.einsum("ep,eq,eij->piqj", W, W, Ke).reshape(n_loc, -1)
        C = np.einsum("ep,eq,eij->piqj", W, W, Ce).reshape(n_loc, -1)
        return f, K, C, power

    @property
    def has_drag(self) -> bool:
        """Whether any body carries drag (a drag area in a crane with wind)."""
        return any(a is not None for a in self._aero)

    # ----------------------------------------------------- MechanicalSystem API
    def mass(self, t: float) -> sp.csr_matrix:
        return sp.csr_matrix(sp.block_diag([self.crane.mass(t), sp.diags(self.point_mass)]))

    def payload_forces(
        self, x: np.ndarray, load_factor: float = 1.0
    ) -> tuple[np.ndarray, sp.coo_matrix]:
        """The bodies' and slings' forces F (ndof,) [N] (elements' dU/dx minus the
        bodies' weight times load_factor) and their tangent dF/dx (sparse)."""
        n = self.ndof
        F = np.zeros(n)
        F[self.n_c :] = -self.body_weights(load_factor)
        fl, Kl = self.local_forces(x)
        F[self._local] += fl
        return F, sp.coo_matrix((Kl.ravel(), (self._rows, self._cols)), shape=(n, n))

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        nc, n = self.n_c, self.ndof
        fc = self.crane.forces(t, x[:nc], v[:nc], load_factor)
        Fp, Kp = self.payload_forces(x, load_factor)
        F = Fp
        F[:nc] += fc.F
        zero = sp.csr_matrix((n - nc, n - nc))
        K = sp.block_diag([fc.K, zero], format="csr") + Kp.tocsr()
        C = sp.block_diag([fc.C, zero], format="csr")
        if self.has_sling_damping:  # the slings' material damping (sling_damping)
            fs, Ks, Cs, _ = self.sling_damping(x, v)
            F[self._local] += fs
            K = K + sp.csr_matrix((Ks.ravel(), (self._rows, self._cols)), shape=(n, n))
            C = C + sp.csr_matrix((Cs.ravel(), (self._rows, self._cols)), shape=(n, n))
        if not self.has_drag:
            return Forces(F, K, C)
        Fd, Kd, Cd, _ = self.drag(t, x, v, load_factor)
        F[nc:] += Fd
        blocks_K, blocks_C = _point_blocks(Kd), _point_blocks(Cd)
        K = K + sp.block_diag([sp.csr_matrix((nc, nc)), blocks_K], format="csr")
        C = C + sp.block_diag([sp.csr_matrix((nc, nc)), blocks_C], format="csr")
        return Forces(F, K, C)

    def prescribed(self, t: float) -> Prescribed:
        return self.crane.prescribed(t)

    def constraints(self, t: float, x: np.ndarray, v: np.ndarray) -> Constraints:
        nc = self.n_c
        con = self.crane.constraints(t, x[:nc], v[:nc])
        jac = sp.hstack([con.jac, sp.csr_matrix((con.jac.shape[0], self.ndof - nc))], "csr")
        return Constraints(con.phi, jac, con.gamma)

    # ------------------------------------------------------------- quantities
    def energies(self, t: float, x: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """The crane's energies (``CraneWorkspace.energies``) plus the bodies' kinetic
        energy and gravity potential and the strain energy of slings, bars and pin [J];
        ``total`` is the sum of all."""
        nc = self.n_c
        out = self.crane.energies(t, x[:nc], v[:nc])
        out.pop("total")
        xp, vp = x[nc:], v[nc:]
        g = np.tile(self.gravity, len(self.bodies) * 4)
        out["payload_kinetic"] = 0.5 * float(np.sum(self.point_mass * vp * vp))
        out["payload_gravity"] = -float(np.sum(self.point_mass * g * xp))
        U = self._laws(x)[2]
        out["sling_strain"] = float(U[self.n_bars_pins :].sum())
        out["rigidity_strain"] = float(U[: self.n_bars_pins].sum())
        out["total"] = float(sum(out.values()))
        return out

    def energy_account(self, s: State) -> tuple[float, float, dict]:
        """(E, E_moving, P) of the full state s for the step check and the work meter
        (``PayloadEnergyAccounts``): the whole system's energy [J], its energy in motion
        and strain [J] (gravity excluded), the drives' powers [W]."""
        nc = self.n_c
        share = State(s.t, s.q[:nc], s.v[:nc], s.qdd[:nc], s.a[:nc], s.lam)
        _, moving, p = self.crane.energy_account(share)
        e = self.energies(s.t, s.q, s.v)
        moving += e["payload_kinetic"] + e["sling_strain"] + e["rigidity_strain"]
        if self.has_sling_damping:  # the slings' damping loss (net: - sling_damping)
            p = dict(p)
            p["sling_damping"] = self.sling_damping(s.q, s.v)[3]
        if self.has_drag:  # the wind's power on the bodies: an input, as on the rope
            p = dict(p)
            p["wind_payload"] = self.drag(s.t, s.q, s.v)[3]
            p["wind"] = p.get("wind", 0.0) + p["wind_payload"]
        return e["total"], moving, p

    def sling_energies(self, x: np.ndarray) -> np.ndarray:
        """The strain energy of every sling (n_slings,) [J] (0 when slack or broken)."""
        return self._laws(x)[2][self.n_bars_pins :].copy()

    def sling_tensions(self, x: np.ndarray) -> np.ndarray:
        """The axial force of every sling (n_slings,) [N] (0 when slack)."""
        return self._laws(x)[3][self.n_bars_pins :].copy()

    def sling_vectors(self, x: np.ndarray) -> np.ndarray:
        """Each sling's vector (n_slings, 3) [m] from its hook point to its attachment."""
        X = x[self._local].reshape(-1, 3)
        return self.W[self.n_bars_pins :] @ X

    def hook_position(self, x: np.ndarray) -> np.ndarray:
        """The hook's position [m]: the rope's bottom node (point hook) or the hook
        block's centre of mass."""
        if self.spec.hook is None:
            return np.array(x[self.i_node : self.i_node + 3])
        return self.points(x, 0).mean(axis=0)

    def pose(self, x: np.ndarray, body: int) -> tuple[np.ndarray, Rotation]:
        """(centre of mass [m], orientation) of a body from its four points: the centroid
        (equal point masses) and the least-squares rotation of the rigid offsets onto
        the points (Kabsch), body axes to the inertial frame."""
        P = self.points(x, body)
        c = P.mean(axis=0)
        R, _ = Rotation.align_vectors(P - c, self.bodies[body].offsets)
        return c, R

    def payload_pose(self, x: np.ndarray) -> tuple[np.ndarray, Rotation]:
        return self.pose(x, len(self.bodies) - 1)

    def payload_angles(self, x: np.ndarray) -> np.ndarray:
        """(yaw about z, pitch about y, roll about x) [rad] of the payload: intrinsic
        z-y'-x'' (Tait-Bryan) angles of its orientation."""
        return self.payload_pose(x)[1].as_euler("ZYX")

    # ------------------------------------------------------------- start
    def initial_guess(self, x_crane: np.ndarray) -> np.ndarray:
        """A system vector with the crane at x_crane and the bodies hung from the rope's
        bottom node as ``hang`` places them."""
        x = np.concatenate([np.asarray(x_crane, float), np.zeros(self.ndof - self.n_c)])
        block, payload = hang(self.spec, x[self.i_node : self.i_node + 3])
        if block is not None:
            x[self.start[0] : self.start[0] + 12] = block
        x[self.start[-1] :] = payload
        return x

    def static_start(
        self, t: float = 0.0, load_steps: int = 4, options: NewtonOptions = NewtonOptions()
    ) -> State:
        """Static equilibrium of crane, hook and payload under gravity at t, as an
        integrator state (``system.simulation.static_start`` with the bodies).

        A payload hanging from one hook point can turn freely about the vertical through
        it (the rope has no torsion stiffness), so the static tangent is singular in
        that turn. The equilibrium is found with springs from the bodies' points to
        anchors, the anchors moved to each solution and the solve repeated with springs
        ten times weaker (from 1e-2 down to 1e-6 of the softest sling's EA/L0, then at
        that) until the points move by < 1e-10 m: the springs then carry < 1e-16 EA/L0 m
        of force, and the free turn stays where the initial guess put it (the spec's
        yaw). The stiff first springs carry a body whose slings start slack in the guess
        to its tilt in a few well-conditioned steps.

        Reeved (a compliant trolley constraint r_Q - r_C - c lambda = 0, docs/hoisting.md
        §2): the static solver knows rigid constraints only, so the runs' stretch is
        iterated as a sheave offset d = R^T c mu until it changes by < 1e-12 m, as
        ``system.simulation._compliant_static`` does for the crane alone (mu: the
        static multiplier, the whole hung weight: hook block, payload and falls)."""
        ws = self.crane
        c = ws.constraint_compliance(t)
        try:
            x, mu = self._anchored_static(self, t, None, load_steps, options)
        except (ValueError, ConvergenceError):
            if not self.has_drag:
                raise
            # a wind that turns the bodies about the hook (turbulence across them, a
            # yawed lifting beam whose payload swings beside the hook: weathervaning)
            # leaves no static rest at the spec's yaw: the bodies start from their rest
            # in still air (the crane and the rope's end in the wind), the wind's load
            # on them acting from t on
            still = replace(self.spec, payload_CdA=0.0, hook_CdA=0.0)
            x, mu = self._anchored_static(type(self)(ws, still), t, None, load_steps, options)
        if c > 0.0:
            sl = ws.slew_at(t)
            R = np.eye(3) if sl is None else sl[3]
            base = np.asarray(ws.parts.sheave_offset, float)
            d = np.zeros(3)
            for _ in range(_COMPLIANT_MAX_ITER):
                d_new = R.T @ (c * mu)
                change = float(np.max(np.abs(d_new - d)))
                if change <= _COMPLIANT_TOL:
                    break
                d = d_new
                offset = CraneModel(replace(ws.parts, sheave_offset=tuple(base + d)), ws.mesh)
                x, mu = self._anchored_static(type(self)(offset, self.spec), t, x, 1, options)
            else:
                raise ValueError(
                    f"reeved payload statics: the runs' stretch c lambda did not settle "
                    f"({change:.3g} m)"
                )
        return consistent_state(self, t, x, np.zeros(self.ndof))

    @staticmethod
    def _anchored_static(
        system: PayloadSystem,
        t: float,
        x: np.ndarray | None,
        load_steps: int,
        options: NewtonOptions,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(positions, trolley multipliers [N]) of ``system``'s equilibrium by the
        anchored solves of ``static_start``, from x (None: from the crane's own
        equilibrium with the bodies placed by ``initial_guess``)."""
        if x is None:
            ws = system.crane
            # from the crane's own equilibrium (rope and its end mass alone): on the
            # flexible crane, Newton from the straight-rope guess with the bodies diverged.
            # In still air: the wind's drag on the hook would blow a rope whose end mass
            # is the (absent) block's sideways, slack (the bodies' weight comes next)
            if ws.parts.aero is not None:
                ws = CraneModel(replace(ws.parts, aero=None), ws.mesh).workspace()
            x0 = straight_rope_guess(ws, t, np.array(ws.parts.structure.eta_gravity))
            x_c = solve_static(ws, x0, t, 2, options)
            assert isinstance(x_c, np.ndarray)
            x = system.initial_guess(x_c)
        n_c = system.n_c
        k_sling = min(sg.EA / sg.length for sg in system.spec.slings)
        moved = math.inf
        mu = np.zeros(3)
        for k in range(60):
            anchored = _Anchored(system, x[n_c:].copy(), k_sling * 10.0 ** -min(2 + k, 6))
            try:  # at full load: the crane is at its equilibrium already; a ramp from
                # zero load would pass through a nearly slack (tension-only) rope
                x_new, mu = solve_static(anchored, x, t, 1, options, return_multipliers=True)
            except ConvergenceError:
                if k:
                    raise
                x_new, mu = solve_static(
                    anchored, x, t, load_steps, options, return_multipliers=True
                )
            moved = float(np.max(np.abs(x_new[n_c:] - x[n_c:])))
            x = x_new
            if moved < 1e-10 and k >= 4:
                break
            if system.has_drag and moved < 1e-6 and k >= 4:
                # the wind's drag gives the free turn a (weak) stiffness of its own, which
                # the anchors approach only slowly: the system without anchors, from here
                try:
                    x, mu = solve_static(system, x, t, 1, options, return_multipliers=True)
                    break
                except ConvergenceError:
                    pass
        else:
            raise ValueError(f"payload statics: the anchored solve did not settle ({moved:.3g} m)")
        return x, np.asarray(mu, float)


class StructuredPayloadSystem(PayloadSystem):
    """``PayloadSystem`` that declares a structured step (``integrate.system.StructuredSystem``):
    the crane's own step operator and banded solver for the crane, the bodies' dense
    block, and their coupling through the rope's bottom node by a rank-3 update
    (``PayloadStepOperator``). The same equations as the sparse path."""

    def step_operator(self, t: float) -> PayloadStepOperator:
        return PayloadStepOperator(self, t)


class PayloadTangent:
    """The tangents of one force evaluation: the crane's (``CraneTangent``) and the
    elements' local block K_loc (dense), with the bodies' drag damping C_loc (or None)."""

    __slots__ = ("C_loc", "K_loc", "crane")

    def __init__(self, crane: Any, K_loc: np.ndarray, C_loc: np.ndarray | None = None):
        self.crane, self.K_loc, self.C_loc = crane, K_loc, C_loc

    def absmax(self) -> float:
        return max(self.crane.absmax(), float(np.max(np.abs(self.K_loc))))


class PayloadStepOperator:
    """The step equations of ``StructuredPayloadSystem`` at the end time t of a step
    (``integrate.system.StepOperator``): unknowns [qdd_crane (n_c), qdd_bodies (n_b),
    lambda (3)], residual [crane rows + elements' forces at the rope's bottom node;
    M_b qdd_b + F_b; Phi / beta'].

    Jacobian. With J_c the crane's step Jacobian (its own solver, on [qdd_c, lambda]),
    E the 3 columns of the rope's bottom node in it, and the elements' local block
    A = bp K_loc + [0, M_b] split at that node into A_hh (3 x 3), A_hb, A_bh, A_bb:

        [[J_c + E A_hh E^T, E A_hb], [A_bh E^T, A_bb]] [x_c; x_b] = [b_c; b_b]

    x_b = A_bb^-1 (b_b - A_bh E^T x_c) leaves (J_c + E S E^T) x_c = b_c - E A_hb A_bb^-1 b_b
    with S = A_hh - A_hb A_bb^-1 A_bh (3 x 3), solved by the rank-3 update: Z = J_c^-1 E
    (three solves per Jacobian), y = J_c^-1 b', x_c = y - Z (I + S E^T Z)^-1 S E^T y.
    """

    def __init__(self, system: StructuredPayloadSystem, t: float):
        self.system, self.t = system, t
        self.crane = system.crane.step_operator(t)
        self.nc = system.n_c
        self.nb = system.ndof - system.n_c
        self.mb = system.point_mass
        self.weights = system.body_weights()

    def _body_terms(
        self, qdd: np.ndarray, q: np.ndarray, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """(R added to the full force rows (n,), K_loc, C_loc or None) of the bodies and
        elements (with the bodies' drag: its K in K_loc, its C in C_loc)."""
        nc = self.nc
        sys_ = self.system
        fl, Kl = sys_.local_forces(q)
        R = np.zeros(q.shape[0])
        R[sys_._local] += fl
        R[nc:] += self.mb * qdd[nc:] - self.weights
        Cl: np.ndarray | None = None
        if sys_.has_sling_damping:  # the slings' material damping (sling_damping)
            fs, Ks, Cs, _ = sys_.sling_damping(q, v)
            R[sys_._local] += fs
            Kl = Kl + Ks
            Cl = Cs
        if not sys_.has_drag:
            return R, Kl, Cl
        Fd, Kd, Cd, _ = sys_.drag(self.t, q, v)
        R[nc:] += Fd
        Cl = np.zeros_like(Kl) if Cl is None else Cl
        for k in range(0, self.nb, 3):  # local order: the rope's node (3), then the bodies
            Kl[3 + k : 6 + k, 3 + k : 6 + k] += Kd[k : k + 3]
            Cl[3 + k : 6 + k, 3 + k : 6 + k] += Cd[k : k + 3]
        return R, Kl, Cl

    def saddle_residual(
        self,
        qdd: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, PayloadTangent | None]:
        nc = self.nc
        op = self.crane
        out = op.saddle_residual(qdd[:nc], q[:nc], v[:nc], lam, bp, tangent)
        if out is None:  # the crane's composed path (a trolley mass, rope damping)
            from ..integrate.residual import saddle_residual as _saddle

            Mq = op.mass_times(qdd[:nc])
            if tangent:
                F, tan_c = op.forces(q[:nc], v[:nc])
            else:
                F, tan_c = op.residual_forces(q[:nc], v[:nc]), None
            phi, G = op.constraints(q[:nc], v[:nc])
            Rc = np.empty(nc + phi.shape[0])
            fmax, qmax = _saddle(Mq, F, G, lam, phi, bp, q[:nc], Rc)
        else:
            Rc, fmax, qmax, tan_c = out
        Rb, Kl, Cl = self._body_terms(qdd, q, v)
        R = np.concatenate([Rc[:nc] + Rb[:nc], Rb[nc:], Rc[nc:]])
        fb = float(np.max(np.abs(Rb[nc:] + self.weights))) if self.nb else 0.0
        fmax = max(fmax, fb, float(np.max(np.abs(Rb[:nc]))) if nc else 0.0)
        qmax = max(qmax, float(np.max(np.abs(q[nc:]))))
        return R, fmax, qmax, (PayloadTangent(tan_c, Kl, Cl) if tangent else None)

    def jacobian(self, tangent: PayloadTangent, gp: float, bp: float) -> _PayloadSolver:
        return _PayloadSolver(
            self, self.crane.jacobian(tangent.crane, gp, bp), tangent.K_loc, bp, tangent.C_loc, gp
        )

    # the parts of the step, for a caller that composes them (``dynamics``' fallback)
    def mass_times(self, qdd: np.ndarray) -> np.ndarray:
        return np.concatenate([self.crane.mass_times(qdd[: self.nc]), self.mb * qdd[self.nc :]])

    def forces(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, PayloadTangent]:
        Fc, tan_c = self.crane.forces(q[: self.nc], v[: self.nc])
        Rb, Kl, Cl = self._body_terms(np.zeros_like(q), q, v)
        return np.concatenate([Fc, np.zeros(self.nb)]) + Rb, PayloadTangent(tan_c, Kl, Cl)

    def residual_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        Fc = self.crane.residual_forces(q[: self.nc], v[: self.nc])
        return np.concatenate([Fc, np.zeros(self.nb)]) + self._body_terms(np.zeros_like(q), q, v)[0]

    def constraints(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        phi, G = self.crane.constraints(q[: self.nc], v[: self.nc])
        return phi, np.hstack([G, np.zeros((G.shape[0], self.nb))])


class _PayloadSolver:
    """The solver of ``PayloadStepOperator.jacobian`` (see there)."""

    def __init__(
        self,
        op: PayloadStepOperator,
        crane_solver: Any,
        K_loc: np.ndarray,
        bp: float,
        C_loc: np.ndarray | None = None,
        gp: float = 0.0,
    ):
        nc, nb = op.nc, op.nb
        self.nc, self.nb, self.crane = nc, nb, crane_solver
        A = bp * K_loc
        if C_loc is not None:  # the bodies' drag damping (the Jacobian's gamma' C)
            A = A + gp * C_loc
        A[3:, 3:] += np.diag(op.mb)  # local order: the rope's node (3), then the bodies
        self.A_hh, self.A_hb, self.A_bh = A[:3, :3], A[:3, 3:], A[3:, :3]
        self.lu_bb = scipy.linalg.lu_factor(A[3:, 3:])
        self.S = self.A_hh - self.A_hb @ scipy.linalg.lu_solve(self.lu_bb, self.A_bh)
        self.ih = op.system.i_node  # the node's rows in the crane's [qdd_c, lambda]
        n_cs = nc + 3  # [qdd_c, lambda]: the trolley constraint's three rows
        Z = np.empty((n_cs, 3))
        for k in range(3):
            e = np.zeros(n_cs)
            e[self.ih + k] = 1.0
            Z[:, k] = crane_solver.solve(e)
        self.Z = Z
        self.cap = scipy.linalg.lu_factor(np.eye(3) + self.S @ Z[self.ih : self.ih + 3])

    def solve(self, b: np.ndarray) -> np.ndarray:
        nc, nb, ih = self.nc, self.nb, self.ih
        b_c = np.concatenate([b[:nc], b[nc + nb :]])
        b_b = b[nc : nc + nb]
        u = scipy.linalg.lu_solve(self.lu_bb, b_b)
        b_c[ih : ih + 3] -= self.A_hb @ u
        y = self.crane.solve(b_c)
        w = scipy.linalg.lu_solve(self.cap, self.S @ y[ih : ih + 3])
        x_c = y - self.Z @ w
        x_b = scipy.linalg.lu_solve(self.lu_bb, b_b - self.A_bh @ x_c[ih : ih + 3])
        return np.concatenate([x_c[:nc], x_b, x_c[nc:]])


class _Anchored:
    """A ``PayloadSystem`` with springs of stiffness k [N/m] from the bodies' coordinates
    to ``anchor`` (``PayloadSystem.static_start``)."""

    def __init__(self, system: PayloadSystem, anchor: np.ndarray, k: float):
        self.system, self.anchor, self.k = system, anchor, k
        self.ndof = system.ndof
        n_b = system.ndof - system.n_c
        self._K = sp.block_diag([sp.csr_matrix((system.n_c, system.n_c)), k * sp.eye(n_b)], "csr")

    def mass(self, t: float) -> sp.csr_matrix:
        return self.system.mass(t)

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        f = self.system.forces(t, x, v, load_factor)
        F = f.F.copy()
        nc = self.system.n_c
        F[nc:] += self.k * (x[nc:] - self.anchor)
        return Forces(F, f.K + self._K, f.C)

    def prescribed(self, t: float) -> Prescribed:
        return self.system.prescribed(t)

    def constraints(self, t: float, x: np.ndarray, v: np.ndarray) -> Constraints:
        return self.system.constraints(t, x, v)


class PayloadEnergyAccounts(EnergyAccounts):
    """The per-step energy check of a payload run (``dynamics.simulate``'s step_check;
    docs/payload.md §5), the crane's (``crane.step_energy_excess``) on the whole system:

        E = the crane's energy + the bodies' kinetic and gravity energy + the strain of
            slings, rigidity bars and pin (``PayloadSystem.energies``' total)
        E_moving = the crane's (kinetic + rope and runs' strain) + the bodies' kinetic +
            sling, bar and pin strain
        P = the crane's drive powers (trolley, hoist, slew, structural damping, wind):
            the drives act on the crane only, and the bodies exchange work with the
            crane through the rope's bottom node alone, an internal force of the whole

    so a step passes when E1 - E0 - W <= ENERGY_CHECK_TOL (E_moving0 + E_moving1 + |W|)
    + 1 J, W the drives' net work by the trapezoidal rule. The account of the last state
    is kept (each step costs one energy and one power evaluation), and the work meter
    reads the powers from it (``WorkMeter(accounts=...)``: it is handed the crane's
    workspace and a ``CraneShare``, whose ``system`` / ``full`` are unwrapped here)."""

    def account(self, system: Any, state: State) -> tuple[float, float, dict]:
        """(E [J], E_moving [J], P [W]) of the full state of ``system`` (or of the
        ``CraneShare`` the work meter hands over)."""
        full = getattr(state, "full", None)
        if full is not None:
            system, state = state.system, full  # type: ignore[attr-defined]
        return super().account(system, state)  # the crane's memo of the last state

    def __call__(self, system: Any, s0: State, s1: State) -> tuple[float, float]:
        return step_energy_excess(self.account(system, s0), self.account(system, s1), s1.t - s0.t)


class PayloadRemesher:
    """The after_step hook of a payload run: the crane's rope remesh
    (``system.simulation.Remesher``) on the crane's share of the state, the bodies'
    coordinates carried over unchanged behind the new crane vector."""

    def __init__(self, events: list | None = None) -> None:
        # events: the list the RemeshEvents go to (a new one by default)
        self.crane = Remesher([] if events is None else events)

    @property
    def events(self) -> list:
        return self.crane.events

    def __call__(self, system: PayloadSystem, state: State) -> tuple[PayloadSystem, State]:
        nc = system.n_c
        sub = State(state.t, state.q[:nc], state.v[:nc], state.qdd[:nc], state.a[:nc], state.lam)
        ws, new = self.crane(system.crane, sub)
        if ws is system.crane:
            return system, state
        q, v, qdd, a = (
            np.concatenate([n, x[nc:]])
            for n, x in zip((new.q, new.v, new.qdd, new.a), (state.q, state.v, state.qdd, state.a))
        )
        return system.with_crane(ws), State(state.t, q, v, qdd, a, state.lam)


@dataclass
class PayloadRun:
    """The outputs of ``run_payload`` at the output times t (n,) [s]: hook position
    (n, 3) [m], payload centre of mass (n, 3) [m], payload (yaw, pitch, roll) (n, 3)
    [rad] (z-y'-x'' angles, yaw unwrapped through turns), hook block (yaw, pitch, roll)
    (n, 3) [rad] (zeros with the point hook), sling tensions (n, k) [N], the trolley's
    force on the rope |lambda| (n,) [N], total energy (n,) [J]; remesh events; stats."""

    t: np.ndarray
    hook: np.ndarray
    payload: np.ndarray
    payload_angles: np.ndarray
    hook_angles: np.ndarray
    sling_tension: np.ndarray
    rope_tension: np.ndarray
    energy: np.ndarray
    events: list
    stats: StepStats
    final_system: PayloadSystem
    final_state: State


def run_payload(
    crane: CraneModel,
    spec: PayloadSpec,
    t_end: float,
    dt: float,
    scheme: AlphaScheme,
    output_every: int = 1,
    options: NewtonOptions = NewtonOptions(),
    state: State | None = None,
    structured: bool = True,
) -> PayloadRun:
    """Simulate the crane with the hook block and payload from static equilibrium at
    t = 0 (or ``state``) to t_end [s] at step dt [s], remeshing the rope as the crane
    run does; structured: the crane's own step with the bodies coupled by a rank-3
    update (``StructuredPayloadSystem``), else the generic sparse path (the same
    equations)."""
    if not structured and crane.workspace().constraint_compliance(0.0) > 0.0:
        # the generic sparse path's constraint rows have no compliance block (the
        # integrator's zero (2,2) block): it would run the reeved crane unreeved
        raise ValueError(
            "run_payload(structured=False): the reeved crane (a compliant trolley "
            "constraint) runs on the structured path only; allowed: structured=True"
        )
    system = (StructuredPayloadSystem if structured else PayloadSystem)(crane, spec)
    state = system.static_start(options=options) if state is None else state
    rec: dict[str, list] = {k: [] for k in ("t", "h", "p", "pa", "ha", "T", "lam", "E")}

    last = [system]  # the system of the last output (the final one: a remesh makes new ones)

    def on_output(sys: PayloadSystem, s: State) -> None:
        last[0] = sys
        rec["t"].append(s.t)
        rec["h"].append(sys.hook_position(s.q))
        rec["p"].append(sys.payload_pose(s.q)[0])
        rec["pa"].append(sys.payload_angles(s.q))
        rec["ha"].append(sys.pose(s.q, 0)[1].as_euler("ZYX") if spec.hook else np.zeros(3))
        rec["T"].append(sys.sling_tensions(s.q))
        rec["lam"].append(float(np.linalg.norm(s.lam)))
        rec["E"].append(sys.energies(s.t, s.q, s.v)["total"])

    remesh = PayloadRemesher()
    _, final, stats = simulate(
        system,
        state,
        t_end,
        dt,
        scheme,
        options,
        output_every,
        on_output=on_output,
        after_step=remesh,
        keep_outputs=False,
        step_check=PayloadEnergyAccounts(),
    )
    pa, ha = np.array(rec["pa"]), np.array(rec["ha"])
    pa[:, 0], ha[:, 0] = np.unwrap(pa[:, 0]), np.unwrap(ha[:, 0])
    return PayloadRun(
        np.array(rec["t"]),
        np.array(rec["h"]),
        np.array(rec["p"]),
        pa,
        ha,
        np.array(rec["T"]),
        np.array(rec["lam"]),
        np.array(rec["E"]),
        list(remesh.events),
        stats,
        last[0],
        final,
    )
