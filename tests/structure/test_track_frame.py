"""The trolley point's one-look-up forms give the numbers of the array forms, bit for
bit: ``Track.locate`` (a bisection of the stations' x as Python floats) against
numpy's searchsorted, and ``ReducedStructure.track_frame`` against the interpolation
of the stations written out (X_P, J, dJ/dx, dX_P/dx)."""

import numpy as np
import pytest

from cranedyn.structure.model import Track


def _searchsorted_locate(xs: np.ndarray, x: float) -> tuple[int, float, float]:
    """The station search as numpy writes it (the form ``locate`` had before)."""
    a = int(np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2))
    l_ab = float(xs[a + 1] - xs[a])
    return a, (x - xs[a]) / l_ab, l_ab


def test_locate_equals_searchsorted_at_and_between_stations():
    xs = np.array([0.0, 1.3, 2.0, 7.25, 7.5, 11.0])
    n = len(xs)
    tr = Track(xs, np.zeros((n, 2), int), np.full((n, 2), 0.5), np.zeros((n - 1, 2), int))
    probes = np.concatenate([xs, xs - 1e-10, xs + 1e-10, np.linspace(-1e-9, 11.0 + 1e-9, 501)])
    for x in probes:
        x = float(x)
        if not (xs[0] - 1e-9 <= x <= xs[-1] + 1e-9):
            continue
        assert tr.locate(x) == _searchsorted_locate(xs, x)
    with pytest.raises(ValueError, match="outside the track"):
        tr.locate(11.1)


def test_track_frame_equals_the_stations_interpolation(reduced):
    X, J = reduced._track_stations
    xs = reduced.model.track.x
    for x in np.linspace(xs[0], xs[-1], 37):
        a, xi, l_ab = _searchsorted_locate(xs, float(x))
        ref = (
            (1.0 - xi) * X[a] + xi * X[a + 1],
            (1.0 - xi) * J[a] + xi * J[a + 1],
            (J[a + 1] - J[a]) / l_ab,
            (X[a + 1] - X[a]) / l_ab,
        )
        frame = reduced.track_frame(float(x))
        assert all(np.array_equal(f, r) for f, r in zip(frame, ref))
        assert all(np.array_equal(f, r) for f, r in zip(reduced.track_jacobian(float(x)), ref))
        assert np.array_equal(reduced.track_tangent(float(x)), ref[3])
