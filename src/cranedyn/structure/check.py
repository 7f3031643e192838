"""Strength check of the crane over its load chart, EN 13001-2 style (SI: N, m, Pa).

Load cases (docs/structure.md, "Strength check"), the hung load at the trolley point
on the track (shared by the two bottom chords):

* loaded, at every chart radius r (``LoadChart.points``): dead load (self-weight and
  every point mass: ballast, winch, slewing unit, cab) times phi1, plus the hoist load
  (rated payload Q(r) + hook block) times phi2;
* unloaded: the hook block alone at the innermost and the outermost radius (the
  ballast's backward moment on the mast is largest at r_min), dead load times phi1;

each case with phi1 = 1 + a and 1 - a (EN 13001-2, 4.2.2.1: the dead load's dynamic
factor when the load is lifted off the ground, the unfavourable sign is not known in
advance: both are checked). phi2 = phi2_min + beta2 v_h (EN 13001-2, table 2).
Member stresses are von Mises at the recovery points of every element end
(stress.py), from the first- or second-order (P-Delta) static solution; with P-Delta
the element end forces include k_G u (the equilibrium of the deformed member).
Utilisation = stress / allowable, allowable = f_y / ``safety_factor`` (1.5: the
allowable-stress form of the EN partial factors gamma_p ~ 1.34 on the hoist load times
gamma_m = 1.1). Not included: member stability (flexural buckling of chords and
braces, EN 13001-3-1), fatigue, out-of-service (storm) wind.

In-service wind (``InServiceWind``; docs/structure.md sec. 12): every case above is
combination A; with a wind each is also checked as combination B, the same loads plus
gamma_w (the member wind loads of ``structure.wind.member_wind_load`` + the drag of the
hook and the rope, horizontal at the trolley point) in the worst horizontal direction
b, against the allowable f_y / s_B (s_B = s_A gamma_p,B / gamma_p,A: the smaller
partial load factor of combination B). The direction search (``worst_direction``):
a grid (every 15 deg) and a local refinement of its three best points, for the whole
structure's peak stress and for each part's (``wind_case``); it evaluates directions by
superposition (exact in first order; in second order on the tangent K + K_G(N_A) of the
case's windless state), and each found direction is then solved exactly (first or
second order); a member's combination-B stress is the largest of those solves.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..constants import G
from .assembly import assemble, gravity_load
from .chart import LoadChart
from .model import StructureModel
from .second_order import GeometricStiffness, second_order_static
from .solve import static_solve
from .stress import StressRecovery
from .wind import RHO_AIR, member_wind_load

HOIST_CLASSES = {"HC1": (1.05, 0.17), "HC2": (1.10, 0.34), "HC3": (1.15, 0.51), "HC4": (1.20, 0.68)}


@dataclass(frozen=True)
class CheckFactors:
    """phi1_a: a of phi1 = 1 +- a [-] (0 .. 0.1); phi2: hoist load factor [-] (>= 1);
    safety_factor: f_y / allowable [-]; p_delta: second-order statics."""

    phi1_a: float = 0.1
    phi2: float = HOIST_CLASSES["HC2"][0] + HOIST_CLASSES["HC2"][1] * 0.5
    safety_factor: float = 1.5
    p_delta: bool = True

    def __post_init__(self) -> None:
        if not 0 <= self.phi1_a <= 0.1:
            raise ValueError(f"phi1_a must be in [0, 0.1] (EN 13001-2), got {self.phi1_a}")
        if not 1 <= self.phi2 <= 3:
            raise ValueError(f"phi2 must be in [1, 3], got {self.phi2}")
        if not 1 <= self.safety_factor <= 3:
            raise ValueError(f"safety_factor must be in [1, 3], got {self.safety_factor}")

    @classmethod
    def static(cls, p_delta: bool = False) -> CheckFactors:
        """All dynamic factors 1 (the plain static load)."""
        return cls(phi1_a=0.0, phi2=1.0, p_delta=p_delta)


@dataclass(frozen=True)
class LoadCase:
    """radius [m], payload [N], hook [N] (unfactored), phi1, phi2 [-]."""

    radius: float
    payload: float
    hook: float
    phi1: float
    phi2: float

    @property
    def label(self) -> str:
        kind = "loaded" if self.payload > 0 else "hook only"
        return f"{kind} r={self.radius:.1f} m phi1={self.phi1:.2f}"


@dataclass(frozen=True)
class CheckResult:
    """cases (k LoadCase), sigma (k, e) [Pa] peak von Mises per case and element,
    allowable [Pa], the model's element sections and groups."""

    cases: list[LoadCase]
    sigma: np.ndarray
    allowable: float
    element_section: tuple[str, ...]
    element_group: tuple[str, ...]
    factors: CheckFactors = field(default_factory=CheckFactors)
    wind_sigma: np.ndarray | None = None
    wind_allowable: float | None = None
    wind_direction: np.ndarray | None = None
    wind_element_direction: np.ndarray | None = None

    @property
    def utilisation_a(self) -> np.ndarray:
        """(k, e) combination A (no wind): sigma / allowable [-]."""
        return self.sigma / self.allowable

    @property
    def utilisation_b(self) -> np.ndarray | None:
        """(k, e) combination B (in-service wind) [-], None without wind."""
        if self.wind_sigma is None or self.wind_allowable is None:
            return None
        return self.wind_sigma / self.wind_allowable

    @property
    def utilisation(self) -> np.ndarray:
        """(k, e) the governing combination's stress / allowable [-]."""
        ub = self.utilisation_b
        return self.utilisation_a if ub is None else np.maximum(self.utilisation_a, ub)

    def governing(self, k: int, e: int) -> str:
        """'A' or 'B': the combination governing element e in case k."""
        ub = self.utilisation_b
        return "B" if ub is not None and ub[k, e] > self.utilisation_a[k, e] else "A"

    def stress(self, k: int, e: int) -> float:
        """von Mises stress [Pa] of the governing combination."""
        if self.governing(k, e) == "B":
            assert self.wind_sigma is not None
            return float(self.wind_sigma[k, e])
        return float(self.sigma[k, e])

    def direction_deg(self, k: int, e: int | None = None) -> float | None:
        """Wind direction [deg] in the structure's frame (towards which it blows) of
        case k's peak stress, or of element e's combination-B stress (None: no wind)."""
        if self.wind_direction is None:
            return None
        if e is not None and self.wind_element_direction is not None:
            return float(np.rad2deg(self.wind_element_direction[k, e]) % 360.0)
        return float(np.rad2deg(self.wind_direction[k]) % 360.0)

    def worst(self) -> tuple[float, int, int]:
        """(peak utilisation, element, case index)."""
        u = self.utilisation
        k, e = np.unravel_index(int(np.argmax(u)), u.shape)
        return float(u[k, e]), int(e), int(k)

    @property
    def passes(self) -> bool:
        return self.worst()[0] <= 1.0

    def by_section(self) -> dict[str, dict]:
        """Per member group (section role): peak utilisation, stress [Pa], element, case."""
        u = self.utilisation
        peak_e = np.max(u, axis=0)
        case_e = np.argmax(u, axis=0)
        sec = np.array(self.element_section)
        out = {}
        for name in dict.fromkeys(self.element_section):
            idx = np.flatnonzero(sec == name)
            i = int(idx[np.argmax(peak_e[idx])])
            k = int(case_e[i])
            out[name] = {
                "part": self.element_group[i],
                "utilisation": float(peak_e[i]),
                "stress_Pa": self.stress(k, i),
                "element": i,
                "case": self.cases[k].label,
            }
            if self.wind_sigma is not None:
                out[name]["combination"] = self.governing(k, i)
                out[name]["wind_direction_deg"] = self.direction_deg(k, i)
        return out


def trolley_load(model: StructureModel, x: float, weight: float) -> np.ndarray:
    """Load vector (ndof,) [N] of a downward weight [N] hung at the trolley point x [m]."""
    if model.track is None:
        raise ValueError("the model has no trolley track")
    nodes, w, _ = model.track.point_weights(x)
    f = np.zeros(model.ndof)
    for nd, wk in zip(nodes, w):
        f[6 * nd + 2] -= wk * weight
    return f


def load_cases(chart: LoadChart, factors: CheckFactors, step: float = 5.0) -> list[LoadCase]:
    """The check's load cases (module docstring)."""
    a = factors.phi1_a
    phis = (1 + a, 1 - a) if a > 0 else (1.0,)
    cases = [
        LoadCase(float(r), float(chart.capacity(r)), chart.hook_weight, p1, factors.phi2)
        for r in chart.points(step)
        for p1 in phis
    ]
    cases += [
        LoadCase(r, 0.0, chart.hook_weight, p1, factors.phi2)
        for r in (chart.min_radius, chart.max_radius)
        for p1 in phis
    ]
    return cases


def solve_case(
    model: StructureModel,
    case: LoadCase,
    *,
    K: sp.spmatrix,
    fg: np.ndarray,
    rec: StressRecovery,
    geometric: GeometricStiffness | None,
    lu: spla.SuperLU | None = None,
    extra: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(u (ndof,) [m, rad], sigma (e,) [Pa]) of one load case; ``geometric`` None:
    first order, else second order with it; ``extra`` (ndof,) [N]: a further (already
    factored) load, the wind of combination B."""
    f = case.phi1 * fg + trolley_load(model, case.radius, case.phi2 * (case.payload + case.hook))
    if extra is not None:
        f = f + extra
    if geometric is None:
        u = static_solve(model, f, K).u if lu is None else _solve(model, lu, f)
        return u, rec.peak_von_mises(u[:, None], case.phi1)[0]
    # tol 1e-6: the fixed point's last passes change the stresses by < 1e-6 of themselves
    res = second_order_static(
        model, f, self_weight=case.phi1, K=K, tol=1e-6, geometric=geometric, lu=lu
    )
    # end forces of the deformed members: (k + k_G) T u_e
    kg_T = res.N[:, None, None] * geometric.unit_local_T
    rec2 = replace(rec, kT=np.ascontiguousarray(rec.kT + kg_T))
    return res.u, rec2.peak_von_mises(res.u[:, None], case.phi1)[0]


def _solve(model: StructureModel, lu: spla.SuperLU, f: np.ndarray) -> np.ndarray:
    free = model.free_dofs()
    u = np.zeros(model.ndof)
    u[free] = lu.solve(f[free])
    return u


@dataclass(frozen=True)
class InServiceWind:
    """The in-service wind of combination B.

    speed: U(z) [m/s] over the height z [m] (e.g. the in-service limit at jib height with
    the wind's profile); hook_CdA [m^2]: drag area of hook + payload; rope_diameter [m],
    rope_Cdn [-]: the hoist rope's cross-flow drag (the rope from the trolley down to
    the hook; its whole drag, like the hook's, is carried horizontally by the trolley in
    the static state); rho [kg/m^3]; step_deg: the direction grid [deg]; safety_factor:
    s_B [-] (allowable f_y / s_B); gamma_w: the wind's partial factor relative to the
    combination's [-].
    """

    speed: Callable[[np.ndarray], np.ndarray]
    hook_CdA: float = 1.0
    rope_diameter: float = 0.02
    rope_Cdn: float = 1.2
    rho: float = RHO_AIR
    step_deg: float = 15.0
    safety_factor: float = 1.5 * 1.22 / 1.34
    gamma_w: float = 1.0

    def __post_init__(self) -> None:
        if not 1 <= self.safety_factor <= 3:
            raise ValueError(f"safety_factor must be in [1, 3], got {self.safety_factor}")
        if not 1 <= self.step_deg <= 90:
            raise ValueError(f"step_deg must be in [1, 90] deg, got {self.step_deg}")
        if self.hook_CdA < 0 or self.rope_diameter < 0 or self.rope_Cdn < 0:
            raise ValueError("hook_CdA, rope_diameter and rope_Cdn must be >= 0")
        if not self.gamma_w >= 0:
            raise ValueError(f"gamma_w must be >= 0, got {self.gamma_w}")

    def hoist_drag(self, z_track: float, n: int = 401) -> float:
        """Largest horizontal drag [N] of hook + rope over the hook's height z_h in
        (0, z_track]: CdA q(z_h) + int_{z_h}^{z_track} Cdn d q(z) dz, q = rho U^2 / 2."""
        z = np.linspace(0.0, z_track, n)
        q = 0.5 * self.rho * np.asarray(self.speed(z), float) ** 2
        dq = self.rope_Cdn * self.rope_diameter * q
        seg = 0.5 * (dq[1:] + dq[:-1]) * np.diff(z)
        rope_above = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
        return float(np.max(self.hook_CdA * q + rope_above))


def trolley_horizontal(model: StructureModel, x: float, force: float, b: float) -> np.ndarray:
    """Load vector (ndof,) [N] of a horizontal force [N] in direction b [rad] (structure
    frame) at the trolley point x [m]."""
    if model.track is None:
        raise ValueError("the model has no trolley track")
    nodes, w, _ = model.track.point_weights(x)
    f = np.zeros(model.ndof)
    for nd, wk in zip(nodes, w):
        f[6 * nd] += wk * force * np.cos(b)
        f[6 * nd + 1] += wk * force * np.sin(b)
    return f


def worst_direction(
    peak: Callable[[np.ndarray], np.ndarray], step: float, levels: int = 4, n_top: int = 3
) -> tuple[float, float]:
    """(b [rad], peak(b)) maximising peak over the horizontal directions: the grid
    0, step, ... and, around its n_top best points, ``levels`` halvings of the step
    (a move to the best of b - h, b, b + h each). peak(bs (m,)) -> (m,)."""
    grid = np.arange(0.0, 2 * np.pi - 1e-12, step)
    vals = np.asarray(peak(grid), float)
    best_b, best_v = float(grid[np.argmax(vals)]), float(np.max(vals))
    for i in np.argsort(vals)[::-1][:n_top]:
        b, v, h = float(grid[i]), float(vals[i]), step
        for _ in range(levels):
            h *= 0.5
            cand = np.array([b - h, b + h])
            cv = np.asarray(peak(cand), float)
            j = int(np.argmax(cv))
            if cv[j] > v:
                b, v = float(cand[j]), float(cv[j])
        if v > best_v:
            best_b, best_v = b, v
    return best_b % (2 * np.pi), best_v


def _solve_many(model: StructureModel, lu: spla.SuperLU, F: np.ndarray) -> np.ndarray:
    free = model.free_dofs()
    U = np.zeros_like(F)
    U[free] = lu.solve(np.ascontiguousarray(F[free]))
    return U


def wind_case(
    model: StructureModel,
    case: LoadCase,
    wind: InServiceWind,
    *,
    K: sp.spmatrix,
    fg: np.ndarray,
    rec: StressRecovery,
    geometric: GeometricStiffness | None,
    lu: spla.SuperLU,
    cache: dict[float, np.ndarray] | None = None,
) -> tuple[float, np.ndarray, np.ndarray]:
    """Combination B of one case: (b [rad], sigma (e,) [Pa], b_e (e,) [rad]): b the
    direction of the case's peak stress, found by ``worst_direction`` (module
    docstring), likewise the worst direction of every part (element_group); each
    element's sigma is the largest of the exact (first- or second-order) solves at
    those directions, b_e the direction that gives it. ``cache``: member wind loads by
    direction, shared between cases."""
    cache = {} if cache is None else cache
    assert model.track is not None
    z_track = float(np.mean(model.nodes[np.unique(model.track.nodes), 2]))
    drag = wind.hoist_drag(z_track)

    def load(b: float) -> np.ndarray:
        key = round(b % (2 * np.pi), 12)
        if key not in cache:
            cache[key] = member_wind_load(model, wind.speed, key, wind.rho)
        return wind.gamma_w * (cache[key] + trolley_horizontal(model, case.radius, drag, key))

    u_a, _ = solve_case(model, case, K=K, fg=fg, rec=rec, geometric=geometric, lu=lu)
    if geometric is None:
        lu_t, rec_t = lu, rec
    else:
        # the tangent of the windless second-order state: the wind's part is linear in
        # it up to the change of the axial forces by the wind itself
        N = geometric.axial_forces(u_a, case.phi1)
        free = model.free_dofs()
        lu_t = spla.splu((K + geometric.matrix(N))[free][:, free].tocsc())
        kg_T = N[:, None, None] * geometric.unit_local_T
        rec_t = replace(rec, kT=np.ascontiguousarray(rec.kT + kg_T))

    seen: dict[float, np.ndarray] = {}

    def stresses(bs: np.ndarray) -> np.ndarray:
        """(m, e) [Pa] of the directions bs (tangent superposition, memoised)."""
        new = [float(b) % (2 * np.pi) for b in bs if round(float(b) % (2 * np.pi), 12) not in seen]
        if new:
            F = np.column_stack([load(b) for b in new])
            U = u_a[:, None] + _solve_many(model, lu_t, F)
            for b, row in zip(new, rec_t.peak_von_mises(U, case.phi1)):
                seen[round(b, 12)] = row
        return np.array([seen[round(float(b) % (2 * np.pi), 12)] for b in bs])

    # each part of the structure (mast, jib, ...) has its own worst direction (the jib's
    # is across the jib, the mast chords' depends on the corner, the load's moment and
    # the shielding): a search per part, the exact solve at each, the element's stress
    # the largest of those solves
    groups = np.asarray(model.element_group)
    step = np.deg2rad(wind.step_deg)

    def part_peak(sel: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        return lambda bs: stresses(bs)[:, sel].max(axis=1)

    b_global, _ = worst_direction(part_peak(np.ones(model.n_elements, bool)), step)
    dirs = [b_global]
    for part in dict.fromkeys(model.element_group):
        b, _ = worst_direction(part_peak(groups == part), step)
        if all(abs(b - d) > 1e-12 for d in dirs):
            dirs.append(b)
    sig = np.full(model.n_elements, -np.inf)
    b_e = np.zeros(model.n_elements)
    for b in dirs:
        _, s_b = solve_case(
            model, case, K=K, fg=fg, rec=rec, geometric=geometric, lu=lu, extra=load(b)
        )
        more = s_b > sig
        sig[more], b_e[more] = s_b[more], b
    return b_global, sig, b_e


def strength_check(
    model: StructureModel,
    chart: LoadChart,
    factors: CheckFactors | None = None,
    *,
    step: float = 5.0,
    g: float = G,
    wind: InServiceWind | None = None,
) -> CheckResult:
    """Run every load case of ``load_cases`` (module docstring) on the full FE model;
    with ``wind`` also combination B of each (``wind_case``)."""
    factors = factors or CheckFactors()
    K, M = assemble(model)
    fg = gravity_load(model, g, M=M)
    rec = StressRecovery.of(model, g=g)
    cases = load_cases(chart, factors, step)
    gs = GeometricStiffness(model, g=g) if factors.p_delta else None
    free = model.free_dofs()
    lu = spla.splu(K[free][:, free].tocsc())
    sig = np.array(
        [solve_case(model, c, K=K, fg=fg, rec=rec, geometric=gs, lu=lu)[1] for c in cases]
    )
    a = CheckResult(
        cases,
        sig,
        model.material.allowable(factors.safety_factor),
        tuple(model.element_section),
        tuple(model.element_group),
        factors,
    )
    if wind is None:
        return a
    cache: dict[float, np.ndarray] = {}
    b_k, sig_b, b_ke = [], [], []
    for c in cases:
        b, s_b, b_e = wind_case(
            model, c, wind, K=K, fg=fg, rec=rec, geometric=gs, lu=lu, cache=cache
        )
        b_k.append(b)
        sig_b.append(s_b)
        b_ke.append(b_e)
    return replace(
        a,
        wind_sigma=np.array(sig_b),
        wind_allowable=model.material.allowable(wind.safety_factor),
        wind_direction=np.array(b_k),
        wind_element_direction=np.array(b_ke),
    )


__all__ = [
    "HOIST_CLASSES",
    "CheckFactors",
    "CheckResult",
    "InServiceWind",
    "LoadCase",
    "load_cases",
    "solve_case",
    "strength_check",
    "trolley_horizontal",
    "trolley_load",
    "wind_case",
    "worst_direction",
]
