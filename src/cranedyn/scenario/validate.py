"""From scenario data to a valid :class:`~.schema.Scenario`: the one validation.

:func:`validate_scenario` validates the data against the schema (strict: no string is
taken for a number) and then checks the motion that the scenario describes
(:func:`check_motion`, rules in docs/scenarios.md, "Validation rules"): the trolley
stays on the jib, the rope within its lengths and the payload above the ground and
under the load chart, and the time step resolves the motion.  Those checks sample the
motion laws, so they run on what :func:`~.build.motion_laws` builds; every problem ends
up in one :class:`~.errors.ScenarioError`.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from ..motion import PlannedLaw
from . import loadchart as lc
from .errors import ScenarioError, validation_messages
from .schema import Scenario, SlewDriveLaw

__all__ = [
    "DT_PERIOD_FRACTION",
    "DT_PHASE_FRACTION",
    "check_motion",
    "check_scenario",
    "check_slew",
    "validate_scenario",
]

# time-step rule: dt <= (shortest acceleration phase) / 20 and dt <= (pendulum period of
# the shortest rope) / 40; for tables dt <= the shortest knot spacing
DT_PHASE_FRACTION = 20
DT_PERIOD_FRACTION = 40


def validate_scenario(
    data: Mapping[str, Any],
    *,
    base_dir: str | os.PathLike[str] = ".",
    source: str | None = None,
) -> Scenario:
    """The valid scenario of ``data`` (the parsed TOML: nested dicts, lists and
    scalars); CSV paths are relative to ``base_dir``; ``source`` names the file in the
    error.  Raises :class:`ScenarioError` listing every problem."""
    # validate the JSON image of the data in strict mode: no silent coercion of strings
    # to numbers or booleans (TOML dates become strings and are rejected)
    blob = json.dumps(data, default=str)
    try:
        scenario = Scenario.model_validate_json(
            blob, strict=True, context={"base_dir": str(base_dir)}
        )
    except ValidationError as err:
        raise ScenarioError(validation_messages(err, Scenario), source) from None
    except ScenarioError as err:  # pragma: no cover - raised outside pydantic
        raise ScenarioError(err.errors, source) from None
    errors = check_scenario(scenario)
    if errors:
        raise ScenarioError(errors, source)
    return scenario


def check_scenario(s: Scenario) -> list[str]:
    """The problems of the motion of ``s`` (its laws built as for a run, on the level
    track at ``structure.track_height``); an empty list if there are none."""
    # These pull the physics (structure, rope, numba, scipy: 1.4 s of CPU): imported here,
    # after the schema checks, so a file the schema refuses answers without them (issue 12)
    from .build import motion_laws, payload_path, slew_law
    from .payload import check_payload, check_payload_ground, payload_centre_path
    from .site import check_site
    from .trolley_drive import check_trolley_drive
    from .winch import check_winch
    from .wind import check_wind

    try:
        trolley, rope = motion_laws(s)
        slew = slew_law(s)
    except ScenarioError as err:
        return err.errors
    errors = check_motion(s, trolley=trolley, rope=rope)
    if slew is not None:
        errors += check_slew(s, slew)
    if s.site is not None and s.site.obstacles:  # the planned path clear of obstacles
        bps = [*trolley.breakpoints, *rope.breakpoints, *(slew.breakpoints if slew else [])]
        try:
            errors += check_site(s, payload_centre_path(s, payload_path(s)), bps)
        except ScenarioError as err:  # pragma: no cover - the laws were built above
            errors += err.errors
    errors += check_reeving(s, trolley)
    errors += check_trolley_drive(s, trolley)  # [trolley_drive] (docs/trolley.md)
    # [payload]: the payload's lowest point (rigging drop + body) above the ground
    style = "motion.path3d" if s.motion.path3d is not None else None
    style = "motion.path" if s.motion.path is not None else style
    errors += check_payload_ground(s, rope, style or "motion.hoist")
    return errors + check_wind(s) + check_payload(s) + check_winch(s)


def check_reeving(s: Scenario, trolley: PlannedLaw) -> list[str]:
    """The problems of the [hoist] reeving of ``s``: the trolley must stay between the
    root sheave and the dead end at the jib head, where the in-run and out-run have
    positive length (docs/hoisting.md)."""
    h = s.hoist
    if h is None or h.reeving == "single":
        return []
    t = np.linspace(0.0, s.scenario.t_end, 2001)
    x = trolley.sample(t)[0]
    errors = []
    if x.min() <= h.root_sheave_x or x.max() >= h.jib_head_x:
        errors.append(
            f"hoist: the trolley runs over {_fmt(x.min())} .. {_fmt(x.max(), 'm')}, outside "
            f"the rope's runs; allowed: hoist.root_sheave_x = {_fmt(h.root_sheave_x, 'm')} "
            f"< x_T < hoist.jib_head_x = {_fmt(h.jib_head_x, 'm')}"
        )
    return errors


def check_slew(s: Scenario, slew: PlannedLaw) -> list[str]:
    """The problems of the slew law theta(t) [rad] of ``s``: its speed and acceleration
    within the crane's limits (``structure.slew_max_speed`` / ``slew_max_accel``), the
    time step resolving its acceleration phases, t_end not before it ends."""
    errors: list[str] = []
    where = "motion.path3d" if s.motion.path3d is not None else "motion.slew"
    if isinstance(s.motion.slew, SlewDriveLaw):  # the drive's own limits, by key
        errors += _drive_limit_problems(s.motion.slew, s)
    dt, t_end = s.solver.dt, s.scenario.t_end
    t_motion = slew.t_end
    if math.isfinite(t_motion) and t_end < t_motion - 1e-9:
        errors.append(
            f"scenario.t_end: {_fmt(t_end, 's')} is shorter than the slew, which ends at "
            f"t = {_fmt(t_motion, 's')}; allowed: t_end >= {_fmt(t_motion, 's')}"
        )
    t_hi = max(t_end, t_motion) if math.isfinite(t_motion) else t_end
    n = int(min(max(math.ceil(t_hi / dt) + 1, 2001), 20001))
    extra = [b for b in slew.breakpoints if math.isfinite(b) and 0 <= b <= t_hi]
    t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    _, w, wd = slew.sample(t)
    for vals, lim, what, unit in (
        (w, s.structure.slew_max_speed, "slew speed", "rad/s"),
        (wd, s.structure.slew_max_accel, "slew acceleration", "rad/s^2"),
    ):
        i = int(np.argmax(np.abs(vals)))
        if abs(vals[i]) > lim * (1 + 1e-6):
            key = "slew_max_speed" if what == "slew speed" else "slew_max_accel"
            errors.append(
                f"{where}: the {what} |{_fmt(vals[i], unit)}| at t = {_fmt(t[i], 's')} "
                f"exceeds the crane's limit structure.{key}; allowed: <= {_fmt(lim, unit)}"
                + (f" ({lim * 60 / (2 * math.pi):.3g} rpm)" if what == "slew speed" else "")
            )
    phases = [p for p in slew.accel_phases if p > 1e-9]
    if phases and dt > min(phases) / DT_PHASE_FRACTION * (1 + 1e-9):
        pmin = min(phases)
        errors.append(
            f"solver.dt: {_fmt(dt, 's')} cannot resolve the shortest acceleration phase "
            f"of the slew ({_fmt(pmin, 's')}); allowed: dt <= phase/{DT_PHASE_FRACTION} = "
            f"{_fmt(pmin / DT_PHASE_FRACTION, 's')}"
        )
    return errors


def _drive_limit_problems(spec: SlewDriveLaw, s: Scenario) -> list[str]:
    """The slewing drive's v_max and a_max against the crane's slewing limits
    (``structure.slew_max_speed`` / ``slew_max_accel``)."""
    out = []
    for key, v, crane_key, unit in (
        ("v_max", spec.v_max, "slew_max_speed", "rad/s"),
        ("a_max", spec.a_max, "slew_max_accel", "rad/s^2"),
    ):
        lim = float(getattr(s.structure, crane_key))
        if v > lim * (1 + 1e-6):
            rpm = f" ({lim * 60 / (2 * math.pi):.3g} rpm)" if key == "v_max" else ""
            out.append(
                f"motion.slew.{key}: {_fmt(v, unit)} exceeds the crane's limit "
                f"structure.{crane_key}; allowed: 0 < {key} <= {_fmt(lim, unit)}{rpm}"
            )
    return out


def _fmt(v: float, unit: str = "") -> str:
    return f"{v:.6g}{(' ' + unit) if unit else ''}"


def _default_note(section: BaseModel, name: str, key: str) -> str:
    """' (the default; set [name] key = ...)' when ``key`` was not written in the file."""
    if key in section.model_fields_set:
        return ""
    return f" (the default: not set in the file; set [{name}] {key} = ...)"


def check_motion(s: Scenario, *, trolley: PlannedLaw, rope: PlannedLaw) -> list[str]:
    """The problems of the motion ``trolley`` (x_T(t) [m]) and ``rope`` (L(t) [m]) of the
    scenario ``s`` (rules in docs/scenarios.md); each message names the key to change."""
    errors: list[str] = []
    m = s.motion
    style = "motion.path" if m.path is not None else None
    if m.path3d is not None:
        style = "motion.path3d"
    tw, hw = (style, style) if style else ("motion.trolley", "motion.hoist")
    dt, t_end = s.solver.dt, s.scenario.t_end
    # a value the user never wrote is named as the default, with the key to set
    dt_s = _fmt(dt, "s") + _default_note(s.solver, "solver", "dt")

    # motion end
    t_motion = max(trolley.t_end, rope.t_end)
    if math.isfinite(t_motion) and t_end < t_motion - 1e-9:
        errors.append(
            f"scenario.t_end: {_fmt(t_end, 's')} is shorter than the motion, which "
            f"ends at t = {_fmt(t_motion, 's')}; allowed: t_end >= "
            f"{_fmt(t_motion, 's')} (about 10 s more recommended for the residual "
            f"sway)"
        )

    # dense sampling over [0, max(t_end, end of the motion)] plus every breakpoint inside
    t_hi = max(t_end, t_motion) if math.isfinite(t_motion) else t_end
    n = int(min(max(math.ceil(t_hi / dt) + 1, 2001), 20001))
    extra = [
        b for law in (trolley, rope) for b in law.breakpoints if math.isfinite(b) and 0 <= b <= t_hi
    ]
    t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    x, _, _ = trolley.sample(t)
    L, Ld, _ = rope.sample(t)

    def first_bad(mask: np.ndarray) -> tuple[int, float]:
        i = int(np.argmax(mask))
        return i, t[i]

    lo, hi = lc.JIB_MIN_RADIUS, lc.JIB_MAX_RADIUS
    bad = (x < lo - 1e-9) | (x > hi + 1e-9)
    if bad.any():
        i, ti = first_bad(bad)
        errors.append(
            f"{tw}: the trolley leaves the jib: x_T = {_fmt(x[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (range visited {_fmt(x.min())} .. "
            f"{_fmt(x.max(), 'm')}); allowed: {lo} m .. {hi} m (T8063 jib)"
        )
    rlo, rhi = lc.MIN_ROPE_LENGTH, lc.MAX_ROPE_LENGTH
    bad = (rlo - 1e-9 > L) | (rhi + 1e-9 < L)
    if bad.any():
        i, ti = first_bad(bad)
        errors.append(
            f"{hw}: the free rope length L = {_fmt(L[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (range visited {_fmt(L.min())} .. "
            f"{_fmt(L.max(), 'm')}) is out of range; allowed: {rlo} m .. {rhi} m"
        )
    zt = s.structure.track_height
    zp = zt - L
    bad = zp < -1e-9
    if bad.any() and not (rhi + 1e-9 < L).any():
        i, ti = first_bad(bad)
        errors.append(
            f"{hw}: the payload goes below the ground: z = {_fmt(zp[i], 'm')} at "
            f"t = {_fmt(ti, 's')} (track height {_fmt(zt, 'm')}, rope "
            f"{_fmt(L[i], 'm')}); allowed: rope length <= track height"
        )

    # load chart at every radius visited
    W = s.payload_weight
    if W > 0:
        on_jib = (x >= lo - 1e-9) & (x <= hi + 1e-9)
        ch = s.structure.load_chart()
        q = np.asarray(ch.capacity(np.clip(x, lo, hi)))
        bad = on_jib & (q * (1 + 1e-12) < W)
        if bad.any():
            i = int(np.argmin(np.where(on_jib, q, np.inf)))
            errors.append(
                f"hook.payload_mass: {_fmt(s.hook.payload_mass, 'kg')} "
                f"({_fmt(W / 1e3, 'kN')}) exceeds the load chart at radius "
                f"{_fmt(x[i], 'm')} (t = {_fmt(t[i], 's')}); allowed there: <= "
                f"{_fmt(q[i] / 1e3, 'kN')} ({_fmt(q[i] / lc.G, 'kg')}); the chart allows "
                f"{ch.max_load / 1e3:g} kN up to {ch.full_load_radius:.1f} m and "
                f"{ch.tip_load / 1e3:g} kN at {ch.max_radius:g} m (structure.chart_*)"
            )

    # time-step rules
    phases = [p for law in (trolley, rope) for p in law.accel_phases if p > 1e-9]
    if phases:
        pmin = min(phases)
        if dt > pmin / DT_PHASE_FRACTION * (1 + 1e-9):
            errors.append(
                f"solver.dt: {dt_s} cannot resolve the shortest "
                f"acceleration phase of the motion ({_fmt(pmin, 's')}); allowed: "
                f"dt <= phase/{DT_PHASE_FRACTION} = "
                f"{_fmt(pmin / DT_PHASE_FRACTION, 's')}"
            )
    spacings = [law.min_knot_spacing for law in (trolley, rope)]
    smin = min(spacings)
    if math.isfinite(smin) and dt > smin * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} is larger than the shortest time interval "
            f"of the motion table ({_fmt(smin, 's')}); allowed: dt <= "
            f"{_fmt(smin, 's')}"
        )
    Lmin = float(np.clip(L.min(), rlo, None))
    T_pend = 2 * math.pi * math.sqrt(Lmin / lc.G)
    if dt > T_pend / DT_PERIOD_FRACTION * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} cannot resolve the pendulum swing of the "
            f"shortest rope (L = {_fmt(Lmin, 'm')}, period {_fmt(T_pend, 's')}); "
            f"allowed: dt <= period/{DT_PERIOD_FRACTION} = "
            f"{_fmt(T_pend / DT_PERIOD_FRACTION, 's')}"
        )

    # rope flow per step: the remesher merges the top element after a step once it is
    # shorter than merge_factor*Ls, so in one step it must not lose more than half of
    # that (it then never gets shorter than merge_factor*Ls/2 and never reaches zero
    # length, which would end the run: docs/scenarios.md, "Time step")
    r = s.rope
    flow_max = float(np.max(np.abs(Ld))) if Ld.size else 0.0
    l_merge = r.merge_factor * r.element_length
    if flow_max * dt > 0.5 * l_merge * (1 + 1e-9):
        errors.append(
            f"solver.dt: {dt_s} lets the hoist move {_fmt(flow_max * dt, 'm')} of "
            f"rope per step (|dL/dt| up to {_fmt(flow_max, 'm/s')}), more than half "
            f"the merge length rope.merge_factor*rope.element_length = "
            f"{_fmt(l_merge, 'm')}; allowed: dt <= {_fmt(0.5 * l_merge / flow_max, 's')}"
            f", or a longer rope.element_length"
        )

    # trolley initial position cross-check
    ip = s.trolley.initial_position
    if ip is not None:
        x0 = trolley(0.0)[0]
        if abs(ip - x0) > 1e-6:
            errors.append(
                f"trolley.initial_position: {_fmt(ip, 'm')} differs from the "
                f"motion's trolley position at t = 0 ({_fmt(x0, 'm')}); allowed: "
                f"{_fmt(x0, 'm')} or leave it out"
            )

    # output
    o = s.output
    if o.every < dt * (1 - 1e-9) or o.every > t_end:
        errors.append(
            f"output.every: {_fmt(o.every, 's')}"
            f"{_default_note(o, 'output', 'every')}; allowed: solver.dt "
            f"({dt_s}) <= every <= t_end ({_fmt(t_end, 's')})"
        )
    if o.paraview_every is not None and o.paraview_every < o.every * (1 - 1e-9):
        errors.append(
            f"output.paraview_every: {_fmt(o.paraview_every, 's')}; allowed: "
            f">= output.every ({_fmt(o.every, 's')})"
        )
    return errors
