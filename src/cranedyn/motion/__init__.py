"""Motion laws for the crane drives and ideal payload paths (SI units).

* :mod:`.law`: what a motion law is, as protocols: ``MotionLaw`` (``law(t) -> (x, xd,
  xdd)``, all the crane asks of a drive) and ``PlannedLaw`` (also ``sample(t_array)``,
  ``t_start``, ``t_end``, ``accel_phases``, ``breakpoints``); ``motion_end``;
* :mod:`.profiles`: ``Constant``, ``Trapezoidal``, ``JerkLimited`` (7-phase S-curve),
  ``ConstantSpeed`` (jerk-limited ramp to a constant speed), ``FunctionLaw``, on the base
  class ``SampledLaw``;
* :mod:`.tables`: ``Table`` (spline through ``(t, x)`` samples, CSV input);
* :mod:`.paths`: payload paths in the XOZ plane (``StraightPath``, ``CurvePath``,
  ``TablePath``) and ``drives_from_path`` (trolley position and free rope length laws).
"""

from .law import LawSamples, MotionLaw, PlannedLaw, motion_end
from .paths import (
    CurvePath,
    DrivesPath,
    OffsetPath,
    Path,
    StraightPath,
    TablePath,
    TrackFunction,
    ZTrack,
    drives_from_path,
    track_function,
)
from .profiles import (
    Constant,
    ConstantSpeed,
    FunctionLaw,
    JerkLimited,
    PiecewiseJerk,
    SampledLaw,
    Trapezoidal,
)
from .tables import Table, TableError, read_csv_columns

__all__ = [
    "Constant",
    "ConstantSpeed",
    "CurvePath",
    "DrivesPath",
    "FunctionLaw",
    "JerkLimited",
    "LawSamples",
    "MotionLaw",
    "OffsetPath",
    "Path",
    "PiecewiseJerk",
    "PlannedLaw",
    "SampledLaw",
    "StraightPath",
    "Table",
    "TableError",
    "TablePath",
    "TrackFunction",
    "Trapezoidal",
    "ZTrack",
    "drives_from_path",
    "motion_end",
    "read_csv_columns",
    "track_function",
]
