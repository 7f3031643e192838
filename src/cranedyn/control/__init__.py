"""Closed-loop control of the crane: drives, sensors, the stepping loop, baseline
controllers (open loop, ZV/ZVD shapers, smoothers, PD/LQR sway damping), the rigid
reference pendulum, metrics, the Gymnasium environment and controller comparison.

See docs/control.md. ``import cranedyn.control`` registers the Gymnasium id
``cranedyn/TowerCrane-v0`` and its slewing twin ``cranedyn/TowerCraneSlew-v0``.
"""

import gymnasium

from .controllers import (
    Controller,
    FunctionController,
    LQRSwayDamping,
    OpenLoop,
    PDSwayDamping,
    lqr_gain,
)
from .drives import HOIST_LIMITS, TROLLEY_LIMITS, DriveLimits, SpeedDrive
from .loop import ClosedLoop, LoopInfo, LoopResult, scenario_variant
from .metrics import compare_summaries, summarize
from .plant import Plant
from .rigid import RigidPlant, pendulum_frequency
from .sensors import MEASUREMENTS, Measurements, Sensor, SensorSuite
from .shapers import InputShaper, Smoother, shaper_impulses

__all__ = [
    "ENV_ID",
    "HOIST_LIMITS",
    "MEASUREMENTS",
    "SLEW_ENV_ID",
    "TROLLEY_LIMITS",
    "ClosedLoop",
    "Controller",
    "DriveLimits",
    "FunctionController",
    "InputShaper",
    "LQRSwayDamping",
    "LoopInfo",
    "LoopResult",
    "Measurements",
    "OpenLoop",
    "PDSwayDamping",
    "Plant",
    "RigidPlant",
    "Sensor",
    "SensorSuite",
    "Smoother",
    "SpeedDrive",
    "compare_summaries",
    "lqr_gain",
    "pendulum_frequency",
    "scenario_variant",
    "shaper_impulses",
    "summarize",
]

ENV_ID = "cranedyn/TowerCrane-v0"
SLEW_ENV_ID = "cranedyn/TowerCraneSlew-v0"


def _register() -> None:
    # the entry point is a string: control.env (and the crane behind it) loads on gym.make
    if ENV_ID not in gymnasium.envs.registry:
        gymnasium.register(id=ENV_ID, entry_point="cranedyn.control.env:TowerCraneEnv")
    if SLEW_ENV_ID not in gymnasium.envs.registry:
        gymnasium.register(id=SLEW_ENV_ID, entry_point="cranedyn.control.env:TowerCraneSlewEnv")


_register()
