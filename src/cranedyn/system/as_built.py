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

    def __getattr__(self, name):
        return getattr(self.base, name)

    def track_jacobian(self, x: float):
        X, J, dJ = self.base.track_jacobian(x)
        return X - J @ self._eta_g, J, dJ

    def track_tangent(self, x: float) -> np.ndarray:
        _, _, dJ = self.base.track_jacobian(x)
        return self.base.track_tangent(x) - dJ @ self._eta_g

    def track_frame(self, x: float):
        """(X_P, J, dJ/dx, dX_P/dx) at x: ``track_jacobian`` and ``track_tangent`` together."""
        X, J, dJ = self.base.track_jacobian(x)
        return X - J @ self._eta_g, J, dJ, self.base.track_tangent(x) - dJ @ self._eta_g

    def node_displacement(self, name_or_index, eta: np.ndarray) -> np.ndarray:
        """Translation (3,) [m] of a point from its as-built (self-weight) position."""
        return self.base.node_displacement(name_or_index, np.asarray(eta, float) - self._eta_g)
