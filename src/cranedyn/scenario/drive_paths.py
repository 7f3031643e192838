"""What a run whose drive is a coordinate of the DAE (the winch's drum, [winch]; the
driven trolley, [trolley_drive]) refuses of the rest of a scenario, where both paths
refuse it for the same reason: neither models slewing (a plane path), wind or the
rope's internal damping. Each drive's own checks (scenario/winch.py,
scenario/trolley_drive.py) add what is theirs."""

from __future__ import annotations

from .schema import Scenario

__all__ = ["refused_by_drive_paths"]


def refused_by_drive_paths(s: Scenario, with_table: str, why: str) -> list[str]:
    """The messages for the keys of ``s`` that neither drive's path has (module
    docstring), each naming the key, its value and what is allowed; ``with_table`` names
    the drive's table in the message ("with a [winch] table"), ``why`` says where the
    path is documented."""
    errors: list[str] = []
    if s.motion.slew is not None:
        errors.append(f"motion.slew: slewing {with_table} {why}; allowed: no [motion.slew]")
    if s.motion.path3d is not None:
        errors.append(
            f"motion.path3d: a slewing 3D path {with_table} {why}; allowed: no [motion.path3d]"
        )
    if s.wind is not None:
        errors.append(f"wind: wind {with_table} {why}; allowed: no [wind] table")
    if s.rope.damping_time > 0:
        errors.append(
            f"rope.damping_time: {s.rope.damping_time:g} s {with_table}: rope damping "
            f"{why}; allowed: 0"
        )
    return errors
