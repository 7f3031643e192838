"""Motion laws for the crane drives and ideal payload paths (SI units).

* :mod:`.profiles`: ``Constant``, ``Trapezoidal``, ``JerkLimited`` (7-phase S-curve),
  ``ConstantSpeed`` (jerk-limited ramp to a constant speed), ``FunctionLaw``;
* :mod:`.tables`: ``Table`` (spline through ``(t, x)`` samples, CSV input);
* :mod:`.paths`: payload paths in the XOZ plane (``StraightPath``, ``CurvePath``,
  ``TablePath``) and ``drives_from_path`` (trolley position and free rope length laws).

A scalar law is a callable ``law(t) -> (x, xd, xdd)`` with ``t_start``, ``t_end`` and a
vectorised ``sample(t_array)``.
"""

from .paths import (
    CurvePath,
    DrivesPath,
    OffsetPath,
    Path,
    StraightPath,
    TablePath,
    drives_from_path,
    track_function,
)
from .profiles import (
    Constant,
    ConstantSpeed,
    FunctionLaw,
    JerkLimited,
    MotionLaw,
    PiecewiseJerk,
    Trapezoidal,
    motion_end,
)
from .tables import Table, TableError, read_csv_columns

__all__ = [
    "Constant",
    "ConstantSpeed",
    "CurvePath",
    "DrivesPath",
    "FunctionLaw",
    "JerkLimited",
    "MotionLaw",
    "OffsetPath",
    "Path",
    "PiecewiseJerk",
    "StraightPath",
    "Table",
    "TableError",
    "TablePath",
    "Trapezoidal",
    "drives_from_path",
    "motion_end",
    "read_csv_columns",
    "track_function",
]
