"""T8063 flat-top tower crane: jib geometry limits and load chart (one place for all).

Known data (paper, section 5; docs/model.md section 3): jib 80 m, maximum lifting height 66 m,
rated load moment 4100 kN m, maximum load 125 kN, 36 kN at the 80 m radius, trolley +
hook self-weight 30.44 kN.  The manufacturer's real load chart is not public; the chart
used here is a model through those points:

    Q(r) = 125 kN                       for r <= r1 = 4100 kN m / 125 kN = 32.8 m
    Q(r) = A / (r - r0)                 for r1 <= r <= 80 m

with ``A`` and ``r0`` chosen so that ``Q(r1) = 125 kN`` and ``Q(80 m) = 36 kN``
(r0 = 1220/89 m = 13.708 m, A = 2386.5 kN m).  Q is continuous and decreasing; the load
moment Q r never exceeds the rated 4100 kN m.  The chart limits the *payload* weight
``payload_mass * g``; the hook's (and trolley's) own weight is not counted against it
(on real charts the hook block is part of the rated load; here the 30.44 kN trolley+hook
self-weight is the hanging mass of the paper's simulations and is always present).

Radii are measured horizontally from the mast axis along the jib; the trolley position
``x_T`` along the jib is this radius.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..constants import G
from ..structure.chart import LoadChart

# --- jib geometry (T8063) -------------------------------------------------------------
JIB_LENGTH = 80.0  # m, jib length = maximum working radius
JIB_MIN_RADIUS = 2.5  # m, innermost trolley position (trolley stops near the mast)
JIB_MAX_RADIUS = 80.0  # m, outermost trolley position (jib tip)
MAX_LIFT_HEIGHT = 66.0  # m, maximum hook height
TRACK_HEIGHT = 68.0  # m, height of the rope's top point: the T8063 model's track

# --- hoisting rope length limits --------------------------------------------------------
MIN_ROPE_LENGTH = 2.0  # m, shortest free rope (hook block just below the trolley)
MAX_ROPE_LENGTH = 70.0  # m, hook height 66 m down to the ground plus a 4 m margin

# --- slewing limits (issue 13) -----------------------------------------------------------
# T8063: top slewing speed 0.8 rpm (the crane's data sheet). The slewing acceleration is
# not published; 0.01 rad/s^2 (top speed in 8.4 s, 0.8 m/s^2 at the 80 m jib tip) is a
# model value in the range of tower-crane slewing drives (5-15 s to top speed). The
# model's mast is soft in torsion (its lowest mode, 0.109 Hz, is the upper structure
# turning on the twisting mast): 0.01 rad/s^2 on I_z = 5.2e7 kg m^2 is 5e5 N m, which
# twists it by ~0.02 rad (1.7 m at the jib tip; docs/crane.md §7.4).
SLEW_MAX_SPEED = 0.8 * 2.0 * 3.141592653589793 / 60.0  # rad/s (0.8 rpm)
SLEW_MAX_ACCEL = 0.01  # rad/s^2
# the slew drive's jerk limit: 0.004 rad/s^3 reaches 0.008 rad/s^2 in 2 s (the built-ins'
# jerk phases), softening the start of the mast's 0.109 Hz twist mode (docs/crane.md §7.4);
# a model value as SLEW_MAX_ACCEL. Scenario laws are not checked against it (a trapezoidal
# law has no jerk limit); the closed loop's slew drive keeps it (docs/control.md)
SLEW_MAX_JERK = 0.004  # rad/s^3

# --- load chart -------------------------------------------------------------------------
MAX_LOAD = 125e3  # N, maximum lifting capacity
RATED_MOMENT = 4100e3  # N m, rated load moment
TIP_LOAD = 36e3  # N, capacity at the 80 m radius
HOOK_SELF_WEIGHT = 30.44e3  # N, trolley + hook self-weight
HOOK_MASS = HOOK_SELF_WEIGHT / G  # kg, 3102.96 kg

R_FULL_LOAD = RATED_MOMENT / MAX_LOAD  # 32.8 m
R0 = (MAX_LOAD * R_FULL_LOAD - TIP_LOAD * JIB_MAX_RADIUS) / (MAX_LOAD - TIP_LOAD)  # m
A_CHART = TIP_LOAD * (JIB_MAX_RADIUS - R0)  # N m


def chart(max_load: float, rated_moment: float, tip_load: float) -> LoadChart:
    """The T8063 jib's load chart with the given points [N, N m, N] (the hook block as
    ``HOOK_SELF_WEIGHT``); the defaults are ``T8063_CHART``."""
    return LoadChart(
        max_load=max_load,
        rated_moment=rated_moment,
        tip_load=tip_load,
        min_radius=JIB_MIN_RADIUS,
        max_radius=JIB_MAX_RADIUS,
        hook_weight=HOOK_SELF_WEIGHT,
    )


def capacity(r: ArrayLike) -> float | np.ndarray:
    """Allowed payload weight [N] at radius ``r`` [m] (array or float); 0 off the jib."""
    r = np.asarray(r, dtype=float)
    with np.errstate(divide="ignore"):
        q = np.where(r <= R_FULL_LOAD, MAX_LOAD, A_CHART / np.maximum(r - R0, 1e-9))
    q = np.where((r < JIB_MIN_RADIUS - 1e-9) | (r > JIB_MAX_RADIUS + 1e-9), 0.0, q)
    return float(q) if q.ndim == 0 else q


def capacity_mass(r: ArrayLike) -> float | np.ndarray:
    """Allowed payload mass [kg] at radius ``r`` [m]."""
    return capacity(r) / G
