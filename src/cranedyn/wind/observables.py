"""Wind outputs of a crane run, as recorder observables (``system.observables``):

* ``wind_hook_v{x,y,z}``, ``wind_jib_v{x,y,z}`` [m/s]: the wind velocity at the hook and at
  the rope's top point on the jib (the trolley);
* ``drag_hook_{x,y,z}``, ``drag_rope_{x,y,z}`` [N]: the aerodynamic force on the hook and
  the resultant of the rope's distributed drag (``CableWorkspace.drag``; relative
  velocities, so both include the aerodynamic damping);
* ``drag_structure_{x,y,z}`` [N] (with the structure's wind load): the resultant of the
  member wind loads (``structure.wind.StructureWind.resultant``), inertial frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..system.observables import Column

if TYPE_CHECKING:
    from ..system.observables import Frame


@dataclass(frozen=True)
class WindAt:
    """The wind velocity [m/s] at the rope's node ``node`` (0: top, -1: hook)."""

    name: str
    node: int

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(
            Column(f"{self.name}_v{c}", "m/s", f"wind velocity at {self.name[5:]} {c}", i)
            for i, c in enumerate("xyz")
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        aero = frame.model.rope.aero
        if aero is None:
            return np.zeros(3)
        r = frame.model.rope.positions(frame.q)[self.node]
        return aero.sample(frame.state.t, r[None, :])[0][0]


@dataclass(frozen=True)
class Drag:
    """The drag [N] on the hook (``part = "hook"``) or the rope's resultant ("rope")."""

    name: str
    part: str

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(
            Column(f"{self.name}_{c}", "N", f"aerodynamic drag on the {self.part} {c}", i)
            for i, c in enumerate("xyz")
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        model = frame.model
        if model.rope.aero is None:
            return np.zeros(3)
        d = model.rope.workspace().drag(frame.state.t, frame.q, frame.qd)
        return np.asarray(d[f"{self.part}_force"], float)


@dataclass(frozen=True)
class StructureDrag:
    """The resultant [N] of the structure's member wind loads (inertial frame)."""

    name: str = "drag_structure"

    @property
    def columns(self) -> tuple[Column, ...]:
        return tuple(
            Column(f"{self.name}_{c}", "N", f"wind load on the structure (resultant) {c}", i)
            for i, c in enumerate("xyz")
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        parts = frame.model.parts
        sw = parts.structure_wind
        if sw is None:
            return np.zeros(3)
        t = frame.state.t
        theta = 0.0 if parts.slew_law is None else float(parts.slew_law(t)[0])
        return np.asarray(sw.resultant(t, theta), float)


def wind_observables(structure: bool = False) -> tuple[WindAt | Drag | StructureDrag, ...]:
    """The wind outputs of the module docstring (``structure``: with the structure's)."""
    out: tuple[WindAt | Drag | StructureDrag, ...] = (
        WindAt("wind_hook", -1),
        WindAt("wind_jib", 0),
        Drag("drag_hook", "hook"),
        Drag("drag_rope", "rope"),
    )
    return (*out, StructureDrag()) if structure else out
