"""A rope reeved over sheaves: spans of ALE-ANCF elements whose material coordinate at
each sheave is an unknown (docs/sheave.md).

The rope is a sequence of stations in material order, a rope end, sheaves, a rope end,
with a span of elements between each two. A station is held: fixed, moving along a
prescribed path c(t), on a point-mass body, or (a rope end only) free. At a sheave the
two spans meeting there each end in a node of their own (own gradient: the rope changes
direction at the sheave), both pinned to the sheave's point by 3 constraint rows each,
and the material coordinate S_k of the rope at the sheave is a coordinate of the system,
shared by the two spans. Inside a span the nodes' material coordinates follow the span's
end coordinates linearly (s_i = (1 - w_i) sigma_A + w_i sigma_B, w_i = i / n_e): an ALE
mesh that keeps each span's elements of equal material length while the material flows
over the sheaves.

Coordinates x = [span nodes (r, r'), 6 each, span by span; S_k, one per sheave; body
positions, 3 each] [m, -, m, m]. The equations are Lagrange's equations of the kinetic
energy T(x, xd), the strain energy U(x) and gravity's V(x) of the discretised rope plus
the bodies, with the sheave friction as a generalised force on S_k:

    M(x) xdd + F(x, xd) + Phi_x^T lambda = 0,     Phi(t, x) = 0,

the mass matrix depending on x (the material coordinates couple to the nodal rates).
The system declares its own step (``step_operator``): ``integrate.dynamics`` forms the
same generalized-alpha step and Newton iteration with it, the residual M(x) xdd + F
and its Jacobian M + gamma' C + beta' K (K includes d(M xdd)/dx) being the system's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as la
from numba import njit
from numpy.typing import ArrayLike

from ..integrate.dynamics import State, StepStats, simulate
from ..integrate.newton import NewtonOptions, absmax
from ..integrate.scheme import AlphaScheme, newmark
from ..integrate.system import ConvergenceError, Forces, Prescribed
from . import _sheave_generated as sg
from .element import _curvature_exponent, axial_force, energy_partials, gauss_rule
from .section import CableSection

Motion = Callable[[float], tuple[ArrayLike, ArrayLike, ArrayLike]]
HOLD_KINDS = ("fixed", "moving", "body", "free")


@dataclass(frozen=True)
class Hold:
    """How a station is held. kind: 'fixed' (at ``position``), 'moving' (along
    ``motion(t) -> (c [m], c' [m/s], c'' [m/s^2])``), 'body' (on body ``body`` at the
    offset it has at t = 0) or 'free' (rope ends only). position: the station's place at
    t = 0 [m] (the start geometry of the spans)."""

    kind: str
    position: tuple[float, float, float]
    motion: Motion | None = None
    body: int = -1

    def __post_init__(self):
        if self.kind not in HOLD_KINDS:
            raise ValueError(f"hold.kind = {self.kind!r}: must be one of {HOLD_KINDS}")
        if len(self.position) != 3 or not all(math.isfinite(v) for v in self.position):
            raise ValueError(f"hold.position = {self.position!r}: must be 3 finite numbers [m]")
        if self.kind == "moving" and self.motion is None:
            raise ValueError("hold.motion: a 'moving' hold needs motion(t) -> (c, c', c'')")


def _xyz(p: ArrayLike) -> tuple[float, float, float]:
    a = np.asarray(p, dtype=float).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))


def fixed(position: ArrayLike) -> Hold:
    """Held at a fixed point [m]."""
    return Hold("fixed", _xyz(position))


def moving(motion: Motion, t0: float = 0.0) -> Hold:
    """Held on the prescribed path motion(t) -> (c, c', c'') [m, m/s, m/s^2]."""
    return Hold("moving", _xyz(motion(t0)[0]), motion)


def on_body(body: int, position: ArrayLike) -> Hold:
    """Held on point-mass body ``body``, at ``position`` [m] at t = 0."""
    return Hold("body", _xyz(position), body=int(body))


def free(position: ArrayLike) -> Hold:
    """A free rope end, at ``position`` [m] at t = 0."""
    return Hold("free", _xyz(position))


@dataclass(frozen=True)
class SheaveFriction:
    """The capstan law at a sheave, regularised in the slip speed (docs/sheave.md §4).

    With w = dS/dt the slip speed (S: the rope's material coordinate at the sheave; w > 0
    when the rope runs from the span after the sheave, b, into the span before it, a) the
    tension ratio across the sheave is

        T_a / T_b = exp(mu_theta tanh(w / slip_speed))

    the Euler-Eytelwein law T_tight = T_slack e^(mu theta) in either direction once
    |w| >> slip_speed, smooth through w = 0. mu_theta: friction coefficient times wrap
    angle [-] (an efficiency eta per sheave is mu_theta = ln(1/eta)); slip_speed [m/s].
    """

    mu_theta: float
    slip_speed: float = 1e-3

    def __post_init__(self):
        if not (math.isfinite(self.mu_theta) and 0.0 <= self.mu_theta <= 5.0):
            raise ValueError(f"friction.mu_theta = {self.mu_theta!r}: must be in [0, 5] [-]")
        if not (math.isfinite(self.slip_speed) and 1e-7 <= self.slip_speed <= 1.0):
            raise ValueError(
                f"friction.slip_speed = {self.slip_speed!r}: must be in [1e-7, 1] [m/s]"
            )

    @classmethod
    def capstan(cls, mu: float, theta: float, slip_speed: float = 1e-3) -> SheaveFriction:
        """Coulomb friction mu [-] over the wrap angle theta [rad]."""
        if not (math.isfinite(mu) and mu >= 0.0):
            raise ValueError(f"friction.mu = {mu!r}: must be >= 0 [-]")
        if not (math.isfinite(theta) and 0.0 <= theta <= 2.0 * math.pi):
            raise ValueError(f"friction.theta = {theta!r}: must be in [0, 2 pi] [rad]")
        return cls(mu * theta, slip_speed)

    @classmethod
    def efficiency(cls, eta: float, slip_speed: float = 1e-3) -> SheaveFriction:
        """A sheave of efficiency eta (T_slack / T_tight while slipping) [-]."""
        if not (math.isfinite(eta) and 0.5 <= eta <= 1.0):
            raise ValueError(f"friction.efficiency = {eta!r}: must be in [0.5, 1] [-]")
        return cls(math.log(1.0 / eta), slip_speed)

    def ratio(self, w: float) -> tuple[float, float]:
        """(T_a / T_b, its derivative in w [s/m]) at the slip speed w [m/s]."""
        th = math.tanh(w / self.slip_speed)
        r = math.exp(self.mu_theta * th)
        return r, r * self.mu_theta * (1.0 - th * th) / self.slip_speed


@dataclass(frozen=True)
class Station:
    """A rope end (material coordinate fixed, or prescribed) or a sheave (material
    coordinate free). inertia: a sheave's rotary inertia as the equivalent mass J / R^2
    [kg] of the rope running over it without slip on the sheave's groove (kinetic energy
    1/2 J (w/R)^2). material: a rope end's material law t -> (dsigma, sigma', sigma'')
    [m, m/s, m/s^2], the change of its material coordinate since t = 0 (dsigma(0) = 0):
    a winch drum reeling the rope in (the rope's material leaves the system there)."""

    hold: Hold
    sheave: bool = False
    friction: SheaveFriction | None = None
    inertia: float = 0.0
    material: Motion | None = None

    def __post_init__(self):
        if not (math.isfinite(self.inertia) and self.inertia >= 0.0):
            raise ValueError(f"sheave.inertia = {self.inertia!r}: must be >= 0 [kg] (J / R^2)")
        if self.inertia and not self.sheave:
            raise ValueError("sheave.inertia: only a sheave has a rotary inertia")
        if self.material is not None:
            if self.sheave:
                raise ValueError("station.material: only a rope end's material is prescribed")
            d0 = float(np.asarray(self.material(0.0)[0]))
            if d0 != 0.0:
                raise ValueError(
                    f"station.material(0) = {d0!r}: must be 0 (a change since t = 0) [m]"
                )


def rope_end(hold: Hold, material: Motion | None = None) -> Station:
    """A rope end: its material point is attached to the hold; with ``material`` the
    material coordinate there moves by material(t) -> (dsigma, sigma', sigma'') [m, m/s,
    m/s^2] (rope reeled in at a drum: dsigma > 0 at the first station)."""
    return Station(hold, sheave=False, material=material)


def sheave(hold: Hold, friction: SheaveFriction | None = None, inertia: float = 0.0) -> Station:
    """A sheave on the hold, frictionless unless ``friction`` is given; ``inertia``: its
    rotary inertia as J / R^2 [kg]."""
    return Station(hold, sheave=True, friction=friction, inertia=inertia)


@dataclass(frozen=True)
class Span:
    """The rope between two stations: unstretched length [m], elements."""

    length: float
    n_elements: int

    def __post_init__(self):
        if not (math.isfinite(self.length) and self.length > 0.0):
            raise ValueError(f"span.length = {self.length!r}: must be > 0 [m]")
        if not (isinstance(self.n_elements, int) and 1 <= self.n_elements <= 200):
            raise ValueError(
                f"span.n_elements = {self.n_elements!r}: must be an integer in [1, 200]"
            )


@dataclass(frozen=True)
class Body:
    """A point mass [kg] at position [m] (t = 0): a hook block, an end mass."""

    mass: float
    position: tuple[float, float, float]

    def __post_init__(self):
        if not (math.isfinite(self.mass) and self.mass > 0.0):
            raise ValueError(f"body.mass = {self.mass!r}: must be > 0 [kg]")


@njit(cache=True)
def _elastic_kernel(Qe, B, Bl, Bll, Cc, Cl, Cll, w, l, EA, EI, m, slack, U, g, H):
    """Strain energy U_e = l sum_g w_g W(c, d, e) of each element with its gradient g
    (ne, 13) and Hessian H (ne, 13, 13) in (q (12), l) at fixed q: the chain rule through
    the invariants c = r'.r', d = r''.r'', e = r'.r'' with r' = B q, r'' = C q (B, C and
    their l-derivatives generated) and the energy partials of ``element.energy_partials``."""
    ne, ng = B.shape[0], B.shape[1]
    a = np.empty(3)
    b = np.empty(3)
    al = np.empty(3)
    bl = np.empty(3)
    all_ = np.empty(3)
    bll = np.empty(3)
    z1 = np.empty((3, 13))
    z2 = np.empty((3, 13, 13))
    Wz = np.empty(3)
    Wzz = np.empty((3, 3))
    for el in range(ne):
        for gp in range(ng):
            for i in range(3):
                a[i] = b[i] = al[i] = bl[i] = all_[i] = bll[i] = 0.0
                for k in range(4):
                    x = Qe[el, k, i]
                    a[i] += B[el, gp, k] * x
                    b[i] += Cc[el, gp, k] * x
                    al[i] += Bl[el, gp, k] * x
                    bl[i] += Cl[el, gp, k] * x
                    all_[i] += Bll[el, gp, k] * x
                    bll[i] += Cll[el, gp, k] * x
            c = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
            d = b[0] * b[0] + b[1] * b[1] + b[2] * b[2]
            e = a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
            W, Wc, Wd, We, Wcc, Wcd, Wce, Wdd, Wde, Wee = energy_partials(c, d, e, EA, EI, m, slack)
            Wz[0], Wz[1], Wz[2] = Wc, Wd, We
            Wzz[0, 0], Wzz[0, 1], Wzz[0, 2] = Wcc, Wcd, Wce
            Wzz[1, 0], Wzz[1, 1], Wzz[1, 2] = Wcd, Wdd, Wde
            Wzz[2, 0], Wzz[2, 1], Wzz[2, 2] = Wce, Wde, Wee
            z2[:] = 0.0
            for k in range(4):
                Bk, Ck = B[el, gp, k], Cc[el, gp, k]
                Blk, Clk = Bl[el, gp, k], Cl[el, gp, k]
                for i in range(3):
                    p = 3 * k + i
                    z1[0, p] = 2.0 * a[i] * Bk
                    z1[1, p] = 2.0 * b[i] * Ck
                    z1[2, p] = b[i] * Bk + a[i] * Ck
                    z2[0, p, 12] = z2[0, 12, p] = 2.0 * (al[i] * Bk + a[i] * Blk)
                    z2[1, p, 12] = z2[1, 12, p] = 2.0 * (bl[i] * Ck + b[i] * Clk)
                    z2[2, p, 12] = z2[2, 12, p] = bl[i] * Bk + b[i] * Blk + al[i] * Ck + a[i] * Clk
                    for j in range(4):
                        Bj, Cj = B[el, gp, j], Cc[el, gp, j]
                        r = 3 * j + i
                        z2[0, p, r] = 2.0 * Bk * Bj
                        z2[1, p, r] = 2.0 * Ck * Cj
                        z2[2, p, r] = Bk * Cj + Ck * Bj
            z1[0, 12] = 2.0 * (a[0] * al[0] + a[1] * al[1] + a[2] * al[2])
            z1[1, 12] = 2.0 * (b[0] * bl[0] + b[1] * bl[1] + b[2] * bl[2])
            z1[2, 12] = 0.0
            z2[0, 12, 12] = 0.0
            z2[1, 12, 12] = 0.0
            z2[2, 12, 12] = 0.0
            for i in range(3):
                z1[2, 12] += al[i] * b[i] + a[i] * bl[i]
                z2[0, 12, 12] += 2.0 * (al[i] * al[i] + a[i] * all_[i])
                z2[1, 12, 12] += 2.0 * (bl[i] * bl[i] + b[i] * bll[i])
                z2[2, 12, 12] += all_[i] * b[i] + 2.0 * al[i] * bl[i] + a[i] * bll[i]
            wg = w[gp]
            wl = wg * l[el]
            U[el] += wl * W
            for p in range(13):
                Wt = Wz[0] * z1[0, p] + Wz[1] * z1[1, p] + Wz[2] * z1[2, p]
                g[el, p] += wl * Wt
                H[el, p, 12] += wg * Wt
                H[el, 12, p] += wg * Wt
                for r in range(13):
                    acc = 0.0
                    for u in range(3):
                        acc += Wz[u] * z2[u, p, r]
                        for v in range(3):
                            acc += Wzz[u, v] * z1[u, p] * z1[v, r]
                    H[el, p, r] += wl * acc
            g[el, 12] += wg * W


class DenseTangent:
    """M, K = dF/dx, C = dF/dxd (dense, ndof x ndof) of one evaluation."""

    def __init__(self, M: np.ndarray, K: np.ndarray, C: np.ndarray):
        self.M, self.K, self.C = M, K, C

    def absmax(self) -> float:
        """max |K| [N/m]."""
        return float(np.max(np.abs(self.K))) if self.K.size else 0.0


class DenseLU:
    """A factorised dense saddle-point matrix (``LinearSolver``)."""

    def __init__(self, J: np.ndarray):
        self.lu = la.lu_factor(J, check_finite=False)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """J^-1 b."""
        return la.lu_solve(self.lu, b, check_finite=False)


@dataclass(frozen=True)
class Evaluation:
    """One evaluation of the rope at (t, x, xd, xdd): the residual's force part
    F_all = M(x) xdd + F(x, xd) [N] (no constraint forces), the inertia part alone, and
    (with tangents) M, K, C of ``DenseTangent``."""

    force: np.ndarray
    inertia: np.ndarray
    tangent: DenseTangent | None


class SheaveRope:
    """A rope reeved over sheaves (module docstring). ``section``: the rope's EA [N], EI
    [N m^2], rhoA [kg/m] (its damping is not modelled here: D must be 0); ``stations``:
    rope end, sheaves..., rope end; ``spans``: one fewer than the stations; ``bodies``:
    point masses the holds may refer to; ``gravity`` [m/s^2]; ``curvature``: 'paper' or
    'exact'; ``gauss``: points per element of the strain energy."""

    def __init__(
        self,
        section: CableSection,
        stations: Sequence[Station],
        spans: Sequence[Span],
        bodies: Sequence[Body] = (),
        gravity: ArrayLike = (0.0, 0.0, -9.81),
        curvature: str = "paper",
        gauss: int = 5,
    ):
        stations, spans, bodies = tuple(stations), tuple(spans), tuple(bodies)
        if len(stations) < 2 or len(spans) != len(stations) - 1:
            raise ValueError(
                f"stations: {len(stations)} given with {len(spans)} spans: need >= 2 stations"
                " and one span fewer"
            )
        if stations[0].sheave or stations[-1].sheave:
            raise ValueError("stations: the first and the last station must be rope ends")
        for k, st in enumerate(stations[1:-1], start=1):
            if not st.sheave:
                raise ValueError(f"stations[{k}]: an inner station must be a sheave")
            if st.hold.kind == "free":
                raise ValueError(f"stations[{k}]: a sheave must be held (fixed, moving or body)")
        for k, st in enumerate(stations):
            if st.hold.kind == "body" and not 0 <= st.hold.body < len(bodies):
                raise ValueError(
                    f"stations[{k}].hold.body = {st.hold.body}: must be in [0, {len(bodies) - 1}]"
                )
        if section.damping != 0.0:
            raise ValueError("section.damping: the sheave rope has no Kelvin-Voigt damping (0)")
        if not (isinstance(gauss, int) and 2 <= gauss <= 10):
            raise ValueError(f"gauss = {gauss!r}: must be an integer in [2, 10]")
        self.section, self.stations, self.spans, self.bodies = section, stations, spans, bodies
        self.gravity = np.asarray(gravity, dtype=float).reshape(3)
        self.m_curv = _curvature_exponent(curvature)
        self.xi, self.w = gauss_rule(gauss)
        # layout
        self.node0 = []  # first node of each span
        n = 0
        for sp_ in spans:
            self.node0.append(n)
            n += sp_.n_elements + 1
        self.n_nodes = n
        self.sheave_index = {}  # station -> coordinate of its S
        k = 6 * n
        for j, st in enumerate(stations):
            if st.sheave:
                self.sheave_index[j] = k
                k += 1
        self.body0 = k
        self.ndof = k + 3 * len(bodies)
        self.sigma0 = np.concatenate([[0.0], np.cumsum([s.length for s in spans])])
        self._elements()
        self._constraint_rows()

    # ------------------------------------------------------------------ layout
    def _elements(self) -> None:
        dofs, wts = [], []
        dump = self.ndof  # the column of a constant material coordinate (dropped)
        for j, sp_ in enumerate(self.spans):
            ia = self.sheave_index.get(j, dump)
            ib = self.sheave_index.get(j + 1, dump)
            for i in range(sp_.n_elements):
                n0 = self.node0[j] + i
                dofs.append(list(range(6 * n0, 6 * n0 + 12)) + [ia, ib])
                w1, w2 = i / sp_.n_elements, (i + 1) / sp_.n_elements
                wts.append([[1.0 - w1, w1], [1.0 - w2, w2]])
        self.el_dofs = np.array(dofs, dtype=np.int64)
        self.el_W = np.array(wts)  # (ne, 2, 2): (s1, s2) = W (sigma_A, sigma_B)
        self.el_span = np.concatenate([[j] * s.n_elements for j, s in enumerate(self.spans)])
        self.ne = len(dofs)

    def station_nodes(self, j: int) -> list[int]:
        """The nodes at station j: one at a rope end, two (end of span j-1, start of span
        j) at a sheave."""
        out = []
        if j > 0:
            out.append(self.node0[j - 1] + self.spans[j - 1].n_elements)
        if j < len(self.spans):
            out.append(self.node0[j])
        return out

    def _constraint_rows(self) -> None:
        rows = []  # (node, station)
        for j, st in enumerate(self.stations):
            if st.hold.kind != "free":
                rows += [(nd, j) for nd in self.station_nodes(j)]
        self.con_rows = rows
        G = np.zeros((3 * len(rows), self.ndof))
        for r, (nd, j) in enumerate(rows):
            G[3 * r : 3 * r + 3, 6 * nd : 6 * nd + 3] = np.eye(3)
            hold = self.stations[j].hold
            if hold.kind == "body":
                b = self.body0 + 3 * hold.body
                G[3 * r : 3 * r + 3, b : b + 3] = -np.eye(3)
        self.G = G

    def holds(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(c, c', c'') of the constraint rows at t: Phi = G x - c(t) [m]."""
        m = self.G.shape[0]
        c, cd, cdd = np.zeros(m), np.zeros(m), np.zeros(m)
        for r, (_, j) in enumerate(self.con_rows):
            hold = self.stations[j].hold
            sl = slice(3 * r, 3 * r + 3)
            if hold.kind == "fixed":
                c[sl] = hold.position
            elif hold.kind == "moving":
                assert hold.motion is not None
                p, v, a = hold.motion(t)
                c[sl], cd[sl], cdd[sl] = p, v, a
            else:
                c[sl] = np.asarray(hold.position) - np.asarray(self.bodies[hold.body].position)
        return c, cd, cdd

    # ------------------------------------------------------------------ state
    def initial_coordinates(self) -> np.ndarray:
        """x at t = 0: each span straight between its stations, uniformly stretched;
        S at the unstretched lengths; the bodies where they are given."""
        x = np.zeros(self.ndof)
        for j, sp_ in enumerate(self.spans):
            A = np.asarray(self.stations[j].hold.position)
            B = np.asarray(self.stations[j + 1].hold.position)
            grad = (B - A) / sp_.length
            for i in range(sp_.n_elements + 1):
                nd = self.node0[j] + i
                x[6 * nd : 6 * nd + 3] = A + (B - A) * i / sp_.n_elements
                x[6 * nd + 3 : 6 * nd + 6] = grad
        for j, k in self.sheave_index.items():
            x[k] = self.sigma0[j]
        for b, body in enumerate(self.bodies):
            x[self.body0 + 3 * b : self.body0 + 3 * b + 3] = body.position
        return x

    def _prescribed_ends(self) -> list[int]:
        return [j for j, st in enumerate(self.stations) if st.material is not None]

    def _time(self, t: float | None) -> float:
        if t is None:
            if self._prescribed_ends():
                raise ValueError(
                    "t: a rope end's material is prescribed, so the time is needed [s]"
                )
            return 0.0
        return float(t)

    def material_coordinates(self, x: np.ndarray, t: float | None = None) -> np.ndarray:
        """sigma of every station [m] at t [s] (rope ends constant or prescribed, sheaves
        from x)."""
        sig = self.sigma0.copy()
        for j, k in self.sheave_index.items():
            sig[j] = x[k]
        for j in self._prescribed_ends():
            law = self.stations[j].material
            assert law is not None
            sig[j] += float(np.asarray(law(self._time(t))[0]))
        return sig

    def _element_s(self, sig: np.ndarray) -> np.ndarray:
        """(s1, s2) of every element (ne, 2) from the station coordinates sig."""
        ab = np.stack([sig[self.el_span], sig[self.el_span + 1]], axis=1)
        return np.einsum("eij,ej->ei", self.el_W, ab)

    def _rates(self, xd: np.ndarray, t: float | None = None, order: int = 1) -> np.ndarray:
        """The stations' material rates of the given order (1: sigma', 2: sigma'')."""
        r = np.zeros(len(self.stations))
        for j, k in self.sheave_index.items():
            r[j] = xd[k]
        for j in self._prescribed_ends():
            law = self.stations[j].material
            assert law is not None
            r[j] = float(np.asarray(law(self._time(t))[order]))
        return r

    def _gather(self, x: np.ndarray) -> np.ndarray:
        """The elements' nodal vectors (ne, 4, 3)."""
        return x[self.el_dofs[:, :12]].reshape(self.ne, 4, 3)

    # ------------------------------------------------------------------ forces
    def evaluate(
        self,
        x: np.ndarray,
        xd: np.ndarray,
        xdd: np.ndarray,
        tangent: bool = True,
        t: float | None = None,
    ) -> Evaluation:
        """M(x) xdd + F(x, xd) [N] at t [s] (needed with a prescribed rope end) and, with
        ``tangent``, M, dF_all/dx, dF_all/dxd."""
        sec = self.section
        sig = self.material_coordinates(x, t)
        s = self._element_s(sig)
        l = s[:, 1] - s[:, 0]
        if not np.all(l > 0.0):
            raise ConvergenceError(
                f"a span's material length left (0, L): station coordinates {sig} [m]"
            )
        sd = self._element_s(self._rates(xd, t, 1))
        sdd = self._element_s(self._rates(xdd, t, 2))
        Q, Qd, Qdd = self._gather(x), self._gather(xd), self._gather(xdd)
        ne = self.ne

        # the three components in one call of the generated operator (rows e, x/y/z)
        def comp(X: np.ndarray) -> np.ndarray:
            return X.transpose(0, 2, 1).reshape(3 * ne, 4)

        rep = np.repeat(np.arange(ne), 3)
        L6: np.ndarray = np.empty((3 * ne, 6))
        K6, C6, M6 = (np.empty((3 * ne, 6, 6)) for _ in range(3))
        sg.inertia_component(
            comp(Q), comp(Qd), comp(Qdd), l[rep], sd[rep], sdd[rep], L6, K6, C6, M6
        )
        L, K, C, M = (X.reshape((ne, 3) + X.shape[1:]) for X in (L6, K6, C6, M6))
        Fin = np.zeros((ne, 14))
        Kin = np.zeros((ne, 14, 14))
        Cin = np.zeros((ne, 14, 14))
        Min = np.zeros((ne, 14, 14))
        for al in range(3):
            idx = np.array([al, 3 + al, 6 + al, 9 + al, 12, 13])
            Fin[:, idx] += L[:, al]
            ix = np.ix_(idx, idx)
            for tgt, src in ((Kin, K), (Cin, C), (Min, M)):
                tgt[:, ix[0], ix[1]] += src[:, al]
        Fin *= sec.rhoA
        # strain energy and gravity in (q, l), then (q, s1, s2) with l = s2 - s1
        B = sg.point_B(self.xi, l)
        Bl = sg.point_B_l(self.xi, l)
        Bll = sg.point_B_ll(self.xi, l)
        Cc = sg.point_C(self.xi, l)
        Cl = sg.point_C_l(self.xi, l)
        Cll = sg.point_C_ll(self.xi, l)
        U = np.zeros(ne)
        g = np.zeros((ne, 13))
        H = np.zeros((ne, 13, 13))
        _elastic_kernel(
            np.ascontiguousarray(Q), B, Bl, Bll, Cc, Cl, Cll, self.w, l,
            sec.EA, sec.EI, self.m_curv, sec.slack, U, g, H,
        )  # fmt: skip
        gr = self.gravity
        f, f1, f2 = sg.vector_f(l), sg.d_vector_f(l), sg.d2_vector_f(l)
        Qg = Q @ gr  # (ne, 4): g . q_k
        g[:, :12] -= sec.rhoA * np.einsum("ek,i->eki", f, gr).reshape(ne, 12)
        g[:, 12] -= sec.rhoA * np.einsum("ek,ek->e", f1, Qg)
        dQl = sec.rhoA * np.einsum("ek,i->eki", f1, gr).reshape(ne, 12)
        H[:, :12, 12] -= dQl
        H[:, 12, :12] -= dQl
        H[:, 12, 12] -= sec.rhoA * np.einsum("ek,ek->e", f2, Qg)
        # (q, l) -> (q, s1, s2): l = s2 - s1
        Floc = Fin.copy()
        Floc[:, :12] += g[:, :12]
        Floc[:, 12] -= g[:, 12]
        Floc[:, 13] += g[:, 12]
        n1 = self.ndof + 1
        F = np.zeros(n1)
        np.add.at(F, self.el_dofs, self._vector_to_dofs(Floc))
        Finert = np.zeros(n1)
        np.add.at(Finert, self.el_dofs, self._vector_to_dofs(Fin))
        tan = None
        if tangent:
            Kloc = sec.rhoA * Kin
            sgn = np.array([-1.0, 1.0])
            Kloc[:, :12, :12] += H[:, :12, :12]
            Kloc[:, :12, 12:] += H[:, :12, 12:13] * sgn
            Kloc[:, 12:, :12] += sgn[:, None] * H[:, 12:13, :12]
            Kloc[:, 12:, 12:] += np.multiply.outer(sgn, sgn) * H[:, 12:13, 12:13]
            Kg = self._scatter(self._matrix_to_dofs(Kloc))
            Cg = self._scatter(self._matrix_to_dofs(sec.rhoA * Cin))
            Mg = self._scatter(self._matrix_to_dofs(sec.rhoA * Min))
        F = F[:-1]
        Finert = Finert[:-1]
        # bodies
        for b, body in enumerate(self.bodies):
            sl = slice(self.body0 + 3 * b, self.body0 + 3 * b + 3)
            inert = body.mass * xdd[sl]
            F[sl] += inert - body.mass * gr
            Finert[sl] += inert
            if tangent:
                Mg[sl, sl] += body.mass * np.eye(3)
        # the sheaves' rotary inertia: T = 1/2 (J / R^2) S'^2
        for j, st in enumerate(self.stations):
            if st.inertia:
                kS = self.sheave_index[j]
                F[kS] += st.inertia * xdd[kS]
                Finert[kS] += st.inertia * xdd[kS]
                if tangent:
                    Mg[kS, kS] += st.inertia
        # sheave friction on S: F_f = P(a N_b) - P(N_b), P(N) = N + N^2 / (2 EA), so that
        # the s-equation's static balance P(N_a) = P(N_b) + F_f reads N_a = a(w) N_b
        # (docs/sheave.md §4)
        for j, st in enumerate(self.stations):
            if st.friction is None:
                continue
            kS = self.sheave_index[j]
            nb = self.node0[j]
            gb = x[6 * nb + 3 : 6 * nb + 6]
            cg = float(np.linalg.norm(gb))
            Nb, dNb = axial_force(cg - 1.0, sec.EA, sec.slack)
            r, dr = st.friction.ratio(float(xd[kS]))
            F[kS] += (r - 1.0) * Nb + (r * r - 1.0) * Nb * Nb / (2.0 * sec.EA)
            if tangent:
                dF_dN = (r - 1.0) + (r * r - 1.0) * Nb / sec.EA
                Kg[kS, 6 * nb + 3 : 6 * nb + 6] += dF_dN * dNb * gb / cg
                Cg[kS, kS] += (Nb + r * Nb * Nb / sec.EA) * dr
        if tangent:
            tan = DenseTangent(Mg, Kg, Cg)
        return Evaluation(F, Finert, tan)

    def _vector_to_dofs(self, Fe: np.ndarray) -> np.ndarray:
        """T^T F of element vectors in (q, s1, s2) (ne, 14): (s1, s2) = W (sigma_A, sigma_B)."""
        out = Fe.copy()
        out[:, 12:] = np.matmul(self.el_W.transpose(0, 2, 1), Fe[:, 12:, None])[:, :, 0]
        return out

    def _matrix_to_dofs(self, Ke: np.ndarray) -> np.ndarray:
        """T^T K T of element matrices in (q, s1, s2) (ne, 14, 14)."""
        W, Wt = self.el_W, self.el_W.transpose(0, 2, 1)
        out = Ke.copy()
        out[:, :12, 12:] = np.matmul(Ke[:, :12, 12:], W)
        out[:, 12:, :12] = np.matmul(Wt, Ke[:, 12:, :12])
        out[:, 12:, 12:] = np.matmul(np.matmul(Wt, Ke[:, 12:, 12:]), W)
        return out

    def _scatter(self, Ke: np.ndarray) -> np.ndarray:
        n1 = self.ndof + 1
        K = np.zeros((n1, n1))
        d = self.el_dofs
        np.add.at(K, (d[:, :, None], d[:, None, :]), Ke)
        return K[:-1, :-1]

    # ------------------------------------------------------------------ outputs
    def energies(self, x: np.ndarray, xd: np.ndarray, t: float | None = None) -> dict[str, float]:
        """kinetic, strain and gravity energy [J] of rope and bodies at t [s] (needed with
        a prescribed rope end)."""
        sec = self.section
        s = self._element_s(self.material_coordinates(x, t))
        l = s[:, 1] - s[:, 0]
        sd = self._element_s(self._rates(xd, t, 1))
        Q, Qd = self._gather(x), self._gather(xd)
        T = sum(
            float(np.sum(sg.kinetic_component(Q[:, :, a], Qd[:, :, a], l, sd))) for a in range(3)
        )
        T *= sec.rhoA
        U = np.zeros(self.ne)
        _elastic_kernel(
            np.ascontiguousarray(Q), sg.point_B(self.xi, l), sg.point_B_l(self.xi, l),
            sg.point_B_ll(self.xi, l), sg.point_C(self.xi, l), sg.point_C_l(self.xi, l),
            sg.point_C_ll(self.xi, l), self.w, l, sec.EA, sec.EI, self.m_curv, sec.slack,
            U, np.zeros((self.ne, 13)), np.zeros((self.ne, 13, 13)),
        )  # fmt: skip
        Vg = -sec.rhoA * float(np.sum(sg.vector_f(l) * (Q @ self.gravity)))
        for j, k in self.sheave_index.items():
            T += 0.5 * self.stations[j].inertia * float(xd[k]) ** 2
        for b, body in enumerate(self.bodies):
            sl = slice(self.body0 + 3 * b, self.body0 + 3 * b + 3)
            T += 0.5 * body.mass * float(xd[sl] @ xd[sl])
            Vg -= body.mass * float(self.gravity @ x[sl])
        return {"kinetic": T, "strain": float(U.sum()), "gravity": Vg}

    def friction_force(self, x: np.ndarray, xd: np.ndarray, j: int) -> float:
        """The friction's generalised force on S at sheave j [N] (0 without friction)."""
        st = self.stations[j]
        if st.friction is None:
            return 0.0
        Nb = self.sheave_tensions(x, j)[1]
        r = st.friction.ratio(float(xd[self.sheave_index[j]]))[0]
        return (r - 1.0) * Nb + (r * r - 1.0) * Nb * Nb / (2.0 * self.section.EA)

    def friction_power(self, x: np.ndarray, xd: np.ndarray) -> float:
        """Power the sheaves' friction dissipates [W] (>= 0 for a rope in tension)."""
        return sum(
            self.friction_force(x, xd, j) * float(xd[k]) for j, k in self.sheave_index.items()
        )

    def sheave_tensions(self, x: np.ndarray, j: int) -> tuple[float, float]:
        """Axial force [N] of the rope at sheave j: (span before it, span after it), from
        the gradients of the two nodes at the sheave."""
        sec = self.section
        na, nb = self.station_nodes(j)
        out = []
        for nd in (na, nb):
            eps = float(np.linalg.norm(x[6 * nd + 3 : 6 * nd + 6])) - 1.0
            out.append(float(axial_force(eps, sec.EA, sec.slack)[0]))
        return out[0], out[1]

    def node_tension(self, x: np.ndarray, node: int) -> float:
        """Axial force [N] at a node, from its gradient."""
        eps = float(np.linalg.norm(x[6 * node + 3 : 6 * node + 6])) - 1.0
        return float(axial_force(eps, self.section.EA, self.section.slack)[0])

    def hold_power(self, t: float, lam: np.ndarray) -> float:
        """Power the holds put into the rope and its bodies [W] at t [s]: the constraint
        forces' -lambda . c'(t) on the moving holds (the fixed and the body holds do no
        work: c' = 0 there). With it E(t) - E(0) = integral of hold_power dt (no friction,
        closed ends)."""
        return -float(lam @ self.holds(t)[1])

    def body_position(self, x: np.ndarray, b: int) -> np.ndarray:
        """Position of body b [m]."""
        return x[self.body0 + 3 * b : self.body0 + 3 * b + 3]

    # ------------------------------------------------------------------ solvers
    def prescribed(self, t: float) -> Prescribed:
        """No prescribed coordinates: every hold is a constraint."""
        e = np.zeros(0)
        return Prescribed(np.zeros(0, dtype=np.int64), e, e, e)

    def mass(self, t: float) -> Any:
        """Not defined: the mass matrix depends on the state (use ``step_operator``)."""
        raise NotImplementedError("SheaveRope: M depends on x; its step operator forms M(x) xdd")

    def forces(self, t: float, x: np.ndarray, v: np.ndarray, load_factor: float = 1.0) -> Forces:
        """F(x, xd) (the residual at xdd = 0) with its tangents (dense)."""
        ev = self.evaluate(x, v, np.zeros_like(x), tangent=True, t=t)
        assert ev.tangent is not None
        return Forces(ev.force, ev.tangent.K, ev.tangent.C)

    def constraints_at(self, t: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, gamma) at t: Phi = G x - c(t) [m], gamma = c''(t) [m/s^2]."""
        c, _, cdd = self.holds(t)
        return self.G @ x - c, cdd

    def step_operator(self, t: float) -> SheaveStep:
        """The step's equations at t (``integrate.system.StepOperator``)."""
        return SheaveStep(self, t)

    def consistent_state(self, t: float, x: np.ndarray, xd: np.ndarray) -> State:
        """State at t with xdd and lambda from [[M, G^T], [G, 0]] [xdd; lam] = [-F; c'']."""
        ev = self.evaluate(x, xd, np.zeros_like(x), tangent=True, t=t)
        assert ev.tangent is not None
        m = self.G.shape[0]
        J = np.block([[ev.tangent.M, self.G.T], [self.G, np.zeros((m, m))]])
        _, cdd = self.constraints_at(t, x)
        sol = np.linalg.solve(J, np.concatenate([-ev.force, cdd]))
        qdd = sol[: self.ndof]
        return State(t, x.copy(), xd.copy(), qdd, qdd.copy(), sol[self.ndof :].copy())

    def static_equilibrium(
        self,
        x0: np.ndarray | None = None,
        t: float = 0.0,
        xd: np.ndarray | None = None,
        tol: float = 1e-10,
        max_iter: int = 60,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(x, lambda) with F(x, xd) + G^T lambda = 0, G x = c(t) at xdd = 0 (Newton).

        xd (default 0): the rates the forces see, e.g. a slip speed on S to evaluate the
        friction law in a quasi-static slipping state. Converged when the update is below
        tol [m] and the residual below tol times the force scale. Start from a taut rope
        (spans whose chords exceed their unstretched lengths, as ``reeved_sheave_rope``
        builds them): an untensioned span has no stiffness across itself but its EI, and
        Newton's first update from there can throw the material out of its spans."""
        x = self.initial_coordinates() if x0 is None else np.array(x0, dtype=float)
        xd = np.zeros(self.ndof) if xd is None else np.asarray(xd, dtype=float)
        m = self.G.shape[0]
        lam = np.zeros(m)
        c, _, _ = self.holds(t)
        for _ in range(max_iter):
            ev = self.evaluate(x, xd, np.zeros(self.ndof), tangent=True, t=t)
            assert ev.tangent is not None
            R = np.concatenate([ev.force + self.G.T @ lam, self.G @ x - c])
            J = np.block([[ev.tangent.K, self.G.T], [self.G, np.zeros((m, m))]])
            dx = np.linalg.solve(J, -R)
            x += dx[: self.ndof]
            lam += dx[self.ndof :]
            scale = max(float(np.max(np.abs(ev.force - ev.inertia))), 1.0)
            if absmax(dx[: self.ndof]) < tol and absmax(R[: self.ndof]) < 1e3 * tol * scale:
                return x, lam
        raise ConvergenceError(f"static equilibrium: no convergence in {max_iter} iterations")

    def simulate(
        self,
        state: State,
        t_end: float,
        h: float,
        scheme: AlphaScheme | None = None,
        options: NewtonOptions = NewtonOptions(),
        on_output: Callable[[Any, State], object] | None = None,
    ) -> tuple[list[State], State, StepStats]:
        """``integrate.dynamics.simulate`` of this rope (default: trapezoidal Newmark)."""
        return simulate(
            self, state, t_end, h, scheme or newmark(), options=options, on_output=on_output
        )


class SheaveStep:
    """The step equations of a ``SheaveRope`` at time t (``StepOperator``): the residual
    [M(x) xdd + F(x, xd) + G^T lam; (G x - c(t)) / beta'] in one call."""

    def __init__(self, rope: SheaveRope, t: float):
        self.rope, self.t = rope, t
        self.c = rope.holds(t)[0]

    def saddle_residual(
        self,
        qdd: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, DenseTangent | None]:
        """(R, max |force term|, max |q|, tangent or None)."""
        ev = self.rope.evaluate(q, v, qdd, tangent, self.t)
        G = self.rope.G
        R = np.concatenate([ev.force + G.T @ lam, (G @ q - self.c) / bp])
        fmax = max(absmax(ev.inertia), absmax(ev.force - ev.inertia))
        return R, fmax, absmax(q), ev.tangent

    def jacobian(self, tangent: DenseTangent, gp: float, bp: float) -> DenseLU:
        """[[M + gp C + bp K, G^T], [G, 0]], factorised."""
        G = self.rope.G
        m = G.shape[0]
        A = tangent.M + gp * tangent.C + bp * tangent.K
        return DenseLU(np.block([[A, G.T], [G, np.zeros((m, m))]]))

    def mass_times(self, qdd: np.ndarray) -> np.ndarray:
        """Not defined alone (M depends on x): ``saddle_residual`` forms M(x) xdd."""
        raise NotImplementedError("SheaveStep: use saddle_residual")

    def forces(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, DenseTangent]:
        """Not defined alone (M depends on x): ``saddle_residual`` forms the residual."""
        raise NotImplementedError("SheaveStep: use saddle_residual")

    def residual_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Not defined alone (M depends on x): ``saddle_residual`` forms the residual."""
        raise NotImplementedError("SheaveStep: use saddle_residual")

    def constraints(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Phi_x) at q."""
        return self.rope.G @ q - self.c, self.rope.G
