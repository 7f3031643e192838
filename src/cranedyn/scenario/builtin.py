"""Built-in scenarios: the paper's two envelope paths (docs/model.md section 6).

The paper (Yu & Li 2025, section 5) does not give its paths exactly; these model its
description (exact numbers also in docs/scenarios.md):

* ``paper-straight``: 60 m rope of 60 elements (Ls = 1 m); the payload rises along a
  straight line from 60 m to 40 m below the track while the trolley runs out from
  x = 14 m to x = 44 m at 1 m/s (jerk-limited S-curve on x: a_max = 0.5 m/s^2,
  j_max = 0.5 m/s^3, start at t = 1 s, end at t = 34 s); the rope shortens 60 m -> 40 m.
* ``paper-curve``: the payload descends along a cubic Bezier curve from 60 m to 65 m
  below the track (horizontal tangents at both ends) while the trolley runs out from
  14 m to 50 m at 1 m/s (same profile, t = 1 s .. 40 s); the rope lengthens 60 -> 65 m.

Heights are given relative to the track height at the path's start (``heights =
"track"``), so the initial rope is exactly 60 m whatever the structure's track height.
"""

from __future__ import annotations

import pathlib

from .schema import Scenario
from .toml_io import load_scenario_text

__all__ = ["BUILTIN_DIR", "builtin_names", "builtin_scenario", "builtin_toml"]

BUILTIN_DIR = pathlib.Path(__file__).resolve().parent

_COMMON_HEAD = """\
[structure]
model = "T8063"            # reduced T8063 lattice model ("rigid": straight rigid track)
preset = "T8063-paper"     # the paper's crane data, first order ("T8063": balanced, P-Delta)
n_modes = 100              # retained modes (paper: 100)
static_correction = true   # add static-correction (Ritz) vectors
damping_ratio = 0.01       # modal damping ratio
as_built = true            # erected plumb, jib cambered: self-weight deflection built out
track_height = 68.0        # m, rope top point height (rigid track; motion validation)

[rope]                     # paper Table 2
radius = 0.01              # m
E = 50e9                   # Pa, effective Young's modulus
rho = 7850.0               # kg/m^3
bending_factor = 1.0       # factor on EI
damping_time = 0.0         # s, Kelvin-Voigt (off)
element_length = 1.0       # m, Ls: 60 m rope = 60 elements
split_factor = 1.5         # split above 1.5 Ls (paper)
merge_factor = 0.5         # merge below 0.5 Ls (paper)
curvature = "paper"

[hook]
hook_mass = 3102.9561671763504   # kg, T8063 trolley+hook self-weight 30.44 kN / 9.81
payload_mass = 0.0               # kg, no payload: the hook self-weight hangs (paper)

[trolley]
mass = 0.0                 # kg, the paper puts the trolley weight into the hook
initial_position = 14.0    # m along the jib (paper)
"""

_COMMON_TAIL = """\
[solver]
scheme = "generalized-alpha"
dt = 0.05                  # s: halving it moves the payload path by < 1 mm RMS and the peaks by < 0.2 %
rho_inf = 0.8
beta = 0.3025              # newmark only
gamma = 0.6                # newmark only
newton_tol = 1e-8
max_iter = 25
newton = "modified"        # or "full": a new tangent at every iteration (docs/performance.md)
max_step_halvings = 6

[output]
every = 0.05               # s
paraview = false           # true: also paraview/crane.pvd (as `cranedyn export --vtk`)
"""

_TOML = {
    "paper-straight": f"""\
# Built-in scenario "paper-straight" (Yu & Li 2025, section 5, Fig. 6a; path modelled on
# its description): the payload rises along a straight line while the trolley runs out
# from 14 m at 1 m/s; the 60 m rope shortens to 40 m (elements 60 -> 40).

[scenario]
name = "paper-straight"
description = "Payload rises on a straight line (rope 60 m -> 40 m) while the trolley runs out from 14 m to 44 m at 1 m/s"
t_end = 45.0               # s: move from 1 s to 34 s, then 11 s of residual sway

{_COMMON_HEAD}
[motion.path]
type = "straight"
heights = "track"          # z relative to the track height at the start: -60 = 60 m rope
start = [14.0, -60.0]      # m, (x, z)
end = [44.0, -40.0]        # m
along = "x"                # the profile drives x: the trolley runs at 1 m/s
v_max = 1.0                # m/s
a_max = 0.5                # m/s^2
j_max = 0.5                # m/s^3 (S-curve: 3 s ramps)
t_start = 1.0              # s

{_COMMON_TAIL}""",
    "paper-curve": f"""\
# Built-in scenario "paper-curve" (Yu & Li 2025, section 5, Fig. 6b; path modelled on its
# description): the payload descends along a smooth curve while the trolley runs out
# from 14 m at 1 m/s; the 60 m rope lengthens to 65 m (elements 60 -> 65).

[scenario]
name = "paper-curve"
description = "Payload descends along a cubic Bezier curve (rope 60 m -> 65 m) while the trolley runs out from 14 m to 50 m at 1 m/s"
t_end = 50.0               # s: move from 1 s to 40 s, then 10 s of residual sway

{_COMMON_HEAD}
[motion.path]
type = "curve"
heights = "track"          # z relative to the track height at the start
# cubic Bezier control points (x, z) in m: equally spaced x, so x(u) is linear and
# z = -60 - 5 (3u^2 - 2u^3): horizontal at both ends, steepest (0.21) in the middle
points = [[14.0, -60.0], [26.0, -60.0], [38.0, -65.0], [50.0, -65.0]]
along = "x"                # the profile drives x: the trolley runs at 1 m/s
v_max = 1.0                # m/s
a_max = 0.5                # m/s^2
j_max = 0.5                # m/s^3
t_start = 1.0              # s

{_COMMON_TAIL}""",
}


# --- slewing built-ins (issue 13) -----------------------------------------------------
_SLEW_HEAD = _COMMON_HEAD.split("[hook]")[0]  # [structure] and [rope] as the paper's

_TOML["slew-90"] = f"""\
# Built-in scenario "slew-90": a 90 degree slew at the T8063's top speed (0.8 rpm,
# jerk-limited) with the trolley at 40 m and a 5 t payload on a 40 m rope; the payload
# swings radially (centrifugal) and tangentially (the slew's acceleration and stop).

[scenario]
name = "slew-90"
description = "90 degree slew at 0.8 rpm, trolley at 40 m, 5 t payload on a 40 m rope"
t_end = 50.0               # s: the slew runs from 1 s to 32.2 s, then ~18 s of residual sway

{_SLEW_HEAD}
[hook]
hook_mass = 3102.9561671763504   # kg, T8063 trolley+hook self-weight 30.44 kN / 9.81
payload_mass = 5000.0            # kg (load chart at 40 m: 9.2 t)

[trolley]
mass = 0.0                 # kg, the trolley weight is in the hook (as the paper)

[motion.trolley]
type = "constant"
value = 40.0               # m

[motion.hoist]
type = "constant"
value = 40.0               # m, free rope length

[motion.slew]
type = "jerk_limited"
start = 0.0                # rad
end = 1.5707963267948966   # rad: 90 degrees counter-clockwise
v_max = 0.08377580409572781  # rad/s: 0.8 rpm, the T8063's top slewing speed
a_max = 0.008              # rad/s^2 (the crane data's limit: 0.01)
j_max = 0.004              # rad/s^3 (2 s jerk phases)
t_start = 1.0              # s

{_COMMON_TAIL}"""

_TOML["pick-and-place"] = f"""\
# Built-in scenario "pick-and-place": a 3 t load picked 2 m above the ground at 20 m
# radius, lifted over a 20 m obstacle, slewed by 115 degrees while the trolley runs
# out to 45 m, and lowered to 5 m: slew, trolley and hoist together along a 3D path
# whose corners are blended (3 s overlaps), so the drives never all stop.

[scenario]
name = "pick-and-place"
description = "3 t load: lift 2 m -> 22 m at 20 m radius, slew 115 deg while running out to 45 m, lower to 5 m"
t_end = 90.0               # s: the move runs from 1 s to 75 s, then 15 s of residual sway

{_SLEW_HEAD}
[hook]
hook_mass = 3102.9561671763504   # kg, T8063 trolley+hook self-weight 30.44 kN / 9.81
payload_mass = 3000.0            # kg (load chart at 45 m: 7.8 t)

[trolley]
mass = 0.0                 # kg, the trolley weight is in the hook (as the paper)

[motion.path3d]
type = "waypoints"
heights = "ground"         # z: payload height above the ground
# [r (m), theta (rad), z (m)]: pick, lift clear of the obstacle, slew + run out, place
points = [[20.0, 0.0, 2.0], [20.0, 0.0, 22.0], [45.0, 2.0, 22.0], [45.0, 2.0, 5.0]]
blend = 3.0                # s: consecutive segments overlap (rounded corners)
t_start = 1.0              # s

[motion.path3d.trolley]    # radius axis
v_max = 1.0                # m/s
a_max = 0.5                # m/s^2
j_max = 0.5                # m/s^3

[motion.path3d.slew]       # slew axis
v_max = 0.08377580409572781  # rad/s: 0.8 rpm
a_max = 0.008              # rad/s^2 (the crane data's limit: 0.01)
j_max = 0.004              # rad/s^3

[motion.path3d.hoist]      # height axis
v_max = 1.0                # m/s
a_max = 0.5                # m/s^2
j_max = 0.5                # m/s^3

{_COMMON_TAIL}
[site]                     # the obstacle the path lifts the load over (docs/scenarios.md)
clearance = 1.0            # m, kept by the load's envelope (and the rope) from obstacles
payload_radius = 0.5       # m, sphere about the hook point holding hook block and load
obstacles = [
  # a 14 m x 14 m building 20 m high under the slew, 40-80 degrees round from the pick
  {{ type = "box", name = "building", min = [8.0, 18.0, 0.0], max = [22.0, 32.0, 20.0] }},
]
"""


# --- wind (issue 16, docs/wind.md): paper-straight in a turbulent wind -------------------
_WIND_TABLE = """\
[wind]                     # docs/wind.md
speed = 15.0               # m/s, mean speed at the reference height
reference_height = 68.0    # m: the jib (track) height
direction = 90.0           # deg: blowing towards +y, across the jib's plane
profile = "power"
alpha = 0.2                # IEC 61400-1 power-law exponent
turbulence = 0.15          # sigma_u / U_ref
spectrum = "kaimal"        # IEC 61400-1 Kaimal; Lambda_1 = 42 m (IEC, z_ref >= 60 m)
seed = 3                   # reproducible; its 3-s gust at jib height: 18.3 m/s at 28.8 s (limit 20)
sample_dt = 0.2            # s
grid_dz = 2.5              # m
CdA = 2.0                  # m^2, hook block
rope_Cdn = 1.2
rope_Cdt = 0.01
in_service_limit = 20.0    # m/s, 3-s gust at jib height (T8063 in-service limit)
exceedance = false
"""
_TOML["paper-straight-wind"] = (
    _TOML["paper-straight"]
    .replace('Built-in scenario "paper-straight"', 'Built-in scenario "paper-straight-wind"')
    .replace('name = "paper-straight"', 'name = "paper-straight-wind"')
    .replace(
        'description = "Payload rises',
        'description = "In a 15 m/s wind with 15 % turbulence across the jib: payload rises',
    )
    + "\n"
    + _WIND_TABLE
)


def builtin_names() -> list[str]:
    """Names of the built-in scenarios."""
    return list(_TOML)


def builtin_toml(name: str) -> str:
    """The complete, commented TOML text of a built-in scenario."""
    try:
        return _TOML[name]
    except KeyError:
        raise KeyError(
            f"unknown built-in scenario {name!r}; available: {', '.join(_TOML)}"
        ) from None


def builtin_scenario(name: str) -> Scenario:
    """A built-in scenario, validated."""
    return load_scenario_text(
        builtin_toml(name), base_dir=BUILTIN_DIR, source=f"(built-in {name!r})"
    )
