"""The FMU's interface: every input, output and parameter, with its SI unit and meaning.

Pure data (no FMI library here): ``slave.py`` registers these rows with pythonfmu and
``docs/fmu.md`` lists them. A new command (the slew drive's ``slew_speed``) or a new
setting (wind) is one more row: an :class:`Input` names the ClosedLoop command key it
feeds, a :class:`Parameter` the scenario key (dotted, for
:func:`cranedyn.scenario.load_any_scenario`) or drive limit it sets.

Units are the FMI 2.0 ``UnitDefinitions`` of :data:`UNITS` (SI base-unit exponents).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "INPUTS",
    "OUTPUTS",
    "PARAMETERS",
    "UNITS",
    "Input",
    "Output",
    "Parameter",
]

# name -> exponents of the SI base units (kg, m, s, rad) for <UnitDefinitions>
UNITS: dict[str, dict[str, int]] = {
    "1": {},
    "kg": {"kg": 1},
    "m": {"m": 1},
    "s": {"s": 1},
    "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2},
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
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


@dataclass(frozen=True)
class Output:
    """A continuous output at the end of each communication step. ``key``: the entry of
    the FMU's output dict (``slave.CraneCore.outputs``); ``kind``: 'Real' or 'Integer'."""

    name: str
    key: str
    unit: str
    description: str
    kind: str = "Real"


@dataclass(frozen=True)
class Parameter:
    """A fixed parameter, set before fmi2ExitInitializationMode.

    target: where it goes — ``scenario:<dotted key>`` (a scenario override),
    ``limit:<drive>.<field>`` (a DriveLimits field), ``start:<drive>`` (the drive's
    position at t = 0: trolley x_T [m], hoist free rope length L [m]),
    ``loop:dt`` (the integrator step), ``mode:<drive>`` (a Boolean: the drive takes
    acceleration commands). ``low`` / ``high``: the allowed range (inclusive; None:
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
)
