"""Trolley travel on the reeved crane leaves the hook height unchanged (docs/hoisting.md §1):
the in-run lengthens by what the out-run loses, so at a constant winch pay-out the falls
keep their length."""

import numpy as np
import pytest

from cranedyn.integrate import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import run, static_start
from cranedyn.system.reeving import RopePath

from .test_reeved_statics_and_bounce import H, reeved


def _travel(path):
    n, L, x0, v = 4, 30.0, 20.0, 0.5
    trolley = ConstantSpeed(x0, v, t_start=1.0, ramp=4.0)
    rv0, _, _ = reeved(n, L, path=path)
    W = rv0.payout(L, x0)  # the winch holds its pay-out [m]
    hoist = rv0.fall_length_law(Constant(W), trolley)
    _rv, p, model = reeved(n, L, trolley=trolley, hoist=hoist, path=path)
    r = run(p, model.mesh, 24.0, 0.02, generalized_alpha(0.9), state=static_start(model),
            output_every=5)  # fmt: skip
    t = np.array([s.t for _, s in r.states])
    hook = np.array([m.rope.positions(s.q)[-1] for m, s in r.states])
    xT = np.array([trolley(ti)[0] for ti in t])
    return t, hook, xT, L


def test_constant_speed_trolley_leaves_the_hook_height_unchanged():
    _t, hook, xT, _L = _travel(RopePath())
    assert xT[-1] - xT[0] > 9.0  # it travelled 10 m
    z0 = hook[0, 2]
    # the swing (theta up to 0.026 rad) lifts the hook by L (1 - cos theta), up to 1.0 cm;
    # what is left is the change of the stretch with the swing's tension, ~ theta^2 x the
    # static stretch (0.10 m): 7e-5 m (measured 9.2e-5 m). Bound 3e-4 m, against the
    # 2 dx / n = 5 m of the wrong path below
    theta = np.arcsin((hook[:, 0] - xT) / (H - hook[:, 2]))
    lift = (H - hook[:, 2]) * (1 - np.cos(theta))
    assert np.max(np.abs(theta)) > 0.005  # it did swing
    assert np.max(np.abs(hook[:, 2] - lift - z0)) < 3e-4


def test_path_with_both_runs_towards_the_jib_head_lowers_the_hook_by_2dx_over_n():
    # the literal path: winch -> jib-head sheave -> trolley -> falls -> trolley ->
    # dead end at the jib head: both runs shorten by dx, the falls gain 2 dx / n
    _t, hook, xT, _L = _travel(RopePath(both_runs_to_head=True))
    drop = hook[0, 2] - hook[-1, 2]
    assert drop == pytest.approx(2 * (xT[-1] - xT[0]) / 4, rel=2e-3)
