"""What the closed loop drives: a plant (``loop.FlexiblePlant``, ``rigid.RigidPlant``).

A plant holds the crane's state between control instants: ``reset`` puts it at rest at
the scenario's start, ``advance(t1)`` integrates it to t1 [s] under its speed drives'
planned laws (``trolley``, ``hoist`` and, on a slewing plant, ``slew``: the loop plans
them from the commands),
``truth`` gives the true values of the measurements at ``t``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from ..scenario.build import Setup
    from .drives import DriveLimits, SpeedDrive


class Plant(Protocol):
    """The interface the closed loop, the metrics and the environment use."""

    kind: str  # "flexible" or "rigid"
    setup: Setup
    g: float  # [m/s^2]
    t: float  # [s] time of the state
    trolley: SpeedDrive  # x_T(t) [m]
    hoist: SpeedDrive  # L(t) [m], free rope length
    trolley_limits: DriveLimits
    hoist_limits: DriveLimits
    slewing: bool  # the plant has the slew drive and the slewing measurements
    slew: SpeedDrive | None  # theta(t) [rad] (None: not slewing)
    slew_limits: DriveLimits  # [rad/s, rad/s^2, rad]

    def reset(self) -> None:
        """The crane at rest at the scenario's start (t = 0)."""

    def advance(self, t1: float) -> None:
        """Integrate to t1 [s] along the drives' laws."""

    def truth(self) -> dict[str, float]:
        """True values at ``t`` of ``sensors.MEASUREMENTS`` (and ``t``, ``n_elements``)."""
        ...

    def peak_stress(self) -> dict[str, float]:
        """``peak_stress`` / ``final_stress`` [Pa] of the structure (NaN without one)."""
        ...

    def extras(self) -> dict[str, float]:
        """Plant-specific numbers for the summary (work, steps, evaluations)."""
        ...
