"""A rigid, straight trolley track: the `rigid` structure option (no structural modes).

It offers the part of ``ReducedStructure``'s interface that the coupled crane uses,
with zero modal coordinates, so rope-only studies and cross-checks need no crane model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_NO_MODES = np.zeros((3, 0))  # J and dJ/dx of a track without modes


@dataclass(frozen=True)
class RigidTrack:
    """Track along +x at height ``height`` [m] (y = 0), usable for x in [x_min, x_max] [m]."""

    height: float = 66.5
    x_min: float = 0.0
    x_max: float = 80.0

    n = 0
    n_modes = 0

    def __post_init__(self):
        if not (self.x_max > self.x_min):
            raise ValueError(f"rigid track: x_max = {self.x_max} must exceed x_min = {self.x_min}")

    @property
    def omega(self) -> np.ndarray:
        return np.zeros(0)

    @property
    def zeta(self) -> np.ndarray:
        return np.zeros(0)

    @property
    def f_gravity(self) -> np.ndarray:
        return np.zeros(0)

    @property
    def eta_gravity(self) -> np.ndarray:
        return np.zeros(0)

    def track_jacobian(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if not (self.x_min - 1e-9 <= x <= self.x_max + 1e-9):
            raise ValueError(f"trolley x = {x} m outside the track [{self.x_min}, {self.x_max}] m")
        return np.array([float(x), 0.0, self.height]), np.zeros((3, 0)), np.zeros((3, 0))

    def track_tangent(self, x: float) -> np.ndarray:
        return np.array([1.0, 0.0, 0.0])

    def track_frame(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(X_P, J, dJ/dx, dX_P/dx) at x in one look-up (``protocols.FramedTrack``): the
        values of ``track_jacobian`` and ``track_tangent``, with the one pair of empty
        Jacobians of this track (no modes: nothing to write into them)."""
        if not (self.x_min - 1e-9 <= x <= self.x_max + 1e-9):
            raise ValueError(f"trolley x = {x} m outside the track [{self.x_min}, {self.x_max}] m")
        return (
            np.array([float(x), 0.0, self.height]),
            _NO_MODES,
            _NO_MODES,
            np.array([1.0, 0.0, 0.0]),
        )
