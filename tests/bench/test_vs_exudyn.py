"""bench/vs_exudyn.py models the same rope pendulum as cranedyn (skipped without the
optional ``bench`` extra, exudyn)."""

from __future__ import annotations

import importlib
import os
import pathlib
import sys

import numpy as np
import pytest

pytest.importorskip("exudyn")
_BENCH = str(pathlib.Path(__file__).resolve().parents[2] / "bench")
_environ = dict(os.environ)
sys.path.insert(0, _BENCH)
vs_exudyn = importlib.import_module("vs_exudyn")
# bench/_common.py pins the thread pools through the environment, and bench/ holds
# scripts, not a package: keep both out of the rest of the test session
sys.path.remove(_BENCH)
os.environ.clear()
os.environ.update(_environ)


def test_static_state_agrees() -> None:
    """Hook position and top force of the static start: the same equations, so equal to
    round-off (the top force also equals the weight of hook and rope)."""
    h_o, lam_o = vs_exudyn.ours_static()
    h_e, lam_e = vs_exudyn.exudyn_static()
    assert np.abs(h_o - h_e).max() < 1e-9
    w = (vs_exudyn.rope_pendulum.M_HOOK + vs_exudyn.rope_pendulum.ROPE.rhoA * 60.0) * vs_exudyn.G
    assert abs(np.linalg.norm(lam_o) - w) < 1e-9 * w
    assert abs(np.linalg.norm(lam_e) - w) < 1e-9 * w


def test_trajectories_agree() -> None:
    """2 s of the moving trolley at dt = 5e-3: the hooks agree to far below the time
    error (6e-6 m over 20 s). The references (dt/16) agree to 4e-12 m over 20 s; at dt
    the two Newton tolerances (ours 1e-10 m, Exudyn relative 1e-8) leave them 1.8e-10 m
    apart (measured); 1e-8 m bounds that with margin."""
    t_end = 2.0
    _, _, t, x = vs_exudyn.ours(t_end, vs_exudyn.DT)
    _, h_o = vs_exudyn.on_grid(t, x, t_end)
    *_, t, x = vs_exudyn.exudyn_run(t_end, vs_exudyn.DT)
    _, h_e = vs_exudyn.on_grid(t, x, t_end)
    assert np.abs(h_o[-1] - h_o[0]).max() > 1e-2  # the hook moved (33 mm)
    assert vs_exudyn.errors(h_o, h_e)[0] < 1e-8
