"""The per-state memos of the energy check and the recorder on the slewing crane
(``CraneWorkspace``: the energies, the slew torque, the slewing terms' state products):
a value handed out for a state is the value a fresh workspace computes for it, bit for
bit, whatever states were asked for in between (a stale memo would show as a difference)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.motion.profiles import JerkLimited
from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build
from cranedyn.system import CraneModel
from cranedyn.system.simulation import static_start


@pytest.fixture(scope="module")
def slewing_crane():
    su = build(builtin_scenario("paper-straight"))
    slew = JerkLimited(0.0, np.pi / 4, 0.08, 0.02, 0.02, t_start=0.0)
    parts = dataclasses.replace(su.parts, slew_law=slew)
    model = CraneModel(parts, su.mesh)
    return model, static_start(model, 0.0, options=su.options)


def _states(model, s0, k, rng):
    n = model.n_struct
    out = []
    for _ in range(k):
        q, v, qdd = s0.q.copy(), s0.v.copy(), s0.qdd.copy()
        q[:n] += 1e-2 * rng.normal(size=n)
        v[:n] += 1e-2 * rng.normal(size=n)
        v[n:] += 1e-2 * rng.normal(size=v.size - n)
        qdd[:n] += 1e-2 * rng.normal(size=n)
        lam = s0.lam + 1e2 * rng.normal(size=s0.lam.shape)
        out.append(dataclasses.replace(s0, t=2.0, q=q, v=v, qdd=qdd, lam=lam))
    return out


def test_memos_give_a_fresh_workspace_s_values(slewing_crane):
    model, s0 = slewing_crane
    assert model.slew is not None
    states = _states(model, s0, 3, np.random.default_rng(3))
    ws = model.workspace()
    for s in (states[0], states[1], states[0], states[2], states[2], states[1]):
        fresh = model.workspace()
        assert ws.slew_torque(s.t, s.q, s.v, s.lam, s.qdd) == fresh.slew_torque(
            s.t, s.q, s.v, s.lam, s.qdd
        )
        assert ws.energies(s.t, s.q, s.v) == fresh.energies(s.t, s.q, s.v)
        assert ws.drive_power(s.t, s.q, s.v, s.lam, s.qdd) == fresh.drive_power(
            s.t, s.q, s.v, s.lam, s.qdd
        )
    # the same state in new arrays (the memo compares values), and one coordinate moved
    s = states[0]
    same = dataclasses.replace(s, q=s.q.copy(), v=s.v.copy())
    t_ref = model.workspace().slew_torque(s.t, s.q, s.v, s.lam, s.qdd)
    assert ws.slew_torque(same.t, same.q, same.v, same.lam, same.qdd) == t_ref
    moved = same.q.copy()
    moved[0] += 1e-3
    assert ws.slew_torque(s.t, moved, s.v, s.lam, s.qdd) == model.workspace().slew_torque(
        s.t, moved, s.v, s.lam, s.qdd
    )
    assert ws.slew_torque(s.t, moved, s.v, s.lam, s.qdd) != t_ref


def test_shared_products_are_the_products(slewing_crane):
    """kinetic_extra and angular_momentum_rate from ``state_products`` equal their
    own products, bit for bit (the same operations in the same order)."""
    model, _ = slewing_crane
    terms = model.slew
    rng = np.random.default_rng(5)
    n = model.n_struct
    for _ in range(3):
        eta, etad, etadd = (rng.normal(size=n) for _ in range(3))
        p = terms.state_products(eta, etad)
        wd, wdd = rng.normal(), rng.normal()
        assert terms.kinetic_extra(wd, eta, etad, p) == terms.kinetic_extra(wd, eta, etad)
        assert terms.angular_momentum_rate(wd, wdd, eta, etad, etadd, p) == (
            terms.angular_momentum_rate(wd, wdd, eta, etad, etadd)
        )
        # the closed forms of the module docstring, as dense products
        T = wd * etad @ (terms.Gy @ eta + terms.b) + 0.5 * wd**2 * (
            eta @ terms.Pm @ eta + 2 * terms.c @ eta + terms.I_z
        )
        assert terms.kinetic_extra(wd, eta, etad, p) == pytest.approx(T, rel=1e-12)
