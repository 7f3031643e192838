"""The Gymnasium env and the closed loop never raise from the physics.

Whatever the physics does under actions from the action space (a Newton failure, a
plausibility limit, any exception, a non-finite state), ``env.step`` ends the episode
cleanly (terminated, the reason in ``info``, the last good observation) and
``ClosedLoop.run`` returns the run up to the failure, marked with it. Bad actions and
bad settings are clear ValueErrors; stepping a finished episode is a RuntimeError.
"""

import collections
import json
import math
import os
import re

import gymnasium as gym
import numpy as np
import pytest

import cranedyn.control  # noqa: F401  (registers the id)
from cranedyn.cli import main
from cranedyn.control import ENV_ID, ClosedLoop, OpenLoop
from cranedyn.control.compare import compare
from cranedyn.control.env import TowerCraneEnv
from cranedyn.control.loop import PlantFailure
from cranedyn.control.rigid import RigidPlant
from cranedyn.integrate.system import ConvergenceError

from ._cases import RIGID_TRACK

END_REASONS = {"time-limit", "drive-limit", "max-sway", "plausibility-limit", "physics-failure"}
FAILURE_REASONS = {"plausibility-limit", "physics-failure"}


class FakeLimitReached(Exception):
    """Stands in for cranedyn.system.limits.LimitReached (CONTRACT.md) where that module
    does not exist yet: the env reads its ``status`` as the real one's."""

    def __init__(self, status, t, value, limit):
        self.status, self.t, self.value, self.limit = status, t, value, limit
        self.message = f"{status} at t = {t} s: {value} > {limit}"
        super().__init__(self.message)


def _make(model="flexible", **kw):
    kw.setdefault("overrides", RIGID_TRACK)
    kw.setdefault("t_end", 10.0)
    return gym.make(ENV_ID, model=model, **kw)


def run_random_episode(env, seed):
    """One episode of seeded ``action_space.sample()`` actions, checking every step's
    contract; returns (reason, status, steps)."""
    space_o, space_a = env.observation_space, env.action_space
    obs, info = env.reset(seed=seed)
    space_a.seed(seed)
    assert space_o.contains(obs) and np.all(np.isfinite(obs))
    base = env.unwrapped
    n_max = math.ceil(base.loop.t_end / base.loop.period - 1e-9)
    for k in range(1, n_max + 1):
        prev_obs, prev_t = obs, base.loop.t
        obs, r, term, trunc, info = env.step(space_a.sample())  # must never raise
        assert isinstance(term, bool) and isinstance(trunc, bool)
        assert not (term and trunc)
        assert obs.dtype == np.float32 and space_o.contains(obs) and np.all(np.isfinite(obs))
        assert isinstance(r, float) and math.isfinite(r)
        if not (term or trunc):
            assert "reason" not in info
            continue
        reason = info["reason"]
        assert reason in END_REASONS
        assert trunc == (reason == "time-limit")
        assert isinstance(info["status"], str) and info["status"]
        assert isinstance(info["message"], str) and info["message"]
        if reason == "time-limit":
            assert info["t"] == pytest.approx(base.loop.t_end, abs=1e-9)
        if reason in FAILURE_REASONS:
            # the step did not happen: the last good observation and instant
            assert np.array_equal(obs, prev_obs) and info["t"] == prev_t
            assert r == -base.terminal_penalty
        with pytest.raises(RuntimeError, match=r"reset\(\)"):
            env.step(space_a.sample())
        return reason, info["status"], k
    raise AssertionError(f"the episode did not end after {n_max} steps")  # pragma: no cover


# 20 quick episodes: the rigid pendulum and the flexible rope on a rigid track (Ls = 6 m),
# speed and acceleration actions, with and without hoist control; 10 s each
QUICK = [
    (model, action, hoist)
    for model in ("rigid", "flexible")
    for action in ("speed", "accel")
    for hoist in (True, False)
]


@pytest.mark.parametrize("model,action,hoist", QUICK)
def test_random_actions_never_raise_quick(model, action, hoist):
    env = _make(model, action=action, control_hoist=hoist)
    n = 3 if model == "rigid" else 2  # 4 x 3 + 4 x 2 = 20 episodes
    outcomes = [run_random_episode(env, 100 + s) for s in range(n)]
    assert all(o[0] in END_REASONS for o in outcomes)


@pytest.mark.parametrize("seed", [1, 2])
def test_random_actions_never_raise_t8063(seed):
    """The flexible rope (Ls = 1 m) on the T8063 structure, the scenario's own model:
    with seed 1 these uniform random actions made Newton fail at t = 21.09 s before the
    tension-only rope; whatever the physics does now, the episode ends cleanly."""
    env = gym.make(ENV_ID, t_end=22.0)
    reason, status, _ = run_random_episode(env, seed)
    if reason in FAILURE_REASONS:
        assert (
            status in {"solver-failure", "physics-error", "non-finite-state"}
            or reason == "plausibility-limit"
        )


# ----------------------------------------------------------------------------- forced failures
def _failing_advance(plant, exc, after: int):
    """plant.advance that raises ``exc`` on its call number after + 1 (once)."""
    real = plant.advance
    calls = {"n": 0}

    def advance(t1):
        calls["n"] += 1
        if calls["n"] == after + 1:
            raise exc
        return real(t1)

    return advance


@pytest.mark.parametrize("model", ["rigid", "flexible"])
@pytest.mark.parametrize(
    "exc,reason,status",
    [
        (
            ConvergenceError(
                "Newton did not converge in 25 iterations at t = 1.13 s", t=1.13, residual=2e-3
            ),
            "physics-failure",
            "solver-failure",
        ),
        (ValueError("math domain error"), "physics-failure", "physics-error"),
        (
            FakeLimitReached("rope-overloaded", 1.15, 0.03, 0.02),
            "plausibility-limit",
            "rope-overloaded",
        ),
    ],
)
def test_forced_failure_ends_the_episode_cleanly(monkeypatch, model, exc, reason, status):
    env = _make(model, terminal_penalty=5.0)
    base = env.unwrapped
    obs0, _ = env.reset(seed=7)
    a = np.array([0.8, -0.3], np.float32)
    first = [obs0] + [env.step(a)[0] for _ in range(5)]
    monkeypatch.setattr(base.loop.plant, "advance", _failing_advance(base.loop.plant, exc, 0))
    obs, r, term, trunc, info = env.step(a)
    assert term and not trunc
    assert np.array_equal(obs, first[-1])  # the last good observation
    assert env.observation_space.contains(obs)
    assert r == -5.0  # the step did not happen: only the terminal penalty
    assert info["reason"] == reason and info["status"] == status
    assert type(exc).__name__ in info["message"] and info["error"] == type(exc).__name__
    assert info["t"] == pytest.approx(1.0, abs=1e-12)  # five 0.2 s steps were good
    with pytest.raises(RuntimeError, match=r"call reset\(\)"):
        env.step(a)
    # reset after the failure: a fresh start, bit-identical to the first episode
    monkeypatch.undo()
    obs0b, _ = env.reset(seed=7)
    again = [obs0b] + [env.step(a)[0] for _ in range(5)]
    assert all(np.array_equal(x, y) for x, y in zip(first, again))
    assert base.loop.failure is None


def test_real_limit_reached_is_read_when_it_exists(monkeypatch):
    """After the plausibility-limits work is merged: its LimitReached ends the episode
    as a plausibility limit with its status (constructed without its __init__, whose
    signature is not part of the contract; the contract fixes the attributes)."""
    limits = pytest.importorskip("cranedyn.system.limits")
    err = limits.LimitReached.__new__(limits.LimitReached)
    for k, v in dict(
        status="hook-on-ground", t=0.3, value=-0.1, limit=0.0, message="hook on the ground"
    ).items():
        object.__setattr__(err, k, v)
    env = _make("rigid")
    env.reset(seed=0)
    monkeypatch.setattr(
        env.unwrapped.loop.plant, "advance", _failing_advance(env.unwrapped.loop.plant, err, 0)
    )
    _, _, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and not trunc
    assert (info["reason"], info["status"]) == ("plausibility-limit", "hook-on-ground")


def test_non_finite_state_ends_the_episode(monkeypatch):
    env = _make("rigid")
    base = env.unwrapped
    obs0, _ = env.reset(seed=0)
    real = base.loop.plant.truth
    monkeypatch.setattr(base.loop.plant, "truth", lambda: dict(real(), sway_angle=math.nan))
    obs, r, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and not trunc and np.array_equal(obs, obs0) and math.isfinite(r)
    assert (info["reason"], info["status"]) == ("physics-failure", "non-finite-state")
    assert "sway_angle" in info["message"]


def test_closed_loop_run_keeps_the_run_up_to_a_failure(monkeypatch, tmp_path):
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", RIGID_TRACK, t_end=10.0)
    real = RigidPlant.advance

    def advance(self, t1):
        if t1 > 4.05:
            raise ConvergenceError("Newton did not converge (forced)", t=t1 - 0.05)
        return real(self, t1)

    monkeypatch.setattr(RigidPlant, "advance", advance)
    res = loop.run(OpenLoop())  # does not raise
    assert res.status == "solver-failure" and res.failure["t"] == pytest.approx(4.0)
    assert res["t"][-1] == pytest.approx(4.0) and len(res["t"]) == 41  # t = 0 .. 4 s
    assert res.summary["status"] == "solver-failure"
    assert "forced" in res.summary["message"]
    assert loop.done and loop.t == pytest.approx(4.0)
    with pytest.raises(RuntimeError, match=r"reset\(\)"):
        loop.step((0.0, 0.0))
    # the run is written and readable (NaN as null)
    json.loads((res.write(tmp_path / "r") / "summary.json").read_text())
    # ClosedLoop.step itself raises PlantFailure with the cause chained
    loop.reset()
    with pytest.raises(PlantFailure, match="solver-failure") as ei:
        for _ in range(100):
            loop.step((0.5, 0.0))
    assert isinstance(ei.value.__cause__, ConvergenceError)
    monkeypatch.undo()
    assert loop.run(OpenLoop()).status == "completed"


def test_compare_marks_a_failed_run(monkeypatch, tmp_path, capsys):
    real = RigidPlant.advance
    t_fail = 20.0

    def advance(self, t1):
        if t1 > t_fail + 1e-9:
            raise ConvergenceError("forced failure")
        return real(self, t1)

    monkeypatch.setattr(RigidPlant, "advance", advance)
    out = tmp_path / "cmp"
    rc = main(
        [
            "compare",
            "--models",
            "rigid",
            "--controllers",
            "open-loop,zv",
            "--rigid-structure",
            "--element-length",
            "6",
            "--out",
            str(out),
            "--no-plots",
        ]
    )
    assert rc == 1  # every file written, but not every run completed
    cap = capsys.readouterr()
    assert "2 run(s) ended early" in cap.err
    md = (out / "comparison.md").read_text()
    assert "solver-failure at t = 20 s [" in md and "ConvergenceError: forced failure" in md
    runs = json.loads((out / "comparison.json").read_text())["runs"]
    assert {r["status"] for r in runs} == {"solver-failure"}


def test_compare_table_says_why_residual_sway_is_na(tmp_path):
    """t_end 20 s ends before the motion does (34 s): no residual window, and the table
    says so instead of printing a bare nan; titles carry the units."""
    compare(
        "paper-straight",
        {"open-loop": OpenLoop},
        tmp_path,
        ("rigid",),
        0.1,
        RIGID_TRACK,
        plots=False,
        t_end=20.0,
    )
    md = (tmp_path / "comparison.md").read_text()
    assert "residual sway [deg]" in md and "tracking RMSE [m]" in md and "peak stress [Pa]" in md
    row = next(line for line in md.splitlines() if line.startswith("| open-loop | rigid |"))
    assert "nan" not in row and "n/a [1]" in row and "completed" in row
    assert (
        "[1] residual sway [deg]: the run ends at t_end = 20 s, before the motion ends (34 s)" in md
    )
    s = json.loads((tmp_path / "comparison.json").read_text())["runs"][0]
    assert (
        s["residual_sway_deg"] is None
        and "before the motion ends" in s["notes"]["residual_sway_deg"]
    )


# ----------------------------------------------------------------------------- actions
@pytest.mark.parametrize(
    "hoist,bad",
    [
        (True, np.zeros(3)),
        (True, np.zeros(1)),
        (True, np.zeros((1, 2))),
        (True, 0.5),
        (True, "left"),
        (True, None),
        (False, np.zeros(2)),
        (False, 0.5),
    ],
)
def test_wrong_action_shapes_are_clear_errors(hoist, bad):
    env = TowerCraneEnv(model="rigid", overrides=RIGID_TRACK, t_end=10.0, control_hoist=hoist)
    env.reset(seed=0)
    shape = "(2,)" if hoist else "(1,)"
    with pytest.raises(ValueError, match=r"expected (numbers of )?shape " + re.escape(shape)):
        env.step(bad)
    env.step(np.zeros(env.action_space.shape, np.float32))  # the episode goes on


@pytest.mark.parametrize("bad", [[math.nan, 0.0], [0.0, math.inf], [-math.inf, 0.0]])
def test_non_finite_actions_are_rejected(bad):
    env = TowerCraneEnv(model="rigid", overrides=RIGID_TRACK, t_end=10.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="NaN or infinite"):
        env.step(np.array(bad))
    assert not env.action_space.contains(np.array(bad, np.float32))


def test_finite_actions_outside_the_box_are_clipped():
    env = TowerCraneEnv(model="rigid", overrides=RIGID_TRACK, t_end=10.0)
    roll = []
    for a in ([5.0, -3.0], [1.0, -1.0]):
        env.reset(seed=0)
        roll.append([env.step(np.array(a))[:2] for _ in range(5)])
    for (o1, r1), (o2, r2) in zip(*roll):
        assert np.array_equal(o1, o2) and r1 == r2


def test_step_before_reset_is_an_error():
    env = TowerCraneEnv(model="rigid", overrides=RIGID_TRACK, t_end=10.0)
    with pytest.raises(RuntimeError, match=r"reset\(\)"):
        env.step(np.zeros(2, np.float32))


def test_after_truncation_step_raises_and_reset_restarts():
    env = _make("rigid", t_end=1.0)
    obs0, _ = env.reset(seed=3)
    for _ in range(5):
        _obs, _r, term, trunc, info = env.step(np.array([0.5, 0.0], np.float32))
    assert trunc and not term and info["reason"] == "time-limit"
    with pytest.raises(RuntimeError, match=r"time-limit.*call reset\(\)"):
        env.step(np.array([0.5, 0.0], np.float32))
    assert np.array_equal(env.reset(seed=3)[0], obs0)


# ----------------------------------------------------------------------------- settings
@pytest.mark.parametrize(
    "kw,name",
    [
        ({"t_end": math.nan}, "t_end"),
        ({"t_end": -1.0}, "t_end"),
        ({"t_end": math.inf}, "t_end"),
        ({"t_end": 0.1}, "t_end"),  # shorter than one period (0.2 s)
        ({"max_sway_deg": math.nan}, "max_sway_deg"),
        ({"max_sway_deg": 0.0}, "max_sway_deg"),
        ({"max_sway_deg": 181.0}, "max_sway_deg"),
        ({"max_sway_deg": "wide"}, "max_sway_deg"),
        ({"period": math.nan}, "period"),
        ({"period": 0.0}, "period"),
        ({"period": -0.2}, "period"),
        ({"period": math.inf}, "period"),
        ({"period": 100.0, "t_end": None}, "period"),
        ({"w_track": -1.0}, "w_track"),
        ({"w_sway": math.nan}, "w_sway"),
        ({"w_effort": math.inf}, "w_effort"),
        ({"terminal_penalty": -1.0}, "terminal_penalty"),
        ({"observations": ("sway_angle", "hook_colour")}, "observations"),
        ({"action": "torque"}, "action"),
    ],
)
def test_bad_settings_are_clear_errors(kw, name):
    kw = dict({"model": "rigid", "overrides": RIGID_TRACK, "t_end": 10.0}, **kw)
    with pytest.raises(ValueError, match=rf"^{name}\b.*(must|choose|'speed')") as ei:
        TowerCraneEnv(**kw)
    assert "\n" not in str(ei.value)


def test_hoist_speed_too_fast_for_the_rope_mesh_is_a_clear_error():
    """A controller may command the hoist's top speed every step: with 0.15 m elements
    (merge length 0.075 m) and dt = 0.05 s, 1.2 m/s moves 0.06 m of rope per step, more
    than half the merge length (the scenario rule of docs/scenarios.md; the scenario's
    own hoist law, 0.67 m/s, passes it), so the env is refused when it is made instead
    of failing mid-episode."""
    ov = dict(RIGID_TRACK, **{"rope.element_length": 0.15, "solver.dt": 0.05})
    with pytest.raises(ValueError, match=r"^hoist_limits\.v_max.*merge length.*allowed: dt <="):
        TowerCraneEnv(model="flexible", overrides=ov, t_end=10.0)


# ----------------------------------------------------------------------------- the long one
VARIANTS = {  # model, overrides
    "rigid": ("rigid", RIGID_TRACK),
    "flexible-track": ("flexible", RIGID_TRACK),
    "flexible-T8063": ("flexible", None),
}


@pytest.mark.slow
def test_random_actions_never_raise_many(capsys):
    """500 random-action episodes (CRANEDYN_ROBUST_EPISODES to change), the scenario's
    full t_end, over the rigid pendulum, the flexible rope on a rigid track and on the
    T8063 structure, speed and acceleration actions, with and without hoist control;
    prints the outcome counts."""
    n = int(os.environ.get("CRANEDYN_ROBUST_EPISODES", "500"))
    combos = [(v, a, h) for v in VARIANTS for a in ("speed", "accel") for h in (True, False)]
    envs = {}
    counts = collections.Counter()
    per_variant = collections.defaultdict(collections.Counter)
    for i in range(n):
        v, a, h = combos[i % len(combos)]
        if (v, a, h) not in envs:
            model, ov = VARIANTS[v]
            envs[v, a, h] = gym.make(ENV_ID, model=model, overrides=ov, action=a, control_hoist=h)
        reason, status, _ = run_random_episode(envs[v, a, h], 1000 + i)
        counts[reason, status] += 1
        per_variant[v][reason, status] += 1
    with capsys.disabled():
        print(f"\n{n} random-action episodes:")
        for (reason, status), c in sorted(counts.items()):
            print(f"  {reason:20s} {status:28s} {c}")
        for v, cs in per_variant.items():
            print(f"  {v}: " + ", ".join(f"{s} {c}" for (_, s), c in sorted(cs.items())))
    assert sum(counts.values()) == n
