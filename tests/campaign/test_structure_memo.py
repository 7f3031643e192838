"""The in-process structure memo of campaign workers (scenario.build.memoize_structures):
one reduced T8063 per process, and the same numbers as without it."""

import numpy as np
import pytest

from cranedyn.campaign.case import _digest_series
from cranedyn.control import ClosedLoop, OpenLoop
from cranedyn.scenario import build as build_mod


def _run():
    loop = ClosedLoop.from_scenario(
        "paper-straight", 0.1, "flexible", overrides={"rope.element_length": 6.0}, t_end=0.3
    )
    res = loop.run(OpenLoop())
    return loop.plant.setup.parts.structure, _digest_series(res.series), res.summary


@pytest.mark.slow  # builds the T8063 modes (fresh test cache) and runs it 3x: 20-40 s here
def test_memo_shares_the_structure_and_keeps_the_numbers():
    try:
        build_mod.memoize_structures(False)
        s_off, d_off, sum_off = _run()
        build_mod.memoize_structures(True)
        s1, d1, sum1 = _run()
        s2, d2, sum2 = _run()  # the second case reuses the first one's structure objects
    finally:
        build_mod.memoize_structures(False)
    assert s1 is s2 and s1 is not s_off  # one as-built T8063 per process
    assert s1.base is s2.base
    # bit-identical: the series' SHA-256 and the stresses (the shared stress map)
    assert d_off == d1 == d2
    assert sum_off["peak_stress"] == sum1["peak_stress"] == sum2["peak_stress"]
    assert np.isfinite(sum1["peak_stress"])
