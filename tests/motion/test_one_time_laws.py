"""The drive laws of a path at one time (``FunctionLaw``'s ``one``: the path's ``at`` and
the track's one-point form, in Python floats) give the array forms' numbers bit for bit,
for every kind of path and of track height, before, during and after the motion."""

import numpy as np
import pytest

from cranedyn.motion.paths import (
    CurvePath,
    OffsetPath,
    StraightPath,
    TablePath,
    drives_from_path,
    track_function,
    track_one,
)
from cranedyn.motion.paths3d import AxisLimits, WaypointPath3D, drives_from_path3d


def _tracks():
    return (
        66.5,  # a level track (a number)
        lambda x: (60.0 + 0.01 * x - 1e-4 * x * x, 0.01 - 2e-4 * x, -2e-4),  # (z, z', z'')
        lambda x: 60.0 + 0.02 * x,  # the height alone: central differences
    )


def _paths():
    straight = StraightPath((14.0, 10.0), (45.0, 30.0), v_max=1.0, a_max=0.5, j_max=0.8)
    return (
        straight,
        StraightPath((14.0, 10.0), (45.0, 30.0), v_max=1.0, a_max=0.5, along="arc"),
        OffsetPath(straight, 0.0, -3.25),
        CurvePath([(14.0, 10.0), (25.0, 30.0), (45.0, 20.0)], v_max=1.0, a_max=0.5),
        TablePath([0.0, 10.0, 20.0, 30.0], [14.0, 20.0, 30.0, 35.0], [10.0, 15.0, 12.0, 20.0]),
    )


@pytest.mark.parametrize("zi", range(3))
@pytest.mark.parametrize("pi", range(5))
def test_path_laws_at_one_time_equal_the_array_form(pi, zi):
    path, z_track = _paths()[pi], _tracks()[zi]
    laws = drives_from_path(path, z_track)
    ts = np.linspace(path.t_start - 2.0, path.t_end + 2.0, 301)
    for law in laws:
        ref = law.sample(ts)
        for i, t in enumerate(ts):
            one = law(float(t))
            assert all(isinstance(v, float) for v in one)
            assert one == (ref[0][i], ref[1][i], ref[2][i])


def test_path_at_equals_sample():
    for path in _paths():
        ts = np.linspace(path.t_start - 1.0, path.t_end + 1.0, 97)
        p, pd, pdd = path.sample(ts)
        for i, t in enumerate(ts):
            (x, z), (xd, zd), (xdd, zdd) = path.at(float(t))
            assert (x, z, xd, zd, xdd, zdd) == (
                p[i, 0], p[i, 1], pd[i, 0], pd[i, 1], pdd[i, 0], pdd[i, 1],
            )  # fmt: skip


def test_track_one_equals_track_function():
    xs = np.linspace(10.0, 60.0, 51)
    for z_track in _tracks():
        zt = track_function(z_track)
        one = track_one(zt)
        z, z1, z2 = zt(xs)
        assert [one(float(x)) for x in xs] == list(zip(z, z1, z2))
    # a track function without a one-point form: through its arrays, the same numbers
    bare = track_function(_tracks()[1])

    def arrays_only(x):
        return bare(x)

    one = track_one(arrays_only)
    assert [one(float(x)) for x in xs] == list(zip(*bare(xs)))


def test_path3d_laws_at_one_time_equal_the_array_form():
    lim = (AxisLimits(1.0, 0.5, 1.0), AxisLimits(0.08, 0.04, 0.08), AxisLimits(0.8, 0.4, 0.8))
    pts = [[45.0, 0.0, 10.0], [45.0, 0.3, 22.0], [30.0, 1.2, 22.0], [25.0, 1.5, 5.0]]
    path = WaypointPath3D(pts, lim, t_start=1.0, blend=2.0)
    for z_track in _tracks():
        laws = drives_from_path3d(path, z_track)
        ts = np.linspace(-1.0, path.t_end + 3.0, 301)
        for law in laws:
            ref = law.sample(ts)
            for i, t in enumerate(ts):
                assert law(float(t)) == (ref[0][i], ref[1][i], ref[2][i])
