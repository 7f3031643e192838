"""The one build step: a validated :class:`~.schema.Scenario` -> the physics objects.

:func:`build` makes what a run needs (:class:`Setup`): the structure (the reduced T8063
model or a rigid track), the motion laws -- trolley position x_T(t) [m] and free rope
length L(t) [m] -- on the track height of that structure, the ideal payload path, the
crane's parts (:class:`~cranedyn.system.crane.CraneParts`), the initial rope mesh, the
time integration scheme, the Newton options and the plausibility limits.  The motion
alone, for any track height, is :func:`motion_laws` and :func:`payload_path` (the
scenario checks of :mod:`.validate` use them on the level track ``structure.track_height``).

The reduced T8063 structure takes seconds to build (the eigen-solve and the static
corrections); it is cached on disk (``io/cache.py``), keyed by its parameters and by
the source of the code that computes it (``structure/``), in ``$CRANEDYN_CACHE``
(default ``~/.cache/cranedyn``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..cable.section import CableSection
from ..constants import G
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme, generalized_alpha, newmark
from ..io.cache import entry_path
from ..motion import (
    Constant,
    ConstantSpeed,
    CurvePath,
    DrivesPath,
    JerkLimited,
    OffsetPath,
    Path,
    PlannedLaw,
    StraightPath,
    Table,
    TableError,
    TablePath,
    Trapezoidal,
    ZTrack,
    drives_from_path,
    track_function,
)
from ..motion.paths3d import AxisLimits, SlewedPath, WaypointPath3D, drives_from_path3d
from ..structure import reduce, t8063
from ..structure.crane import T8063, params_dict
from ..structure.modal import ReducedStructure
from ..system.as_built import AsBuilt
from ..system.crane import CraneParts
from ..system.limits import PlausibilityLimits
from ..system.rope import RemeshRule, RopeMesh
from ..system.track import RigidTrack
from .errors import ScenarioError
from .schema import (
    ConstantLaw,
    ConstantSpeedLaw,
    CurvePathSpec,
    JerkLimitedLaw,
    LawSpec,
    Path3DSpec,
    PathSpec,
    Scenario,
    StraightPathSpec,
    TableLaw,
    TablePathSpec,
    TrapezoidalLaw,
)
from .wind import rope_aero, wind_field

__all__ = [
    "GRAVITY",
    "Setup",
    "build",
    "motion_laws",
    "path3d",
    "payload_path",
    "reduced_t8063",
    "slew_law",
]

GRAVITY = G  # [m/s^2], the paper's Tables 1 and 2


# --- the motion ----------------------------------------------------------------------
def _law(spec: LawSpec | None, scenario: Scenario, where: str) -> PlannedLaw:
    try:
        if isinstance(spec, ConstantLaw):
            return Constant(spec.value)
        if isinstance(spec, JerkLimitedLaw):
            return JerkLimited(
                spec.start, spec.end, spec.v_max, spec.a_max, spec.j_max, t_start=spec.t_start
            )
        if isinstance(spec, TrapezoidalLaw):
            return Trapezoidal(spec.start, spec.end, spec.v_max, spec.a_max, t_start=spec.t_start)
        if isinstance(spec, ConstantSpeedLaw):
            return ConstantSpeed(
                spec.start,
                spec.speed,
                t_start=spec.t_start,
                ramp=spec.ramp,
                distance=spec.distance,
            )
        if isinstance(spec, TableLaw):
            if spec.csv is not None:
                return Table.from_csv(scenario.file_path(spec.csv), spec.column, kind=spec.kind)
            assert spec.t is not None and spec.x is not None  # the schema's _one_source
            return Table(spec.t, spec.x, kind=spec.kind, name="inline table")
    except (ValueError, TableError) as err:
        raise ScenarioError(f"{where}: {err}") from None
    raise TypeError(f"unknown law spec {spec!r}")  # pragma: no cover


def _path(spec: PathSpec, scenario: Scenario, z_track: ZTrack) -> Path:
    where = "motion.path"
    try:
        if isinstance(spec, StraightPathSpec):
            path: Path = StraightPath(
                spec.start,
                spec.end,
                v_max=spec.v_max,
                a_max=spec.a_max,
                j_max=spec.j_max,
                t_start=spec.t_start,
                along=spec.along,
            )
        elif isinstance(spec, CurvePathSpec):
            path = CurvePath(
                spec.points,
                v_max=spec.v_max,
                a_max=spec.a_max,
                j_max=spec.j_max,
                t_start=spec.t_start,
                along=spec.along,
            )
        elif isinstance(spec, TablePathSpec):
            if spec.csv is not None:
                path = TablePath.from_csv(scenario.file_path(spec.csv), kind=spec.kind)
            else:
                assert spec.t is not None and spec.x is not None and spec.z is not None
                path = TablePath(spec.t, spec.x, spec.z, kind=spec.kind, name="inline table path")
        else:  # pragma: no cover
            raise TypeError(f"unknown path spec {spec!r}")
    except (ValueError, TableError) as err:
        raise ScenarioError(f"{where}: {err}") from None
    if spec.heights == "track":
        x0 = float(path.start_point[0])
        z0 = float(track_function(z_track)(np.array([x0]))[0][0])
        path = OffsetPath(path, 0.0, z0)
    return path


def _track(scenario: Scenario, z_track: ZTrack | None) -> ZTrack:
    return scenario.structure.track_height if z_track is None else z_track


def path3d(scenario: Scenario, z_track: ZTrack | None = None) -> WaypointPath3D:
    """The 3D payload path of a ``[motion.path3d]`` scenario (``z_track`` as in
    :func:`payload_path`; heights = "track": z relative to the track at the first
    waypoint's radius)."""
    spec = scenario.motion.path3d
    assert isinstance(spec, Path3DSpec)
    zt = _track(scenario, z_track)
    pts = np.array(spec.points, float)
    if spec.heights == "track":
        pts[:, 2] += float(track_function(zt)(np.array([pts[0, 0]]))[0][0])
    limits = tuple(
        AxisLimits(a.v_max, a.a_max, a.j_max) for a in (spec.trolley, spec.slew, spec.hoist)
    )
    try:
        return WaypointPath3D(pts, limits, t_start=spec.t_start, blend=spec.blend)  # type: ignore[arg-type]
    except ValueError as err:
        raise ScenarioError(f"motion.path3d: {err}") from None


def slew_law(scenario: Scenario, z_track: ZTrack | None = None) -> PlannedLaw | None:
    """The slew angle law theta(t) [rad] of the scenario (``[motion.slew]`` or the 3D
    path's), None when the crane does not slew."""
    m = scenario.motion
    if m.path3d is not None:
        return drives_from_path3d(path3d(scenario, z_track), _track(scenario, z_track))[2]
    if m.slew is None:
        return None
    return _law(m.slew, scenario, "motion.slew")


def payload_path(scenario: Scenario, z_track: ZTrack | None = None) -> Path:
    """The ideal payload path (x_p, z_p)(t) [m]: for a path scenario the path itself,
    for separate laws the path they imply.  ``z_track``: the track height (a number or a
    callable, see :func:`cranedyn.motion.track_function`); default
    ``structure.track_height``.  Raises :class:`ScenarioError` if a law cannot be built
    (a CSV table gone bad since validation). With slewing, a 3D path
    (``motion.paths3d``: ``position3d(t)``; its planar view holds the inertial x, z)."""
    zt = _track(scenario, z_track)
    m = scenario.motion
    if m.path3d is not None:
        return path3d(scenario, zt)
    planar: Path
    if m.path is None:
        trolley, rope = motion_laws(scenario, zt)
        planar = DrivesPath(trolley, rope, zt)
    else:
        planar = _path(m.path, scenario, zt)
    slew = slew_law(scenario, zt)
    return planar if slew is None else SlewedPath(planar, slew)


def motion_laws(scenario: Scenario, z_track: ZTrack | None = None) -> tuple[PlannedLaw, PlannedLaw]:
    """``(trolley_law, rope_length_law)``: x_T(t) [m] along the jib and the free rope
    length L(t) [m] (for a path, ``L = z_track(x_T) - z_p``; ``z_track`` as in
    :func:`payload_path`).  Raises :class:`ScenarioError` naming each law that cannot be
    built."""
    m = scenario.motion
    if m.path3d is not None:
        zt3 = _track(scenario, z_track)
        tl, rl, _ = drives_from_path3d(path3d(scenario, zt3), zt3)
        return tl, rl
    if m.path is None:
        laws, errors = [], []
        for spec, where in ((m.trolley, "motion.trolley"), (m.hoist, "motion.hoist")):
            try:
                laws.append(_law(spec, scenario, where))
            except ScenarioError as err:
                errors.extend(err.errors)
        if errors:
            raise ScenarioError(errors)
        return laws[0], laws[1]
    zt = _track(scenario, z_track)
    return drives_from_path(_path(m.path, scenario, zt), zt)


# --- the crane -----------------------------------------------------------------------
def reduced_t8063(
    n_modes: int, static_correction: bool, damping_ratio: float, *, use_cache: bool = True
) -> ReducedStructure:
    """The reduced T8063 structure, from the disk cache when it is there."""
    model = t8063()
    key = {
        "params": params_dict(T8063),
        "n_modes": n_modes,
        "static_correction": static_correction,
        "damping_ratio": damping_ratio,
        "g": GRAVITY,
    }
    path = entry_path("t8063", key, code=("structure",))
    if use_cache and path.exists():
        try:
            d = np.load(path)
            return ReducedStructure(
                model, d["Phi"], d["omega"], d["zeta"], d["f_gravity"], int(d["n_modes"]), GRAVITY
            )
        except (OSError, KeyError, ValueError):
            pass  # unreadable cache entry: rebuild it
    red = reduce(
        model,
        n_modes=n_modes,
        static_correction=static_correction,
        damping_ratio=damping_ratio,
        g=GRAVITY,
    )
    if use_cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp.npz")
            np.savez(
                tmp,
                Phi=red.Phi,
                omega=red.omega,
                zeta=red.zeta,
                f_gravity=red.f_gravity,
                n_modes=red.n_modes,
            )
            tmp.replace(path)
        except OSError:
            pass  # a read-only home is no reason to fail a run
    return red


def self_weight_track(
    structure: ReducedStructure | RigidTrack | AsBuilt,
) -> Callable[[float], tuple[float, float, float]]:
    """Height of the rope's top point along the track, x -> (z, dz/dx, d2z/dx2) [m, -, 1/m].

    The crane as erected stands deflected under its own weight (real jibs are built
    with a camber for it); the operator's "trolley height" is that of this state, so
    the ideal rope length L = z_track(x_T) - z_payload uses the track's height under
    self-weight (the hook's own load is not included: its sag is a path error the
    platform is there to show). The track is piecewise linear: d2z/dx2 = 0.
    """
    eta_g = np.asarray(structure.eta_gravity, float)

    def z_track(x: float) -> tuple[float, float, float]:
        X, J, dJ = structure.track_jacobian(float(x))
        dX = structure.track_tangent(float(x))
        return float(X[2] + J[2] @ eta_g), float(dX[2] + dJ[2] @ eta_g), 0.0

    return z_track


@dataclass(frozen=True)
class Setup:
    """What a run needs, built from a scenario."""

    scenario: Scenario
    parts: CraneParts
    mesh: RopeMesh
    scheme: AlphaScheme
    options: NewtonOptions
    track_height: float  # [m] height of the rope's top point at the start (self-weight state)
    path: Path  # the ideal payload path (x, z)(t) [m]
    # the run's plausibility limits (rope breaking strain, member yield, ground, sheave)
    limits: PlausibilityLimits = PlausibilityLimits()


def build(scenario: Scenario, *, use_cache: bool = True) -> Setup:
    """Everything a run of ``scenario`` needs (see the module docstring); ``use_cache``:
    read and write the reduced structure in the disk cache."""
    st = scenario.structure
    structure: ReducedStructure | RigidTrack | AsBuilt
    if st.model == "rigid":
        structure = RigidTrack(st.track_height)
    else:
        reduced = reduced_t8063(
            st.n_modes, st.static_correction, st.damping_ratio, use_cache=use_cache
        )
        structure = AsBuilt(reduced) if st.as_built else reduced
    z_track = self_weight_track(structure)
    trolley, rope_length = motion_laws(scenario, z_track)
    r = scenario.rope
    section = CableSection.circular(
        radius=r.radius,
        E=r.E,
        rho=r.rho,
        bending_factor=r.bending_factor,
        damping_time=r.damping_time,
        tension_only=r.tension_only,
        slack_strain=r.slack_strain,
    )
    rule = RemeshRule(r.element_length, r.split_factor, r.merge_factor)
    parts = CraneParts(
        structure=structure,
        section=section,
        trolley_law=trolley,
        rope_length=rope_length,
        hook_mass=scenario.hook.hook_mass + scenario.hook.payload_mass,
        trolley_mass=scenario.trolley.mass,
        gravity=(0.0, 0.0, -GRAVITY),
        rule=rule,
        curvature=r.curvature,
        slew_law=slew_law(scenario, z_track),
        aero=rope_aero(scenario, wind_field(scenario)),  # [wind] (scenario/wind.py)
    )
    L0 = rope_length(0.0)[0]
    n0 = max(1, round(L0 / rule.Ls))
    mesh = RopeMesh.initial(L0, rule, n0 if abs(L0 / n0 - rule.Ls) <= 0.5 * rule.Ls else None)
    sv = scenario.solver
    scheme = (
        generalized_alpha(sv.rho_inf)
        if sv.scheme == "generalized-alpha"
        else newmark(sv.beta, sv.gamma)
    )
    options = NewtonOptions(
        tol_r=sv.newton_tol, max_iter=sv.max_iter, reuse_jacobian=sv.newton == "modified"
    )
    z0 = z_track(trolley(0.0)[0])[0]
    return Setup(
        scenario,
        parts,
        mesh,
        scheme,
        options,
        z0,
        payload_path(scenario, z_track),
        limits=PlausibilityLimits.from_scenario(scenario, structure),
    )
