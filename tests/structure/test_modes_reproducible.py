"""The modes of one model are the same numbers every time they are computed: ARPACK's
default start vector is random and advances from call to call, so without a fixed one
two builds of the same structure (a fresh cache, another worker) give modes that differ
at round-off, and a degenerate pair (a square section's two bending planes) in an
arbitrary basis; every run's last digits would then depend on which build it read."""

import numpy as np

from cranedyn.structure.sections import box
from cranedyn.structure.solve import modes

from .helpers import line_model


def test_modes_of_the_same_model_are_bitwise_equal_from_call_to_call():
    sec = box("sq", 0.4, 0.4, 0.01)  # Iy = Iz: degenerate bending pairs
    m = line_model(20.0, 60, sec)  # 360 free DOFs: the sparse (ARPACK) branch
    assert len(m.free_dofs()) > 300
    runs = [modes(m, 12) for _ in range(3)]
    for w, phi in runs[1:]:
        assert np.array_equal(w, runs[0][0])
        assert np.array_equal(phi, runs[0][1])
