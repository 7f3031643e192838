"""Regression of issue 11: random actions on the rigid quick variant of the env
(``bench/random_actions.py --quick``) no longer reach impossible rope states.

Seeds 3 and 6 are the two of eight that, with the linear axial law (a rope that pushes),
ended with 9.6-9.9 MN at the sheave, strains of -0.79 .. +1.94 and the hook above the
track: when the undamped axial hook bounce drove the rope into compression, Newton's
first iterate left the predictor for a folded state and converged to a spurious root of
the step equations (docs/crane.md, "Random actions: root cause"). Bound: the rope's own
failure limit, rope.breaking_strain = 2 % (T < EA x 2 % = 314 kN = 10 hook weights);
the measured peaks with the tension-only law are 66 and 83 kN (2.2 and 2.7 hook
weights: slack-and-snatch of the undamped axial mode, which random hoist accelerations
pump; no tighter a-priori bound exists without rope damping).
"""

import math

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import cranedyn.control  # noqa: E402,F401  (registers the env id)
from cranedyn.cable.assembly import gather  # noqa: E402
from cranedyn.cable.element import axial_strain  # noqa: E402

QUICK = {"structure.model": "rigid", "rope.element_length": 6.0}


@pytest.mark.parametrize("seed", [3, 6])
def test_random_actions_stay_physical(seed):
    env = gymnasium.make("cranedyn/TowerCrane-v0", period=0.2, overrides=QUICK)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    base = env.unwrapped
    plant = base.loop.plant
    sec = plant.setup.parts.section
    breaking = plant.setup.scenario.rope.breaking_strain
    peak_T, peak_eps = 0.0, -math.inf
    while True:
        _, _, term, trunc, _ = env.step(env.action_space.sample())  # raises on failure
        m, s = plant.model, plant.state
        _, q = m.split(s.q)
        l = m.rope.material_state(plant.t)[3]
        peak_eps = max(peak_eps, float(axial_strain(gather(q, m.rope.n_elements), l,
                                                    np.linspace(0, 1, 7)).max()))
        peak_T = max(peak_T, base.loop.truth["tension"])
        if term or trunc:
            break
    assert trunc and plant.t == pytest.approx(45.0)
    assert peak_eps < breaking
    assert peak_T < sec.EA * breaking
