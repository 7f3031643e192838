"""The [winch] table of a scenario: the drive it builds and what it is refused with.

The keys (units, allowed ranges) are ``schema.WinchSection`` / ``schema.WinchCommand``
(``Scenario.winch``). ``winch_drive`` validates a mapping (a parsed TOML table) or takes
a validated section and returns the ``system.winch.WinchDrive``, or raises one
``ScenarioError`` naming every bad key with its allowed range. ``check_winch`` lists the
keys of a scenario that the winch's path (``system/winch_rope.py``) does not carry, so
that such a scenario is refused at validation (exit 2), not at the run.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from ..system.winch import SpeedCommand, WinchDrive
from .drive_paths import refused_by_drive_paths
from .errors import ScenarioError, validation_messages
from .schema import Scenario, TrolleyDriveSection, WinchCommand, WinchSection

__all__ = [
    "WinchCommand",
    "WinchSection",
    "check_winch",
    "motor_keys",
    "winch_drive",
    "winch_section",
]


class _WinchRoot(BaseModel):
    """The root the messages' dotted keys start from (``winch.<key>``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    winch: WinchSection


def winch_section(table: Mapping[str, Any], source: str | None = None) -> WinchSection:
    """The validated [winch] table, or a ``ScenarioError`` listing every bad key
    (``winch.<key>: what, the value, what is allowed``)."""
    try:
        return _WinchRoot.model_validate({"winch": dict(table)}).winch
    except ValidationError as err:
        raise ScenarioError(validation_messages(err, _WinchRoot), source) from None


def winch_drive(table: Mapping[str, Any] | WinchSection, source: str | None = None) -> WinchDrive:
    """The ``WinchDrive`` of a [winch] table (validated here) or of a validated section."""
    sec = table if isinstance(table, WinchSection) else winch_section(table, source)
    c = sec.command
    return WinchDrive(
        drum_radius=sec.drum_radius,
        drum_inertia=sec.drum_inertia,
        command=SpeedCommand(tuple(c.times), tuple(c.speeds)),
        anti_windup=sec.anti_windup,
        **motor_keys(sec),
    )


def motor_keys(sec: WinchSection | TrolleyDriveSection) -> dict[str, Any]:
    """The ``WinchDrive`` arguments of the motor, speed loop, brake and fault that a
    [winch] and a [trolley_drive] section name alike (the trolley's drive is the
    winch's motor on a wheel or drum; each section's own ranges, scenario/schema.py)."""
    names = (
        "motor_inertia",
        "gear_ratio",
        "rated_torque",
        "base_speed",
        "kp",
        "ki",
        "brake_torque",
        "brake_slip_speed",
        "fault_time",
    )
    return {n: getattr(sec, n) for n in names}


def check_winch(s: Scenario) -> list[str]:
    """The keys of ``s`` the winch's path refuses (``WinchRope.on_crane``: no trolley
    mass, no slewing, no wind, no rope damping; the falls are [hoist] reeving's), each
    message naming the key, its value and what is allowed with a [winch] table; empty
    without [winch]."""
    w = s.winch
    if w is None:
        return []
    errors: list[str] = []
    why = "is not in the winch's path (docs/winch.md)"
    if s.trolley.mass > 0:
        errors.append(
            f"trolley.mass: {s.trolley.mass:g} kg with a [winch] table: a trolley mass {why}; "
            "allowed: 0"
        )
    errors += refused_by_drive_paths(s, "with a [winch] table", why)
    reeving = s.hoist.reeving if s.hoist is not None else "single"
    n = {"single": 1, "2-fall": 2, "4-fall": 4}[reeving]
    if w.falls not in (1, n):
        errors.append(
            f"winch.falls: {w.falls} on the crane: the falls are hoist.reeving's "
            f"({reeving!r}: {n}); allowed: 1 or {n}"
        )
    if s.payload is not None:
        errors.append(f"payload: a rigid payload with a [winch] table {why}; allowed: no [payload]")
    times = w.command.times
    if times and not (math.isfinite(times[0]) and math.isfinite(times[-1])):
        errors.append(f"winch.command.times: {times}: must be finite [s]")
    return errors
