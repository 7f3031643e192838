"""The FMU's interface: every input, output and parameter, with its SI unit and meaning.

Pure data (no FMI library here): ``slave.py`` registers these rows with pythonfmu and
``docs/fmu.md`` lists them. A new command (the slew drive's ``slew_speed``) or a new
setting (wind) is one more row: an :class:`Input` names the ClosedLoop command key it
feeds, a :class:`Parameter` the scenario key (dotted, for
:func:`cranedyn.scenario.load_any_scenario`) or drive limit it sets.

Units are the FMI 2.0 ``UnitDefinitions`` of :data:`UNITS` (SI base-unit exponents).

Each row has a ``scope``: ``""`` (every FMU), ``"slew"`` (only the FMU of a slewing
scenario: one with ``[motion.slew]`` or a 3D path, e.g. ``slew-90``,
``pick-and-place``), ``"wind"`` (only the FMU of a scenario with a ``[wind]`` table,
e.g. ``paper-straight-wind``) or ``"payload"`` (only the FMU of a scenario with
``[payload]``: the hook block's and payload's outputs); :func:`select` picks the rows
of an FMU's features, so a planar scenario's FMU keeps exactly the variables it had
before slewing, wind and payload.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "PARAMETERS",
    "SCOPES",
    "UNITS",
    "Input",
    "Output",
    "Parameter",
    "select",
]

# the optional parts of the interface (a row's ``scope``; "" is every FMU's)
SCOPES = ("slew", "wind", "payload")

# name -> exponents of the SI base units (kg, m, s, rad) for <UnitDefinitions>
UNITS: dict[str, dict[str, float]] = {  # unit -> its <BaseUnit> attributes
    "1": {},
    "kg": {"kg": 1},
    "m": {"m": 1},
    "s": {"s": 1},
    "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1},
    "deg": {"rad": 1, "factor": 0.017453292519943295},  # deg = (pi / 180) rad
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "rad/s3": {"rad": 1, "s": -3},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3},
}


@dataclass(frozen=True)
class Input:
    """A continuous Real input held over each communication step (zero-order hold).

    command: the ClosedLoop command key it feeds; mode: the drive mode it belongs to
    ('speed' or 'accel'; the drive's ``*_accel_mode`` parameter picks one); drive: the
    drive whose limits bound it (|value| <= v_max for a speed, <= a_max for an
    acceleration; beyond, or not finite, fmi2DoStep fails with a message)."""

    name: str
    command: str
    drive: str
    mode: str
    unit: str
    description: str
    scope: str = ""


@dataclass(frozen=True)
class Output:
    """A continuous output at the end of each communication step. ``key``: the entry of
    the FMU's output dict (``slave.CraneCore.outputs``); ``kind``: 'Real' or 'Integer'."""

    name: str
    key: str
    unit: str
    description: str
    kind: str = "Real"
    scope: str = ""


@dataclass(frozen=True)
class Parameter:
    """A fixed parameter, set before fmi2ExitInitializationMode.

    target: where it goes — ``scenario:<dotted key>`` (a scenario override),
    ``limit:<drive>.<field>`` (a DriveLimits field), ``start:<drive>`` (the drive's
    position at t = 0: trolley x_T [m], hoist free rope length L [m]),
    ``loop:dt`` (the integrator step), ``mode:<drive>`` (a Boolean: the drive takes
    acceleration commands); slew: the slew angle theta [rad] at t = 0. ``kind``:
    'Real', 'Boolean' or 'Integer' (the wind's seed). ``low`` / ``high``: the allowed range (inclusive; None:
    open), checked at fmi2ExitInitializationMode; the scenario's own checks (load
    chart, rope-flow rule, ...) apply too."""

    name: str
    target: str
    unit: str
    description: str
    low: float | None = None
    high: float | None = None
    kind: str = "Real"
    low_open: bool = False  # True: low itself is not allowed (> low)
    scope: str = ""


def select(rows: tuple, features: tuple[str, ...] | list[str]) -> tuple:
    """The rows of ``rows`` (INPUTS, OUTPUTS or PARAMETERS) an FMU with ``features``
    (a subset of :data:`SCOPES`) has: every row of scope "" and those of its features,
    a name once (``payload_y`` is a slewing and a payload output: the first row)."""
    bad = [f for f in features if f not in SCOPES]
    if bad:
        raise ValueError(f"FMU features {bad}: allowed {', '.join(SCOPES)}")
    out: dict[str, object] = {}
    for r in rows:
        if (r.scope == "" or r.scope in features) and r.name not in out:
            out[r.name] = r
    return tuple(out.values())


INPUTS: tuple[Input, ...] = (
    Input(
        "trolley_speed_cmd",
        "trolley_speed",
        "trolley",
        "speed",
        "m/s",
        "Trolley speed command along the jib (positive: outwards); the drive ramps to it "
        "at trolley_a_max; magnitude at most trolley_v_max",
    ),
    Input(
        "trolley_accel_cmd",
        "trolley_accel",
        "trolley",
        "accel",
        "m/s2",
        "Trolley acceleration command (used when trolley_accel_mode); magnitude at most "
        "trolley_a_max; the speed saturates at trolley_v_max",
    ),
    Input(
        "hoist_speed_cmd",
        "hoist_speed",
        "hoist",
        "speed",
        "m/s",
        "Hoist speed command: rate of the free rope length (positive pays rope out, "
        "lowering the hook); magnitude at most hoist_v_max",
    ),
    Input(
        "hoist_accel_cmd",
        "hoist_accel",
        "hoist",
        "accel",
        "m/s2",
        "Hoist acceleration command (used when hoist_accel_mode); magnitude at most hoist_a_max",
    ),
    Input(
        "slew_speed_cmd",
        "slew_speed",
        "slew",
        "speed",
        "rad/s",
        "Slew speed command (positive: counter-clockwise seen from above); the drive "
        "approaches it jerk-limited at slew_j_max and slew_a_max; magnitude at most slew_v_max",
        scope="slew",
    ),
    Input(
        "slew_accel_cmd",
        "slew_accel",
        "slew",
        "accel",
        "rad/s2",
        "Slew acceleration command (used when slew_accel_mode); magnitude at most "
        "slew_a_max; the speed saturates at slew_v_max",
        scope="slew",
    ),
)

OUTPUTS: tuple[Output, ...] = (
    Output("trolley_position", "trolley_position", "m", "Trolley position x_T along the jib"),
    Output("trolley_speed", "trolley_speed", "m/s", "Trolley speed dx_T/dt"),
    Output("rope_length", "rope_length", "m", "Free rope length L (sheave to hook)"),
    Output(
        "rope_speed", "rope_speed", "m/s", "Rate of the free rope length (positive: paying out)"
    ),
    Output("payload_x", "payload_x", "m", "Payload (hook) position x, inertial frame"),
    Output("payload_z", "payload_z", "m", "Payload (hook) height z, inertial frame"),
    Output(
        "sway_angle",
        "sway_angle",
        "rad",
        "Angle of the line trolley point -> payload from the downward vertical "
        "(positive: payload on the +x side)",
    ),
    Output("sway_rate", "sway_rate", "rad/s", "Time derivative of sway_angle"),
    Output(
        "rope_angle",
        "rope_angle",
        "rad",
        "Angle of the rope just below the sheave from the vertical (rigid model: sway_angle)",
    ),
    Output("rope_tension", "tension", "N", "Rope force at the trolley"),
    Output(
        "jib_tip_deflection",
        "tip_deflection",
        "m",
        "Vertical jib-tip displacement (negative: down; 0 without a flexible structure)",
    ),
    Output(
        "von_mises_peak",
        "von_mises_peak",
        "Pa",
        "Largest von Mises stress over all structure members now, self-weight "
        "included (0 without a flexible structure)",
    ),
    Output(
        "trolley_power",
        "trolley_power",
        "W",
        "Power the trolley drive puts into the crane (negative: it brakes)",
    ),
    Output(
        "hoist_power",
        "hoist_power",
        "W",
        "Power the hoist drive puts into the crane (negative while lowering a load)",
    ),
    Output(
        "rope_elements",
        "n_elements",
        "1",
        "Number of rope elements after remeshing (0 for the rigid model)",
        "Integer",
    ),
    Output(
        "slew_angle",
        "slew_angle",
        "rad",
        "Slew angle theta of the jib about the mast's vertical axis (counter-clockwise "
        "seen from above; 0: the jib along +x)",
        scope="slew",
    ),
    Output("slew_rate", "slew_rate", "rad/s", "Slew rate dtheta/dt", scope="slew"),
    Output(
        "payload_y",
        "payload_y",
        "m",
        "Payload (hook) position y, inertial frame",
        scope="slew",
    ),
    Output(
        "sway_tangential",
        "sway_tangential",
        "rad",
        "Sway angle of the line trolley point -> payload in the vertical plane normal to "
        "the jib (positive: payload ahead, counter-clockwise); sway_angle is then the "
        "radial one, in the jib's vertical plane",
        scope="slew",
    ),
    Output(
        "sway_tangential_rate",
        "sway_tangential_rate",
        "rad/s",
        "Time derivative of sway_tangential",
        scope="slew",
    ),
    Output(
        "slew_torque",
        "slew_torque",
        "N.m",
        "Torque about the mast's axis the slew drive exerts to hold the jib on its law",
        scope="slew",
    ),
    Output(
        "slew_power",
        "slew_power",
        "W",
        "Power the slew drive puts into the crane, slew_torque * slew_rate",
        scope="slew",
    ),
    # [payload]: payload_x/y/z are then the payload's centre of mass, sway_angle the
    # rope's chord to the hook (control/payload_plant.py)
    *(
        Output(
            f"hook_{c}",
            f"hook_{c}",
            "m",
            f"Hook position {c}, inertial frame: the hook block's centre of mass "
            "(the rope's bottom node with the point hook)",
            scope="payload",
        )
        for c in "xyz"
    ),
    *(
        Output(
            f"hook_v{c}", f"hook_v{c}", "m/s", f"Hook velocity {c}, inertial frame", scope="payload"
        )
        for c in "xyz"
    ),
    Output(
        "payload_y",
        "payload_y",
        "m",
        "Payload position y, inertial frame (its centre of mass)",
        scope="payload",
    ),
    *(
        Output(
            f"payload_v{c}",
            f"payload_v{c}",
            "m/s",
            f"Payload centre-of-mass velocity {c}, inertial frame",
            scope="payload",
        )
        for c in "xyz"
    ),
    Output(
        "payload_sway_angle",
        "payload_sway_angle",
        "rad",
        "Angle of the line trolley point -> payload centre from the downward vertical "
        "in the jib's vertical plane (sway_angle is the rope's chord to the hook)",
        scope="payload",
    ),
    Output(
        "payload_sway_rate",
        "payload_sway_rate",
        "rad/s",
        "Time derivative of payload_sway_angle",
        scope="payload",
    ),
    Output(
        "payload_sway_tangential",
        "payload_sway_tangential",
        "rad",
        "Angle of the line trolley point -> payload centre from the downward vertical "
        "in the vertical plane normal to the jib (planar crane: towards +y)",
        scope="payload",
    ),
    Output(
        "payload_sway_tangential_rate",
        "payload_sway_tangential_rate",
        "rad/s",
        "Time derivative of payload_sway_tangential",
        scope="payload",
    ),
)

PARAMETERS: tuple[Parameter, ...] = (
    Parameter(
        "payload_mass",
        "scenario:hook.payload_mass",
        "kg",
        "Payload mass on the hook (checked against the load chart at the initial radius)",
        low=0.0,
    ),
    Parameter(
        "trolley_initial_position",
        "start:trolley",
        "m",
        "Trolley position at t = 0 (the crane starts at rest in static equilibrium)",
    ),
    Parameter(
        "rope_initial_length",
        "start:hoist",
        "m",
        "Free rope length at t = 0",
    ),
    Parameter(
        "structure_damping_ratio",
        "scenario:structure.damping_ratio",
        "1",
        "Modal damping ratio of the crane structure (flexible model on the T8063 only)",
        low=0.0,
        high=0.2,
    ),
    Parameter(
        "trolley_v_max", "limit:trolley.v_max", "m/s", "Trolley top speed", 0.0, low_open=True
    ),
    Parameter(
        "trolley_a_max",
        "limit:trolley.a_max",
        "m/s2",
        "Trolley acceleration limit",
        0.0,
        low_open=True,
    ),
    Parameter("trolley_tau", "limit:trolley.tau", "s", "Trolley speed-loop lag (0: none)", low=0.0),
    Parameter("trolley_x_min", "limit:trolley.x_min", "m", "Inner trolley limit switch position"),
    Parameter("trolley_x_max", "limit:trolley.x_max", "m", "Outer trolley limit switch position"),
    Parameter("hoist_v_max", "limit:hoist.v_max", "m/s", "Hoist top speed", 0.0, low_open=True),
    Parameter(
        "hoist_a_max", "limit:hoist.a_max", "m/s2", "Hoist acceleration limit", 0.0, low_open=True
    ),
    Parameter("hoist_tau", "limit:hoist.tau", "s", "Hoist speed-loop lag (0: none)", low=0.0),
    Parameter(
        "hoist_length_min", "limit:hoist.x_min", "m", "Shortest free rope length (upper limit)"
    ),
    Parameter(
        "hoist_length_max", "limit:hoist.x_max", "m", "Longest free rope length (lower limit)"
    ),
    Parameter(
        "internal_step",
        "loop:dt",
        "s",
        "Integrator time step of the flexible model, independent of the communication "
        "step (a step that is not a multiple of it ends with one shorter step); the "
        "rigid model integrates with DOP853 to rtol 1e-9 and ignores it",
        0.0,
        0.1,
        low_open=True,
    ),
    Parameter(
        "trolley_accel_mode",
        "mode:trolley",
        "1",
        "false: the trolley follows trolley_speed_cmd; true: trolley_accel_cmd",
        kind="Boolean",
    ),
    Parameter(
        "hoist_accel_mode",
        "mode:hoist",
        "1",
        "false: the hoist follows hoist_speed_cmd; true: hoist_accel_cmd",
        kind="Boolean",
    ),
    # the slew drive (slewing scenarios): the scenario's structure.slew_max_* by default; no
    # angle limits (a collector ring lets the jib turn without end)
    Parameter(
        "slew_initial_angle",
        "start:slew",
        "rad",
        "Slew angle at t = 0 (the crane starts at rest)",
        scope="slew",
    ),
    Parameter(
        "slew_v_max",
        "limit:slew.v_max",
        "rad/s",
        "Slew top speed",
        0.0,
        low_open=True,
        scope="slew",
    ),
    Parameter(
        "slew_a_max",
        "limit:slew.a_max",
        "rad/s2",
        "Slew acceleration limit",
        0.0,
        low_open=True,
        scope="slew",
    ),
    Parameter(
        "slew_j_max",
        "limit:slew.j_max",
        "rad/s3",
        "Slew jerk limit of speed commands",
        0.0,
        low_open=True,
        scope="slew",
    ),
    Parameter(
        "slew_accel_mode",
        "mode:slew",
        "1",
        "false: the slew drive follows slew_speed_cmd; true: slew_accel_cmd",
        kind="Boolean",
        scope="slew",
    ),
    # the wind of a scenario with a [wind] table (docs/wind.md): its other keys
    # (profile, spectrum, gust, ...) stay the scenario's; drag acts on the flexible
    # model only
    Parameter(
        "wind_speed",
        "scenario:wind.speed",
        "m/s",
        "Mean wind speed at the scenario's wind reference height",
        0.0,
        60.0,
        scope="wind",
    ),
    Parameter(
        "wind_direction",
        "scenario:wind.direction",
        "deg",
        "Direction the wind blows towards, from +x counter-clockwise seen from above "
        "(0: along the jib at zero slew)",
        -360.0,
        360.0,
        scope="wind",
    ),
    Parameter(
        "wind_turbulence",
        "scenario:wind.turbulence",
        "1",
        "Turbulence intensity sigma_u / U_ref",
        0.0,
        0.5,
        scope="wind",
    ),
    Parameter(
        "wind_seed",
        "scenario:wind.seed",
        "1",
        "Seed of the turbulence box (the same seed: the same wind)",
        0.0,
        2.0**31 - 1,
        kind="Integer",
        scope="wind",
    ),
)
