"""Slewing parts of the build step: the slewing drive of a scenario (``[motion.slew]
type = "drive"``) as a motion law, and a 3D path table (``[motion.path3d] type =
"table"``) as a path.

The speed commands (inline ``t`` / ``speed`` or a CSV file with columns ``t`` [s] and
``speed`` [rad/s]) go through the drive's limits, ``motion.speed_drive.CommandedDrive``:
the same :class:`~cranedyn.motion.speed_drive.SpeedDrive` as the closed loop's.
"""

from __future__ import annotations

import math

import numpy as np

from ..motion import TableError, ZTrack, read_csv_columns, track_function
from ..motion.paths3d import COORDINATES, TablePath3D
from ..motion.speed_drive import CommandedDrive, DriveLimits
from .errors import ScenarioError
from .payload import planned_rise
from .schema import Path3DTableSpec, Scenario, SlewDriveLaw, drive_command_problems

__all__ = ["drive_limits", "path3d_table", "slew_drive_law"]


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


def path3d_table(spec: Path3DTableSpec, scenario: Scenario, z_track: ZTrack) -> TablePath3D:
    """The 3D path of a ``[motion.path3d] type = "table"`` spec (CSV or inline columns;
    heights = "track": z relative to the track at the first row's radius)."""
    where = "motion.path3d"
    names = COORDINATES[spec.coordinates]
    try:
        if spec.csv is not None:
            cols = read_csv_columns(scenario.file_path(spec.csv), names)
            name = f"CSV file {spec.csv!r}"
        else:
            cols = {c: np.asarray(getattr(spec, c), float) for c in names}
            name = "inline 3D path table"
        t, a, b, z = (np.asarray(cols[c], float) for c in names)
        z = z + planned_rise(scenario)  # the payload's path -> its rope end's
        if spec.heights == "track" and a.size:
            r0 = float(np.hypot(a[0], b[0])) if spec.coordinates == "cartesian" else float(a[0])
            z = z + float(track_function(z_track)(np.array([r0]))[0][0])
        return TablePath3D(t, a, b, z, coordinates=spec.coordinates, kind=spec.kind, name=name)
    except (ValueError, TableError) as err:
        raise ScenarioError(f"{where}: {err}") from None
