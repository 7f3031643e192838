"""The ALE-ANCF cable element and standalone cable problems (docs/model.md §1)."""

from .element import Quadrature, elastic_forces
from .model import Cable, CableModel, CableResult, CableWorkspace, constant_motion
from .section import CableSection

__all__ = [
    "Cable",
    "CableModel",
    "CableResult",
    "CableSection",
    "CableWorkspace",
    "Quadrature",
    "constant_motion",
    "elastic_forces",
]
