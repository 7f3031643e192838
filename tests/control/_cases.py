"""Shared cheap cases for the control tests.

RIGID_TRACK: the built-in scenario on a rigid straight track with a coarse rope
(Ls = 6 m: 10 elements for the 60 m rope) and dt = 0.05 s: the flexible plant then runs
a 45 s case in about a second, and the rigid-pendulum plant in a fraction of that.
CONSTANT_L: the same with the payload path level (rope length constant at 60 m), the
trolley running 14 m -> 34 m (motion 1 s .. 24 s): the case of the textbook shaper
theory (a linear pendulum of constant frequency).
"""

import numpy as np

G = 9.81
RIGID_TRACK = {"structure.model": "rigid", "rope.element_length": 6.0, "solver.dt": 0.05}
CONSTANT_L = dict(RIGID_TRACK, **{"motion.path.end": [34.0, -60.0], "scenario.t_end": 60.0})


def linear_residual(drive, L, omega, t0, t1):
    """Residual sway amplitude [rad] of the linear constant-length pendulum
    L th'' + g th = -a(t) driven from rest by the drive's acceleration law on [t0, t1]:
    |int a e^{i w s} ds| / (L w), exact for a piecewise-constant acceleration (the
    drive's segments here are all constant-acceleration ones)."""
    segs = drive.segments
    acc = 0j
    for i, s in enumerate(segs):
        a, b = max(s.t0, t0), min(segs[i + 1].t0 if i + 1 < len(segs) else t1, t1)
        if b <= a:
            continue
        assert s.kind == "acc"
        acc += s.a * (np.exp(1j * omega * b) - np.exp(1j * omega * a)) / (1j * omega)
    return abs(acc) / (L * omega)


def max_linear_residual(drive, L, omega, t_from, t_to, n=200):
    """max over t in [t_from, t_to] of the linear residual accumulated on [0, t]."""
    return max(linear_residual(drive, L, omega, 0.0, t) for t in np.linspace(t_from, t_to, n))


def zero_crossings(t, y):
    """Times of the sign changes of y (linear interpolation)."""
    t, y = np.asarray(t), np.asarray(y)
    i = np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def mean_period(t, y):
    z = zero_crossings(t, y)
    return 2.0 * float(np.mean(np.diff(z))), z


__all__ = [
    "CONSTANT_L",
    "RIGID_TRACK",
    "G",
    "linear_residual",
    "max_linear_residual",
    "mean_period",
    "zero_crossings",
]
