"""The closed loop's slew drive limits from a scenario's crane data (issue 13).

The scenario's ``[structure]`` keys ``slew_max_speed`` [rad/s], ``slew_max_accel``
[rad/s^2] and ``slew_max_jerk`` [rad/s^3] are the crane's slewing limits, next to its
load chart: the scenario validation checks the slew law against the first two
(``scenario.validate.check_slew``), and the slew drive of ``ClosedLoop`` / the
Gymnasium environment commands within all three, so a crane with other limits changes
what a controller may command (and the environment's action scale). Their defaults are
the T8063 model's (``scenario.loadchart``), equal to ``drives.SLEW_LIMITS``.
"""

from __future__ import annotations

from ..scenario.schema import Scenario
from .drives import DriveLimits

__all__ = ["scenario_slew_limits"]


def scenario_slew_limits(scenario: Scenario) -> DriveLimits:
    """The slew drive's limits of a scenario's crane data: v_max [rad/s], a_max
    [rad/s^2], j_max [rad/s^3] (no lag, no angle limits)."""
    st = scenario.structure
    return DriveLimits(
        v_max=float(st.slew_max_speed),
        a_max=float(st.slew_max_accel),
        j_max=float(st.slew_max_jerk),
    )
