"""Payload paths and the drive laws derived from them."""

import numpy as np
import pytest

from cranedyn.motion import (
    CurvePath,
    DrivesPath,
    StraightPath,
    TablePath,
    drives_from_path,
    track_function,
)


def _fd_check(sample, t0, t1, n=4001, tol=1e-5):
    """Derivatives returned by sample() vs central differences of the values."""
    t = np.linspace(t0, t1, n)
    h = 1e-5
    _x, xd, xdd = sample(t)
    xp, xdp, _ = sample(t + h)
    xm, xdm, _ = sample(t - h)
    assert np.max(np.abs((xp - xm) / (2 * h) - xd)) < tol
    assert (
        np.max(np.abs((xdp - xdm) / (2 * h) - xdd)) < 10 * tol
    )  # xdd is continuous, the jerk jumps


def test_straight_path_along_x():
    p = StraightPath((14.0, 6.5), (44.0, 26.5), v_max=1.0, a_max=0.5, j_max=0.5, t_start=1.0)
    P0, _, _ = p(0.0)
    P1, _, _ = p(100.0)
    assert np.allclose(P0, [14.0, 6.5]) and np.allclose(P1, [44.0, 26.5])
    _, v, _ = p(20.0)
    assert v[0] == pytest.approx(1.0) and v[1] == pytest.approx(20.0 / 30.0)
    _fd_check(p.sample, 0.0, 36.0)
    P, _, _ = p.sample(np.linspace(0, 36, 101))
    # stays on the line
    assert np.allclose((P[:, 1] - 6.5) * 30.0, (P[:, 0] - 14.0) * 20.0)


def test_straight_path_along_arc():
    p = StraightPath((0.0, 0.0), (3.0, 4.0), v_max=1.0, a_max=1.0, along="arc")
    _, v, _ = p(3.0)
    assert np.hypot(*v) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="x0 != x1"):
        StraightPath((1.0, 0.0), (1.0, 5.0), v_max=1.0, a_max=1.0)


CTRL = [(14.0, 6.5), (26.0, 6.5), (38.0, 1.5), (50.0, 1.5)]


@pytest.mark.parametrize("along", ["x", "arc"])
def test_curve_path(along):
    c = CurvePath(CTRL, v_max=1.0, a_max=0.5, j_max=0.5, t_start=1.0, along=along)
    assert np.allclose(c(0.0)[0], CTRL[0], atol=1e-9)
    assert np.allclose(c(c.t_end + 1)[0], CTRL[-1], atol=1e-9)
    _fd_check(c.sample, 0.0, c.t_end + 1.0)
    _, v, _ = c(20.0)
    if along == "x":
        assert v[0] == pytest.approx(1.0)
    else:
        assert np.hypot(*v) == pytest.approx(1.0)
    # points lie on the Bezier: x linear in u here, so z = 6.5 - 5 (3u^2 - 2u^3)
    P, _, _ = c.sample(np.linspace(0, c.t_end, 301))
    u = (P[:, 0] - 14.0) / 36.0
    assert np.allclose(P[:, 1], 6.5 - 5 * (3 * u**2 - 2 * u**3), atol=1e-9)


def test_curve_path_rejects_non_monotonic_x():
    with pytest.raises(ValueError, match="monotonic"):
        CurvePath([(0, 0), (10, 5), (-2, 5), (8, 0)], v_max=1, a_max=1)


def test_table_path(tmp_path):
    f = tmp_path / "path.csv"
    f.write_text("t,x,z\n0,14,6.5\n10,20,10\n20,30,12\n30,40,20\n")
    p = TablePath.from_csv(f)
    assert np.allclose(p(10.0)[0], [20.0, 10.0])
    _fd_check(p.sample, 0.0, 30.0)
    f.write_text("t,x\n0,14\n10,20\n20,30\n")
    with pytest.raises(ValueError, match="missing column"):
        TablePath.from_csv(f)


def _track(x):
    # a sagging track: z, dz/dx, d2z/dx2
    return 66.5 - 1e-3 * x**2, -2e-3 * x, -2e-3


@pytest.mark.parametrize("z_track", [66.5, _track, lambda x: 66.5 - 1e-3 * x**2])
def test_drives_from_path(z_track):
    c = CurvePath(CTRL, v_max=1.0, a_max=0.5, j_max=0.5, t_start=1.0)
    trolley, rope = drives_from_path(c, z_track)
    t = np.linspace(0, c.t_end + 1, 500)
    P, _, _ = c.sample(t)
    x, _, _ = trolley.sample(t)
    L, _, _ = rope.sample(t)
    zt, _, _ = track_function(z_track)(x)
    assert np.allclose(x, P[:, 0])
    assert np.allclose(L, zt - P[:, 1])
    tol = 1e-5 if not (callable(z_track) and z_track is not _track) else 1e-3
    _fd_check(trolley.sample, 0.0, c.t_end + 1.0, n=801)
    _fd_check(rope.sample, 0.0, c.t_end + 1.0, n=801, tol=tol)
    assert trolley.t_end == c.t_end and rope.accel_phases == c.accel_phases
    # the inverse: the path implied by the drives is the path
    back = DrivesPath(trolley, rope, z_track)
    Pb, Vb, _ = back.sample(t)
    _, V, _ = c.sample(t)
    assert np.allclose(Pb, P) and np.allclose(Vb, V, atol=1e-6)
