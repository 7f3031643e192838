"""The slewing drive of a scenario (``[motion.slew] type = "drive"``) as a motion law.

The speed commands (inline ``t`` / ``speed`` or a CSV file with columns ``t`` [s] and
``speed`` [rad/s]) go through the drive's limits, ``motion.speed_drive.CommandedDrive``:
the same :class:`~cranedyn.motion.speed_drive.SpeedDrive` as the closed loop's.
"""

from __future__ import annotations

import math

from ..motion import TableError, read_csv_columns
from ..motion.speed_drive import CommandedDrive, DriveLimits
from .errors import ScenarioError
from .schema import Scenario, SlewDriveLaw, drive_command_problems

__all__ = ["drive_limits", "slew_drive_law"]


def drive_limits(spec: SlewDriveLaw) -> DriveLimits:
    """The DriveLimits [rad/s, rad/s^2, s, rad/s^3] of a slew drive spec (no angle limits:
    a collector ring lets the upper structure turn without end)."""
    return DriveLimits(
        v_max=spec.v_max,
        a_max=spec.a_max,
        tau=spec.tau,
        j_max=math.inf if spec.j_max is None else spec.j_max,
    )


def slew_drive_law(spec: SlewDriveLaw, scenario: Scenario) -> CommandedDrive:
    """The slew angle law theta(t) [rad] of the drive ``spec``; a bad CSV file raises
    :class:`ScenarioError` naming ``motion.slew.csv`` and the row."""
    where = "motion.slew"
    if spec.csv is not None:
        try:
            cols = read_csv_columns(scenario.file_path(spec.csv), ["t", "speed"])
        except TableError as err:
            raise ScenarioError(f"{where}.csv: {err}") from None
        t, v = cols["t"].tolist(), cols["speed"].tolist()
        problems = drive_command_problems(t, v, spec.v_max, f"{where}.csv")
        if problems:
            raise ScenarioError(problems)
    else:
        assert spec.t is not None and spec.speed is not None  # the schema's _consistent
        t, v = list(spec.t), list(spec.speed)
    try:
        return CommandedDrive(drive_limits(spec), spec.start, t, v, name="slew drive")
    except ValueError as err:  # pragma: no cover - the schema's checks come first
        raise ScenarioError(f"{where}: {err}") from None
