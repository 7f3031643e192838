"""The built-in campaigns (``cranedyn campaign baselines --out DIR``)."""

from __future__ import annotations

__all__ = ["builtin_campaign_names", "builtin_campaign_text"]

_BASELINES = """\
# Built-in campaign "baselines": four baseline controllers on paper-straight, paired
# (every controller and plant sees the same 25 sampled conditions and the same sensor
# noise), on the flexible T8063 crane and on the rigid reference pendulum:
# 4 controllers x 25 samples x 2 plants = 200 cases.

[campaign]
name = "baselines"
description = "open loop, ZV, ZVD and LQR on paper-straight over payload mass, initial rope length and sway-sensor noise"
seed = 17

[base]
scenario = "paper-straight"
# the rope elements of the README's controller table (6 m): the sway is the rope's
# first mode, which 6 m elements resolve (docs/control.md)
set = { "rope.element_length" = 6.0 }

[run]
kind = "closed-loop"
plants = ["flexible", "rigid"]
period = 0.1          # s, control period
t_end = "auto"        # the motion end + 3 sway periods (as cranedyn compare)

controllers = ["open-loop", "zv", "zvd", "lqr"]

[sensors]             # noise: standard deviation [unit of the measurement]
trolley_position = { noise = 0.005 }   # m
trolley_speed = { noise = 0.01 }       # m/s
rope_length = { noise = 0.02 }         # m
sway_angle = { noise = 0.0 }           # rad: a factor below
sway_rate = { noise = 0.0005 }         # rad/s

[design]
type = "lhs"          # Latin hypercube (scipy.stats.qmc), seeded by campaign.seed
samples = 25
paired = true

[[factors]]
key = "hook.payload_mass"        # kg; the load chart allows 8031 kg at the path's 44 m
name = "payload_mass"
range = [0.0, 8000.0]

[[factors]]
key = "motion.path.start[1]"     # m, the path's start height below the track:
name = "path_start_z"            # -60 is a 60 m initial rope (L0 in the table)
range = [-65.0, -45.0]

[[factors]]
key = "sensors.sway_angle.noise" # rad
name = "sway_noise"
range = [0.0, 0.002]
"""

_QUICK = """\
# Built-in campaign "baselines-quick": the "baselines" design on a rigid track and the
# rigid pendulum only, 5 samples (20 cases, about a minute on one core).

[campaign]
name = "baselines-quick"
seed = 17

[base]
scenario = "paper-straight"
set = { "structure.model" = "rigid", "rope.element_length" = 6.0 }

[run]
plants = ["rigid"]
t_end = "auto"

controllers = ["open-loop", "zv", "zvd", "lqr"]

[sensors]
trolley_position = { noise = 0.005 }
trolley_speed = { noise = 0.01 }
rope_length = { noise = 0.02 }
sway_angle = { noise = 0.0 }
sway_rate = { noise = 0.0005 }

[design]
type = "lhs"
samples = 5

[[factors]]
key = "hook.payload_mass"
name = "payload_mass"
range = [0.0, 8000.0]

[[factors]]
key = "motion.path.start[1]"
name = "path_start_z"
range = [-65.0, -45.0]

[[factors]]
key = "sensors.sway_angle.noise"
name = "sway_noise"
range = [0.0, 0.002]
"""

_TEXT = {"baselines": _BASELINES, "baselines-quick": _QUICK}


def builtin_campaign_names() -> tuple[str, ...]:
    return tuple(_TEXT)


def builtin_campaign_text(name: str) -> str:
    """The TOML text of a built-in campaign (KeyError for an unknown name)."""
    return _TEXT[name]
