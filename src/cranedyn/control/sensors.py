"""Measurements a real crane offers, each optional, with Gaussian noise and a delay.

Keys (SI units; angles in rad, positive when the payload is on the +x side of the
trolley):

================== ===================================================================
trolley_position   x_T [m] along the jib (drive encoder)
trolley_speed      x_T' [m/s]
rope_length        free rope length L [m] (hoist encoder)
rope_speed         L' [m/s] (positive: paying out, the hook goes down)
rope_angle         angle of the rope just below the sheave [rad], from the top
                   element's gradient (an angle sensor at the trolley)
sway_angle         angle of the line trolley point -> payload from the vertical [rad]
                   (a camera / hook tracker)
sway_rate          its time derivative [rad/s] (gyroscope on the hook block)
payload_x          payload (hook) position x [m]
payload_z          payload height z [m]
tension            rope force at the trolley |lambda| [N] (load cell)
tip_deflection     vertical jib-tip displacement [m] (negative: down; 0 on a rigid track)
================== ===================================================================

Noise: ``value + std * N(0, 1)`` drawn from a seeded ``numpy.random.Generator``;
delay: a FIFO of the past true values, the delay rounded to whole control periods
(until the FIFO is full the oldest value available is returned).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["MEASUREMENTS", "Measurements", "Sensor", "SensorSuite"]

MEASUREMENTS = (
    "trolley_position",
    "trolley_speed",
    "rope_length",
    "rope_speed",
    "rope_angle",
    "sway_angle",
    "sway_rate",
    "payload_x",
    "payload_z",
    "tension",
    "tip_deflection",
)


@dataclass(frozen=True)
class Sensor:
    """One measurement channel: Gaussian noise std (unit of the measurement) and delay [s]."""

    noise: float = 0.0
    delay: float = 0.0

    def __post_init__(self) -> None:
        if not (self.noise >= 0 and self.delay >= 0):
            raise ValueError(f"sensor: noise and delay must be >= 0, got {self}")


class Measurements(dict[str, float]):
    """The measured values by key; also readable as attributes (``m.sway_angle``)."""

    def __getattr__(self, name: str) -> float:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(f"no measurement {name!r}; available: {', '.join(self)}") from None


class SensorSuite:
    """The measurements fitted on the crane.

    ``sensors``: mapping key -> Sensor (or None: ideal); a sequence of keys; or None for
    all of :data:`MEASUREMENTS`, ideal.
    """

    def __init__(self, sensors: Mapping[str, Sensor | None] | Iterable[str] | None = None) -> None:
        chosen: Mapping[str, Sensor | None]
        if sensors is None:
            chosen = {k: Sensor() for k in MEASUREMENTS}
        elif isinstance(sensors, Mapping):
            chosen = sensors
        else:
            chosen = {k: Sensor() for k in sensors}
        bad = [k for k in chosen if k not in MEASUREMENTS]
        if bad:
            raise ValueError(f"unknown measurement(s) {bad}; available: {', '.join(MEASUREMENTS)}")
        self.sensors = {k: (v if isinstance(v, Sensor) else Sensor()) for k, v in chosen.items()}
        self._fifo: dict[str, deque[float]] = {}
        self._n: dict[str, int] = {}
        self.rng = np.random.default_rng(0)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(k for k in MEASUREMENTS if k in self.sensors)

    def reset(self, period: float, seed: int | None = None) -> None:
        """Empty the delay lines (delays in periods of ``period`` [s]); reseed the noise."""
        self.rng = np.random.default_rng(seed)
        self._n = {k: round(s.delay / period) for k, s in self.sensors.items()}
        self._fifo = {k: deque(maxlen=n + 1) for k, n in self._n.items()}

    def measure(self, truth: Mapping[str, float]) -> Measurements:
        """Measurements from the true values of one control instant (call once per period)."""
        out = Measurements()
        for k in self.keys:
            s = self.sensors[k]
            fifo = self._fifo.setdefault(k, deque(maxlen=self._n.get(k, 0) + 1))
            fifo.append(float(truth[k]))
            v = fifo[0]
            if s.noise > 0:
                v = v + s.noise * float(self.rng.standard_normal())
            out[k] = v
        return out


def angle_and_rate(dx: float, dz: float, dxd: float, dzd: float) -> tuple[float, float]:
    """Angle of the vector (dx, -dz) from the downward vertical and its rate (dz > 0 down)."""
    th = math.atan2(dx, dz)
    r2 = dx * dx + dz * dz
    return th, (dz * dxd - dx * dzd) / r2
