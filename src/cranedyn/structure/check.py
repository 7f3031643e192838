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
braces, EN 13001-3-1), fatigue, wind (in service: once the wind load exists).
"""

from __future__ import annotations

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

    @property
    def utilisation(self) -> np.ndarray:
        """(k, e) sigma / allowable [-]."""
        return self.sigma / self.allowable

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
            out[name] = {
                "part": self.element_group[i],
                "utilisation": float(peak_e[i]),
                "stress_Pa": float(self.sigma[case_e[i], i]),
                "element": i,
                "case": self.cases[int(case_e[i])].label,
            }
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
) -> tuple[np.ndarray, np.ndarray]:
    """(u (ndof,) [m, rad], sigma (e,) [Pa]) of one load case; ``geometric`` None:
    first order, else second order with it."""
    f = case.phi1 * fg + trolley_load(model, case.radius, case.phi2 * (case.payload + case.hook))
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


def strength_check(
    model: StructureModel,
    chart: LoadChart,
    factors: CheckFactors | None = None,
    *,
    step: float = 5.0,
    g: float = G,
) -> CheckResult:
    """Run every load case of ``load_cases`` (module docstring) on the full FE model."""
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
    return CheckResult(
        cases,
        sig,
        model.material.allowable(factors.safety_factor),
        tuple(model.element_section),
        tuple(model.element_group),
        factors,
    )


__all__ = [
    "HOIST_CLASSES",
    "CheckFactors",
    "CheckResult",
    "LoadCase",
    "load_cases",
    "solve_case",
    "strength_check",
    "trolley_load",
]
