"""The [winch] table of a scenario: keys, units, allowed ranges, and the drive it builds.

Data only, as ``schema.py``: ``WinchSection`` is the table, ``winch_drive`` validates a
mapping (a parsed TOML table) and returns the ``system.winch.WinchDrive``, or raises one
``ScenarioError`` naming every bad key with its allowed range. Not yet a key of the
``Scenario`` model: ``cranedyn run`` does not run the winch's path (docs/winch.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from ..system.winch import SpeedCommand, WinchDrive
from .errors import ScenarioError, validation_messages
from .schema import F, _Section


class WinchCommand(_Section):
    """The drum speed command: a piecewise-linear table, end values held."""

    times: list[float] = F(..., "Times of the table, strictly increasing", "s", "finite")
    speeds: list[float] = F(
        ..., "Drum speeds at the times (+ hoists)", "rad/s", "|w| <= 100", min_length=1
    )

    @model_validator(mode="after")
    def _table(self) -> WinchCommand:
        if len(self.times) != len(self.speeds):
            raise ValueError(
                f"times has {len(self.times)} entries, speeds {len(self.speeds)}: "
                "they must have the same length"
            )
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError(f"times = {self.times}: must increase strictly [s]")
        if any(abs(w) > 100.0 for w in self.speeds):
            raise ValueError(f"speeds = {self.speeds}: |speed| must be <= 100 rad/s")
        return self


class WinchSection(_Section):
    """The winch drive (system/winch.py; docs/winch.md)."""

    drum_radius: float = F(..., "Drum radius (to the rope's centre)", "m", "0 < r <= 2", gt=0, le=2)
    drum_inertia: float = F(..., "Drum inertia", "kg m^2", "0 .. 1e6", ge=0, le=1e6)
    motor_inertia: float = F(0.0, "Motor inertia (motor side)", "kg m^2", "0 .. 1e3", ge=0, le=1e3)
    gear_ratio: float = F(1.0, "Motor speed / drum speed", "-", "1 .. 1000", ge=1, le=1000)
    rated_torque: float = F(
        ..., "Motor torque up to the base speed (motor side)", "N m", "0 < T <= 1e6", gt=0, le=1e6
    )
    base_speed: float = F(
        ..., "Motor base speed (constant power above)", "rad/s", "0 < w <= 1e4", gt=0, le=1e4
    )
    kp: float = F(
        ..., "Speed loop proportional gain (drum side)", "N m s/rad", "0 .. 1e9", ge=0, le=1e9
    )
    ki: float = F(
        0.0, "Speed loop integral gain (drum side)", "N m/rad", "0 .. 1e10", ge=0, le=1e10
    )
    brake_torque: float = F(
        0.0, "Brake holding torque (drum side)", "N m", "0 .. 1e8", ge=0, le=1e8
    )
    brake_slip_speed: float = F(
        1e-3, "Brake regularisation speed", "rad/s", "1e-6 .. 1", ge=1e-6, le=1.0
    )
    fault_time: float | None = F(
        None, "Time of a drive fault (motor off, brake on); none: no fault", "s", ">= 0", ge=0
    )
    falls: int = F(1, "Rope falls between trolley and hook", "-", "1 .. 8", ge=1, le=8)
    command: WinchCommand

    def drive(self) -> WinchDrive:
        """The ``WinchDrive`` of this table."""
        c = self.command
        return WinchDrive(
            drum_radius=self.drum_radius,
            drum_inertia=self.drum_inertia,
            command=SpeedCommand(tuple(c.times), tuple(c.speeds)),
            motor_inertia=self.motor_inertia,
            gear_ratio=self.gear_ratio,
            rated_torque=self.rated_torque,
            base_speed=self.base_speed,
            kp=self.kp,
            ki=self.ki,
            brake_torque=self.brake_torque,
            brake_slip_speed=self.brake_slip_speed,
            fault_time=self.fault_time,
        )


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


def winch_drive(table: Mapping[str, Any], source: str | None = None) -> WinchDrive:
    """``winch_section(table).drive()``."""
    return winch_section(table, source).drive()
