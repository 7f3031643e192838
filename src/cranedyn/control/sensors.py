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
slew_angle         slew angle theta [rad] (slewing encoder; counter-clockwise from above)
slew_rate          theta' [rad/s]
sway_tangential    angle of the line trolley point -> payload from the vertical in the
                   vertical plane normal to the jib [rad], positive towards the
                   direction of positive slewing (``sway_angle`` is then the radial one,
                   in the vertical plane through the jib, positive outwards)
sway_tangential_rate  its time derivative [rad/s]
payload_y          payload (hook) position y [m] (inertial; 0 for a planar crane)
slew_torque        the slew drive's torque about z [N m] (drive current)
slew_power         its power [W] (torque x slew rate)
hook_x/y/z         the hook's position [m]: the hook block's centre of mass, or the
                   rope's bottom node with the point hook (a hook tracker)
hook_vx/vy/vz      its velocity [m/s]
payload_vx/vy/vz   the payload's centre-of-mass velocity [m/s] (``payload_x/y/z`` is
                   then the payload's centre of mass, not the hook)
payload_sway_angle angle of the line trolley point -> payload centre from the vertical
                   [rad] (radial: in the vertical plane through the jib; a camera on
                   the load), ``payload_sway_rate`` its rate [rad/s]
payload_sway_tangential  the same line's angle in the vertical plane normal to the jib
                   [rad] (positive towards +theta; on a planar crane: towards +y),
                   ``payload_sway_tangential_rate`` its rate [rad/s]
================== ===================================================================

``slew_angle`` .. ``slew_power`` exist only on a slewing plant (``plant.slewing``), the
``hook_*`` / ``payload_v*`` / ``payload_sway_*`` ones (and ``payload_y``) only on the
plant with the hook block and payload bodies (``payload_plant.PayloadPlant``: a
scenario with ``[payload]`` on the flexible crane; there ``sway_angle`` and its kin are
the rope's chord from the trolley to the rope's end, the hook): a suite built with
``sensors=None`` ("all") measures those the plant provides; naming one the plant does
not provide is a ValueError.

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

__all__ = [
    "ALL_MEASUREMENTS",
    "MEASUREMENTS",
    "PAYLOAD_MEASUREMENTS",
    "SLEW_MEASUREMENTS",
    "UNITS",
    "Measurements",
    "Sensor",
    "SensorSuite",
    "sway_components",
]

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
# on a slewing plant only (module docstring)
SLEW_MEASUREMENTS = (
    "slew_angle",
    "slew_rate",
    "sway_tangential",
    "sway_tangential_rate",
    "payload_y",
    "slew_torque",
    "slew_power",
)
# on the plant with the [payload] bodies only (module docstring; payload_y too)
PAYLOAD_MEASUREMENTS = (
    "hook_x",
    "hook_y",
    "hook_z",
    "hook_vx",
    "hook_vy",
    "hook_vz",
    "payload_vx",
    "payload_vy",
    "payload_vz",
    "payload_sway_angle",
    "payload_sway_rate",
    "payload_sway_tangential",
    "payload_sway_tangential_rate",
)
ALL_MEASUREMENTS = MEASUREMENTS + SLEW_MEASUREMENTS + PAYLOAD_MEASUREMENTS
# the SI unit of every measurement (the environment's observations, the campaigns' tables)
UNITS = {
    "trolley_position": "m",
    "trolley_speed": "m/s",
    "rope_length": "m",
    "rope_speed": "m/s",
    "rope_angle": "rad",
    "sway_angle": "rad",
    "sway_rate": "rad/s",
    "payload_x": "m",
    "payload_z": "m",
    "tension": "N",
    "tip_deflection": "m",
    "slew_angle": "rad",
    "slew_rate": "rad/s",
    "sway_tangential": "rad",
    "sway_tangential_rate": "rad/s",
    "payload_y": "m",
    "slew_torque": "N m",
    "slew_power": "W",
    "hook_x": "m",
    "hook_y": "m",
    "hook_z": "m",
    "hook_vx": "m/s",
    "hook_vy": "m/s",
    "hook_vz": "m/s",
    "payload_vx": "m/s",
    "payload_vy": "m/s",
    "payload_vz": "m/s",
    "payload_sway_angle": "rad",
    "payload_sway_rate": "rad/s",
    "payload_sway_tangential": "rad",
    "payload_sway_tangential_rate": "rad/s",
}
assert set(UNITS) == set(ALL_MEASUREMENTS)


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
    all of :data:`ALL_MEASUREMENTS` that the plant provides, ideal.
    """

    def __init__(self, sensors: Mapping[str, Sensor | None] | Iterable[str] | None = None) -> None:
        chosen: Mapping[str, Sensor | None]
        self.all = sensors is None
        if sensors is None:
            chosen = {k: Sensor() for k in ALL_MEASUREMENTS}
        elif isinstance(sensors, Mapping):
            chosen = sensors
        else:
            chosen = {k: Sensor() for k in sensors}
        bad = [k for k in chosen if k not in ALL_MEASUREMENTS]
        if bad:
            raise ValueError(
                f"unknown measurement(s) {bad}; available: {', '.join(ALL_MEASUREMENTS)}"
            )
        self.sensors = {k: (v if isinstance(v, Sensor) else Sensor()) for k, v in chosen.items()}
        self._fifo: dict[str, deque[float]] = {}
        self._n: dict[str, int] = {}
        self.rng = np.random.default_rng(0)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(k for k in ALL_MEASUREMENTS if k in self.sensors)

    def check(self, provided: Iterable[str]) -> None:
        """A ValueError naming the chosen measurements the plant does not provide (the
        slewing ones on a planar plant, the payload ones without the [payload] bodies);
        with ``sensors=None`` those are dropped."""
        have = set(provided)
        missing = [k for k in self.keys if k not in have]
        if not missing:
            return
        if self.all:
            self.sensors = {k: v for k, v in self.sensors.items() if k in have}
            return
        why = []
        if any(k in SLEW_MEASUREMENTS for k in missing):  # payload_y: either plant
            why.append("this plant does not slew (no slewing law and slewing=False)")
        if any(k in PAYLOAD_MEASUREMENTS or k == "payload_y" for k in missing):
            why.append(
                "this plant carries no hook block and payload bodies (a scenario with "
                "[payload] on the flexible plant has them)"
            )
        raise ValueError(
            f"measurement(s) {missing}: {'; '.join(why) or 'not provided by this plant'}; "
            "available: " + ", ".join(k for k in ALL_MEASUREMENTS if k in have)
        )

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


def sway_components(
    d: tuple[float, float, float],
    dv: tuple[float, float, float],
    theta: float,
    theta_dot: float,
) -> tuple[float, float, float, float]:
    """(radial, radial rate, tangential, tangential rate) [rad, rad/s] of the rope chord
    d = payload - trolley point (inertial x, y, z [m]; dv its rate [m/s]) on a jib at
    slew angle theta [rad] turning at theta_dot [rad/s]: the angles from the downward
    vertical in the vertical planes through (radial, positive outwards) and normal to
    (tangential, positive towards +theta) the jib.

    In the slewing frame d_r = c dx + s dy, d_t = -s dx + c dy (c, s of theta), whose
    rates gain theta_dot (d_t, -d_r) from the turning frame; then
    ``angle_and_rate`` of (d_r, -dz) and (d_t, -dz). theta = 0 gives the planar
    ``angle_and_rate(dx, -dz, ...)`` exactly."""
    c, s = math.cos(theta), math.sin(theta)
    dr = c * d[0] + s * d[1]
    dt = -s * d[0] + c * d[1]
    drd = c * dv[0] + s * dv[1] + theta_dot * dt
    dtd = -s * dv[0] + c * dv[1] - theta_dot * dr
    ar, ard = angle_and_rate(dr, -d[2], drd, -dv[2])
    at, atd = angle_and_rate(dt, -d[2], dtd, -dv[2])
    return ar, ard, at, atd
