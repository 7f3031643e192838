"""The [trolley_drive] table of a scenario: the drive it builds and what it is refused with.

The keys (units, allowed ranges) are ``schema.TrolleyDriveSection`` /
``schema.TrolleyCommand`` (``Scenario.trolley_drive``; None without the table, so older
scenario files are unchanged). ``trolley_drive`` returns the ``system.trolley_drive.
TrolleyDrive`` of a validated section (the motor, curve, speed loop and brake are the
winch's ``WinchDrive``). ``check_trolley_drive`` lists what the driven trolley's path
(``system/trolley_crane.py``) does not carry, and a command that would run the trolley
off the jib, so that such a scenario is refused at validation (exit 2), not at the run.
"""

from __future__ import annotations

import numpy as np

from ..motion.law import PlannedLaw
from ..system.trolley_drive import TrolleyDrive, TrolleyRope, trolley_speed_command
from ..system.winch import WinchDrive
from . import loadchart as lc
from .drive_paths import refused_by_drive_paths
from .schema import Scenario, TrolleyDriveSection
from .winch import motor_keys

__all__ = ["check_trolley_drive", "commanded_travel", "trolley_drive"]


def trolley_drive(sec: TrolleyDriveSection) -> TrolleyDrive:
    """The ``TrolleyDrive`` of a validated [trolley_drive] section."""
    c = sec.command
    motor = WinchDrive(
        drum_radius=sec.wheel_radius,
        drum_inertia=sec.drum_inertia,
        command=trolley_speed_command(c.times, c.speeds, sec.wheel_radius),
        **motor_keys(sec),
    )
    rope = None
    if sec.transmission == "rope":
        assert sec.rope_ea is not None and sec.rope_pretension is not None  # validated
        rope = TrolleyRope(
            sec.rope_ea,
            sec.rope_drum_position,
            sec.rope_head_position,
            sec.rope_pretension,
            sec.rope_damping,
        )
    return TrolleyDrive(motor, sec.rolling_resistance, sec.rolling_speed, rope)


def commanded_travel(sec: TrolleyDriveSection) -> tuple[float, float, float]:
    """(min, max, end) [m] of the commanded displacement int v_cmd dt from the table's
    first time to its last (the table is piecewise linear: its integral's extremes lie at the knots or
    where the speed crosses zero; after the table the end speed is held, which the run's
    t_end bounds: see ``check_trolley_drive``)."""
    t = np.asarray(sec.command.times, float)
    v = np.asarray(sec.command.speeds, float)
    X = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(t) * (v[1:] + v[:-1]))])
    ext = list(X)
    for k in range(t.size - 1):  # a zero crossing inside a segment
        if v[k] * v[k + 1] < 0:
            f = v[k] / (v[k] - v[k + 1])
            ext.append(X[k] + 0.5 * f * (t[k + 1] - t[k]) * v[k])
    return float(min(ext)), float(max(ext)), float(X[-1])


def check_trolley_drive(s: Scenario, trolley: PlannedLaw | None = None) -> list[str]:
    """The keys of ``s`` the driven trolley's path refuses, each message naming the key,
    its value and what is allowed with a [trolley_drive] table; a commanded travel that
    leaves the jib; the reference law ``trolley`` (x_T(t), when given) moving at t = 0.
    Empty without the table."""
    d = s.trolley_drive
    if d is None:
        return []
    errors: list[str] = []
    why = "is not in the driven trolley's path (docs/trolley.md)"
    if s.winch is not None:
        errors.append(
            f"winch: a [winch] table with a [trolley_drive] table {why} (one drive per run); "
            "allowed: one of the two"
        )
    errors += refused_by_drive_paths(s, "with [trolley_drive]", why)
    reeving = s.hoist.reeving if s.hoist is not None else "single"
    if reeving != "single":
        errors.append(
            f"hoist.reeving: {reeving!r} with [trolley_drive]: reeved falls {why}; "
            "allowed: 'single'"
        )
    if s.payload is not None:
        errors.append(f"payload: a rigid payload with [trolley_drive] {why}; allowed: no [payload]")
    J = d.drum_inertia + d.gear_ratio**2 * d.motor_inertia
    if s.trolley.mass + J / d.wheel_radius**2 <= 0:
        errors.append(
            "trolley_drive.drum_inertia: 0 with trolley.mass = 0 and motor_inertia = 0: the "
            "trolley's coordinate has no inertia; allowed: trolley.mass > 0 or an inertia > 0"
        )
    errors += _check_rope(s, d, trolley)
    if trolley is not None:
        x0, v0, _ = trolley(0.0)
        if abs(v0) > 1e-12:
            errors.append(
                f"motion.trolley: moving at {v0:g} m/s at t = 0 with [trolley_drive]: the "
                "driven trolley starts at rest where the law starts; allowed: a law at rest "
                "at t = 0"
            )
        lo, hi, end = commanded_travel(d)
        # the end speed is held from the table's last time to t_end
        end += d.command.speeds[-1] * max(0.0, s.scenario.t_end - d.command.times[-1])
        lo, hi = min(lo, end), max(hi, end)
        a, b = lc.JIB_MIN_RADIUS, lc.JIB_MAX_RADIUS
        if x0 + lo < a - 1e-9 or x0 + hi > b + 1e-9:
            errors.append(
                f"trolley_drive.command.speeds: the command runs the trolley over "
                f"{x0 + lo:.4g} .. {x0 + hi:.4g} m from x_T(0) = {x0:.4g} m (to t_end = "
                f"{s.scenario.t_end:g} s), off the jib; allowed: {a} m .. {b} m (T8063 jib)"
            )
    return errors


def _check_rope(s: Scenario, d: TrolleyDriveSection, trolley: PlannedLaw | None) -> list[str]:
    """The trolley rope's keys (transmission "rope"): required values, the rigid track
    only, the drum before the head sheave, the commanded travel between them, and both
    runs able to take the start's pull (the pretension's slack-free range at rest)."""
    if d.transmission != "rope":
        return []
    errors = []
    for key in ("rope_ea", "rope_pretension"):
        if getattr(d, key) is None:
            errors.append(
                f"trolley_drive.{key}: required with transmission = 'rope'; allowed: "
                + ("0 < EA <= 1e9 N" if key == "rope_ea" else "0 < T0 <= 1e6 N")
            )
    if s.structure.model != "rigid":
        errors.append(
            f"trolley_drive.transmission: 'rope' on structure.model = "
            f"{s.structure.model!r}: the trolley rope on the flexible jib is not in the "
            "driven trolley's path yet (docs/trolley.md §9); allowed: 'wheel', or "
            "structure.model = 'rigid'"
        )
    if d.rope_head_position <= d.rope_drum_position:
        errors.append(
            f"trolley_drive.rope_head_position: {d.rope_head_position:g} m at or before "
            f"the drum's rope_drum_position = {d.rope_drum_position:g} m; allowed: > "
            f"{d.rope_drum_position:g} m"
        )
    elif trolley is not None:
        x0 = trolley(0.0)[0]
        lo, hi, end = commanded_travel(d)
        end += d.command.speeds[-1] * max(0.0, s.scenario.t_end - d.command.times[-1])
        lo, hi = min(lo, end), max(hi, end)
        a, b = d.rope_drum_position, d.rope_head_position
        if x0 + lo <= a or x0 + hi >= b:
            errors.append(
                f"trolley_drive.command.speeds: the command runs the trolley over "
                f"{x0 + lo:.4g} .. {x0 + hi:.4g} m, past the trolley rope's drum "
                f"(rope_drum_position = {a:g} m) or head sheave (rope_head_position = "
                f"{b:g} m); allowed: strictly between them"
            )
    return errors
