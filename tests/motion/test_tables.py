"""Tabulated laws: knots reproduced, continuous derivatives, holding, CSV errors."""

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from cranedyn.motion import Table, TableError

T = [0.0, 2.0, 5.0, 7.0, 10.0]
X = [14.0, 15.0, 20.0, 21.0, 24.0]


@pytest.mark.parametrize("kind", ["rest", "clamped", "natural"])
def test_reproduces_knots_and_holds(kind):
    tab = Table(T, X, kind=kind)
    x, _, _ = tab.sample(np.array(T))
    assert np.allclose(x, X, atol=1e-12)
    assert tab(-3.0) == (14.0, 0.0, 0.0)
    assert tab(99.0) == (24.0, 0.0, 0.0)
    assert (tab.t_start, tab.t_end) == (0.0, 10.0)


@pytest.mark.parametrize("kind", ["rest", "clamped", "natural"])
def test_derivatives_consistent_and_continuous_inside(kind):
    tab = Table(T, X, kind=kind)
    t = np.linspace(0.0, 10.0, 20001)
    x, xd, xdd = tab.sample(t)
    assert np.max(np.abs(x[0] + cumulative_trapezoid(xd, t, initial=0) - x)) < 1e-6
    assert np.max(np.abs(xd[0] + cumulative_trapezoid(xdd, t, initial=0) - xd)) < 1e-6
    eps = 1e-9
    for tk in T[1:-1]:
        a = tab.sample(np.array([tk - eps]))
        b = tab.sample(np.array([tk + eps]))
        for k in range(3):
            assert abs(a[k][0] - b[k][0]) < 1e-6


def test_rest_kind_is_continuous_at_the_ends():
    tab = Table(T, X, kind="rest")
    for te in (T[0], T[-1]):
        for side in (-1e-9, 1e-9):
            _x, xd, xdd = tab(te + side)
            assert abs(xd) < 1e-6 and abs(xdd) < 1e-5
    clamped = Table(T, X, kind="clamped")
    assert abs(clamped(T[0] + 1e-9)[1]) < 1e-6  # zero end velocity
    assert abs(clamped(T[0] + 1e-9)[2]) > 1e-3  # ... but a jump in acceleration


def test_bad_tables():
    with pytest.raises(TableError, match="strictly"):
        Table([0, 2, 1], [0, 1, 2])
    with pytest.raises(TableError, match="non-finite"):
        Table([0, 1, 2], [0, np.nan, 2])
    with pytest.raises(TableError, match="too few rows"):
        Table([0, 1], [0, 1])
    with pytest.raises(TableError, match="kind"):
        Table(T, X, kind="linear")


def test_csv_roundtrip(tmp_path):
    p = tmp_path / "law.csv"
    p.write_text("# trolley\nt,x,extra\n" + "".join(f"{a},{b},0\n" for a, b in zip(T, X)))
    tab = Table.from_csv(p)
    assert np.allclose(tab.sample(np.array(T))[0], X)


@pytest.mark.parametrize(
    "text,match",
    [
        ("t,y\n0,1\n1,2\n2,3\n", "missing column"),
        ("t,x\n0,1\n1,abc\n2,3\n", "not a number"),
        ("t,x\n0,1\n2,2\n1,3\n", "strictly"),
        ("t,x\n0,1\n1,2\n", "too few rows"),
        ("t,x\n0,1\n1,nan\n2,3\n", "non-finite"),
        ("", "empty"),
        ("t,x\n0,1\n1\n2,3\n", "fields"),
    ],
)
def test_bad_csv(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(TableError, match=match):
        Table.from_csv(p)


def test_missing_csv_file(tmp_path):
    with pytest.raises(TableError, match="cannot be read"):
        Table.from_csv(tmp_path / "nope.csv")
