"""Gymnasium environment ``cranedyn/TowerCrane-v0``: the closed loop as an RL task.

Each ``step`` holds the action over one control period (default 0.2 s) of the crane
simulation (flexible ALE-ANCF crane, or the rigid reference with ``model="rigid"``).

* Action: ``Box(-1, 1, (2,))`` (``(1,)`` with ``control_hoist=False``): trolley and hoist
  commands normalised by the drives' v_max (``action="speed"``) or a_max
  (``action="accel"``). Without hoist control the hoist follows the scenario's law.
* Observation: ``Box`` float32 of the chosen measurements (default trolley position and
  speed, rope length and speed, sway angle and rate) followed by ``ref_trolley_error``
  = x_ref(t) - x_T and ``ref_rope_error`` = L_ref(t) - L, the scenario's laws being the
  reference; values are clipped to the documented bounds.
* Reward per step (true values, not the noisy measurements):
  ``-(w_track |r_payload - r_ideal(t)|^2 [m^2] + w_sway theta^2 [rad^2]
  + w_effort (a_T^2 + a_H^2)/a_max^2) * period``, with a_T, a_H the drives' mean
  accelerations over the step and r_ideal the scenario's ideal payload path.
* Terminated when a drive reaches a position limit (trolley travel, rope length) or
  |sway| exceeds ``max_sway_deg``; truncated at the scenario's t_end.
* Seeding: ``reset(seed=...)`` seeds the sensor noise; the physics is deterministic, so
  seeded runs are bit-identical.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .drives import HOIST_LIMITS, TROLLEY_LIMITS
from .loop import ClosedLoop
from .sensors import Sensor

__all__ = ["TowerCraneEnv", "DEFAULT_OBSERVATIONS"]

DEFAULT_OBSERVATIONS = ("trolley_position", "trolley_speed", "rope_length", "rope_speed",
                        "sway_angle", "sway_rate")

_BOUNDS = {"trolley_position": 200.0, "trolley_speed": 10.0, "rope_length": 200.0,
           "rope_speed": 10.0, "rope_angle": math.pi, "sway_angle": math.pi,
           "sway_rate": 20.0, "payload_x": 500.0, "payload_z": 500.0, "tension": 1e7,
           "tip_deflection": 10.0, "ref_trolley_error": 200.0, "ref_rope_error": 200.0}


class TowerCraneEnv(gym.Env):
    """See the module docstring. ``scenario``: Scenario, built-in name or TOML path;
    ``overrides``: dotted scenario keys (e.g. a rigid, coarse variant); ``noise`` /
    ``delay``: per-measurement sensor noise std / delay [s]."""

    metadata = {"render_modes": []}

    def __init__(self, scenario="paper-straight", model: str = "flexible", overrides=None,
                 period: float = 0.2, observations=DEFAULT_OBSERVATIONS, action: str = "speed",
                 control_hoist: bool = True, noise: dict | None = None, delay: dict | None = None,
                 w_track: float = 1.0, w_sway: float = 100.0, w_effort: float = 0.01,
                 max_sway_deg: float = 20.0, t_end: float | None = None,
                 trolley_limits=TROLLEY_LIMITS, hoist_limits=HOIST_LIMITS, render_mode=None):
        if action not in ("speed", "accel"):
            raise ValueError(f"action = {action!r}: 'speed' or 'accel'")
        noise, delay = dict(noise or {}), dict(delay or {})
        sensors = {k: Sensor(noise.get(k, 0.0), delay.get(k, 0.0)) for k in observations}
        self.loop = ClosedLoop.from_scenario(scenario, period, model, overrides, sensors,
                                             trolley_limits, hoist_limits, t_end)
        self.obs_keys = tuple(observations) + ("ref_trolley_error", "ref_rope_error")
        hi = np.array([_BOUNDS[k] for k in self.obs_keys], np.float32)
        self.observation_space = spaces.Box(-hi, hi, dtype=np.float32)
        n = 2 if control_hoist else 1
        self.action_space = spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
        self.action_mode, self.control_hoist = action, control_hoist
        self.w = (float(w_track), float(w_sway), float(w_effort))
        self.max_sway = math.radians(max_sway_deg)
        self.render_mode = render_mode
        self._n_events = 0

    def _obs(self, meas) -> np.ndarray:
        info = self.loop.info
        t = self.loop.t
        tr = self.loop.truth
        x = meas.get("trolley_position", tr["trolley_position"])
        L = meas.get("rope_length", tr["rope_length"])
        vals = [meas[k] for k in self.obs_keys[:-2]]
        vals += [info.trolley_ref(t)[0] - x, info.hoist_ref(t)[0] - L]
        hi = self.observation_space.high
        return np.clip(np.asarray(vals, np.float64), -hi, hi).astype(np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        noise_seed = int(self.np_random.integers(2**31 - 1))
        meas = self.loop.reset(seed=noise_seed)
        self._n_events = 0
        return self._obs(meas), {"t": self.loop.t}

    def step(self, action):
        a = np.clip(np.asarray(action, np.float64).ravel(), -1.0, 1.0)
        lp = self.loop
        info = lp.info
        T = info.period
        t0 = lp.t
        cmd = {}
        tl, hl = info.trolley_limits, info.hoist_limits
        if self.action_mode == "speed":
            cmd["trolley_speed"] = float(a[0]) * tl.v_max
            if self.control_hoist:
                cmd["hoist_speed"] = float(a[1]) * hl.v_max
        else:
            cmd["trolley_accel"] = float(a[0]) * tl.a_max
            if self.control_hoist:
                cmd["hoist_accel"] = float(a[1]) * hl.a_max
        if not self.control_hoist:
            L0, L1 = info.hoist_ref(t0)[1], info.hoist_ref(t0 + T)[1]
            cmd["hoist_accel"] = (L1 - L0) / T
        v0 = (lp.plant.trolley(t0)[1], lp.plant.hoist(t0)[1])
        meas = lp.step(cmd)
        tr = lp.truth
        aT = (tr["trolley_speed"] - v0[0]) / T
        aH = (tr["rope_speed"] - v0[1]) / T
        ideal = info.path(min(lp.t, info.path.t_end) if math.isfinite(info.path.t_end) else lp.t)[0]
        e2 = (tr["payload_x"] - ideal[0]) ** 2 + (tr["payload_z"] - ideal[1]) ** 2
        wt, ws, we = self.w
        effort = (aT / tl.a_max) ** 2 + (aH / hl.a_max) ** 2
        reward = -(wt * e2 + ws * tr["sway_angle"] ** 2 + we * effort) * T
        events = lp.limit_events
        new = [e for e in events[self._n_events:] if ("stop_at" in e[1] or "hold_at" in e[1])]
        self._n_events = len(events)
        terminated = bool(new) or abs(tr["sway_angle"]) > self.max_sway
        truncated = (not terminated) and lp.done
        info_out = {"t": lp.t, "tracking_error": math.sqrt(e2), "sway_angle": tr["sway_angle"],
                    "limit_events": new}
        return self._obs(meas), float(reward), terminated, truncated, info_out
