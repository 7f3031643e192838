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
        peak_eps = max(
            peak_eps,
            float(axial_strain(gather(q, m.rope.n_elements), l, np.linspace(0, 1, 7)).max()),
        )
        peak_T = max(peak_T, base.loop.truth["tension"])
        if term or trunc:
            break
    assert trunc and plant.t == pytest.approx(45.0)
    assert peak_eps < breaking
    assert peak_T < sec.EA * breaking


def test_flexible_seed1_slack_step_is_not_a_spurious_root():
    """Flexible T8063 (Ls = 1 m), seed 1: the rope goes slack at t = 19.1 s. Without the
    step energy check (``CraneModel.step_energy_check``) a step that fails at 0.05 s is
    halved and the two steps of 0.025 s from t = 19.15 s converge to a folded rope
    (strain -0.85, 187 kN at the sheave) with 1.1e5 J more energy than the drives put
    in (28 J); the run then raised ConvergenceError at t = 19.32 s. With the check that
    step is rejected and halved again, and the episode passes the slack phase. Bounds:
    over t <= 20.4 s the rope stays within its breaking strain (2 %) and nowhere
    folds (strain > -0.5: a 1 m element is at most half its length; the folded state
    had -0.85); the measured minimum is -3e-3 (docs/crane.md)."""
    env = gymnasium.make("cranedyn/TowerCrane-v0", period=0.2, t_end=20.4)
    env.reset(seed=1)
    env.action_space.seed(1)
    plant = env.unwrapped.loop.plant
    breaking = plant.setup.scenario.rope.breaking_strain
    eps_min, eps_max = math.inf, -math.inf
    while True:
        _, _, term, trunc, _ = env.step(env.action_space.sample())  # raises on failure
        m, s = plant.model, plant.state
        rope = m.rope
        eps = axial_strain(
            gather(m.split(s.q)[1], rope.n_elements),
            rope.material_state(s.t)[3],
            np.array([0.0, 0.5, 1.0]),
        )
        eps_min, eps_max = min(eps_min, eps.min()), max(eps_max, eps.max())
        if term or trunc:
            break
    assert plant.t == pytest.approx(20.4)
    assert eps_max < breaking
    assert eps_min > -0.5
