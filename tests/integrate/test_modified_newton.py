"""Modified Newton (``NewtonOptions.reuse_jacobian``, the time stepper's default): the
converged states are the full-Newton ones to the convergence tolerance, the Jacobian
is reused (and formed anew where it must be), and a stale Jacobian cannot make a
solve fail that full Newton would converge."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.newton import JacobianCache, NewtonOptions, newton
from cranedyn.motion.profiles import ConstantSpeed
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)

# the bound below is in units of tol_q: this test checks the Newton error itself, so it
# sets the tolerance it was written for (not the time stepper's default)
FULL = NewtonOptions(tol_q=1e-10, reuse_jacobian=False)
MODIFIED = NewtonOptions(tol_q=1e-10, reuse_jacobian=True)


def hoisting_crane():
    """Rigid track, 20 m of rope in 2 m elements reeled in at 1 m/s while the trolley
    runs out at 1 m/s: merges every 2 s, so the mesh (the system) changes under Newton."""
    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    parts = CraneParts(
        RigidTrack(66.5),
        rope,
        ConstantSpeed(14.0, 1.0, ramp=2.0),
        ConstantSpeed(20.0, -1.0, ramp=2.0),
        3000.0,
        rule=RemeshRule(2.0),
    )
    mesh = RopeMesh.initial(20.0, parts.rule)
    return parts, mesh, static_start(CraneModel(parts, mesh))


@pytest.fixture(scope="module")
def both_runs():
    parts, mesh, st = hoisting_crane()
    return [
        run(parts, mesh, 6.0, 0.01, generalized_alpha(0.8), output_every=10, state=st, options=o)
        for o in (FULL, MODIFIED)
    ]


def test_modified_newton_gives_the_full_newton_trajectory(both_runs):
    full, mod = both_runs
    assert len(full.events) == len(mod.events) >= 2  # merges happened in both
    assert [e.t for e in full.events] == [e.t for e in mod.events]
    # Each step leaves both variants within tol_q = 1e-10 m of the step's solution (full
    # Newton: the last update is below tol_q and converging quadratically; modified: its
    # contraction bound is, ``newton._modified_newton``); the difference a step leaves is
    # carried, not amplified (the scheme is stable), over 600 steps: <= 600 tol_q = 6e-8 m.
    # (Measured: 1.4e-9 m.)
    worst = 0.0
    for (mf, sf), (mm, sm) in zip(full.states, mod.states):
        assert mf.mesh == mm.mesh
        worst = max(worst, np.abs(mf.rope.positions(sf.q) - mm.rope.positions(sm.q)).max())
    assert worst <= 600 * FULL.tol_q


def test_modified_newton_reuses_the_jacobian(both_runs):
    full, mod = both_runs
    assert full.stats.jacobians >= full.stats.steps  # one per iteration, at least one a step
    # reused across steps: formed anew after each remesh (a new system) and when the
    # updates stop contracting (the top element's length changes at every step here, so
    # that is about every third step), far fewer than full Newton's
    assert len(mod.events) < mod.stats.jacobians < full.stats.jacobians / 2


def test_cache_key_is_the_system_and_the_step_size():
    cache, system = JacobianCache(), object()
    cache.put(system, 0.01, "J")
    assert cache.get(system, 0.01 * (1 + 1e-12)) == "J"  # t_(n+1) - t_n, last-bit changes
    assert cache.get(system, 0.005) is None  # a halved step
    assert cache.get(object(), 0.01) is None  # a remeshed rope: a new system
    assert cache.evaluations == 1


class _Dense:
    def __init__(self, J):
        self.J = np.atleast_2d(J)

    def solve(self, b):
        return np.linalg.solve(self.J, b)


def test_a_stale_jacobian_is_replaced_and_the_solve_converges():
    # R(x) = x^3 + x - 10 (root x = 2), started at 3 with a cached Jacobian of the wrong
    # sign: its first update moves away from the root, the update after grows, and the
    # solve must form a fresh Jacobian there and converge with the same test as full Newton.
    def R(x):
        return np.array([x[0] ** 3 + x[0] - 10.0])

    def evaluate(x):
        return R(x), _Dense(3 * x[0] ** 2 + 1), 10.0

    def residual(x):
        return R(x), 10.0

    opts = NewtonOptions(tol_q=1e-12, reuse_jacobian=True)
    cache, system = JacobianCache(), object()
    cache.put(system, 1.0, _Dense(-5.0))
    x, rep = newton(
        evaluate,
        np.array([3.0]),
        lambda dx: abs(dx[0]),
        opts,
        solve=lambda J, b: J.solve(b),
        residual=residual,
        reuse=(cache, system, 1.0),
    )
    assert x[0] == pytest.approx(2.0, abs=1e-12)
    assert rep.jacobians >= 1 and cache.evaluations == 1 + rep.jacobians
    xf, _ = newton(
        evaluate,
        np.array([3.0]),
        lambda dx: abs(dx[0]),
        NewtonOptions(tol_q=1e-12, reuse_jacobian=False),
        solve=lambda J, b: J.solve(b),
        residual=residual,
    )
    assert abs(x[0] - xf[0]) <= 1e-12


def test_failing_carry_over_backs_off_to_fresh_starts():
    from cranedyn.integrate.newton import MAX_FRESH_STARTS

    cache = JacobianCache()
    runs = []
    for _ in range(7):  # consecutive steps whose carried-over Jacobian had to be renewed
        cache.carried_over(renewed=True)
        runs.append(cache.fresh_starts)
    assert runs == [1, 2, 4, 8, 16, 32, 32] and MAX_FRESH_STARTS == 32
    cache.carried_over(renewed=False)  # carried over and converged on it: back to reuse
    assert cache.backoff == 0
    cache.carried_over(renewed=True)
    assert cache.fresh_starts == 1
