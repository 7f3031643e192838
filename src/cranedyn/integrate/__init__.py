"""Time integration and nonlinear solution: schemes, Newton, statics (docs/model.md §5)."""

from .dynamics import State, consistent_state, simulate, step
from .newton import NewtonOptions
from .scheme import AlphaScheme, generalized_alpha, newmark
from .static import solve_static
from .system import Constraints, ConvergenceError, Forces, MechanicalSystem, Prescribed

__all__ = [
    "AlphaScheme",
    "Constraints",
    "ConvergenceError",
    "Forces",
    "MechanicalSystem",
    "NewtonOptions",
    "Prescribed",
    "State",
    "consistent_state",
    "generalized_alpha",
    "newmark",
    "simulate",
    "solve_static",
    "step",
]
