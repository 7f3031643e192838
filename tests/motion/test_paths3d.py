"""3D payload paths (motion/paths3d.py): exact derivatives, waypoints, axis limits, and
the three drive laws that follow."""

import numpy as np
import pytest

from cranedyn.motion.paths import StraightPath
from cranedyn.motion.paths3d import AxisLimits, SlewedPath, WaypointPath3D, drives_from_path3d
from cranedyn.motion.profiles import JerkLimited

LIMITS = (AxisLimits(1.0, 0.5, 0.5), AxisLimits(0.0838, 0.01, 0.005), AxisLimits(1.0, 0.5, 0.5))
POINTS = [[20.0, 0.0, 2.0], [20.0, 0.0, 22.0], [45.0, 2.0, 22.0], [45.0, 2.0, 5.0]]


@pytest.mark.parametrize("blend", [0.0, 3.0])
def test_derivatives_are_those_of_the_positions(blend):
    path = WaypointPath3D(POINTS, LIMITS, t_start=1.0, blend=blend)
    t = np.linspace(0.0, path.t_end + 2.0, 4001)
    h = 1e-4
    # away from the profiles' phase boundaries (the jerk jumps there: a difference across
    # one errs by h * jump / 4)
    bp = np.array(path.breakpoints)
    t = t[np.min(np.abs(t[:, None] - bp[None, :]), axis=1) > 2 * h]
    _, pd, pdd = path.sample3d(t)
    pp, pm = path.sample3d(t + h)[0], path.sample3d(t - h)[0]
    vp, vm = path.sample3d(t + h)[1], path.sample3d(t - h)[1]
    # central differences: O(h^2) truncation (|p'''| <= ~2 m/s^3) and round-off
    # 1e-14 * 50 m / h: 1e-6 bounds both
    np.testing.assert_allclose((pp - pm) / (2 * h), pd, atol=1e-6)
    np.testing.assert_allclose((vp - vm) / (2 * h), pdd, atol=1e-6)


def test_stops_at_each_waypoint_without_blend_and_respects_every_axis_limit():
    path = WaypointPath3D(POINTS, LIMITS, t_start=1.0)
    for k, prof in enumerate(path.profiles):
        r, th, z = (c[0] for c in path.cylindrical(np.array([prof.t_end])))
        np.testing.assert_allclose([r[0], th[0], z[0]], POINTS[k + 1], atol=1e-12)
    t = np.linspace(0.0, path.t_end, 20001)
    for axis, lim in zip(path.cylindrical(t), LIMITS):
        assert np.max(np.abs(axis[1])) <= lim.v_max * (1 + 1e-9)
        assert np.max(np.abs(axis[2])) <= lim.a_max * (1 + 1e-9)
    # each segment runs at the speed of its binding axis (the slew segment: the trolley's
    # 1 m/s over 25 m binds before the slew's 0.0838 rad/s over 2 rad)
    r, th, _ = path.cylindrical(t)
    assert np.max(np.abs(r[1])) == pytest.approx(1.0, rel=1e-9)
    assert np.max(np.abs(th[1])) == pytest.approx(2.0 / 25.0, rel=1e-9)


def test_drive_laws_realise_the_path():
    path = WaypointPath3D(POINTS, LIMITS, t_start=1.0, blend=3.0)

    def z_track(x):  # a sagging track: z, dz/dx, d2z/dx2
        return 68.0 - 1e-4 * x * x, -2e-4 * x, -2e-4

    trolley, rope, slew = drives_from_path3d(path, z_track)
    t = np.linspace(0.0, path.t_end, 801)
    x, xd, xdd = trolley.sample(t)
    L, Ld, Ldd = rope.sample(t)
    th, thd, thdd = slew.sample(t)
    zt = 68.0 - 1e-4 * x * x
    hook = np.stack([x * np.cos(th), x * np.sin(th), zt - L], -1)
    np.testing.assert_allclose(hook, path.sample3d(t)[0], atol=1e-12)
    # the trolley and slew laws are the path's radius and angle with their rates
    (r, r1, r2), (a, a1, a2), _ = path.cylindrical(t)
    np.testing.assert_array_equal(np.array([x, xd, xdd]), np.array([r, r1, r2]))
    np.testing.assert_array_equal(np.array([th, thd, thdd]), np.array([a, a1, a2]))
    # the rope law's rates by the chain rule: compare with central differences
    h = 1e-5
    bp = np.array(path.breakpoints)
    t = t[np.min(np.abs(t[:, None] - bp[None, :]), axis=1) > 2 * h]
    Ld, Ldd = rope.sample(t)[1:]
    np.testing.assert_allclose(
        (rope.sample(t + h)[0] - rope.sample(t - h)[0]) / (2 * h), Ld, atol=1e-6
    )
    np.testing.assert_allclose(
        (rope.sample(t + h)[1] - rope.sample(t - h)[1]) / (2 * h), Ldd, atol=1e-6
    )


def test_slewed_planar_path_turns_the_jib_plane():
    base = StraightPath((14.0, 10.0), (44.0, 30.0), v_max=1.0, a_max=0.5, j_max=0.5)
    slew = JerkLimited(0.0, np.pi / 2, 0.08, 0.01, 0.005, t_start=1.0)
    path = SlewedPath(base, slew)
    t = np.linspace(0.0, 40.0, 401)
    p = path.sample3d(t)[0]
    (xz, _, _), th = base.sample(t), slew.sample(t)[0]
    np.testing.assert_allclose(p[:, 0], xz[:, 0] * np.cos(th), atol=1e-12)
    np.testing.assert_allclose(p[:, 1], xz[:, 0] * np.sin(th), atol=1e-12)
    np.testing.assert_allclose(p[:, 2], xz[:, 1], atol=1e-12)
    np.testing.assert_allclose(path.sample(t)[0], p[:, [0, 2]])


def test_bad_waypoints_are_refused_clearly():
    with pytest.raises(ValueError, match="coincide"):
        WaypointPath3D([[20, 0, 2], [20, 0, 2]], LIMITS)
    with pytest.raises(ValueError, match="blend"):
        WaypointPath3D(POINTS, LIMITS, blend=100.0)
