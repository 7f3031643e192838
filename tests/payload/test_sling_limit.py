"""The slings' breaking load (issue 14): the plausibility limit ``sling-overloaded``
(``system.limits.sling_overloaded``, checked by ``PayloadLimitChecker`` after every step),
and its scenario keys (``[[payload.slings]] breaking_load``, ``payload.sling_breaking_strain``);
the working load limit below it, watched at every step without stopping
(``system.limits.SlingWatch``; ``[[payload.slings]] working_load_limit``,
``payload.sling_design_factor``)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.integrate import generalized_alpha
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.payload import payload_spec
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.system.limits import PlausibilityLimits, SlingWatch, sling_overloaded
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling, run_payload
from cranedyn.system.payload_loop import run_with_payload

from . import rig
from .test_payload_ground import pick_and_place

M = 2000.0
BODY = RigidBody.box(M, (2.0, 0.6, 0.6))
# two 2 m slings from the point hook to +-0.9 m: each at alpha to the vertical
SLINGS = (Sling((-0.9, 0.0, 0.3), 2.0, 5e7), Sling((0.9, 0.0, 0.3), 2.0, 5e7))
COS_A = np.sqrt(2.0**2 - 0.9**2) / 2.0
DT, T_END = 0.02, 1.5


def _with_breaking(load: float | None) -> PayloadSpec:
    return PayloadSpec(BODY, tuple(dataclasses.replace(s, breaking_load=load) for s in SLINGS))


def _swing(spec: PayloadSpec):
    """The rig's 5 m rope with its 1 t hook and the payload, set swinging in the x-z
    plane (0.3 rad/s about y), from the static state."""
    sys_ = rig.system(5.0, 1000.0, spec)
    st = sys_.static_start()
    return sys_, st, rig.swing_state(sys_, st, np.array([0.0, 0.3, 0.0]), [np.zeros(3)])


def test_static_sling_tension_is_the_closed_form():
    # each of two symmetric slings carries m g / (2 cos alpha); the slings' stretch
    # (T / EA ~ 2e-4) turns them by ~2e-4 rad, so the closed form holds to ~1e-4 relative
    sys_, st, _ = _swing(_with_breaking(None))
    T = sys_.sling_tensions(st.q)
    np.testing.assert_allclose(T, M * rig.G / (2.0 * COS_A), rtol=1e-3)


def test_a_swing_whose_tension_peak_crosses_the_breaking_load_stops_there():
    # the free swing (no breaking load) gives the tension history; with the breaking
    # load set between the static tension and the swing's peak, the run must stop on
    # the first output step whose tension exceeds it, with that tension as its value
    sys_, st, s0 = _swing(_with_breaking(None))
    T_static = float(sys_.sling_tensions(st.q).max())
    free = run_payload(sys_.crane, sys_.spec, T_END, DT, generalized_alpha(0.8), state=s0)
    T = free.sling_tension.max(axis=1)
    peak = float(T.max())
    assert peak > 1.02 * T_static  # the centripetal part m v^2 / l: ~ +4 % here
    limit = 0.5 * (T_static + peak)
    first = int(np.argmax(limit < T))
    assert first > 0 and np.all(T[:first] <= limit)

    spec = _with_breaking(limit)
    sys_b, _, s0b = _swing(spec)
    e = rig.run_to_limit(sys_b, s0b, T_END, DT, PlausibilityLimits())
    assert e.status == "sling-overloaded" and e.limit == limit
    assert e.t == pytest.approx(free.t[first], abs=1e-9)
    # the same state: the same tension, to the round-off of the two code paths
    assert e.value == pytest.approx(T[first], rel=1e-9)
    assert e.message.startswith("sling ") and "breaking load" in e.message


def test_the_check_lists_every_overloaded_sling_most_loaded_first():
    r = sling_overloaded(2.0, np.array([10e3, 30e3, np.nan, 5e3]), [20e3, 25e3, 1e3, None])
    # sling 0 holds (10 < 20 kN), sling 3 is not checked; the NaN one counts as the
    # most loaded, then sling 1 at 30 / 25 = 1.2 of its load
    assert [x.message.split()[1] for x in r] == ["2", "1"]
    assert r[1].value == 30e3 and r[1].limit == 25e3 and r[1].status == "sling-overloaded"
    assert sling_overloaded(0.0, np.array([1.0, 2.0]), [None, None]) == []


def spec(extra_first: str = "", extra_payload: str = "") -> PayloadSpec | None:
    """The payload of pick-and-place with two slings, with extra keys in the first
    [[payload.slings]] table and in [payload]."""
    t = pick_and_place(np.hypot(0.5, 0.3), site=False)
    t = t.replace("mass = 3000.0\n", "mass = 3000.0\n" + extra_payload, 1)
    t = t.replace("[[payload.slings]]\n", "[[payload.slings]]\n" + extra_first, 1)
    return payload_spec(load_scenario_text(t))


def test_scenario_breaking_loads():
    s = spec()
    assert [x.breaking_load for x in s.slings] == [pytest.approx(5e7 * 0.02)] * 2
    s = spec("breaking_load = 2.5e5\n", "sling_breaking_strain = 0.01\n")
    assert [x.breaking_load for x in s.slings] == [2.5e5, pytest.approx(5e7 * 0.01)]
    with pytest.raises(ScenarioError, match=r"breaking_load.*1e\+?0?2 \.\. 1e\+?0?9|1e2 \.\. 1e9"):
        spec("breaking_load = -1.0\n")
    with pytest.raises(ScenarioError, match="sling_breaking_strain"):
        spec("", "sling_breaking_strain = 0.5\n")


def test_the_working_load_watch_sees_the_first_step_above_and_the_peak():
    # the same free swing, every step an output: with the working load limit set between
    # the static tension and the peak, the run goes on to the end, and the watch's first
    # time above and peak are the recorded history's (the same states: to round-off)
    sys_, st, s0 = _swing(_with_breaking(None))
    T_static = float(sys_.sling_tensions(st.q).max())
    free = run_payload(sys_.crane, sys_.spec, T_END, DT, generalized_alpha(0.8), state=s0)
    T = free.sling_tension  # (steps, slings) [N]
    wll = 0.5 * (T_static + float(T.max()))
    first = [int(np.argmax(wll < T[:, k])) for k in range(2)]
    assert all(f > 0 for f in first)

    spec = PayloadSpec(BODY, tuple(dataclasses.replace(s, working_load_limit=wll) for s in SLINGS))
    sys_w, _, s0w = _swing(spec)
    watch = SlingWatch((wll, wll))
    crane = sys_w.crane
    run = run_with_payload(
        crane.parts, crane.mesh, T_END, DT, generalized_alpha(0.8), 1, spec=spec,
        state=s0w, limits=PlausibilityLimits(), watch=watch,
    )  # fmt: skip
    assert run.final_state.t == pytest.approx(T_END, abs=1e-12)  # a warning, not a stop
    for k in range(2):
        assert watch.first_above[k] == pytest.approx(free.t[first[k]], abs=1e-9)
        assert watch.peak[k] == pytest.approx(T[:, k].max(), rel=1e-9)
    w = watch.warnings()
    assert [x["sling"] for x in w] == [0, 1] and all(
        x["kind"] == "sling-above-working-load" for x in w
    )
    assert w[0]["working_load_limit_N"] == wll and "the run went on" in w[0]["message"]


def test_the_watch_without_limits_or_never_above_warns_nothing():
    watch = SlingWatch((None, 2e4))
    watch.see(0.0, np.array([5e4, 1e4]))
    watch.see(0.1, np.array([6e4, 1.5e4]))
    assert watch.warnings() == []  # sling 0 has no limit, sling 1 stays below its own
    np.testing.assert_array_equal(watch.peak, [6e4, 1.5e4])
    np.testing.assert_array_equal(watch.peak_t, [0.1, 0.1])
    watch.see(0.2, np.array([1e3, np.nan]))  # a NaN tension is above any limit: the worst
    assert watch.first_above == [None, 0.2] and np.isnan(watch.peak[1])
    assert not SlingWatch((None, None)).watching


def test_scenario_working_load_limits():
    brk = 5e7 * 0.02  # the default breaking load EA * sling_breaking_strain [N]
    s = spec()  # the default design factor 5 (EN 13414-1, ASME B30.9 wire rope slings)
    assert [x.working_load_limit for x in s.slings] == [pytest.approx(brk / 5)] * 2
    s = spec("working_load_limit = 1.5e5\n", "sling_design_factor = 4.0\n")
    assert [x.working_load_limit for x in s.slings] == [1.5e5, pytest.approx(brk / 4)]
    with pytest.raises(
        ScenarioError, match=r"payload\.slings\[0\]\.working_load_limit.*breaking load"
    ):
        spec("breaking_load = 2e5\nworking_load_limit = 3e5\n")
    with pytest.raises(ScenarioError, match="sling_design_factor"):
        spec("", "sling_design_factor = 0.5\n")
    with pytest.raises(ValueError, match="working_load_limit"):
        Sling((0.0, 0.0, 0.0), 1.0, 5e7, breaking_load=1e5, working_load_limit=2e5)
