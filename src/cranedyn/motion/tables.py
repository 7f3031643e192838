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

Limits on CSV files (refused with a :class:`TableError` before anything else is read):
a regular file only (not a directory, FIFO, device or socket; checked on the opened
file, so a FIFO never blocks), at most ``MAX_TABLE_BYTES`` (16 MiB) and
``MAX_TABLE_ROWS`` (50 000) data rows, UTF-8 text (a leading byte-order mark is
ignored).  Error messages never quote a file that does not look like a CSV table: the
header found is shown only when it is a short line of printable text with a comma.
"""

from __future__ import annotations

import csv
import os
import pathlib
import stat
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .law import LawSamples
from .profiles import SampledLaw

if TYPE_CHECKING:  # scipy.interpolate (0.5 s of imports) only where a table is built
    from scipy.interpolate import BSpline, PPoly

__all__ = [
    "MAX_TABLE_BYTES",
    "MAX_TABLE_ROWS",
    "MIN_ROWS",
    "TABLE_KINDS",
    "Table",
    "TableError",
    "read_csv_columns",
    "read_text_file",
]

TABLE_KINDS = ("rest", "clamped", "natural")
MIN_ROWS = 3
# 50 000 rows is a 500 s move sampled every 10 ms; 16 MiB holds them with room for
# comments and extra columns.  Inlined into a scenario.toml (about 26 bytes a value),
# the largest tables still fit the scenario file limit (scenario.toml_io).
MAX_TABLE_ROWS = 50_000
MAX_TABLE_BYTES = 16 * 2**20
# the header line shown in an error only when it looks like one (see _looks_like_header)
_MAX_HEADER_SHOWN = 200
_MAX_CELL_SHOWN = 24

_LINE_CHARS = {9: None, 10: None, 13: None}  # tab, newline, carriage return: allowed
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


class TableError(ValueError):
    """A bad motion table (CSV format, non-monotonic time, NaN, too few rows...)."""


def _check_time_values(t: np.ndarray, values: dict[str, np.ndarray], where: str) -> None:
    if t.ndim != 1:
        raise TableError(f"{where}: t must be a 1-D sequence")
    n = t.size
    if n < MIN_ROWS:
        raise TableError(
            f"{where}: too few rows ({n}); a motion table needs at least {MIN_ROWS} rows"
        )
    for name, v in {"t": t, **values}.items():
        if v.shape != t.shape:
            raise TableError(f"{where}: column {name!r} has {v.size} values but t has {n}")
        bad = ~np.isfinite(v)
        if bad.any():
            i = int(np.argmax(bad))
            raise TableError(
                f"{where}: column {name!r} has a non-finite value ({v[i]!r}) "
                f"in row {i + 1}; all values must be finite numbers"
            )
    dt = np.diff(t)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0))
        raise TableError(
            f"{where}: time must increase strictly; row {i + 2} has "
            f"t = {t[i + 1]!r} after t = {t[i]!r}"
        )


def read_text_file(
    path: str | os.PathLike[str],
    max_bytes: int,
    where: str,
    *,
    error: Callable[[str], Exception] = TableError,
    unreadable: str = "{where}: cannot be read ({reason})",
) -> str:
    """The UTF-8 text of the regular file ``path`` (at most ``max_bytes`` bytes).

    Opened without blocking (a FIFO with no writer does not hang) and checked with
    ``fstat`` on the open file, so what is read is what was checked: a directory, FIFO,
    device or socket, a file over ``max_bytes`` or text that is not UTF-8 raises
    ``error(message)`` (``where`` names the file in the message; ``unreadable`` is the
    message when the operating system refuses it).  A leading UTF-8 byte-order mark is
    dropped."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(os.fspath(path), flags)
    except (OSError, ValueError) as err:  # ValueError: a NUL in the path
        raise error(
            unreadable.format(where=where, reason=getattr(err, "strerror", None) or err)
        ) from None
    too_big = (
        f"{where}: larger than {max_bytes} bytes ({max_bytes / 2**20:g} MiB); "
        f"allowed: at most {max_bytes} bytes"
    )
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = next((k for test, k in _KINDS if test(st.st_mode)), "not a plain file")
            raise error(f"{where}: is {kind}; allowed: a regular file")
        if st.st_size > max_bytes:
            raise error(too_big.replace("larger than", f"{st.st_size} bytes, larger than"))
        chunks, n = [], 0
        while n <= max_bytes:  # the file may grow after fstat: read no more than allowed
            b = os.read(fd, max_bytes + 1 - n)
            if not b:
                break
            chunks.append(b)
            n += len(b)
    except OSError as err:
        raise error(unreadable.format(where=where, reason=err.strerror or err)) from None
    finally:
        os.close(fd)
    if n > max_bytes:
        raise error(too_big)
    data = b"".join(chunks)
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(f"{where}: not UTF-8 text (byte {err.start}); allowed: UTF-8 text") from None


def _looks_like_header(line: str) -> bool:
    """A short line of printable text with a comma: a CSV header worth quoting (so an
    error never prints a line of some other file, e.g. a password or key file)."""
    return len(line) <= _MAX_HEADER_SHOWN and line.isprintable() and "," in line


def read_csv_columns(path: str | os.PathLike[str], columns: Sequence[str]) -> dict[str, np.ndarray]:
    """Read the named columns of a CSV file with a header line (see module doc and its
    limits: a regular UTF-8 file of at most ``MAX_TABLE_BYTES`` bytes and
    ``MAX_TABLE_ROWS`` data rows)."""
    path = pathlib.Path(path)
    where = f"CSV file {str(path)!r}"
    text = read_text_file(path, MAX_TABLE_BYTES, where)
    want = ",".join(columns)
    bad = None
    if not text.translate(_LINE_CHARS).isprintable():  # at C speed; locate it only if bad
        bad = next(i for i, ch in enumerate(text) if not (ch.isprintable() or ch in "\t\r\n"))
    if bad is not None:
        raise TableError(
            f"{where}: not a CSV table (a control or non-printable character "
            f"U+{ord(text[bad]):04X} at character {bad}); expected a header "
            f"line {want!r} and rows of numbers"
        )
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise TableError(f"{where}: empty; expected a header line {want!r} and data rows")
    if len(lines) - 1 > MAX_TABLE_ROWS:
        raise TableError(f"{where}: {len(lines) - 1} data rows; allowed: at most {MAX_TABLE_ROWS}")
    head = lines[0].strip()
    if not _looks_like_header(head):
        raise TableError(
            f"{where}: not a CSV table (its first line is not a "
            f"comma-separated header); expected a header line {want!r}"
        )
    try:
        rows = list(csv.reader(lines))
    except csv.Error as err:  # e.g. a field over the csv module's size limit
        raise TableError(
            f"{where}: not a CSV table ({err}); expected a header line {want!r} and rows of numbers"
        ) from None
    header = [h.strip() for h in rows[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise TableError(
            f"{where}: missing column(s) {missing} in the header {head!r}; "
            f"required columns: {list(columns)} (header line {want!r}, SI "
            f"units)"
        )
    idx = {c: header.index(c) for c in columns}
    data: dict[str, list[float]] = {c: [] for c in columns}
    for r, row in enumerate(rows[1:], start=2):
        for c, i in idx.items():
            if i >= len(row):
                raise TableError(
                    f"{where}: data row {r} has {len(row)} fields, expected {len(header)}"
                )
            cell = row[i].strip()
            try:
                data[c].append(float(cell))
            except ValueError:
                shown = (
                    repr(cell) if len(cell) <= _MAX_CELL_SHOWN else f"a {len(cell)}-character value"
                )
                raise TableError(
                    f"{where}: data row {r}, column {c!r}: {shown} is not a number"
                ) from None
    return {c: np.asarray(v, dtype=float) for c, v in data.items()}


def _interpolant(t: np.ndarray, x: np.ndarray, kind: str) -> PPoly | BSpline:
    from scipy.interpolate import CubicSpline, make_interp_spline

    if kind == "rest":
        return make_interp_spline(t, x, k=5, bc_type=([(1, 0.0), (2, 0.0)], [(1, 0.0), (2, 0.0)]))
    if kind == "clamped":
        return CubicSpline(t, x, bc_type="clamped")
    if kind == "natural":
        return CubicSpline(t, x, bc_type="natural")
    raise TableError(f"unknown table kind {kind!r}; allowed: {', '.join(TABLE_KINDS)}")


class Table(SampledLaw):
    """Piecewise-polynomial interpolation of ``(t, x)`` samples (see module doc)."""

    def __init__(self, t: ArrayLike, x: ArrayLike, *, kind: str = "rest", name: str = "table"):
        t = np.asarray(t, dtype=float).ravel()
        x = np.asarray(x, dtype=float).ravel()
        if kind not in TABLE_KINDS:
            raise TableError(
                f"{name}: unknown table kind {kind!r}; allowed: {', '.join(TABLE_KINDS)}"
            )
        _check_time_values(t, {"x": x}, name)
        self.t_knots, self.x_knots, self.kind = t, x, kind
        self._s = _interpolant(t, x, kind)
        self._ds = self._s.derivative(1)
        self._dds = self._s.derivative(2)
        self.t_start, self.t_end = float(t[0]), float(t[-1])

    @classmethod
    def from_csv(
        cls, path: str | os.PathLike[str], column: str = "x", *, kind: str = "rest"
    ) -> Table:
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
        # a table has no explicit phases; scenario.validate uses min_knot_spacing instead
        return []

    def sample(self, t: ArrayLike, /) -> LawSamples:
        t = np.asarray(t, dtype=float)
        tc = np.clip(t, self.t_start, self.t_end)
        inside = (t >= self.t_start) & (t <= self.t_end)
        x = np.asarray(self._s(tc), dtype=float)
        # exact end values outside the table (and at the end knots)
        x = np.where(
            t <= self.t_start, self.x_knots[0], np.where(t >= self.t_end, self.x_knots[-1], x)
        )
        xd = np.where(inside, self._ds(tc), 0.0)
        xdd = np.where(inside, self._dds(tc), 0.0)
        return x, np.asarray(xd, float), np.asarray(xdd, float)

    def __repr__(self) -> str:
        return (
            f"Table({self.t_knots.size} rows, t = {self.t_start}..{self.t_end} s, "
            f"kind={self.kind!r})"
        )
