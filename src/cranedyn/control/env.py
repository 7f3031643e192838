"""Gymnasium environment ``cranedyn/TowerCrane-v0``: the closed loop as an RL task.

Each ``step`` holds the action over one control period (default 0.2 s) of the crane
simulation (flexible ALE-ANCF crane, or the rigid reference with ``model="rigid"``).

* Action: ``Box(-1, 1, (2,))`` (``(1,)`` with ``control_hoist=False``): trolley and hoist
  commands normalised by the drives' v_max (``action="speed"``) or a_max
  (``action="accel"``). Without hoist control the hoist follows the scenario's law.
  An action of another shape, or one that cannot be read as numbers, is a ValueError
  naming the expected shape; a NaN or infinite entry is a ValueError (outside the
  space; Gymnasium lets an env reject such actions); finite entries outside [-1, 1]
  are clipped to it (the drives saturate). No action inside the space ever raises.
* Observation: ``Box`` float32 of the chosen measurements (default trolley position and
  speed, rope length and speed, sway angle and rate) followed by ``ref_trolley_error``
  = x_ref(t) - x_T and ``ref_rope_error`` = L_ref(t) - L, the scenario's laws being the
  reference; values are clipped to the documented bounds, so an observation is always
  finite and inside ``observation_space``.
* Reward per step (true values, not the noisy measurements):
  ``-(w_track |r_payload - r_ideal(t)|^2 [m^2] + w_sway theta^2 [rad^2]
  + w_effort (a_T^2 + a_H^2)/a_max^2) * period``, with a_T, a_H the drives' mean
  accelerations over the step and r_ideal the scenario's ideal payload path; a step
  that terminates the episode also gets ``-terminal_penalty`` (default 0: with this
  all-negative reward an early end otherwise pays, so set it when training).
* Episode end (``info["reason"]``, ``info["status"]``, ``info["message"]`` on the last
  step only):

  - ``terminated`` (a terminal, failed state of the crane task): ``"drive-limit"``
    (a drive stopped at a position limit: trolley travel, rope length; status the
    event, e.g. ``"trolley:stop_at_x_max"``), ``"max-sway"`` (|sway| > max_sway_deg),
    ``"plausibility-limit"`` (``cranedyn.system.limits.LimitReached``: status
    ``"rope-overloaded"``, ``"hook-on-ground"``, ...) and ``"physics-failure"``
    (the physics could not continue: status ``"solver-failure"`` for a
    ConvergenceError, ``"non-finite-state"``, ``"physics-error"`` for any other
    exception). On a plausibility limit or a physics failure the step did not
    happen: the observation returned is the last good one (the start of the step),
    the reward is ``-terminal_penalty`` and ``info`` adds ``error`` (the exception
    type) and ``t_failed`` [s]; ``step`` does not raise.
  - ``truncated``: ``"time-limit"``, t_end reached (the observation has no clock, so
    the time limit is outside the MDP); not set when the same step terminates.
* After the episode ended, ``step`` raises RuntimeError ("call reset()"): Gymnasium
  leaves stepping a finished episode undefined; this makes the misuse loud.
  ``reset`` after any end (a failure included) gives a fresh start, bit-identical for
  the same seed.
* Seeding: ``reset(seed=...)`` seeds the sensor noise; the physics is deterministic, so
  seeded runs are bit-identical.

Slewing: ``cranedyn/TowerCraneSlew-v0`` (:class:`TowerCraneSlewEnv`, default scenario
``slew-90``), or ``slewing=True``: the action gains a last entry, the slew command
normalised by the slew drive's v_max [rad/s] / a_max [rad/s^2] (the scenario's crane
data ``[structure] slew_max_speed`` / ``slew_max_accel``, or ``slew_limits=``); the default
observations add ``slew_angle``, ``slew_rate``, ``sway_tangential``,
``sway_tangential_rate`` and the reference errors end with ``ref_slew_error`` =
theta_ref(t) - theta [rad] (the scenario's slewing law, or the initial angle); the
reward's tracking error is the 3D distance from the ideal path, its sway term
``w_sway (theta_r^2 + theta_t^2)`` (radial and tangential) and its effort term adds
``(a_S/a_S,max)^2``; ``max-sway`` watches both components. The planar environment is
unchanged (a slewing observation there is a ValueError naming it).

Hook block and payload (issue 14, docs/payload.md): a scenario with ``[payload]`` on
the flexible model runs the crane with its bodies (``payload_plant.PayloadPlant``, the
same plant as ``payload_closed_loop``). The default observations then add
:data:`PAYLOAD_OBSERVATIONS` (the hook's and the payload's position [m] and velocity
[m/s] in the jib's plane, the payload's sway angle [rad] and rate [rad/s]; with
slewing also their y components and the tangential payload sway: the keys of
``sensors.PAYLOAD_MEASUREMENTS``), ``payload_x/z`` are the payload's centre of mass,
``sway_angle`` the rope's chord to the hook, and the reference path is the payload
centre's (the scenario's lowered by the rigging's drop, as ``cranedyn run`` records
``path_error``). The reward's sway term adds the payload's sway,
``w_sway (theta_hook^2 + theta_payload^2)`` (slewing: both components of each), and
``max-sway`` watches the payload's sway too. The bodies' plausibility limits end the
episode as terminated with ``reason`` ``"plausibility-limit"`` and ``status``
``"payload-on-ground"``, ``"hook-on-ground"`` or ``"sling-overloaded"`` (the crane's
``"rope-overloaded"``, ... as well): the limits of ``cranedyn run``, checked after every
integrator step. A payload observation without ``[payload]`` is a ValueError naming
it; the rigid reference (``model="rigid"``) refuses ``[payload]`` (it has no bodies).

``observation_units`` (a tuple, one SI unit per entry of the observation vector) and
``observation_keys`` say what each entry is.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..scenario.schema import Scenario
from .drives import HOIST_LIMITS, TROLLEY_LIMITS, DriveLimits
from .loop import PlantFailure, scenario_variant
from .payload_plant import closed_loop
from .sensors import PAYLOAD_MEASUREMENTS, SLEW_MEASUREMENTS, UNITS, Measurements, Sensor
from .slew_summary import ideal_payload_3d

__all__ = [
    "DEFAULT_OBSERVATIONS",
    "PAYLOAD_OBSERVATIONS",
    "PAYLOAD_SLEW_OBSERVATIONS",
    "SLEW_OBSERVATIONS",
    "TowerCraneEnv",
    "TowerCraneSlewEnv",
]

DEFAULT_OBSERVATIONS = (
    "trolley_position",
    "trolley_speed",
    "rope_length",
    "rope_speed",
    "sway_angle",
    "sway_rate",
)
SLEW_OBSERVATIONS = DEFAULT_OBSERVATIONS + (
    "slew_angle",
    "slew_rate",
    "sway_tangential",
    "sway_tangential_rate",
)
# added to the defaults with [payload] (module docstring)
PAYLOAD_OBSERVATIONS = (
    "hook_x",
    "hook_z",
    "hook_vx",
    "hook_vz",
    "payload_x",
    "payload_z",
    "payload_vx",
    "payload_vz",
    "payload_sway_angle",
    "payload_sway_rate",
)
PAYLOAD_SLEW_OBSERVATIONS = PAYLOAD_OBSERVATIONS + (
    "hook_y",
    "hook_vy",
    "payload_y",
    "payload_vy",
    "payload_sway_tangential",
    "payload_sway_tangential_rate",
)

_BOUNDS = {
    "trolley_position": 200.0,
    "trolley_speed": 10.0,
    "rope_length": 200.0,
    "rope_speed": 10.0,
    "rope_angle": math.pi,
    "sway_angle": math.pi,
    "sway_rate": 20.0,
    "payload_x": 500.0,
    "payload_z": 500.0,
    "tension": 1e7,
    "tip_deflection": 10.0,
    "slew_angle": 100.0,  # [rad] the crane may turn on and on (about 16 turns)
    "slew_rate": 1.0,
    "sway_tangential": math.pi,
    "sway_tangential_rate": 20.0,
    "payload_y": 500.0,
    "slew_torque": 1e8,
    "slew_power": 1e8,
    "hook_x": 500.0,
    "hook_y": 500.0,
    "hook_z": 500.0,
    "hook_vx": 20.0,
    "hook_vy": 20.0,
    "hook_vz": 20.0,
    "payload_vx": 20.0,
    "payload_vy": 20.0,
    "payload_vz": 20.0,
    "payload_sway_angle": math.pi,
    "payload_sway_rate": 20.0,
    "payload_sway_tangential": math.pi,
    "payload_sway_tangential_rate": 20.0,
    "ref_trolley_error": 200.0,
    "ref_rope_error": 200.0,
    "ref_slew_error": 100.0,
}
# the SI unit of every observation (``TowerCraneEnv.observation_units``): the
# measurements' (``sensors.UNITS``) and the reference errors'
_UNITS = {
    **UNITS,
    "ref_trolley_error": "m",
    "ref_rope_error": "m",
    "ref_slew_error": "rad",
}


class TowerCraneEnv(gym.Env):
    """See the module docstring. ``scenario``: Scenario, built-in name or TOML path;
    ``overrides``: dotted scenario keys (e.g. a rigid, coarse variant); ``noise`` /
    ``delay``: per-measurement sensor noise std / delay [s]."""

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 (gym.Env's attribute)
    observation_space: spaces.Box
    action_space: spaces.Box

    def __init__(
        self,
        scenario: Scenario | str = "paper-straight",
        model: str = "flexible",
        *,
        overrides: Mapping[str, object] | None = None,
        period: float = 0.2,
        observations: Sequence[str] | None = None,
        action: str = "speed",
        control_hoist: bool = True,
        noise: Mapping[str, float] | None = None,
        delay: Mapping[str, float] | None = None,
        w_track: float = 1.0,
        w_sway: float = 100.0,
        w_effort: float = 0.01,
        max_sway_deg: float = 20.0,
        t_end: float | None = None,
        trolley_limits: DriveLimits = TROLLEY_LIMITS,
        hoist_limits: DriveLimits = HOIST_LIMITS,
        render_mode: str | None = None,
        terminal_penalty: float = 0.0,
        slewing: bool = False,
        slew_limits: DriveLimits | None = None,
        wind: Mapping[str, object] | None = None,
        wind_seed: int | None = None,
    ) -> None:
        slewing = bool(slewing)
        # the scenario first: with [payload] on the flexible model the plant carries the
        # bodies (payload_plant.closed_loop), which sets the default observations
        sc = scenario_variant(scenario, overrides)
        self.payload = model == "flexible" and sc.payload is not None
        if observations is None:
            observations = SLEW_OBSERVATIONS if slewing else DEFAULT_OBSERVATIONS
            if self.payload:
                extra = PAYLOAD_SLEW_OBSERVATIONS if slewing else PAYLOAD_OBSERVATIONS
                observations = tuple(observations) + extra
        # check the settings before the (costly) set-up: a clear error naming the argument
        if action not in ("speed", "accel"):
            raise ValueError(f"action = {action!r}: 'speed' or 'accel'")
        period = _number("period", period, "> 0 [s]", lambda v: v > 0)
        if t_end is not None:
            t_end = _number(
                "t_end",
                t_end,
                f">= period = {period:g} [s] (or None: the scenario's)",
                lambda v: v >= period,
            )
        max_sway_deg = _number(
            "max_sway_deg", max_sway_deg, "in (0, 180] [deg]", lambda v: 0 < v <= 180
        )
        weights = [
            _number(k, v, ">= 0", lambda v: v >= 0)
            for k, v in (
                ("w_track", w_track),
                ("w_sway", w_sway),
                ("w_effort", w_effort),
                ("terminal_penalty", terminal_penalty),
            )
        ]
        bad = [k for k in observations if k not in _BOUNDS or k.startswith("ref_")]
        if bad or not len(observations):
            allowed = ", ".join(k for k in _BOUNDS if not k.startswith("ref_"))
            raise ValueError(f"observations {bad or list(observations)}: choose from {allowed}")
        planar_only = [
            k
            for k in observations
            if k in SLEW_MEASUREMENTS and not slewing and not (k == "payload_y" and self.payload)
        ]
        if planar_only:
            raise ValueError(
                f"observations {planar_only}: slewing measurements need slewing=True "
                "(or the id cranedyn/TowerCraneSlew-v0)"
            )
        no_bodies = [k for k in observations if k in PAYLOAD_MEASUREMENTS and not self.payload]
        if no_bodies:
            raise ValueError(
                f"observations {no_bodies}: the hook block and payload measurements need "
                "a scenario with [payload] on model='flexible' (docs/payload.md)"
            )
        noise, delay = dict(noise or {}), dict(delay or {})
        sensors = {k: Sensor(noise.get(k, 0.0), delay.get(k, 0.0)) for k in observations}
        # wind (issue 16, docs/wind.md): [wind] keys and a seed; reset(options={"wind_seed":
        # k}) rebuilds the loop with another turbulence seed (an RL user's randomisation)
        self._loop_args: dict[str, Any] = dict(
            scenario=sc,  # the overrides applied
            period=period,
            model=model,
            sensors=sensors,
            trolley_limits=trolley_limits,
            hoist_limits=hoist_limits,
            t_end=t_end,
            slewing=slewing,
            slew_limits=slew_limits,
            wind=dict(wind) if wind is not None else None,
        )
        self.slewing = slewing
        self.loop = closed_loop(**self._loop_args, wind_seed=wind_seed)
        if not self.loop.t_end >= period:
            raise ValueError(
                f"period = {period:g} s: must not exceed the scenario's t_end "
                f"= {self.loop.t_end:g} s"
            )
        self.obs_keys = (
            tuple(observations)
            + ("ref_trolley_error", "ref_rope_error")
            + (("ref_slew_error",) if slewing else ())
        )
        self._n_ref = 3 if slewing else 2
        self.observation_keys = self.obs_keys
        self.observation_units = tuple(_UNITS[k] for k in self.obs_keys)
        hi = np.array([_BOUNDS[k] for k in self.obs_keys], np.float32)
        self.observation_space = spaces.Box(-hi, hi, dtype=np.float32)
        n = (2 if control_hoist else 1) + (1 if slewing else 0)
        self.action_space = spaces.Box(-1.0, 1.0, (n,), dtype=np.float32)
        self.action_mode, self.control_hoist = action, bool(control_hoist)
        self.w = tuple(weights[:3])
        self.terminal_penalty = weights[3]
        self.max_sway = math.radians(max_sway_deg)
        self.render_mode = render_mode
        self._n_events = 0
        # None: never reset; False: running; else the end's info dict
        self._ended: dict[str, Any] | bool | None = None
        self._last_obs = np.zeros(len(self.obs_keys), np.float32)
        self._last_info: dict[str, Any] = {}

    def _obs(self, meas: Measurements) -> np.ndarray:
        info = self.loop.info
        t = self.loop.t
        tr = self.loop.truth
        x = meas.get("trolley_position", tr["trolley_position"])
        L = meas.get("rope_length", tr["rope_length"])
        vals = [meas[k] for k in self.obs_keys[: -self._n_ref]]
        vals += [info.trolley_ref(t)[0] - x, info.hoist_ref(t)[0] - L]
        if self.slewing:
            th = meas.get("slew_angle", tr["slew_angle"])
            th_ref = float(info.slew_ref(t)[0]) if info.slew_ref is not None else info.theta0
            vals.append(th_ref - th)
        hi = self.observation_space.high
        return np.clip(np.asarray(vals, np.float64), -hi, hi).astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode (the crane at rest at the scenario's start): (observation, info)."""
        super().reset(seed=seed)
        if options and options.get("wind_seed") is not None:  # a new wind (docs/wind.md)
            self.loop = closed_loop(**self._loop_args, wind_seed=int(options["wind_seed"]))
        noise_seed = int(self.np_random.integers(2**31 - 1))
        meas = self.loop.reset(seed=noise_seed)
        self._n_events = 0
        self._ended = False
        self._last_obs = self._obs(meas)
        self._last_info = {"t": self.loop.t}
        return self._last_obs.copy(), dict(self._last_info)

    def _action(self, action: object) -> np.ndarray:
        """The action as float64 in [-1, 1]: see the module docstring."""
        shape = self.action_space.shape
        what = "(trolley, hoist" if self.control_hoist else "(trolley"
        what += ", slew)" if self.slewing else ("," if not self.control_hoist else "") + ")"
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(
                f"action {action!r}: expected numbers of shape {shape} {what}"
            ) from err
        if a.shape != shape:
            raise ValueError(
                f"action of shape {a.shape}: expected shape {shape} {what}, "
                f"each in [-1, 1] ({self.action_mode} / the drive's "
                f"{'v_max' if self.action_mode == 'speed' else 'a_max'})"
            )
        if not np.all(np.isfinite(a)):
            raise ValueError(
                f"action {a.tolist()}: NaN or infinite entries are outside the "
                "action space Box(-1, 1)"
            )
        return np.clip(a, -1.0, 1.0)

    def _end(self, info: dict[str, Any], reason: str, status: str, message: str) -> dict[str, Any]:
        info.update(reason=reason, status=status, message=message)
        self._ended = dict(info)
        return info

    def step(self, action: object) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Advance one control period with ``action`` in [-1, 1] (module docstring):
        (observation, reward, terminated, truncated, info)."""
        if self._ended is None:
            raise RuntimeError("call reset() before step()")
        if isinstance(self._ended, dict):
            e = self._ended
            raise RuntimeError(
                f"the episode ended at t = {e['t']:.6g} s ({e['reason']}: "
                f"{e['status']}): call reset() before step()"
            )
        a = self._action(action)
        lp = self.loop
        info = lp.info
        T = info.period
        t0 = lp.t
        cmd: dict[str, float] = {}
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
        sl = info.slew_limits
        if self.slewing and sl is not None:
            key, scale = (
                ("slew_speed", sl.v_max)
                if self.action_mode == "speed"
                else (
                    "slew_accel",
                    sl.a_max,
                )
            )
            cmd[key] = float(a[-1]) * scale
        v0 = (lp.plant.trolley(t0)[1], lp.plant.hoist(t0)[1])
        w0 = lp.plant.slew(t0)[1] if lp.plant.slew is not None else 0.0
        try:
            meas = lp.step(cmd)
        except PlantFailure as err:
            return self._failed(err.failure)
        tr = lp.truth
        aT = (tr["trolley_speed"] - v0[0]) / T
        aH = (tr["rope_speed"] - v0[1]) / T
        wt, ws, we = self.w
        effort = (aT / tl.a_max) ** 2 + (aH / hl.a_max) ** 2
        sway2 = tr["sway_angle"] ** 2
        if self.payload:  # the payload's swing under the hook (module docstring)
            sway2 += tr["payload_sway_angle"] ** 2
            if self.slewing:
                sway2 += tr["payload_sway_tangential"] ** 2
        if self.slewing and sl is not None:
            p3 = ideal_payload_3d(info, np.array([lp.t]))[0]
            e2 = (
                (tr["payload_x"] - p3[0]) ** 2
                + (tr["payload_y"] - p3[1]) ** 2
                + (tr["payload_z"] - p3[2]) ** 2
            )
            effort += ((tr["slew_rate"] - w0) / T / sl.a_max) ** 2
            sway2 += tr["sway_tangential"] ** 2
        else:
            ideal = info.path(
                min(lp.t, info.path.t_end) if math.isfinite(info.path.t_end) else lp.t
            )[0]
            e2 = (tr["payload_x"] - ideal[0]) ** 2 + (tr["payload_z"] - ideal[1]) ** 2
        reward = -(wt * e2 + ws * sway2 + we * effort) * T
        obs = self._obs(meas)
        if not (math.isfinite(reward) and np.all(np.isfinite(obs))):  # pragma: no cover
            # the loop checks the state is finite; a finite state this far out (a reward
            # overflowing) is as much a failed simulation
            return self._failed(
                {
                    "reason": "physics-failure",
                    "status": "non-finite-state",
                    "error": "",
                    "t": t0,
                    "t_failed": lp.t,
                    "message": f"non-finite reward {reward!r} at t = {lp.t:.6g} s",
                }
            )
        events = lp.limit_events
        new = [e for e in events[self._n_events :] if ("stop_at" in e[1] or "hold_at" in e[1])]
        self._n_events = len(events)
        info_out = {
            "t": lp.t,
            "tracking_error": math.sqrt(e2),
            "sway_angle": tr["sway_angle"],
            "limit_events": new,
        }
        if self.payload:
            info_out["payload_sway_angle"] = tr["payload_sway_angle"]
        terminated = truncated = False
        if new:
            terminated = True
            self._end(
                info_out,
                "drive-limit",
                new[0][1],
                "; ".join(f"{name} at t = {t:.6g} s (position {x:.6g} m)" for t, name, x in new),
            )
        elif self._sway(tr) > self.max_sway:
            terminated = True
            sway = self._sway(tr)
            self._end(
                info_out,
                "max-sway",
                "max-sway",
                f"|sway| = {math.degrees(sway):.4g} deg exceeds "
                f"max_sway_deg = {math.degrees(self.max_sway):.4g} deg",
            )
        elif lp.done:
            truncated = True
            self._end(info_out, "time-limit", "time-limit", f"t_end = {lp.t_end:.6g} s reached")
        if terminated:
            reward -= self.terminal_penalty
        self._last_obs, self._last_info = (
            obs,
            {
                k: v
                for k, v in info_out.items()
                if k in ("t", "tracking_error", "sway_angle", "payload_sway_angle")
            },
        )
        return obs, float(reward), terminated, truncated, info_out

    def _sway(self, tr: Mapping[str, float]) -> float:
        """The largest |sway| [rad] that ``max-sway`` watches (module docstring)."""
        keys = ["sway_angle"] + (["sway_tangential"] if self.slewing else [])
        if self.payload:
            keys += ["payload_sway_angle"] + (["payload_sway_tangential"] if self.slewing else [])
        return max(abs(float(tr[k])) for k in keys)

    def _failed(
        self, failure: Mapping[str, Any]
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """End the episode on a failure of the physics: the last good observation, a
        reward of -terminal_penalty, terminated (see the module docstring)."""
        info = dict(
            self._last_info,
            limit_events=[],
            error=failure.get("error", ""),
            t_failed=failure.get("t_failed", math.nan),
        )
        info["t"] = failure["t"]
        self._end(info, failure["reason"], failure["status"], failure["message"])
        return self._last_obs.copy(), -float(self.terminal_penalty), True, False, info


def _number(
    name: str, value: SupportsFloat | str, allowed: str, ok: Callable[[float], bool]
) -> float:
    """value as a float, or a ValueError naming the argument and the allowed range."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a number {allowed}") from None
    if not (math.isfinite(v) and ok(v)):
        raise ValueError(f"{name} = {value!r}: must be finite and {allowed}")
    return v


class TowerCraneSlewEnv(TowerCraneEnv):
    """``cranedyn/TowerCraneSlew-v0``: :class:`TowerCraneEnv` with ``slewing=True`` on
    the built-in ``slew-90`` by default (module docstring, "Slewing")."""

    def __init__(self, scenario: Scenario | str = "slew-90", model: str = "flexible", **kw: Any):
        kw["slewing"] = True
        super().__init__(scenario, model, **kw)
