"""Obstacle geometry (motion.obstacles): signed distances of boxes and vertical
cylinders from points and vertical segments, against brute force over their surfaces."""

import numpy as np
import pytest

from cranedyn.motion.obstacles import Box, Cylinder, clearances, first_violation, min_clearance

RNG = np.random.default_rng(7)


def _box_surface(lo, hi, n=60):
    """Points on the six faces of a box, n x n per face."""
    u = np.linspace(0, 1, n)
    a, b = np.meshgrid(u, u)
    out = []
    for ax in range(3):
        o = [i for i in range(3) if i != ax]
        for side in (lo[ax], hi[ax]):
            p = np.empty((a.size, 3))
            p[:, ax] = side
            p[:, o[0]] = lo[o[0]] + a.ravel() * (hi[o[0]] - lo[o[0]])
            p[:, o[1]] = lo[o[1]] + b.ravel() * (hi[o[1]] - lo[o[1]])
            out.append(p)
    return np.vstack(out)


def test_box_distance_outside_is_the_distance_to_its_surface():
    box = Box("b", (8.0, 18.0, 0.0), (22.0, 32.0, 20.0))
    surf = _box_surface(np.array(box.lo), np.array(box.hi))
    p = RNG.uniform([-10, 0, -5], [40, 50, 40], (200, 3))
    outside = ~np.all((p > box.lo) & (p < box.hi), axis=1)
    d = box.distance(p)
    brute = np.linalg.norm(p[:, None, :] - surf[None], axis=-1).min(axis=1)
    # the grid's spacing h <= 20/59 m bounds brute force's excess: at most h/sqrt(2)
    h = 20.0 / 59
    assert np.all(d[outside] <= brute[outside] + 1e-12)
    assert np.all(brute[outside] - d[outside] <= h / np.sqrt(2))
    assert np.all(d[~outside] < 0)
    # inside: minus the depth to the nearest face
    assert box.distance(np.array([[10.0, 25.0, 10.0]]))[0] == pytest.approx(-2.0)


def test_cylinder_distance_closed_forms():
    cyl = Cylinder("mast 2", (30.0, -10.0), 1.5, 0.0, 50.0)
    p = np.array([
        [35.0, -10.0, 20.0],   # beside: 5 - 1.5
        [30.0, -10.0, 53.0],   # above the axis: 3
        [34.5, -6.0, 52.0],    # off the rim: hypot(rho - R, 2), rho = hypot(4.5, 4)
        [30.5, -10.0, 10.0],   # inside: -(1.5 - 0.5)
    ])  # fmt: skip
    rho = np.hypot(4.5, 4.0)
    ref = [3.5, 3.0, np.hypot(rho - 1.5, 2.0), -1.0]
    assert cyl.distance(p) == pytest.approx(ref, abs=1e-12)


def test_the_rope_segment_above_a_point():
    # a box above the payload (another crane's jib at 30-32 m): the point is 10 m below
    # it, the rope from the point up to 60 m passes through it
    box = Box("jib", (0.0, -1.0, 30.0), (50.0, 1.0, 32.0))
    p = np.array([[20.0, 0.0, 20.0], [20.0, 5.0, 20.0]])
    assert box.distance(p) == pytest.approx([10.0, np.hypot(4.0, 10.0)])
    assert box.distance(p, np.array([60.0, 60.0])) == pytest.approx([-1.0, 4.0])


def test_first_violation_and_min_clearance():
    obs = [Box("a", (0, 0, 0), (1, 1, 1)), Cylinder("c", (5.0, 0.0), 1.0, 0.0, 2.0)]
    p = np.array([[3.0, 0.5, 0.5], [2.5, 0.0, 0.5], [1.5, 0.5, 0.5], [4.5, 0.0, 1.0]])
    c = clearances(obs, p, 1.0)  # distances - 1 m
    assert c[0] == pytest.approx([1.0, 0.5, -0.5, 2.5])
    assert first_violation(c) == (0, 2)
    assert min_clearance(obs, p, 1.0)[1:] == (1, 3)  # inside the cylinder by 0.5: -1.5
    assert min_clearance(obs, p, 1.0)[0] == pytest.approx(-1.5)
    assert first_violation(clearances(obs, p[:2], 0.0)) is None


def test_combine_equals_the_stacked_norm_form():
    """The distance's combination of the per-axis parts, written elementwise, gives the
    numbers of its stacked form (np.linalg.norm and max over the last axis) bit for bit,
    for 2 and 3 parts, any length, and a NaN part (NaN either way)."""
    from cranedyn.motion.obstacles import _combine

    rng = np.random.default_rng(5)
    for n in (1, 2, 7, 8, 9, 64, 1000, 4099):
        for k in (2, 3):
            parts = [rng.standard_normal(n) * 10.0 ** rng.integers(-3, 4, n) for _ in range(k)]
            if n > 8:
                parts[1][3] = np.nan
            q = np.stack(parts, -1)
            want = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0)
            got = _combine(parts)
            assert np.array_equal(got, want, equal_nan=True)
            assert np.array_equal(np.isnan(got), np.isnan(want))
