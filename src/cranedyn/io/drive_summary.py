"""The chunked read-back that the driven runs' summary keys share (``winch_summary``,
``trolley_summary``): peaks of |column| over the rows, the last row, and the scale of
the energy balance (the largest |energy term|, |E - E0| among them), read from the
recorded columns in chunks so that a recovered run (``cranedyn recover``) gets the same.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np

__all__ = ["Columns", "scan_drive_columns"]


class Columns(Protocol):
    """What the summaries read: the recorder's (or a results file's) series and columns."""

    @property
    def series(self) -> list[tuple[str, str, str]]: ...

    def columns(self, names: list[str], chunk: int = ...) -> object: ...


def scan_drive_columns(
    recorder: Columns, names: list[str], peaks: Sequence[str], terms: Sequence[str]
) -> tuple[dict[str, float], dict[str, float], float]:
    """Read ``names`` (with "time" and "energy_total") chunk by chunk: the largest finite
    |value| of each column in ``peaks`` (0.0 with none), the last row of every column
    read (empty with no rows) and the largest finite |value| of the energy terms
    ``terms`` and of |E - E0| (E: energy_total, E0 its first row) [J]."""
    peak = dict.fromkeys(peaks, 0.0)
    last: dict[str, float] = {}
    e0 = math.nan
    scale = 0.0
    for c in recorder.columns(names):  # type: ignore[attr-defined]
        if not len(c["time"]):
            continue
        for col in peaks:
            v = np.abs(np.asarray(c[col], float))
            if np.isfinite(v).any():
                peak[col] = max(peak[col], float(np.nanmax(v)))
        if math.isnan(e0):
            e0 = float(c["energy_total"][0])
        de = np.abs(np.asarray(c["energy_total"], float) - e0)
        for arr in (*(c[t] for t in terms), de):
            a = np.abs(np.asarray(arr, float))
            if np.isfinite(a).any():
                scale = max(scale, float(np.nanmax(a)))
        last = {k: float(np.asarray(v)[-1]) for k, v in c.items()}
    return peak, last, scale
