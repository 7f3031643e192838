"""Closed-loop control of the crane: drives, sensors, the stepping loop, baseline
controllers (open loop, ZV/ZVD shapers, smoothers, PD/LQR sway damping), the rigid
reference pendulum, metrics, the Gymnasium environment and controller comparison.

See docs/control.md. ``import cranedyn.control`` registers the Gymnasium id
``cranedyn/TowerCrane-v0``.
"""

from .controllers import (Controller, FunctionController, LQRSwayDamping, OpenLoop,
                          PDSwayDamping, lqr_gain)
from .drives import HOIST_LIMITS, TROLLEY_LIMITS, DriveLimits, SpeedDrive
from .loop import ClosedLoop, LoopInfo, LoopResult, scenario_variant
from .metrics import compare_summaries, summarize
from .rigid import RigidPlant, pendulum_frequency
from .sensors import MEASUREMENTS, Measurements, Sensor, SensorSuite
from .shapers import InputShaper, Smoother, shaper_impulses

__all__ = ["Controller", "FunctionController", "LQRSwayDamping", "OpenLoop", "PDSwayDamping",
           "lqr_gain", "DriveLimits", "SpeedDrive", "TROLLEY_LIMITS", "HOIST_LIMITS",
           "ClosedLoop", "LoopInfo", "LoopResult", "scenario_variant", "summarize",
           "compare_summaries", "RigidPlant", "pendulum_frequency", "MEASUREMENTS",
           "Measurements", "Sensor", "SensorSuite", "InputShaper", "Smoother",
           "shaper_impulses", "ENV_ID"]

ENV_ID = "cranedyn/TowerCrane-v0"


def _register():
    try:
        import gymnasium
    except ImportError:  # pragma: no cover
        return
    if ENV_ID not in gymnasium.envs.registry:
        gymnasium.register(id=ENV_ID, entry_point="cranedyn.control.env:TowerCraneEnv")


_register()
