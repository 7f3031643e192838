"""Deterministic gusts: the IEC 61400-1 extreme operating gust and a user (t, U) table.

IEC 61400-1 Ed. 3, 6.3.2.2 (EOG), added to the mean speed at every height:

    dU(t) = -0.37 V_gust sin(3 pi tau / T) (1 - cos(2 pi tau / T)),  tau = t - t0 in [0, T],

0 outside; T = 10.5 s. It dips by 0.268 V_gust at tau = 0.234 T (and again at 0.766 T), peaks at +0.74 V_gust at
tau = T/2 and returns to 0 with zero slope. The standard's amplitude,
V_gust = min(1.35 (V_e1 - V_hub), 3.3 sigma_1 / (1 + 0.1 D / Lambda_1)), is
``iec_gust_amplitude``; a scenario may give V_gust directly.

A table gust is the reference speed U_ref(t) [m/s] itself (linear between rows, held
before the first and after the last); the profile's shape scales it to other heights.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

EOG_PERIOD = 10.5  # s, IEC 61400-1 Ed. 3


def iec_gust_amplitude(
    sigma_1: float, D: float, lam: float, v_e1: float | None = None, v_hub: float = 0.0
) -> float:
    """IEC V_gust [m/s] from the turbulence standard deviation sigma_1 [m/s], the size D [m]
    (the rotor diameter in the standard; here the structure's exposed size) and Lambda_1 [m];
    with the 1-year extreme V_e1 [m/s] the smaller of the two IEC bounds."""
    g = 3.3 * sigma_1 / (1.0 + 0.1 * D / lam)
    return g if v_e1 is None else min(1.35 * (v_e1 - v_hub), g)


@dataclass(frozen=True)
class OperatingGust:
    """IEC extreme operating gust: amplitude V_gust [m/s], start t0 [s], period T [s]."""

    amplitude: float
    start: float = 0.0
    period: float = EOG_PERIOD

    def __post_init__(self) -> None:
        if not self.period > 0:
            raise ValueError(f"gust period must be > 0 s, got {self.period}")

    def delta(self, t: float) -> float:
        """dU(t) [m/s], added to the mean speed at every height."""
        tau = t - self.start
        if tau <= 0.0 or tau >= self.period:
            return 0.0
        x = np.pi * tau / self.period
        return float(-0.37 * self.amplitude * np.sin(3.0 * x) * (1.0 - np.cos(2.0 * x)))


@dataclass(frozen=True)
class SpeedTable:
    """Reference speed U_ref(t) [m/s] from a table: t (n,) [s] increasing, U (n,) >= 0."""

    t: tuple[float, ...]
    speed: tuple[float, ...]

    def __post_init__(self) -> None:
        t, u = np.asarray(self.t, float), np.asarray(self.speed, float)
        if t.ndim != 1 or t.size < 1 or t.size != u.size:
            raise ValueError("a speed table needs columns t and U of the same length >= 1")
        if np.any(np.diff(t) <= 0):
            raise ValueError("the table's times t must increase strictly")
        if np.any(u < 0) or not np.all(np.isfinite(u)):
            raise ValueError("the table's speeds U must be finite and >= 0 m/s")

    def speed_at(self, t: float) -> float:
        """U_ref(t) [m/s]."""
        return float(np.interp(t, self.t, self.speed))

    @classmethod
    def from_csv(cls, path: str | Path) -> SpeedTable:
        """Read a CSV with a header row naming columns ``t`` [s] and ``U`` [m/s]."""
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        try:
            t = tuple(float(r["t"]) for r in rows)
            u = tuple(float(r["U"]) for r in rows)
        except (KeyError, ValueError) as exc:
            raise ValueError(
                f"{path}: need numeric columns 't' [s] and 'U' [m/s] ({exc})"
            ) from None
        return cls(t, u)
