"""The closed loop's drives: the T8063-like limits of the trolley, hoist and slew drives
and the drives at rest at a scenario's start.

The drive itself (:class:`SpeedDrive`: speed commands through acceleration and jerk
limits and an optional first-order lag, position limits as limit switches, exact
piecewise laws) is ``motion.speed_drive``'s, re-exported here: the closed loop and a
scenario's ``[motion.slew] type = "drive"`` share that one implementation.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..motion.speed_drive import DriveLimits, Segment, SpeedDrive, speed_variation

if TYPE_CHECKING:
    from ..system.crane import CraneParts

__all__ = [
    "HOIST_LIMITS",
    "SLEW_LIMITS",
    "TROLLEY_LIMITS",
    "DriveLimits",
    "Segment",
    "SpeedDrive",
    "drives_at_rest",
    "slew_drive_at_rest",
    "speed_variation",
]


# T8063-like drives: trolley up to 1 m/s (the paper's trolley speed), hoist 1 m/s
TROLLEY_LIMITS = DriveLimits(v_max=1.2, a_max=0.6, x_min=2.5, x_max=80.0)
HOIST_LIMITS = DriveLimits(v_max=1.2, a_max=0.6, x_min=2.0, x_max=70.0)
# T8063-like slewing: 0.8 rpm top speed (the crane's data), 0.01 rad/s^2 (the load chart's
# limit: 0.4 m/s^2 tangential at 40 m, like the trolley's 0.6 m/s^2), jerk 0.004 rad/s^3
# (2.5 s to full acceleration, as the built-in slew-90); a collector ring lets the upper
# structure turn without end, so no angle limits
SLEW_LIMITS = DriveLimits(v_max=0.8 * 2 * math.pi / 60, a_max=0.01, j_max=0.004)


def drives_at_rest(
    parts: CraneParts, trolley_limits: DriveLimits, hoist_limits: DriveLimits
) -> tuple[SpeedDrive, SpeedDrive]:
    """(trolley, hoist) SpeedDrives at rest at the scenario's t = 0 trolley position [m]
    and free rope length [m] (``parts``: the CraneParts of the scenario's set-up)."""
    x0 = float(parts.trolley_law(0.0)[0])
    L0 = float(parts.rope_length(0.0)[0])
    return (
        SpeedDrive(trolley_limits, x0, name="trolley"),
        SpeedDrive(hoist_limits, L0, name="hoist"),
    )


def slew_drive_at_rest(parts: CraneParts, limits: DriveLimits) -> SpeedDrive:
    """The slew SpeedDrive at rest at the scenario's t = 0 slew angle [rad] (0 when the
    scenario has no slewing law: ``CraneParts.slew_law`` None or absent)."""
    law = getattr(parts, "slew_law", None)
    theta0 = float(law(0.0)[0]) if law is not None else 0.0
    return SpeedDrive(limits, theta0, name="slew")
