"""bench/rmse_study.py's rigid pendulum against the closed form of the linear pendulum,
and its crossing finder."""

from __future__ import annotations

import importlib
import math
import os
import pathlib
import sys

import numpy as np
import pytest

from cranedyn.constants import G
from cranedyn.motion import Constant, Trapezoidal
from cranedyn.motion.paths import DrivesPath

_BENCH = str(pathlib.Path(__file__).resolve().parents[2] / "bench")
_environ = dict(os.environ)
sys.path.insert(0, _BENCH)
rmse_study = importlib.import_module("rmse_study")
# bench/_common.py pins the thread pools through the environment, and bench/ holds
# scripts, not a package: keep both out of the rest of the test session
sys.path.remove(_BENCH)
os.environ.clear()
os.environ.update(_environ)


def test_rigid_run_against_the_linear_pendulum():
    """A 50 m rope under a slow trapezoidal trolley move (v = 1 cm/s: angles below
    5e-4 rad) against the linear pendulum theta'' + w^2 theta = -x''/L: with x'' = a on
    [t0, t0 + Ta], 0 in the cruise and -a on the stop ramp,
    theta = -(a / g) sum_k s_k (1 - cos w (t - t_k)) over the acceleration switches
    t_k passed (s_k = +1, -1, -1, +1). The payload's x - x_T = L sin(theta) is held to
    1e-6 of its peak: the linearisation's largest error is the pendulum's amplitude-
    dependent frequency, a phase drift theta^2/16 * w t = 3.5e-7 over the 60 s; the
    ODE's tolerances (rtol 1e-10, atol 1e-12 rad) add < 1e-8 m. Measured: 1.2e-7."""
    L, v, a = 50.0, 0.01, 0.002  # m, m/s, m/s^2
    trolley = Trapezoidal(14.0, 14.3, v, a, t_start=1.0)
    rope = Constant(L)
    path = DrivesPath(trolley, rope, rmse_study.Z_TRACK)
    t_end = 60.0
    run = rmse_study.rigid_run(trolley, rope, path, t_end, trolley.breakpoints)
    t = run["t"]
    w = math.sqrt(G / L)
    t0, t1, t2, t3 = trolley.breakpoints
    theta = np.zeros_like(t)
    for tk, sk in ((t0, 1), (t1, -1), (t2, -1), (t3, 1)):
        on = t > tk
        theta[on] -= (a / G) * sk * (1 - np.cos(w * (t[on] - tk)))
    dx = run["actual"][:, 0] - trolley.sample(t)[0]
    ref = L * np.sin(theta)
    assert np.abs(ref).max() > 5e-3  # a swing worth comparing (~1 cm)
    np.testing.assert_allclose(dx, ref, rtol=0, atol=1e-6 * np.abs(ref).max())


def test_crossings():
    """The piecewise-linear crossings of a sampled sine with a level."""
    x = np.linspace(0.0, 2 * math.pi, 2001)
    got = rmse_study.crossings(x, np.sin(x), 0.5)
    assert got == pytest.approx([math.pi / 6, 5 * math.pi / 6], abs=1e-6)
