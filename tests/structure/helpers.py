"""Small model builders shared by the structure tests."""

import numpy as np

from cranedyn.structure.model import StructureModel

FIXED = (1, 1, 1, 1, 1, 1)


def line_model(
    L,
    n,
    sec,
    direction=(1.0, 0.0, 0.0),
    vecxz=(0.0, 0.0, 1.0),
    origin=(0.0, 0.0, 0.0),
    fixed_nodes=(0,),
):
    """A straight member of length L [m] in n equal elements, clamped at the listed nodes."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    X = np.asarray(origin, float) + np.linspace(0.0, L, n + 1)[:, None] * d
    el = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return StructureModel(
        X,
        el,
        [sec.name] * n,
        np.tile(np.asarray(vecxz, float), (n, 1)),
        {sec.name: sec},
        supports=[(k, FIXED) for k in fixed_nodes],
    )
