"""What an integrator needs from a mechanical system, and nothing more.

A system has n generalised coordinates q with equations of motion

    M(t) qdd + F(t, q, v) = 0,       F = internal + inertial(ALE) - external forces,

of which some coordinates are prescribed functions of time (eliminated). A system may
also have holonomic constraints Phi(t, q) = 0 (m equations) imposed with Lagrange
multipliers lambda, which add Phi_q^T lambda to the forces (the index-3 DAE of docs/model.md
§4). The integrators in this package see the system only through this protocol, as
OpenSees' integrators see elements only through their residual, tangent and mass.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp


@dataclass(frozen=True)
class Forces:
    """F(t, q, v) [N] with its tangents K = dF/dq [N/m] and C = dF/dv [N s/m] (sparse)."""

    F: np.ndarray
    K: sp.spmatrix
    C: sp.spmatrix


@dataclass(frozen=True)
class Prescribed:
    """Coordinates prescribed at one instant: indices and their values, rates, accelerations."""

    index: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray


@dataclass(frozen=True)
class Constraints:
    """Phi(t, q) (m,) [m], its Jacobian Phi_q (m, n) (sparse) and the acceleration-level
    right-hand side gamma (m,) [m/s^2] with Phi_q qdd = gamma (for consistent initial
    accelerations). The constraints are taken linear in q (Phi_q independent of q), so
    Phi_q^T lambda adds nothing to the tangent; that holds for the trolley constraint.
    """

    phi: np.ndarray
    jac: sp.spmatrix
    gamma: np.ndarray


def constraints_of(system: object, t: float, q: np.ndarray, v: np.ndarray) -> Constraints | None:
    """The system's constraints at (t, q, v), or None for an unconstrained system."""
    fun = getattr(system, "constraints", None)
    return None if fun is None else fun(t, q, v)


class MechanicalSystem(Protocol):
    @property
    def ndof(self) -> int: ...

    def mass(self, t: float) -> sp.spmatrix: ...

    def forces(
        self, t: float, q: np.ndarray, v: np.ndarray, load_factor: float = 1.0
    ) -> Forces: ...

    def prescribed(self, t: float) -> Prescribed: ...

    # optional: def constraints(self, t, q, v) -> Constraints


class Tangent(Protocol):
    """The tangents K = dF/dq, C = dF/dv of one force evaluation, in whatever form the
    step operator keeps them (handed back to ``StepOperator.jacobian``)."""

    def absmax(self) -> float: ...

    # max |K| [N/m]: the round-off floor of the residual test (``newton.force_scale``)


class LinearSolver(Protocol):
    """A factorised (or factorisable) step Jacobian: solve(b) -> x with J x = b."""

    def solve(self, b: np.ndarray) -> np.ndarray: ...


class StepOperator(Protocol):
    """What a system offers for the Newton iterations of one step ending at t.

    The step's equations at the fixed time t in a structured form, with the system's
    own linear solver: ``dynamics.step`` uses it instead of the sparse ``mass`` /
    ``forces`` / ``constraints`` (which define the same equations: the operator gives
    the same residual and Jacobian, only faster). Vectors are full system vectors. The
    residual itself is formed by the integrator (``residual.saddle_residual``).
    """

    def mass_times(self, qdd: np.ndarray) -> np.ndarray: ...  # M(t) qdd

    def forces(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, Tangent]: ...

    # F(t, q, v) and its tangents at (q, v)

    def residual_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray: ...

    # F(t, q, v) without the tangents (a residual check)

    def constraints(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None: ...

    # (Phi (m,), Phi_q (m, n) dense) or None

    def jacobian(self, tangent: Tangent, gp: float, bp: float) -> LinearSolver: ...

    # [[M + gp C + bp K, Phi_q^T], [Phi_q, 0]] with the K, C of ``tangent``

    def saddle_residual(
        self,
        qdd: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        lam: np.ndarray,
        bp: float,
        tangent: bool,
    ) -> tuple[np.ndarray, float, float, Tangent | None] | None: ...

    # the whole step residual [M qdd + F + Phi_q^T lam; Phi / bp] in one call, with
    # max(|F|, |M qdd|), max |q| and (with ``tangent``) the tangents; None where the
    # operator has no such path (``dynamics`` then composes mass_times / forces /
    # constraints)


@runtime_checkable
class StructuredSystem(Protocol):
    """A system that declares its own structured step (``StepOperator``) and linear
    solver: ``dynamics.step`` takes that path when it has no prescribed coordinates
    and no other solver is asked for."""

    def step_operator(self, t: float) -> StepOperator: ...


class ConvergenceError(RuntimeError):
    """Newton did not converge; carries the time and the last residual norm."""

    def __init__(self, message: str, t: float | None = None, residual: float | None = None):
        super().__init__(message)
        self.t = t
        self.residual = residual
        self.last_state: object | None = None  # the state before the failing step (``simulate``)
