"""The ``[wind]`` table built into physics objects and checked (docs/wind.md).

``wind_field(s)`` makes the ``WindField`` of the scenario (mean profile, turbulence on a
vertical line of heights from 1 m to above the jib, IEC gust, speed table);
``rope_aero(s)`` the rope's and hook's ``RopeAero``; ``check_wind(s)`` the in-service
limit: the 3-s gust at jib height (``structure.track_height``) over [0, t_end] must not
exceed ``wind.in_service_limit`` unless ``wind.exceedance`` is set.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..cable.drag import RopeAero
from ..structure.assembly import assemble
from ..structure.modal import ReducedStructure
from ..structure.wind import StructureWind, wind_loads, with_wind_correction
from ..wind import (
    MeanProfile,
    OperatingGust,
    SpeedTable,
    TurbulenceBox,
    TurbulenceSpec,
    WindField,
    height_grid,
    iec_length_scale,
    synthesize,
)
from .errors import ScenarioError
from .schema import Scenario, WindSection

GUST_WINDOW = 3.0  # s: the gust's averaging time (EN 13001-2 / ISO 4302: 3-s gust)
GRID_BOTTOM = 1.0  # m: the turbulence grid's lowest height


def _profile(w: WindSection) -> MeanProfile:
    return MeanProfile(
        w.speed,
        z_ref=w.reference_height,
        kind=w.profile,
        alpha=w.alpha,
        z0=w.roughness,
        z_min=max(GRID_BOTTOM, 2 * w.roughness),
    )


@lru_cache(maxsize=8)
def _box(spec: TurbulenceSpec, U: float, duration: float, z_top: float) -> TurbulenceBox:
    # cached: validation and the run's build synthesise the same box
    return synthesize(spec, U, duration, height_grid(GRID_BOTTOM, z_top, spec.dz))


def wind_field(s: Scenario) -> WindField | None:
    """The scenario's wind field (None without a [wind] table)."""
    w = s.wind
    if w is None:
        return None
    table = None
    if w.table is not None:
        try:
            table = SpeedTable.from_csv(s.file_path(w.table))
        except (OSError, ValueError) as err:
            raise ScenarioError(f"wind.table: {err}") from None
    U = table.speed[0] if table is not None else w.speed
    box = None
    if w.turbulence > 0:
        lam = w.length_scale if w.length_scale is not None else iec_length_scale(w.reference_height)
        spec = TurbulenceSpec(w.turbulence, lam, w.spectrum, w.seed, dt=w.sample_dt, dz=w.grid_dz)
        U_turb = max(U, max(table.speed) if table is not None else 0.0)
        if U_turb > 0:
            z_top = max(s.structure.track_height, w.reference_height) + 2 * w.grid_dz
            box = _box(spec, float(U_turb), float(s.scenario.t_end), float(z_top))
    gust = (
        OperatingGust(w.gust_amplitude, w.gust_start, w.gust_period)
        if w.gust_amplitude > 0
        else None
    )
    return WindField(_profile(w), np.deg2rad(w.direction), box, gust, table)


def rope_aero(s: Scenario, field: WindField | None) -> RopeAero | None:
    """Drag on the rope and the hook in ``field`` (None without a [wind] table)."""
    w = s.wind
    if w is None:
        return None
    d = w.rope_diameter if w.rope_diameter is not None else 2 * s.rope.radius
    return RopeAero(
        d=d,
        wind=None if field is None else field.velocity,
        rho=w.rho_air,
        Cdn=w.rope_Cdn,
        Cdt=w.rope_Cdt,
        hook_CdA=w.CdA,
        hook_node=-1,
    )


def gust_at(field: WindField, z: float, t_end: float, dt: float) -> tuple[float, float]:
    """(max 3-s gust [m/s], its time [s]) of the horizontal speed at height z [m] over
    [0, t_end], sampled every dt [s] (a run shorter than 3 s: its mean)."""
    n = max(int(np.ceil(t_end / dt)), 1)
    t = np.linspace(0.0, t_end, n + 1)
    v = np.array([field.speed(ti, [z])[0] for ti in t])
    k = max(1, min(round(GUST_WINDOW / (t[1] - t[0])), v.size))
    avg = np.convolve(v, np.ones(k) / k, mode="valid")
    i = int(np.argmax(avg))
    return float(avg[i]), float(t[i] + 0.5 * (k - 1) * (t[1] - t[0]))


def check_wind(s: Scenario) -> list[str]:
    """The in-service limit (module docstring); [] when it holds or is studied."""
    w = s.wind
    if w is None:
        return []
    try:
        field = wind_field(s)
    except ScenarioError as err:
        return err.errors
    assert field is not None
    z = s.structure.track_height
    gust, t = gust_at(field, z, s.scenario.t_end, min(w.sample_dt, 0.1))
    if gust > w.in_service_limit and not w.exceedance:
        return [
            f"wind: the 3-s gust at jib height ({z:.6g} m) reaches {gust:.4g} m/s at "
            f"t = {t:.4g} s, above the in-service limit wind.in_service_limit = "
            f"{w.in_service_limit:.4g} m/s; allowed: a gust <= the limit, or set "
            f"wind.exceedance = true to study the exceedance"
        ]
    return []


# --- the structure's wind load --------------------------------------------------------
CORRECTION_DIRECTIONS = 8  # with slewing: the loads of 8 directions (every 45 deg)


def structure_wind(
    s: Scenario, reduced: ReducedStructure, field: WindField | None, slewing: bool
) -> tuple[ReducedStructure, StructureWind | None]:
    """The reduced structure with the static correction of the scenario's mean member
    wind load and the load itself (``structure.wind``); (reduced, None) without wind.

    The correction vectors are K^-1 f of the mean load (the profile's speeds) at the
    wind's direction (no slewing: the structure's frame is the inertial one), with
    slewing at 8 directions every 45 deg from it (exact there, close between:
    docs/wind.md). K is the first-order stiffness (with ``structure.p_delta`` the
    correction is not the second-order model's K^-1 f)."""
    w = s.wind
    if w is None or field is None:
        return reduced, None
    # the load's shape: the profile at the mean speed (a table alone: at its largest)
    U_c = w.speed if w.speed > 0 else (max(field.table.speed) if field.table is not None else 0.0)
    if U_c <= 0:
        return reduced, None

    def speed(z: np.ndarray) -> np.ndarray:
        return U_c * field.profile.shape(z)[0]

    model = reduced.model
    K, M = assemble(model)
    n = CORRECTION_DIRECTIONS if slewing else 1
    dirs = [field.direction + 2 * np.pi * k / n for k in range(n)]
    loads = wind_loads(model, speed, dirs, w.rho_air)
    corrected = with_wind_correction(reduced, loads, K, M)
    return corrected, StructureWind(model, corrected.Phi, field, w.rho_air, speed=speed)
