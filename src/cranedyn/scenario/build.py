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

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from functools import wraps
from typing import Any, TypeVar, cast

import numpy as np

from ..cable.drag import RopeAero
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
from ..motion.paths3d import (
    AxisLimits,
    SlewedPath,
    TablePath3D,
    WaypointPath3D,
    drives_from_path3d,
)
from ..structure import reduce
from ..structure.check import trolley_load
from ..structure.crane import T8063, TowerCraneParams, build_tower_crane, params_dict, preset
from ..structure.modal import ReducedStructure
from ..structure.stress import stress_map
from ..system.as_built import AsBuilt
from ..system.crane import CraneParts
from ..system.limits import PlausibilityLimits
from ..system.payload import PayloadSpec
from ..system.protocols import track_frame
from ..system.reeving import Reeving, RopePath, reeving_of
from ..system.rope import RemeshRule, RopeMesh
from ..system.track import RigidTrack
from .errors import ScenarioError
from .payload import hung_mass, payload_spec, planned_rise, rope_end_mass
from .schema import (
    ConstantLaw,
    ConstantSpeedLaw,
    CurvePathSpec,
    JerkLimitedLaw,
    LawSpec,
    Path3DSpec,
    Path3DTableSpec,
    PathSpec,
    Scenario,
    SlewDriveLaw,
    StraightPathSpec,
    TableLaw,
    TablePathSpec,
    TrapezoidalLaw,
)
from .slewing import path3d_table, slew_drive_law
from .wind import rope_aero, structure_wind, wind_field

__all__ = [
    "GRAVITY",
    "Setup",
    "build",
    "crane_params",
    "memoize_structures",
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
    # heights relative to the track, and the payload's path raised to its rope end's
    # (payload.path_point = "payload"): one offset
    dz = planned_rise(scenario)
    if spec.heights == "track":
        x0 = float(path.start_point[0])
        dz += float(track_function(z_track)(np.array([x0]))[0][0])
    return OffsetPath(path, 0.0, dz) if dz != 0.0 else path


def _track(scenario: Scenario, z_track: ZTrack | None) -> ZTrack:
    return scenario.structure.track_height if z_track is None else z_track


def path3d(scenario: Scenario, z_track: ZTrack | None = None) -> WaypointPath3D | TablePath3D:
    """The 3D payload path of a ``[motion.path3d]`` scenario (``z_track`` as in
    :func:`payload_path`; heights = "track": z relative to the track at the first
    waypoint's (or row's) radius)."""
    if isinstance(scenario.motion.path3d, Path3DTableSpec):
        return path3d_table(scenario.motion.path3d, scenario, _track(scenario, z_track))
    spec = scenario.motion.path3d
    assert isinstance(spec, Path3DSpec)
    zt = _track(scenario, z_track)
    pts = np.array(spec.points, float)
    pts[:, 2] += planned_rise(scenario)  # the payload's path -> its rope end's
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
    if isinstance(m.slew, SlewDriveLaw):  # the slewing drive (scenario/slewing.py)
        return slew_drive_law(m.slew, scenario)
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
    n_modes: int,
    static_correction: bool,
    damping_ratio: float,
    *,
    use_cache: bool = True,
    params: TowerCraneParams = T8063,
    hung_load: tuple[float, float] = (0.0, 0.0),
) -> ReducedStructure:
    """The reduced T8063 structure, from the disk cache when it is there.

    params: the crane (default the paper's, first order); with ``params.p_delta`` the
    modes and static corrections are those of K + K_G, K_G of the axial forces under
    self-weight and the hung weight ``hung_load`` = (x [m], W [N]) at the trolley
    radius x (docs/structure.md, "Geometric stiffness"); hung_load is ignored otherwise.
    """
    model = build_tower_crane(params)
    key: dict = {
        "params": params_dict(params),
        "n_modes": n_modes,
        "static_correction": static_correction,
        "damping_ratio": damping_ratio,
        "g": GRAVITY,
    }
    if params.p_delta:
        key["hung_load"] = [float(hung_load[0]), float(hung_load[1])]
    path = entry_path("t8063", key, code=("structure",))
    if use_cache and path.exists():
        try:
            d = np.load(path)
            return ReducedStructure(
                model, d["Phi"], d["omega"], d["zeta"], d["f_gravity"], int(d["n_modes"]), GRAVITY
            )
        except (OSError, KeyError, ValueError):
            pass  # unreadable cache entry: rebuild it
    geometric = (
        trolley_load(model, hung_load[0], hung_load[1])
        if params.p_delta and hung_load[1] > 0
        else (np.zeros(model.ndof) if params.p_delta else None)
    )
    red = reduce(
        model,
        n_modes=n_modes,
        static_correction=static_correction,
        damping_ratio=damping_ratio,
        g=GRAVITY,
        geometric_load=geometric,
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


def crane_params(scenario: Scenario) -> TowerCraneParams:
    """The crane data of ``scenario``: its ``structure.preset`` with the scenario's
    overrides (``p_delta``, ``counterweight_mass``, ``counterweight_blocks``,
    ``counterweight_frames``, the ``chart_*`` keys; docs/structure.md, "Presets")."""
    st = scenario.structure
    over: dict = {}
    if st.p_delta is not None:
        over["p_delta"] = st.p_delta
    if st.counterweight_mass is not None:
        over["counterweight"] = st.counterweight_mass * GRAVITY
    if st.counterweight_blocks is not None:
        over["counterweight_blocks"] = st.counterweight_blocks
    if st.counterweight_frames is not None:
        over["counterweight_frames"] = st.counterweight_frames
    over["load_chart"] = st.load_chart()
    return preset(st.preset, **over)


def _initial_trolley_x(scenario: Scenario) -> float:
    """The trolley's radius at t = 0 [m] (on the level track: the reference radius of
    the hung load in the reduced model's geometric stiffness)."""
    trolley, _ = motion_laws(scenario)
    return float(trolley(0.0)[0])


def strength_warnings(
    scenario: Scenario, reduced: ReducedStructure, trolley: PlannedLaw, t_end: float
) -> list[str]:
    """The scenario's static load against the members' allowable stress (fy / 1.5):
    self-weight + hook + payload at 25 radii over the range the trolley visits, on the
    reduced model (exact for vertical loads on the track: its static corrections; with
    K_G if the preset has P-Delta). A message naming the keys to change if a member is
    over; none otherwise (the dynamic factors are the strength check's business:
    ``cranedyn structure check``)."""
    model = reduced.model
    t = np.linspace(0.0, t_end, 401)
    xs, _, _ = trolley.sample(t)
    lo, hi = model.track.x_min, model.track.x_max  # type: ignore[union-attr]
    radii = np.linspace(max(lo, float(np.min(xs))), min(hi, float(np.max(xs))), 25)
    W = hung_mass(scenario) * GRAVITY
    eta = np.array(
        [
            reduced.eta_gravity
            + reduced.static_response(reduced.modal_force(trolley_load(model, x, W)))
            for x in radii
        ]
    )
    vm = stress_map(reduced).von_mises_block(eta)
    allowable = model.material.allowable(1.5)
    kk, ee = np.unravel_index(int(np.nanargmax(vm)), vm.shape)
    k, e = int(kk), int(ee)
    peak = float(vm[k, e])
    if not peak > allowable:
        return []
    st = scenario.structure
    return [
        f"hook.payload_mass: {scenario.hook.payload_mass:g} kg with the hook block "
        f"({W / 1e3:.2f} kN) at radius {radii[k]:.1f} m puts member {e} "
        f"({model.element_section[e]}, {model.element_group[e]}) at {peak / 1e6:.1f} MPa "
        f"under its static load, over the allowable {allowable / 1e6:.0f} MPa (fy / 1.5) "
        f"of structure.preset = {st.preset!r}; lighten the payload, keep the trolley "
        f"further in, or use preset 'T8063' (`cranedyn structure check` runs the chart)"
    ]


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
    # the last (x, value): the rope-length law asks at x_T(t) once per time, and x_T
    # stands still before and after the move
    last: list = [None, None]

    def z_track(x: float) -> tuple[float, float, float]:
        x = float(x)
        if last[0] == x:
            return last[1]
        # one look-up for the four (the trolley point asks for the same frame at x_T(t),
        # which AsBuilt keeps); its dX_P/dx is track_tangent's number
        X, J, dJ, dX = track_frame(structure, x)
        out = (float(X[2] + J[2] @ eta_g), float(dX[2] + dJ[2] @ eta_g), 0.0)
        last[0], last[1] = x, out
        return out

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
    # warnings about the crane data for a human (the strength check of the hung load)
    warnings: tuple[str, ...] = ()
    # [payload]: the hook block and payload bodies (system.payload; None: point-mass hook)
    payload: PayloadSpec | None = None


def build(scenario: Scenario, *, use_cache: bool = True) -> Setup:
    """Everything a run of ``scenario`` needs (see the module docstring); ``use_cache``:
    read and write the reduced structure in the disk cache."""
    st = scenario.structure
    structure: ReducedStructure | RigidTrack | AsBuilt
    wind_load = None
    if st.model == "rigid":
        structure = RigidTrack(st.track_height)
    else:
        x0 = _initial_trolley_x(scenario)
        reduced = reduced_t8063(
            st.n_modes,
            st.static_correction,
            st.damping_ratio,
            use_cache=use_cache,
            params=crane_params(scenario),
            hung_load=(x0, hung_mass(scenario) * GRAVITY),
        )
        # [wind]: the static correction of the member wind load and the load (scenario/wind.py)
        reduced, wind_load = structure_wind(
            scenario, reduced, wind_field(scenario), slew_law(scenario) is not None
        )
        structure = _as_built(reduced) if st.as_built else reduced
    z_track = self_weight_track(structure)
    trolley, rope_length = motion_laws(scenario, z_track)
    warnings: list[str] = []
    if st.model != "rigid":
        warnings += strength_warnings(scenario, reduced, trolley, scenario.scenario.t_end)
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
    reeving, section, aero = _reeved(
        scenario, section, rope_aero(scenario, wind_field(scenario))
    )  # [hoist]: the falls as one bundle (docs/hoisting.md)
    parts = CraneParts(
        structure=structure,
        section=section,
        trolley_law=trolley,
        rope_length=rope_length,
        hook_mass=rope_end_mass(scenario),  # 0 with a rigid hook block (scenario/payload.py)
        trolley_mass=scenario.trolley.mass,
        gravity=(0.0, 0.0, -GRAVITY),
        rule=rule,
        curvature=r.curvature,
        slew_law=slew_law(scenario, z_track),
        aero=aero,  # [wind] (scenario/wind.py; n times the drag when reeved)
        structure_wind=wind_load,
        reeving=reeving,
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
        warnings=tuple(warnings),
        payload=payload_spec(scenario),  # [payload] (scenario/payload.py)
    )


# --- [hoist]: reeving (system/reeving.py, docs/hoisting.md) -----------------------------
def reeving_of_scenario(scenario: Scenario, rope: CableSection) -> Reeving | None:
    """The scenario's reeving of the single rope ``rope`` (None: the single fall)."""
    h = scenario.hoist
    if h is None:
        return None
    path = RopePath(h.root_sheave_x, h.jib_head_x, h.winch_line, winch_line_load=h.winch_line_load)
    return reeving_of(h.reeving, rope, h.sheave_efficiency, path, h.sheave_slip_speed)


def _reeved(
    scenario: Scenario, rope: CableSection, aero: RopeAero | None
) -> tuple[Reeving | None, CableSection, RopeAero | None]:
    """(reeving, the rope model's section, its drag): for n falls the bundle's section
    (n EA, n EI, n rhoA) and n times the single rope's drag (n ropes side by side, no
    shielding: an upper bound); the single fall's own section and drag otherwise."""
    rv = reeving_of_scenario(scenario, rope)
    if rv is None:
        return None, rope, aero
    if aero is not None:
        aero = dataclasses.replace(aero, d=rv.falls * aero.d)
    return rv, rv.bundle_section(), aero


# --- an in-process memo of the structures (opt-in: campaign workers) -------------------
# Off by default: every build reads the disk cache. A campaign worker runs many cases on
# the same crane; with the memo on, the reduced T8063 and its as-built wrapper -- with
# what those objects cache, the stress map (structure/stress.py) and the track look-ups
# -- are made once per process, not read and rebuilt for every case. The structures are
# immutable descriptions (their caches are pure functions of them), so a case's numbers
# do not depend on what ran before it in the process (tests/campaign checks it).
_STRUCTURE_MEMO: dict[str, Any] | None = None
_F = TypeVar("_F", bound=Callable[..., Any])


def memoize_structures(on: bool = True) -> None:
    """Keep every structure built in this process in memory (``on``) or not (the
    default; turning it off also drops what was kept)."""
    global _STRUCTURE_MEMO
    _STRUCTURE_MEMO = {} if on else None


def _memoized(fn: _F) -> _F:
    """``fn`` answered from the memo (keyed on the repr of its arguments) when it is on."""

    @wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        memo = _STRUCTURE_MEMO
        if memo is None:
            return fn(*args, **kwargs)
        key = f"{fn.__name__}{(args, sorted(kwargs.items()))!r}"
        if key not in memo:
            memo[key] = fn(*args, **kwargs)
        return memo[key]

    return cast("_F", wrapper)


reduced_t8063 = _memoized(reduced_t8063)


def _as_built(reduced: ReducedStructure) -> AsBuilt:
    """``AsBuilt(reduced)``; one per reduced structure while the memo is on (the memo
    also holds ``reduced``, so its id stays unique)."""
    memo = _STRUCTURE_MEMO
    if memo is None:
        return AsBuilt(reduced)
    key = f"as-built {id(reduced)}"
    if key not in memo:
        memo[key] = AsBuilt(reduced)
    return cast("AsBuilt", memo[key])
