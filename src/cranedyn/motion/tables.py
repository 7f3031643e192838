"""Tabulated motion laws: ``Table(t, x)`` and CSV input.

CSV format (``Table.from_csv``): plain text, comma separated, one header line naming the
columns, then one row per time point, SI units: ``t`` in s and the value column (``x`` by
default: a trolley position in m or a free rope length in m).  Lines starting with ``#``
and blank lines are ignored; extra columns are allowed and ignored.  Example::

    # trolley position along the jib
    t,x
    0.0,14.0
    10.0,20.0
    30.0,40.0

Interpolation (``kind``):

* ``"rest"`` (default): quintic interpolating spline (``scipy.interpolate.make_interp_spline``,
  ``k = 5``) with zero velocity *and* zero acceleration at both ends.  x, xd and xdd are
  continuous everywhere, including at the table ends where the law starts/stops holding
  the end values: the natural choice for crane moves between rest states.
* ``"clamped"``: cubic spline with zero end velocities (``CubicSpline(bc_type="clamped")``):
  C2 inside the table, but the acceleration jumps to 0 at the table ends.
* ``"natural"``: natural cubic spline (zero end accelerations): C2 inside, the velocity
  jumps to 0 at the table ends unless the data start and end at rest.

Outside ``[t[0], t[-1]]`` every kind holds the end value with zero velocity and
acceleration.  All kinds pass exactly through the knots.
"""

from __future__ import annotations

import csv
import pathlib
from typing import Sequence

import numpy as np
from scipy.interpolate import CubicSpline, make_interp_spline

from .profiles import MotionLaw

__all__ = ["Table", "TableError", "read_csv_columns", "TABLE_KINDS", "MIN_ROWS"]

TABLE_KINDS = ("rest", "clamped", "natural")
MIN_ROWS = 3


class TableError(ValueError):
    """A bad motion table (CSV format, non-monotonic time, NaN, too few rows...)."""


def _check_time_values(t: np.ndarray, values: dict[str, np.ndarray], where: str) -> None:
    if t.ndim != 1:
        raise TableError(f"{where}: t must be a 1-D sequence")
    n = t.size
    if n < MIN_ROWS:
        raise TableError(f"{where}: too few rows ({n}); a motion table needs at least "
                         f"{MIN_ROWS} rows")
    for name, v in {"t": t, **values}.items():
        if v.shape != t.shape:
            raise TableError(f"{where}: column {name!r} has {v.size} values but t has {n}")
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argmax(bad))
            raise TableError(f"{where}: column {name!r} has a non-finite value ({v[i]!r}) "
                             f"in row {i + 1}; all values must be finite numbers")
    dt = np.diff(t)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0))
        raise TableError(f"{where}: time must increase strictly; row {i + 2} has "
                         f"t = {t[i + 1]!r} after t = {t[i]!r}")


def read_csv_columns(path, columns: Sequence[str]) -> dict[str, np.ndarray]:
    """Read the named columns of a CSV file with a header line (see module doc)."""
    path = pathlib.Path(path)
    where = f"CSV file {str(path)!r}"
    try:
        text = path.read_text()
    except OSError as err:
        raise TableError(f"{where}: cannot be read ({err.strerror or err})") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise TableError(f"{where}: empty; expected a header line "
                         f"{','.join(columns)!r} and data rows")
    rows = list(csv.reader(lines))
    header = [h.strip() for h in rows[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise TableError(f"{where}: missing column(s) {missing} in the header {header}; "
                         f"required columns: {list(columns)} (header line, SI units)")
    idx = {c: header.index(c) for c in columns}
    data: dict[str, list[float]] = {c: [] for c in columns}
    for r, row in enumerate(rows[1:], start=2):
        for c, i in idx.items():
            if i >= len(row):
                raise TableError(f"{where}: data row {r} has {len(row)} fields, expected "
                                 f"{len(header)}")
            cell = row[i].strip()
            try:
                data[c].append(float(cell))
            except ValueError:
                raise TableError(f"{where}: data row {r}, column {c!r}: {cell!r} is not a "
                                 f"number") from None
    return {c: np.asarray(v, dtype=float) for c, v in data.items()}


def _interpolant(t: np.ndarray, x: np.ndarray, kind: str):
    if kind == "rest":
        return make_interp_spline(t, x, k=5, bc_type=([(1, 0.0), (2, 0.0)], [(1, 0.0), (2, 0.0)]))
    if kind == "clamped":
        return CubicSpline(t, x, bc_type="clamped")
    if kind == "natural":
        return CubicSpline(t, x, bc_type="natural")
    raise TableError(f"unknown table kind {kind!r}; allowed: {', '.join(TABLE_KINDS)}")


class Table(MotionLaw):
    """Piecewise-polynomial interpolation of ``(t, x)`` samples (see module doc)."""

    def __init__(self, t, x, kind: str = "rest", name: str = "table"):
        t = np.asarray(t, dtype=float).ravel()
        x = np.asarray(x, dtype=float).ravel()
        if kind not in TABLE_KINDS:
            raise TableError(f"{name}: unknown table kind {kind!r}; allowed: "
                             f"{', '.join(TABLE_KINDS)}")
        _check_time_values(t, {"x": x}, name)
        self.t_knots, self.x_knots, self.kind = t, x, kind
        self._s = _interpolant(t, x, kind)
        self._ds = self._s.derivative(1)
        self._dds = self._s.derivative(2)
        self.t_start, self.t_end = float(t[0]), float(t[-1])

    @classmethod
    def from_csv(cls, path, column: str = "x", kind: str = "rest") -> "Table":
        cols = read_csv_columns(path, ["t", column])
        return cls(cols["t"], cols[column], kind=kind, name=f"CSV file {str(path)!r}")

    @property
    def breakpoints(self) -> list[float]:
        return [float(v) for v in self.t_knots]

    @property
    def min_knot_spacing(self) -> float:
        return float(np.min(np.diff(self.t_knots)))

    @property
    def accel_phases(self) -> list[float]:
        # a table has no explicit phases; the validator uses min_knot_spacing instead
        return []

    def sample(self, t):
        t = np.asarray(t, dtype=float)
        tc = np.clip(t, self.t_start, self.t_end)
        inside = (t >= self.t_start) & (t <= self.t_end)
        x = np.asarray(self._s(tc), dtype=float)
        # exact end values outside the table (and at the end knots)
        x = np.where(t <= self.t_start, self.x_knots[0],
                     np.where(t >= self.t_end, self.x_knots[-1], x))
        xd = np.where(inside, self._ds(tc), 0.0)
        xdd = np.where(inside, self._dds(tc), 0.0)
        return x, np.asarray(xd, float), np.asarray(xdd, float)

    def __repr__(self) -> str:
        return (f"Table({self.t_knots.size} rows, t = {self.t_start}..{self.t_end} s, "
                f"kind={self.kind!r})")


