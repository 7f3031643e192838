"""The remesher's "nothing to do" kept while the workspace hands out the same material
state (a rope of constant length; docs/performance.md, "energy helper"): the skipped
look-up must be one whose answer could not have changed."""

from dataclasses import replace

import cranedyn.system.simulation as simulation
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import static_start

from ..cable.test_rope_fast_step import crane_workspace


def _crane(length_law):
    ws = crane_workspace(length_law)
    return ws, static_start(ws)


def test_constant_rope_asks_once_and_a_hoisted_one_every_time(monkeypatch):
    calls = []
    real = simulation.remesh_top_block
    monkeypatch.setattr(simulation, "remesh_top_block", lambda *a: calls.append(a[-1]) or real(*a))
    ws, st = _crane(Constant(12.0))
    r = simulation.Remesher()
    for t in (0.1, 0.2, 0.3):
        s = replace(st, t=t)
        m, s_out = r(ws, s)
        assert m is ws and s_out is s
    assert len(calls) == 1 and r.events == []
    # a new workspace (as after a remesh) is asked again
    ws2, _ = _crane(Constant(12.0))
    r(ws2, st)
    assert len(calls) == 2
    # a hoisted rope's top node moves: a new material state at every t, asked every time;
    # paying out 0.5 m/s over 3 s grows the 1 m top element past the split length
    ws, st = _crane(ConstantSpeed(12.0, 0.5))
    calls.clear()
    r = simulation.Remesher()
    t = 0.0
    for _ in range(60):
        t += 0.05
        ws, st = r(ws, replace(st, t=t))
    assert len(calls) >= 60 and r.events and r.events[0].kind == "split"
