"""The one-time fast paths of the motion laws give the array forms' numbers, bit for bit:
``WaypointPath3D.cylindrical`` at one time (Python floats over the S-curves' scalar form)
and its memo, ``position3d``'s memo, and ``FunctionLaw``'s memo of the last time."""

import numpy as np

from cranedyn.motion.paths3d import AxisLimits, WaypointPath3D
from cranedyn.motion.profiles import FunctionLaw


def _path() -> WaypointPath3D:
    lim = (AxisLimits(1.0, 0.5, 1.0), AxisLimits(0.08, 0.04, 0.08), AxisLimits(0.8, 0.4, 0.8))
    pts = [[45.0, 0.0, 10.0], [45.0, 0.3, 22.0], [30.0, 1.2, 22.0], [25.0, 1.5, 5.0]]
    return WaypointPath3D(pts, lim, t_start=1.0, blend=2.0)


def test_cylindrical_at_one_time_equals_array_form_bit_for_bit():
    p = _path()
    ts = np.linspace(-1.0, p.t_end + 3.0, 1201)  # before, during (blends), after the path
    ref = p.cylindrical(ts)
    for i, t in enumerate(ts):
        for one in (p.cylindrical(np.array([t])), p.cylindrical(np.array([t]))):  # memo hit
            for a in range(3):
                for k in range(3):
                    assert one[a][k].shape == (1,)
                    assert one[a][k][0] == ref[a][k][i]
        scalar = p.cylindrical(t)  # 0-d: as the array form of a 0-d t
        assert all(float(scalar[a][k]) == ref[a][k][i] for a in range(3) for k in range(3))
        pos = p.position3d(t)
        assert np.array_equal(pos, p.sample3d(np.array([t, t]))[0][0])
        pos[:] = np.nan  # a copy: the memo is not changed through it
        assert np.all(np.isfinite(p.position3d(t)))


def test_function_law_evaluates_once_per_time():
    calls = []

    def fn(t):
        calls.append(float(t[0]))
        return t**2, 2 * t, 2 + 0 * t

    law = FunctionLaw(fn, t_start=0.0, t_end=1.0)
    assert law(0.5) == law(0.5) == (0.25, 1.0, 2.0)
    assert law(0.75) == (0.5625, 1.5, 2.0)
    assert law(0.5) == (0.25, 1.0, 2.0)
    assert calls == [0.5, 0.75, 0.5]  # the last time only is kept
