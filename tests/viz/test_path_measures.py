"""The path-error measures (cranedyn.path_error) against hand-computable cases, and their
place in summary.json.

Tolerances: the measures are sums of squares of exact differences, so a case whose
answer is exact in floating point is held to 1e-12 m (round-off of ~1e3 terms of
size ~10 m); a curved path is held to the polyline's chord error kappa h^2 / 8 (stated
where used).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cranedyn.path_error import PathErrorStats, Polyline, path_polyline, rms, synchronous_errors


class LinePath:
    """r*(t) = p0 + v (t - t0) d for t0 <= t <= t1 (held outside): a constant-speed line."""

    def __init__(self, p0, d, v, t0, t1):
        self.p0, self.d, self.v = np.asarray(p0, float), np.asarray(d, float), float(v)
        self.d = self.d / np.linalg.norm(self.d)
        self.t_start, self.t_end = float(t0), float(t1)

    def sample(self, t):
        tc = np.clip(np.asarray(t, float), self.t_start, self.t_end)
        p = self.p0 + np.outer(self.v * (tc - self.t_start), self.d)
        return p, np.zeros_like(p), np.zeros_like(p)


class CirclePath:
    """A quarter circle of radius R about the origin in the XOZ plane at angular speed w."""

    def __init__(self, R, w, t1):
        self.R, self.w, self.t_start, self.t_end = float(R), float(w), 0.0, float(t1)

    def sample(self, t):
        ph = self.w * np.clip(np.asarray(t, float), 0.0, self.t_end)
        p = self.R * np.column_stack([np.cos(ph), np.sin(ph)])
        return p, np.zeros_like(p), np.zeros_like(p)


def _measures(path, t, actual, moving=None):
    st = PathErrorStats(path_polyline(path, float(t[-1])), moving or (path.t_start, path.t_end))
    st.add(t, actual, path.sample(t)[0])
    return st.result()


def test_straight_path_with_a_normal_offset():
    """The payload runs in step with the path, offset by delta along the path's normal:
    every measure is delta (the height part delta * n_z, the horizontal delta * |n_x|)."""
    d = np.array([3.0, 2.0]) / math.hypot(3.0, 2.0)
    n = np.array([-d[1], d[0]])
    delta = 0.4255
    path = LinePath([14.0, 8.0], d, 1.0, 1.0, 34.0)
    t = np.arange(0.0, 45.0001, 0.05)
    p = path.sample(t)[0] + delta * n
    m = _measures(path, t, p)
    assert m["rmse_closest_m"] == pytest.approx(delta, abs=1e-12)
    assert m["max_closest_distance_m"] == pytest.approx(delta, abs=1e-12)
    assert m["rmse_height_m"] == pytest.approx(delta * n[1], abs=1e-12)
    assert m["mean_height_error_m"] == pytest.approx(delta * n[1], abs=1e-12)
    assert m["rmse_horizontal_m"] == pytest.approx(delta * abs(n[0]), abs=1e-12)
    assert m["rmse_while_moving_m"] == pytest.approx(delta, abs=1e-12)
    assert rms(synchronous_errors(p, path.sample(t)[0])) == pytest.approx(delta, abs=1e-12)


def test_time_shifted_path_closest_zero_synchronous_v_tau():
    """A payload that runs the path late by tau at speed v: it is always on the path
    (closest distance 0) while the synchronous error is v tau at every point of the
    cruise, so the synchronous RMSE over it is exactly v tau."""
    v, tau = 1.0, 0.7
    d = np.array([3.0, 2.0]) / math.hypot(3.0, 2.0)
    path = LinePath([14.0, 8.0], d, v, 1.0, 34.0)
    t = np.arange(1.0 + tau, 34.0 + 1e-9, 0.05)  # the late payload is on the path here
    p = path.sample(t - tau)[0]
    m = _measures(path, t, p)
    assert m["rmse_closest_m"] == pytest.approx(0.0, abs=1e-12)
    assert m["max_closest_distance_m"] == pytest.approx(0.0, abs=1e-12)
    assert m["rmse_while_moving_m"] == pytest.approx(v * tau, abs=1e-12)
    # the height part of v tau: v tau d_z
    assert m["rmse_height_m"] == pytest.approx(v * tau * d[1], abs=1e-12)


def test_sway_along_a_level_path():
    """A horizontal path with the payload swinging along it, x = x*(t) + A sin(w t): the
    synchronous RMSE over whole periods is A / sqrt(2); the payload stays on the line
    (closest 0, height 0) while it is inside the path's extent."""
    A, w = 2.37, 2 * math.pi / 15.5
    path = LinePath([0.0, 8.0], [1.0, 0.0], 1.0, 0.0, 200.0)
    t = np.linspace(20.0, 20.0 + 5 * 15.5, 5 * 620, endpoint=False)  # 5 whole periods
    p = path.sample(t)[0] + np.column_stack([A * np.sin(w * t), 0 * t])
    m = _measures(path, t, p)
    assert m["rmse_while_moving_m"] == pytest.approx(A / math.sqrt(2), abs=1e-12)
    assert m["rmse_horizontal_m"] == pytest.approx(A / math.sqrt(2), abs=1e-12)
    assert m["rmse_height_m"] == 0.0
    assert m["rmse_closest_m"] == pytest.approx(0.0, abs=1e-12)


def test_circle_lagging_outside():
    """A quarter circle of radius R; the payload at radius R + delta and lagging by an
    angle phi: closest distance delta, synchronous error the chord
    sqrt(R^2 + (R+delta)^2 - 2 R (R+delta) cos phi). Tolerance: the polyline's chord
    error kappa h^2 / 8 = (1/10) (0.02)^2 / 8 = 5e-6 m (h <= 0.02 m)."""
    R, w, delta, phi = 10.0, 0.1, 0.3, 0.05
    path = CirclePath(R, w, 0.5 * math.pi / w)
    t = np.linspace(phi / w, path.t_end, 400)
    ph = w * t - phi
    p = (R + delta) * np.column_stack([np.cos(ph), np.sin(ph)])
    m = _measures(path, t, p)
    line = path_polyline(path, None)
    assert line.h_max <= 0.02 * 1.01
    chord = (1 / R) * line.h_max**2 / 8
    assert m["rmse_closest_m"] == pytest.approx(delta, abs=chord + 1e-12)
    e = math.sqrt(R**2 + (R + delta) ** 2 - 2 * R * (R + delta) * math.cos(phi))
    assert m["rmse_while_moving_m"] == pytest.approx(e, abs=1e-12)


def test_polyline_distance_is_exact_against_brute_force():
    """The k-d tree search against the point-to-segment distance over every segment,
    for points near and far (up to 30 m) from a random polyline with uneven segments."""
    rng = np.random.default_rng(7)
    v = np.cumsum(rng.normal(size=(300, 3)) * rng.uniform(0.01, 1.0, (300, 1)), axis=0)
    line = Polyline(v)
    p = (
        v[rng.integers(0, 300, 500)]
        + rng.normal(size=(500, 3)) * rng.choice([0.01, 1, 30], 500)[:, None]
    )
    a, b = v[:-1], v[1:]
    ab = b - a
    u = np.clip(np.einsum("pij,ij->pi", p[:, None] - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
    brute = np.linalg.norm(p[:, None] - (a + u[..., None] * ab), axis=2).min(axis=1)
    np.testing.assert_allclose(line.distance(p), brute, rtol=0, atol=1e-12)


def test_polyline_distance_far_off_a_dense_planar_path():
    """Points far out of the plane of a densely sampled planar arc (vertices bunched
    where it is slow): the search shell sqrt(d_v^2 + h^2/4) (Polyline's docstring) holds
    the nearest segment, against brute force over every segment."""
    rng = np.random.default_rng(11)
    s = np.sort(rng.uniform(0.0, 1.0, 4000)) ** 3  # dense near s = 0
    v = np.column_stack([40.0 * np.cos(s), np.zeros_like(s), 40.0 * np.sin(s)])
    line = Polyline(v)
    k = rng.integers(0, len(v), 300)
    p = v[k] + np.column_stack(
        [rng.normal(size=300), rng.uniform(-50.0, 50.0, 300), rng.normal(size=300)]
    )
    a, b = line.vertices[:-1], line.vertices[1:]
    ab = b - a
    u = np.clip(np.einsum("pij,ij->pi", p[:, None] - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
    brute = np.linalg.norm(p[:, None] - (a + u[..., None] * ab), axis=2).min(axis=1)
    np.testing.assert_allclose(line.distance(p), brute, rtol=0, atol=1e-12)


def test_points_that_are_not_finite_have_no_distance():
    """A NaN row gets a NaN distance; the others are unaffected."""
    line = Polyline([[0.0, 0.0], [10.0, 0.0]])
    d = line.distance([[5.0, 2.0], [np.nan, 1.0], [12.0, 0.0]])
    assert d[0] == pytest.approx(2.0, abs=1e-12) and math.isnan(d[1])
    assert d[2] == pytest.approx(2.0, abs=1e-12)


def test_chunks_give_the_same_measures():
    """The accumulator over chunks of the outputs equals one pass over all of them."""
    path = LinePath([14.0, 8.0], [3.0, 2.0], 1.0, 1.0, 34.0)
    t = np.arange(0.0, 45.0001, 0.05)
    rng = np.random.default_rng(1)
    p = path.sample(t)[0] + rng.normal(size=(len(t), 2))
    line = path_polyline(path, 45.0)
    one = PathErrorStats(line, (1.0, 34.0))
    one.add(t, p, path.sample(t)[0])
    many = PathErrorStats(line, (1.0, 34.0))
    for i in range(0, len(t), 97):
        many.add(t[i : i + 97], p[i : i + 97], path.sample(t[i : i + 97])[0])
    for k, v in one.result().items():
        assert many.result()[k] == pytest.approx(v, rel=1e-12, abs=1e-15), k


def test_moving_window_and_pythagoras():
    """Only the points with t_s <= t <= t_e count while moving; RMSE^2 = RMSE_h^2 +
    RMSE_z^2 per point and so over any set of points."""
    path = LinePath([0.0, 0.0], [1.0, 1.0], 1.0, 10.0, 20.0)
    t = np.arange(0.0, 30.0001, 1.0)
    off = np.where((t >= 10) & (t <= 20), 1.0, 3.0)  # 1 m while moving, 3 m outside
    p = path.sample(t)[0] + np.column_stack([0 * t, off])
    m = _measures(path, t, p)
    assert m["comparison_points_while_moving"] == 11
    assert m["rmse_while_moving_m"] == pytest.approx(1.0, abs=1e-12)
    assert m["rmse_height_while_moving_m"] == pytest.approx(1.0, abs=1e-12)
    all_ = math.sqrt((11 * 1.0 + 20 * 9.0) / 31)
    assert m["rmse_height_m"] == pytest.approx(all_, abs=1e-12)
    e = synchronous_errors(p, path.sample(t)[0])
    assert rms(e) ** 2 == pytest.approx(m["rmse_horizontal_m"] ** 2 + m["rmse_height_m"] ** 2)


def test_a_path_at_rest_is_a_point():
    """A path that never moves (t_end = t_start): the closest distance is the distance to
    its one point."""
    path = LinePath([5.0, 1.0], [1.0, 0.0], 1.0, 2.0, 2.0)
    t = np.linspace(0, 10, 11)
    p = np.column_stack([5.0 + 3.0 + 0 * t, 1.0 + 4.0 + 0 * t])
    m = _measures(path, t, p)
    assert m["rmse_closest_m"] == pytest.approx(5.0, abs=1e-12)


def test_summary_reports_the_measures(flex_dir):
    """summary.json of a (short) paper-straight run: the new keys beside the old ones,
    consistent with each other and with the recorded series."""
    import xarray as xr

    s = json.loads((flex_dir / "summary.json").read_text())
    with xr.open_dataset(flex_dir / "results.nc") as ds:
        err = ds["path_error"].values
        dz = ds["payload_z"].values - ds["ideal_z"].values
    assert s["rmse_m"] == pytest.approx(rms(err), rel=1e-12)
    assert s["rmse_height_m"] == pytest.approx(rms(dz), rel=1e-12)
    assert s["mean_height_error_m"] == pytest.approx(float(np.mean(dz)), rel=1e-12)
    assert s["rmse_m"] ** 2 == pytest.approx(s["rmse_horizontal_m"] ** 2 + s["rmse_height_m"] ** 2)
    assert 0.0 <= s["rmse_closest_m"] <= s["rmse_m"]
    assert s["max_closest_distance_m"] <= s["max_path_error_m"] + 1e-12
    # the trolley starts at 1 s: the outputs from 1 s to the run's end (3 s) are moving
    assert s["comparison_points_while_moving"] == 41
