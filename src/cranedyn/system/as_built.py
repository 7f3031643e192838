"""The crane as erected: its self-weight deflection built out (plumbed mast, cambered jib).

A real tower crane is erected plumb and its jib is fabricated with a camber, so that
under its own weight (and counterweight) it stands at its nominal geometry. With the
reduced model u = Phi eta about the stress-free geometry X, this means the stress-free
geometry is X - Phi eta_g, where eta_g is the static modal response to gravity. The
wrapper below shifts every point the coupled model looks at by -J eta_g, so that

* the trolley point is r_P = X_P(x) + J(x) (eta - eta_g): at the nominal track under
  self-weight, deflecting further only under the rope's pull and dynamics;
* displacements of named points (jib tip, cab) are measured from the as-built state;
* the dynamics, energies and stresses are untouched (eta still includes the response
  to gravity, so member stresses include self-weight).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..structure.modal import ReducedStructure
    from ..structure.model import StructureModel


class AsBuilt:
    """Wraps a ReducedStructure; see the module docstring. The track and the named
    points' displacements are shifted; the modal terms, stresses and the rest are the
    base structure's (explicit members below, no attribute forwarding)."""

    def __init__(self, structure: ReducedStructure):
        self.base = structure
        self._eta_g = np.asarray(structure.eta_gravity, float)
        self._frame_x: float | None = None  # memo of track_frame (the last x)
        self._frame: tuple = ()
        self._point_rows: dict = {}  # name or node -> J (3, nm) of base.point_jacobian

    # ------------------------------------------- the base structure's, unchanged
    @property
    def model(self) -> StructureModel:
        return self.base.model

    @property
    def Phi(self) -> np.ndarray:
        return self.base.Phi

    @property
    def omega(self) -> np.ndarray:
        return self.base.omega

    @property
    def zeta(self) -> np.ndarray:
        return self.base.zeta

    @property
    def f_gravity(self) -> np.ndarray:
        return self.base.f_gravity

    @property
    def n_modes(self) -> int:
        return self.base.n_modes

    @property
    def g(self) -> float:
        return self.base.g

    @property
    def n(self) -> int:
        return self.base.n

    @property
    def n_static(self) -> int:
        return self.base.n_static

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.base.frequencies_hz

    def stiffness(self) -> np.ndarray:
        return self.base.stiffness()

    def damping(self) -> np.ndarray:
        return self.base.damping()

    @property
    def eta_gravity(self) -> np.ndarray:
        return self.base.eta_gravity

    def modal_force(self, f_full: np.ndarray) -> np.ndarray:
        return self.base.modal_force(f_full)

    def static_response(self, f_modal: np.ndarray) -> np.ndarray:
        return self.base.static_response(f_modal)

    def full_displacement(self, eta: np.ndarray) -> np.ndarray:
        return self.base.full_displacement(eta)

    def point_jacobian(self, name_or_index: str | int) -> tuple[np.ndarray, np.ndarray]:
        return self.base.point_jacobian(name_or_index)

    def stresses(self, eta: np.ndarray, self_weight: float = 1.0) -> Any:
        return self.base.stresses(eta, self_weight)

    def von_mises(self, u_full: np.ndarray, self_weight: float = 1.0) -> Any:
        return self.base.von_mises(u_full, self_weight)

    # ------------------------------------------------------------- as built

    def track_frame(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(X_P, J, dJ/dx, dX_P/dx) at x, shifted to the as-built track (read-only arrays).

        Memoised for the last x: within a time step the rope-length law (through the
        track height z_track(x_T)) and the trolley point ask at the same x_T(t)."""
        x = float(x)
        if self._frame_x != x:
            X, J, dJ, dX = self.base.track_frame(x)
            frame = (X - J @ self._eta_g, J, dJ, dX - dJ @ self._eta_g)
            for a in frame:
                a.flags.writeable = False
            self._frame_x, self._frame = x, frame
        return self._frame

    def track_jacobian(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.track_frame(x)[:3]

    def track_tangent(self, x: float) -> np.ndarray:
        return self.track_frame(x)[3]

    def node_displacement(self, name_or_index: str | int, eta: np.ndarray) -> np.ndarray:
        """Translation (3,) [m] of a point from its as-built (self-weight) position:
        J (eta - eta_g), as ``base.node_displacement`` of eta - eta_g, with the point's
        modal Jacobian J kept (the recorder asks for the same points at every output)."""
        J = self._point_rows.get(name_or_index)
        if J is None:
            J = self._point_rows[name_or_index] = self.base.point_jacobian(name_or_index)[1]
        return J @ (np.asarray(eta, float) - self._eta_g)
