"""The scenario's [payload] table as a ``system.payload.PayloadSpec`` (docs/payload.md):
the payload (and optionally the hook block) as rigid bodies on slings."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..motion import Path, PlannedLaw
from ..system.crane import CraneModel
from ..system.payload import (
    HookBlock,
    PayloadRun,
    PayloadSpec,
    RigidBody,
    Sling,
    lowest_depth,
    rigging_drop,
    run_payload,
)
from .schema import HookBlockSection, PayloadSection, Scenario

if TYPE_CHECKING:
    from .build import Setup


def _body(mass: float, sec: PayloadSection | HookBlockSection) -> RigidBody:
    if sec.box is not None:
        return RigidBody.box(mass, sec.box)
    assert sec.inertia is not None  # the schema asks for exactly one of box and inertia
    J = np.diag(np.asarray(sec.inertia, float))
    return RigidBody(mass, tuple(tuple(float(v) for v in row) for row in J))


def check_payload(s: Scenario) -> list[str]:
    """The problems of the [payload] table that need other tables (messages naming the
    keys); an empty list if there are none or there is no [payload]."""
    p = s.payload
    if p is None:
        return []
    errors: list[str] = []
    if s.hook.payload_mass != 0.0:
        errors.append(
            f"hook.payload_mass: {s.hook.payload_mass:g} kg with a [payload] table; allowed: 0 "
            f"(the rigid payload's mass is payload.mass = {p.mass:g} kg)"
        )
    if p.hook_block is not None and not s.hook.hook_mass > 0:
        errors.append(
            "hook.hook_mass: 0 kg with payload.hook_block; allowed: > 0 kg (the rigid hook "
            "block's mass)"
        )
    if p.path_point == "payload" and s.motion.path is None and s.motion.path3d is None:
        errors.append(
            "payload.path_point: 'payload' without motion.path or motion.path3d (the "
            "trolley and hoist laws are the drives' own: the hoist law is the rope's "
            "length); allowed: 'rope_end', or give the payload's path"
        )
    if p.sling_break == "drop" and s.hoist is not None and s.hoist.reeving != "single":
        errors.append(
            f"payload.sling_break: 'drop' with hoist.reeving = {s.hoist.reeving!r} (the "
            "break's restart solves the unreeved crane's constraint); allowed: 'stop', or "
            "hoist.reeving = 'single'"
        )
    hb = p.hook_block
    if hb is not None and hb.drag_area > 0 and s.wind is not None and s.wind.CdA > 0:
        # the block's drag on its own points, and the rope end's hook drag: counted twice
        errors.append(
            f"payload.hook_block.drag_area: {hb.drag_area:g} m^2 with wind.CdA = "
            f"{s.wind.CdA:g} m^2 (the hook's drag on the rope's end); allowed: one of the "
            "two, set wind.CdA = 0 to give the block its own drag"
        )
    return errors


def payload_centre_path(s: Scenario, path: Path) -> Path:
    """The planned payload point's path: ``path`` (the scenario's, the rope end's)
    lowered by the rigging's drop with [payload] (the payload's centre, as ``payload_x/
    y/z`` of the run), ``path`` itself without (or when the rigging cannot hang)."""
    # imported here: system.payload_observables imports system.observables, which
    # imports this package (a cycle at module level)
    from ..system.payload_observables import lowered_path

    spec = payload_spec(s)
    if spec is None:
        return path
    try:
        return lowered_path(path, spec)
    except ValueError:  # a sling shorter than its horizontal span: the build says so
        return path


def check_payload_ground(s: Scenario, rope: PlannedLaw, hoist_key: str) -> list[str]:
    """The planned payload against the ground (docs/payload.md §5): the scenario's hoist
    law (or path) ``rope`` (L(t) [m]) places the rope's end at z = track height - L, the
    payload's lowest point hangs ``lowest_depth`` (rigging drop + the body's extent below
    its centre) lower and must stay at z >= 0. Sampled as ``check_motion`` samples the
    laws; ``hoist_key`` names the law in the message. [] without [payload] or when the
    rigging cannot hang (reported by the build)."""
    spec = payload_spec(s)
    if spec is None:
        return []
    try:
        depth = lowest_depth(spec)
    except ValueError:  # a sling shorter than its horizontal span: the build says so
        return []
    dt, t_end = s.solver.dt, s.scenario.t_end
    t_hi = max(t_end, rope.t_end) if np.isfinite(rope.t_end) else t_end
    n = int(min(max(np.ceil(t_hi / dt) + 1, 2001), 20001))
    extra = [b for b in rope.breakpoints if np.isfinite(b) and 0 <= b <= t_hi]
    t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    L = rope.sample(t)[0]
    zt = s.structure.track_height
    z = zt - L - depth
    i = int(np.argmin(z))
    if not z[i] < -1e-9:
        return []
    drop = rigging_drop(spec)
    return [
        f"{hoist_key}: the payload goes below the ground: its lowest point z = {z[i]:.6g} m "
        f"at t = {t[i]:.6g} s (rope end at {zt - L[i]:.6g} m, rigging drop "
        f"{drop:.6g} m from payload.slings, body {depth - drop:.6g} m below its centre "
        f"from payload.box/inertia); allowed: rope length <= track height - "
        f"{depth:.6g} m = {zt - depth:.6g} m (the rope end at z >= {depth:.6g} m), or "
        "shorter payload.slings"
    ]


def planned_rise(s: Scenario) -> float:
    """How far [m] the scenario's path is raised to become the rope end's path: the
    rigging's drop d (``rigging_drop``) when ``payload.path_point = "payload"`` (the path
    given is the payload's centre, so the rope's end must run d above it), else 0. 0 too
    when the rigging cannot hang (a sling shorter than its span: the build says so)."""
    spec = payload_spec(s)
    if spec is None or s.payload is None or s.payload.path_point != "payload":
        return 0.0
    try:
        return rigging_drop(spec)
    except ValueError:
        return 0.0


def payload_spec(s: Scenario) -> PayloadSpec | None:
    """The ``PayloadSpec`` of the scenario's [payload] table; None without one (today's
    point-mass hook). The hook block, when given, has the mass hook.hook_mass."""
    p = s.payload
    if p is None:
        return None
    hook = None
    if p.hook_block is not None:
        hb = p.hook_block
        hook = HookBlock(_body(s.hook.hook_mass, hb), hb.rope_point, hb.hook_points)
    slings = []
    for sg in p.slings:
        EA = p.sling_EA if sg.EA is None else sg.EA
        brk = EA * p.sling_breaking_strain if sg.breaking_load is None else sg.breaking_load
        wll = (
            brk / p.sling_design_factor if sg.working_load_limit is None else sg.working_load_limit
        )
        slings.append(Sling(sg.attach, sg.length, EA, sg.hook_point, brk, wll))
    hook_CdA = (
        0.0 if p.hook_block is None else p.hook_block.drag_coefficient * p.hook_block.drag_area
    )
    return PayloadSpec(
        _body(p.mass, p),
        tuple(slings),
        hook,
        p.yaw,
        p.rigidity_frequency,
        p.slack_strain,
        payload_CdA=p.drag_coefficient * p.drag_area,
        hook_CdA=hook_CdA,
        sling_damping_time=p.sling_damping_time,
        sling_break=p.sling_break,
    )


def rope_end_mass(s: Scenario) -> float:
    """The point mass on the rope's bottom node [kg]: hook (+ point payload) as today;
    0 with a rigid hook block (the block carries its own mass)."""
    if s.payload is not None and s.payload.hook_block is not None:
        return 0.0
    return s.hook.hook_mass + s.hook.payload_mass


def hung_mass(s: Scenario) -> float:
    """Everything that hangs from the rope [kg]: hook, point payload and rigid payload."""
    return s.hook.hook_mass + s.hook.payload_mass + (0.0 if s.payload is None else s.payload.mass)


def run_payload_setup(setup: Setup, t_end: float | None = None) -> PayloadRun:
    """Run a built [payload] scenario (``build.build``'s Setup with ``payload``) to t_end
    [s] (default: scenario.t_end) with its solver and output interval, through
    ``system.payload.run_payload`` (the generic sparse path)."""
    if setup.payload is None:
        raise ValueError("run_payload_setup: the scenario has no [payload] table")
    s = setup.scenario
    dt = s.solver.dt
    every = max(1, round(s.output.every / dt))
    return run_payload(
        CraneModel(setup.parts, setup.mesh),
        setup.payload,
        s.scenario.t_end if t_end is None else t_end,
        dt,
        setup.scheme,
        every,
        setup.options,
    )
