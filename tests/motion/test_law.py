"""The motion laws satisfy the protocols of cranedyn.motion.law (checked by mypy on this
file and at run time by isinstance: the members exist and behave as documented)."""

import math

import numpy as np

from cranedyn.control.drives import TROLLEY_LIMITS, SpeedDrive
from cranedyn.motion import (
    Constant,
    ConstantSpeed,
    JerkLimited,
    MotionLaw,
    PlannedLaw,
    StraightPath,
    Table,
    TablePath,
    Trapezoidal,
    drives_from_path,
    motion_end,
)


def _planned() -> list[PlannedLaw]:
    path = StraightPath((14.0, 8.0), (44.0, 28.0), v_max=1.0, a_max=0.5, j_max=0.5)
    return [
        Constant(3.0),
        Trapezoidal(0.0, 10.0, 1.0, 0.5, t_start=1.0),
        JerkLimited(0.0, 10.0, 1.0, 0.5, 0.5),
        ConstantSpeed(14.0, 1.0, ramp=2.0),
        Table([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 1.5, 1.5]),
        *drives_from_path(path, 68.0),
    ]


def test_planned_laws_satisfy_the_protocol():
    t = np.linspace(-1.0, 40.0, 7)
    for law in _planned():
        assert isinstance(law, PlannedLaw) and isinstance(law, MotionLaw)
        x, xd, xdd = law.sample(t)
        assert x.shape == xd.shape == xdd.shape == t.shape
        assert law(2.5) == tuple(float(v[0]) for v in law.sample(np.array([2.5])))
        assert law.t_start <= law.t_end
        assert all(p > 0 for p in law.accel_phases)
        assert law.breakpoints[0] == law.t_start
        expected = 1.0 if isinstance(law, Table) else math.inf  # only the table has knots
        assert law.min_knot_spacing == expected
    table_path = TablePath([0.0, 0.5, 2.0], [14.0, 15.0, 16.0], [8.0, 8.0, 9.0])
    assert all(law.min_knot_spacing == 0.5 for law in drives_from_path(table_path, 68.0))


def test_a_feedback_drive_is_a_motion_law_not_a_planned_one():
    drive: MotionLaw = SpeedDrive(TROLLEY_LIMITS, 14.0)
    assert isinstance(drive, MotionLaw) and not isinstance(drive, PlannedLaw)
    assert drive(0.0) == (14.0, 0.0, 0.0)
    # a law without a planned end does not end the motion
    assert motion_end([drive, ConstantSpeed(0.0, 1.0)], 99.0) == 99.0
    assert motion_end([drive, Trapezoidal(0.0, 2.0, 1.0, 1.0)], math.inf) == 3.0
