"""What a ``[payload]`` run records of the hook block and payload bodies (observables of
``system.observables``' protocol; docs/payload.md, "Outputs").

Each reads the payload system and the full state from the frame's ``CraneShare``
(``system.payload_loop``): the recorder's frame carries the crane's share of the state,
the bodies ride along with it.

* ``hook_x/y/z`` [m]: the hook (the rope's bottom node, or the hook block's centre).
* ``payload_centre_x/y/z`` [m]: the payload's centre of mass.
* ``payload_yaw/pitch/roll`` [rad], ``hook_yaw/pitch/roll`` [rad] (with a hook block):
  intrinsic z-y'-x'' angles of the body's orientation (``PayloadSystem.pose``); the yaw
  is unwrapped through turns against the previous output (a continuous series).
* ``sling_<i>_tension`` [N] (i = 1..k, the [[payload.slings]] order): the axial force
  of each sling (0 when slack).
* ``energy_payload`` [J]: the bodies' kinetic energy + gravity potential + the strain
  energy of slings, rigidity bars and pin; ``energy_system_total`` [J]: that plus the
  crane's ``energy_total`` (``PayloadSystem.energies``' total); ``energy_residual_system``
  [J]: E - E(t_0) - the drives' net work since t_0 (the balance the per-step check holds
  step by step, ``PayloadEnergyAccounts``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .observables import Column, Frame, Observable
from .payload import PayloadSpec, PayloadSystem

__all__ = [
    "BodyAngles",
    "PayloadCentre",
    "PayloadEnergy",
    "PayloadHook",
    "SlingTensions",
    "net_work",
    "payload_observables",
    "sling_column",
]


def _payload(frame: Frame) -> tuple[PayloadSystem, np.ndarray, np.ndarray]:
    """(payload system, full q, full v) of a frame of a payload run."""
    sys_, full = getattr(frame.state, "system", None), getattr(frame.state, "full", None)
    if sys_ is None or full is None:
        raise ValueError("payload observables need the frames of a payload run (CraneShare)")
    return sys_, full.q, full.v


def _xyz(name: str, what: str) -> tuple[Column, ...]:
    return tuple(Column(f"{name}_{c}", "m", f"{what} position {c}", i) for i, c in enumerate("xyz"))


def sling_column(i: int) -> str:
    """The recorded column of sling i (0-based) [N]."""
    return f"sling_{i + 1}_tension"


@dataclass(frozen=True)
class PayloadHook:
    """The hook's position [m] (rope's bottom node or hook block centre)."""

    name: str = "hook"

    @property
    def columns(self) -> tuple[Column, ...]:
        return _xyz("hook", "hook (block centre or the rope's bottom node)")

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, _ = _payload(frame)
        return s.hook_position(q)


@dataclass(frozen=True)
class PayloadCentre:
    """The payload's centre of mass [m]."""

    name: str = "payload_centre"

    @property
    def columns(self) -> tuple[Column, ...]:
        return _xyz("payload_centre", "payload centre of mass")

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, _ = _payload(frame)
        return s.payload_pose(q)[0]


@dataclass(frozen=True)
class BodyAngles:
    """(yaw, pitch, roll) [rad] of the payload (``body = "payload"``) or the hook block
    (``"hook"``); the yaw unwrapped against the previous output."""

    body: str = "payload"
    # the last yaw returned [rad] (for the unwrapping; one run per observable)
    _last: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def name(self) -> str:
        return f"{self.body}_angles"

    @property
    def columns(self) -> tuple[Column, ...]:
        what = "payload" if self.body == "payload" else "hook block"
        return tuple(
            Column(f"{self.body}_{a}", "rad", f"{what} {a} (z-y'-x'' angles)", i)
            for i, a in enumerate(("yaw", "pitch", "roll"))
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, _ = _payload(frame)
        i = len(s.bodies) - 1 if self.body == "payload" else 0
        ang = np.array(s.pose(q, i)[1].as_euler("ZYX"))
        if self._last:  # the turn nearest to the previous yaw
            prev = self._last[0]
            ang[0] = prev + math.remainder(ang[0] - prev, 2.0 * math.pi)
        self._last[:] = [float(ang[0])]
        return ang


@dataclass(frozen=True)
class SlingTensions:
    """The axial force of each of the k slings [N] (a k-vector; column i = sling i)."""

    n: int
    name: str = "sling_tensions"

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(
            Column(sling_column(i), "N", f"axial force of sling {i + 1} (0 when slack)", i)
            for i in range(self.n)
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, _ = _payload(frame)
        return s.sling_tensions(q)


def net_work(work: dict) -> float:
    """The drives' net work [J] of a work meter's dict: trolley + hoist + slew - the
    structure's damping + the wind's (``crane.step_energy_excess``'s net)."""
    return (
        work["trolley"]
        + work["hoist"]
        + work.get("slew", 0.0)
        - work["structure_damping"]
        + work.get("wind", 0.0)
    )


@dataclass(frozen=True)
class PayloadEnergy:
    """The bodies' energy [J], the whole system's total [J] and its energy residual [J]:
    E(t) - E(t_0) - W(t), W the drives' net work since the first output (``net_work``;
    NaN when the frame carries no work)."""

    name: str = "payload_energy"
    # E(t_0) of the first output [J] (one run per observable)
    _e0: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def columns(self) -> tuple[Column, ...]:
        return (
            Column(
                "energy_payload",
                "J",
                "hook block and payload: kinetic + gravity + sling, bar and pin strain",
                0,
            ),
            Column("energy_system_total", "J", "total energy of crane, hook block and payload", 1),
            Column(
                "energy_residual_system",
                "J",
                "energy balance residual of crane and bodies: E - E(0) - net work of the drives",
                2,
            ),
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, v = _payload(frame)
        e = s.energies(frame.state.t, q, v)
        bodies = e["payload_kinetic"] + e["payload_gravity"]
        bodies += e["sling_strain"] + e["rigidity_strain"]
        work = getattr(frame.state, "work", None)
        if work is None:
            return np.array([bodies, e["total"], math.nan])
        if not self._e0:
            self._e0[:] = [e["total"] - net_work(work)]
        return np.array([bodies, e["total"], e["total"] - self._e0[0] - net_work(work)])


def payload_observables(spec: PayloadSpec) -> tuple[Observable, ...]:
    """The observables of a payload run of ``spec`` (the module docstring)."""
    obs: tuple[Observable, ...] = (PayloadHook(), PayloadCentre(), BodyAngles("payload"))
    if spec.hook is not None:
        obs = (*obs, BodyAngles("hook"))
    return (*obs, SlingTensions(len(spec.slings)), PayloadEnergy())
