"""The slings' breaking load (issue 14): the plausibility limit ``sling-overloaded``
(``system.limits.sling_overloaded``, checked by ``PayloadLimitChecker`` after every step),
and its scenario keys (``[[payload.slings]] breaking_load``, ``payload.sling_breaking_strain``)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.integrate import generalized_alpha
from cranedyn.scenario.errors import ScenarioError
from cranedyn.scenario.payload import payload_spec
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.system.limits import PlausibilityLimits, sling_overloaded
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling, run_payload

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


def test_scenario_breaking_loads():
    def spec(extra_first: str = "", extra_payload: str = ""):
        t = pick_and_place(np.hypot(0.5, 0.3), site=False)
        t = t.replace("mass = 3000.0\n", "mass = 3000.0\n" + extra_payload, 1)
        t = t.replace("[[payload.slings]]\n", "[[payload.slings]]\n" + extra_first, 1)
        return payload_spec(load_scenario_text(t))

    s = spec()
    assert [x.breaking_load for x in s.slings] == [pytest.approx(5e7 * 0.02)] * 2
    s = spec("breaking_load = 2.5e5\n", "sling_breaking_strain = 0.01\n")
    assert [x.breaking_load for x in s.slings] == [2.5e5, pytest.approx(5e7 * 0.01)]
    with pytest.raises(ScenarioError, match=r"breaking_load.*1e\+?0?2 \.\. 1e\+?0?9|1e2 \.\. 1e9"):
        spec("breaking_load = -1.0\n")
    with pytest.raises(ScenarioError, match="sling_breaking_strain"):
        spec("", "sling_breaking_strain = 0.5\n")
