"""Plausibility limits (system/limits.py): each limit ends a run on the step it is
reached, with the results so far; the stress bound that keeps the check cheap is sound."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)
from cranedyn.system.limits import LimitChecker, LimitReached, PlausibilityLimits

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
M_HOOK = 30440.0 / 9.81  # [kg]
H = 68.0  # track height [m]
G = 9.81


def rigid(trolley, hoist, L0):
    p = CraneParts(RigidTrack(H), ROPE, trolley, hoist, M_HOOK, rule=RemeshRule(1.0))
    return p, RopeMesh.initial(L0, p.rule, round(L0))


def first_exceedance(err, value_of, below: bool):
    """The recorded outputs: the last one reaches the limit, none before it does."""
    states = err.run.states
    vals = [value_of(m, s) for m, s in states]
    last, before = vals[-1], vals[:-1]
    if below:
        assert last < err.limit and all(v >= err.limit for v in before)
    else:
        assert last > err.limit and all(v <= err.limit for v in before)
    assert states[-1][1].t == pytest.approx(err.t)


def test_hook_driven_into_the_ground_ends_on_the_step_it_gets_there():
    # lowering the hook 50 m -> 65 m of rope under a 68 m track; a raised "ground" at
    # z = 5 m is reached when about 63 m are paid out
    p, mesh = rigid(Constant(20.0), ConstantSpeed(50.0, 1.0, ramp=1.0, distance=15.0), 50.0)
    lim = PlausibilityLimits(ground_z=5.0)
    with pytest.raises(LimitReached) as e:
        run(p, mesh, 20.0, 0.05, generalized_alpha(0.8), keep_states=True, limits=lim)
    err = e.value
    assert err.status == "hook-on-ground" and err.limit == 5.0
    first_exceedance(err, lambda m, s: m.rope.positions(m.split(s.q)[1])[-1][2], below=True)
    # the hook is at 68 - L(t) minus the rope's static stretch (~0.2 m): L(t) ~ 63 m
    L = p.rope_length(err.t)[0]
    assert 62.5 < L < 63.1


def test_hook_pulled_into_the_sheave():
    p, mesh = rigid(Constant(20.0), ConstantSpeed(10.0, -1.0, ramp=1.0, distance=8.0), 10.0)
    lim = PlausibilityLimits(min_rope_length=4.0)
    with pytest.raises(LimitReached) as e:
        run(p, mesh, 12.0, 0.05, generalized_alpha(0.8), keep_states=True, limits=lim)
    err = e.value
    assert err.status == "hook-at-sheave"

    def dist(m, s):
        eta, q = m.split(s.q)
        return float(np.linalg.norm(m.rope.positions(q)[-1] - m.trolley_point(s.t, eta)[0]))

    first_exceedance(err, dist, below=True)


def test_rope_strain_at_the_static_start_is_the_hanging_weight_over_EA():
    # closed form: the top of a hanging rope carries the hook and the whole rope, so
    # eps_max = (m_hook + rhoA L) g / EA. The check looks at the nodes and the Gauss
    # points; the top node is where it is largest, so it must find exactly that (up to
    # Newton's tolerance, 1e-8 relative).
    L = 40.0
    p, mesh = rigid(Constant(20.0), Constant(L), L)
    model = CraneModel(p, mesh)
    st = static_start(model)
    eps = LimitChecker(PlausibilityLimits(breaking_strain=1.0), p.structure).max_rope_strain(
        model, st
    )
    expected = (M_HOOK + ROPE.rhoA * L) * G / ROPE.EA
    assert eps == pytest.approx(expected, rel=1e-6)
    # a breaking strain below it: ends at the static start (t = 0), with that state kept
    lim = PlausibilityLimits(breaking_strain=0.9 * expected)
    with pytest.raises(LimitReached) as e:
        run(p, mesh, 1.0, 0.05, generalized_alpha(0.8), state=st, limits=lim)
    assert e.value.status == "rope-overloaded" and e.value.t == 0.0
    assert len(e.value.run.states) == 1 and e.value.value == pytest.approx(expected, rel=1e-6)


def test_rope_overload_during_a_hoisting_acceleration():
    # lifting with an acceleration a adds m a to the rope force: a breaking strain 1 %
    # above the static one is exceeded once the hoist accelerates (a = 1 m/s^2 over the
    # ramp: +10 %), not before
    L = 30.0
    p, mesh = rigid(Constant(20.0), ConstantSpeed(L, -1.0, t_start=1.0, ramp=2.0), L)
    static = (M_HOOK + ROPE.rhoA * L) * G / ROPE.EA
    lim = PlausibilityLimits(breaking_strain=1.01 * static)
    with pytest.raises(LimitReached) as e:
        run(p, mesh, 4.0, 0.02, generalized_alpha(0.8), keep_states=True, limits=lim)
    err = e.value
    assert err.status == "rope-overloaded" and 1.0 < err.t < 3.0
    chk = LimitChecker(lim, p.structure)
    first_exceedance(err, chk.max_rope_strain, below=False)


def test_no_limit_reached_is_todays_run():
    p, mesh = rigid(Constant(20.0), Constant(20.0), 20.0)
    lim = PlausibilityLimits(breaking_strain=0.02, ground_z=0.0, min_rope_length=1.0)
    a = run(p, mesh, 0.5, 0.05, generalized_alpha(0.8), limits=lim)
    b = run(p, mesh, 0.5, 0.05, generalized_alpha(0.8))
    np.testing.assert_array_equal(a.final_state.q, b.final_state.q)


# ---------------------------------------------------------------- the T8063 structure


@pytest.fixture(scope="module")
def t8063_setup():
    from cranedyn.scenario import builtin_scenario
    from cranedyn.scenario.build import build

    return build(builtin_scenario("paper-straight"))


def test_stress_bound_is_never_below_the_exact_peak(t8063_setup):
    """The bound max vm(eta0) + s . |eta - eta0| >= max vm(eta) (seminorm argument in
    limits.py), for random increments of growing size about the self-weight state."""
    st = t8063_setup.parts.structure
    chk = LimitChecker(PlausibilityLimits(yield_stress=345e6), st)
    eta0 = np.array(st.eta_gravity)
    chk.peak_stress(eta0)
    sm, s = chk._stress_data()
    rng = np.random.default_rng(1)
    scale = np.abs(eta0).max()
    for size in (1e-4, 1e-3, 1e-2, 1e-1):
        for _ in range(10):
            eta = eta0 + size * scale * rng.standard_normal(eta0.size)
            exact = float(sm.von_mises(eta).max())
            bound = chk._peak0 + float(s @ np.abs(eta - eta0))
            assert bound >= exact * (1 - 1e-12)  # round-off of the two evaluations only


def test_structure_overload_found_on_its_step_not_an_output_later(t8063_setup):
    """A yield stress between the static and the dynamic peak of paper-straight: the run
    ends on the first step whose exact peak exceeds it (every step is an output here)."""
    su = t8063_setup
    model = CraneModel(su.parts, su.mesh)
    s0 = static_start(model, 0.0, options=su.options)
    chk = LimitChecker(PlausibilityLimits(yield_stress=1.0), su.parts.structure)
    peak0 = chk.peak_stress(model.split(s0.q)[0])
    lim = PlausibilityLimits(yield_stress=peak0 + 2e6)  # 2 MPa above the start
    with pytest.raises(LimitReached) as e:
        run(
            su.parts,
            su.mesh,
            10.0,
            su.scenario.solver.dt,
            su.scheme,
            1,
            su.options,
            state=s0,
            keep_states=True,
            limits=lim,
        )
    err = e.value
    assert err.status == "structure-overloaded" and err.t > 0
    first_exceedance(err, lambda m, s: chk.peak_stress(m.split(s.q)[0]), below=False)


def test_a_1e6_kg_payload_ends_structure_overloaded_at_the_start(tmp_path):
    """Through the Python API (no load-chart check): the static start itself is past
    yield; the run ends there with the start state written, not "completed"."""
    import json

    from cranedyn.runner import run_scenario
    from cranedyn.scenario import builtin_scenario

    sc = builtin_scenario("paper-straight")
    heavy = sc.model_copy(update={"hook": sc.hook.model_copy(update={"payload_mass": 1e6})})
    res = run_scenario(heavy, tmp_path, t_stop=1.0)
    assert res.status == "structure-overloaded" and res.exit_code == 3
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "structure-overloaded" and s["t_end_reached_s"] == 0.0
    kinds = [r["status"] for r in s["limits_reached"]]
    assert kinds[0] == "structure-overloaded" and "rope-overloaded" in kinds  # every one listed
    assert s["limits_reached"][0]["value"] > 345e6
    import xarray as xr

    with xr.open_dataset(tmp_path / "results.nc") as ds:
        assert ds.sizes["time"] == 1 and ds.attrs["status"] == "structure-overloaded"


def test_stress_above_allowable_is_a_warning_not_an_ending(tmp_path):
    """20 t on the hook at 14 m: the peak member stress (~270 MPa by the 1e6 kg case's
    slope) is over the allowable fy/1.5 = 230 MPa, under yield: the run goes on and its
    summary says so."""
    from cranedyn.runner import run_scenario
    from cranedyn.scenario import builtin_scenario

    sc = builtin_scenario("paper-straight")
    sc = sc.model_copy(update={"hook": sc.hook.model_copy(update={"payload_mass": 2e4})})
    res = run_scenario(sc, tmp_path, t_stop=0.2)
    s = res.summary
    assert res.status == "completed" and s["limits_reached"] == []
    assert 230e6 < s["peak_von_mises_Pa"] < 345e6
    assert [w["kind"] for w in s["warnings"]] == ["stress-above-allowable"]
    assert s["warnings"][0]["t_s"] == 0.0


def test_rope_strain_bound_is_never_below_the_strain_at_any_point():
    """The nodal bound of limits.py against |r'| - 1 sampled densely (201 points per
    element) on random, strongly curved and stretched elements."""
    from cranedyn.cable.assembly import gather
    from cranedyn.cable.element import axial_strain
    from cranedyn.system.limits import _rope_strain_bound

    rng = np.random.default_rng(3)
    xi = np.linspace(0.0, 1.0, 201)
    for _ in range(50):
        ne = 5
        l = rng.uniform(0.2, 2.0, ne)
        x = np.concatenate([[0.0], np.cumsum(l)])
        q = np.zeros((ne + 1, 6))
        q[:, 0] = x * (1 + rng.uniform(-0.05, 0.05))
        q[:, 1:3] = rng.normal(0, 0.1, (ne + 1, 2))
        q[:, 3:] = [1.0, 0.0, 0.0] + rng.normal(0, 0.2, (ne + 1, 3))
        q = q.ravel()
        dense = axial_strain(gather(q, ne), l, xi).max()
        assert _rope_strain_bound(q, l) >= dense - 1e-12  # round-off only
