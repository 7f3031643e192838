"""The coupled crane: structure + hoisting rope + trolley constraint (docs/model.md §2, §4, §5)."""

from .crane import CraneModel, CraneParts, CraneWorkspace
from .rope import RemeshRule, RopeMesh
from .simulation import CraneRun, run, static_start
from .track import RigidTrack

__all__ = [
    "CraneModel",
    "CraneParts",
    "CraneRun",
    "CraneWorkspace",
    "RemeshRule",
    "RigidTrack",
    "RopeMesh",
    "run",
    "static_start",
]
