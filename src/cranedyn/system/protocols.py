"""What the coupled crane needs from its parts, declared (checked by mypy).

``TrackStructure``: the structure the trolley runs on, in modal coordinates eta (n,):
``ReducedStructure`` (structure/modal.py), ``AsBuilt`` (its self-weight built out) and
``RigidTrack`` (no modes) provide it. ``DriveLaw``: a drive's motion law t -> (value,
rate, acceleration) (SI), as the trolley and hoist laws of ``CraneParts`` are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

# t [s] -> (x, x', x'') of a drive (trolley position [m], free rope length [m], ...)
DriveLaw = Callable[[float], tuple[float, float, float]]


class TrackStructure(Protocol):
    """The structure as the crane sees it: modal terms and the trolley track.

    n: modal coordinates; omega [rad/s], zeta [-], f_gravity (n,) (modal gravity load),
    eta_gravity (n,) (static response to gravity); track_jacobian(x) -> (X_P (3,) [m],
    J (3, n), dJ/dx (3, n)) and track_tangent(x) -> dX_P/dx (3,) at the track
    coordinate x [m]."""

    @property
    def n(self) -> int: ...

    @property
    def omega(self) -> np.ndarray: ...

    @property
    def zeta(self) -> np.ndarray: ...

    @property
    def f_gravity(self) -> np.ndarray: ...

    @property
    def eta_gravity(self) -> np.ndarray: ...

    def track_jacobian(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...

    def track_tangent(self, x: float) -> np.ndarray: ...


@runtime_checkable
class FramedTrack(Protocol):
    """A track that gives X_P, J, dJ/dx and dX_P/dx in one look-up (``track_frame``)."""

    def track_frame(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]: ...


_FRAMED: dict[type, bool] = {}  # class -> provides track_frame


def track_frame(
    structure: TrackStructure, x: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(X_P, J, dJ/dx, dX_P/dx) of the structure's track at x [m]."""
    cls = type(structure)
    framed = _FRAMED.get(cls)
    if framed is None:  # a runtime protocol check is slow: once per class
        framed = _FRAMED[cls] = isinstance(structure, FramedTrack)
    if framed:  # all four in one go (fewer track look-ups)
        return structure.track_frame(x)  # type: ignore[attr-defined]
    X, J, dJ = structure.track_jacobian(x)
    return X, J, dJ, structure.track_tangent(x)
