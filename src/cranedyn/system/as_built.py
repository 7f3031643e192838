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

import numpy as np


class AsBuilt:
    """Wraps a ReducedStructure; see the module docstring. Everything else is delegated."""

    def __init__(self, structure):
        self.base = structure
        self._eta_g = np.asarray(structure.eta_gravity, float)
        self._frame_x, self._frame = None, None  # memo of track_frame
        self._point_rows = {}  # name or node -> J (3, nm) of base.point_jacobian

    def __getattr__(self, name):
        return getattr(self.base, name)

    def track_frame(self, x: float):
        """(X_P, J, dJ/dx, dX_P/dx) at x, shifted to the as-built track (read-only arrays).

        Memoised for the last x: within a time step the rope-length law (through the
        track height z_track(x_T)) and the trolley point ask at the same x_T(t)."""
        x = float(x)
        if self._frame_x != x:
            X, J, dJ = self.base.track_jacobian(x)
            frame = (X - J @ self._eta_g, J, dJ, self.base.track_tangent(x) - dJ @ self._eta_g)
            for a in frame:
                a.flags.writeable = False
            self._frame_x, self._frame = x, frame
        return self._frame

    def track_jacobian(self, x: float):
        return self.track_frame(x)[:3]

    def track_tangent(self, x: float) -> np.ndarray:
        return self.track_frame(x)[3]

    def node_displacement(self, name_or_index, eta: np.ndarray) -> np.ndarray:
        """Translation (3,) [m] of a point from its as-built (self-weight) position:
        J (eta - eta_g), as ``base.node_displacement`` of eta - eta_g, with the point's
        modal Jacobian J kept (the recorder asks for the same points at every output)."""
        J = self._point_rows.get(name_or_index)
        if J is None:
            J = self._point_rows[name_or_index] = self.base.point_jacobian(name_or_index)[1]
        return J @ (np.asarray(eta, float) - self._eta_g)
