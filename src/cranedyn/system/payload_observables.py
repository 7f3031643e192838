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
* ``payload_x/y/z`` [m] and ``path_error`` [m] (``PayloadPathPoint``, replacing the
  rope end's in the recorder's row): the payload's centre of mass and its distance from
  the payload's ideal path, the scenario's ideal path lowered by the rigging's drop
  (``LoweredPath``, ``payload.rigging_drop``); ``rope_end_path_error`` [m]: the rope's
  bottom node's distance from the scenario's own ideal path (what ``path_error`` is in
  a run without [payload]).
* ``energy_payload`` [J]: the bodies' kinetic energy + gravity potential + the strain
  energy of slings, rigidity bars and pin; ``energy_system_total`` [J]: that plus the
  crane's ``energy_total`` (``PayloadSystem.energies``' total); ``energy_residual_system``
  [J]: E - E(t_0) - the drives' net work since t_0 (the balance the per-step check holds
  step by step, ``PayloadEnergyAccounts``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..motion.paths import Path
from .observables import Column, Frame, Observable
from .payload import PayloadSpec, PayloadSystem, rigging_drop

__all__ = [
    "BodyAngles",
    "LoweredPath",
    "PayloadCentre",
    "PayloadEnergy",
    "PayloadHook",
    "PayloadPathPoint",
    "SlingTensions",
    "lowered_path",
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
    structure's damping - the slings' damping - the strain energy of slings that broke
    (``payload_loop.SlingBreaker``) + the wind's (``crane.step_energy_excess``'s net)."""
    return (
        work["trolley"]
        + work["hoist"]
        + work.get("slew", 0.0)
        - work["structure_damping"]
        - work.get("sling_damping", 0.0)
        - work.get("sling_break", 0.0)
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


class LoweredPath(Path):
    """An ideal path (``motion.paths.Path``, planar (x, z) or 3D with ``position3d``)
    lowered by ``drop`` [m]: the payload's centre's ideal path when the scenario's path
    is the rope end's (docs/payload.md §5); its times and phases are the path's own."""

    def __init__(self, path: Path, drop: float):
        self.path, self.drop = path, float(drop)
        self.t_start, self.t_end = path.t_start, path.t_end

    def sample(self, t: object, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        p, pd, pdd = self.path.sample(t)  # type: ignore[arg-type]
        p = np.array(p, float)
        p[..., -1] -= self.drop  # the last component is z, planar or 3D
        return p, pd, pdd

    @property
    def accel_phases(self) -> list[float]:
        return self.path.accel_phases

    @property
    def breakpoints(self) -> list[float]:
        return self.path.breakpoints

    @property
    def min_knot_spacing(self) -> float:
        return self.path.min_knot_spacing


def lowered_path(path: Path, spec: PayloadSpec) -> Path:
    """The payload centre's ideal path of a [payload] run: ``path`` (the scenario's, the
    rope end's) lowered by ``rigging_drop(spec)``; a 3D path stays one (``position3d``)."""
    low = LoweredPath(path, rigging_drop(spec))
    if not hasattr(path, "position3d"):
        return low
    return _Lowered3D(path, low.drop)


class _Lowered3D(LoweredPath):
    """``LoweredPath`` of a 3D path (``position3d`` and ``sample3d`` lowered too)."""

    def position3d(self, t: float) -> np.ndarray:
        """The 3D path's point at t [s] lowered [m]."""
        base: Any = self.path
        p = np.array(base.position3d(t), dtype=float)
        p[2] -= self.drop
        return p

    def sample3d(self, t: object, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The 3D path's samples at t [s], the positions lowered [m]."""
        base: Any = self.path
        p, pd, pdd = base.sample3d(t)
        p = np.array(p, float)
        p[..., 2] -= self.drop
        return p, pd, pdd


@dataclass(frozen=True)
class PayloadPathPoint:
    """The payload's centre as the run's payload point: ``payload_x/y/z`` [m] and
    ``path_error`` [m] against ``path`` (the lowered ideal path, planar (x, 0, z) or 3D),
    and ``rope_end_path_error`` [m]: the rope's bottom node against ``rope_path`` (the
    scenario's own). Its columns replace the rope end's of the recorder's row (an
    observable's column of a core series' name is written after the core's)."""

    path: Path
    rope_path: Path
    name: str = "payload_point"

    @property
    def columns(self) -> tuple[Column, ...]:
        return (
            *(
                Column(f"payload_{c}", "m", f"payload centre of mass {c} position", i)
                for i, c in enumerate("xyz")
            ),
            Column("path_error", "m", "distance of the payload's centre from its ideal path", 3),
            Column(
                "rope_end_path_error",
                "m",
                "distance of the rope's bottom node from the scenario's ideal path",
                4,
            ),
        )

    @staticmethod
    def _ideal(path: Path, t: float) -> np.ndarray:
        pos3 = getattr(path, "position3d", None)
        if pos3 is not None:
            return np.asarray(pos3(t), float)
        (x, z), _, _ = path(t)
        return np.array([x, 0.0, z])

    def __call__(self, frame: Frame) -> np.ndarray:
        s, q, _ = _payload(frame)
        t = frame.state.t
        c = s.payload_pose(q)[0]
        rope_end = np.asarray(q[s.i_node : s.i_node + 3], float)
        return np.array(
            [
                *c,
                np.linalg.norm(c - self._ideal(self.path, t)),
                np.linalg.norm(rope_end - self._ideal(self.rope_path, t)),
            ]
        )


def payload_observables(
    spec: PayloadSpec, path: Path | None = None, rope_path: Path | None = None
) -> tuple[Observable, ...]:
    """The observables of a payload run of ``spec`` (the module docstring); with
    ``path`` (the lowered ideal path, ``lowered_path``) and ``rope_path`` (the
    scenario's) the payload's centre is the run's payload point (``PayloadPathPoint``)."""
    obs: tuple[Observable, ...] = (PayloadHook(), PayloadCentre(), BodyAngles("payload"))
    if path is not None and rope_path is not None:
        obs = (PayloadPathPoint(path, rope_path), *obs)
    if spec.hook is not None:
        obs = (*obs, BodyAngles("hook"))
    return (*obs, SlingTensions(len(spec.slings)), PayloadEnergy())
