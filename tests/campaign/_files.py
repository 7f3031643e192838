"""Small campaign files for the tests: a rigid track, 6 m rope elements, a few seconds."""

QUICK = """\
[campaign]
name = "quick"
seed = 5

[base]
scenario = "paper-straight"
set = { "structure.model" = "rigid", "rope.element_length" = 6.0 }

[run]
plants = ["flexible", "rigid"]
t_end = 3.0
controllers = ["open-loop", { type = "pd", name = "pd-soft", params = { zeta = 0.3 } }]

[sensors]
trolley_position = { noise = 0.005 }
trolley_speed = {}
rope_length = {}
sway_angle = {}
sway_rate = {}

[design]
type = "lhs"
samples = 2

[[factors]]
key = "hook.payload_mass"
range = [0.0, 4000.0]

[[factors]]
key = "sensors.sway_angle.noise"
name = "sway_noise"
range = [0.0, 0.002]
"""

# a 2 x 2 grid of which one corner (7000 kg at a 50 m radius: the chart allows 6703 kg)
# exceeds the load chart;
# each end of each factor alone, with the other at its base value, is allowed
GRID_WITH_A_BAD_CORNER = """\
[campaign]
name = "corner"

[base]
scenario = "paper-straight"
set = { "structure.model" = "rigid", "rope.element_length" = 6.0 }

[run]
plants = ["rigid"]
t_end = 2.0
controllers = ["open-loop"]

[design]
type = "grid"

[[factors]]
key = "hook.payload_mass"
values = [0.0, 7000.0]

[[factors]]
key = "motion.path.end[0]"
name = "end_x"
values = [44.0, 50.0]
"""
