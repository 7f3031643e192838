"""Write examples/winch/paper-straight-winch.toml: the built-in paper-straight with its
hoist driven by a winch (docs/winch.md, "paper-straight on the winch").

The drive is bench/winch_paper_straight.py's illustrative winch: 0.3 m drum (100 kg m^2),
50:1 gear, 0.5 kg m^2 motor of 400 N m up to 157 rad/s, a PI speed loop with
omega_n = 10 rad/s, zeta = 1 on J = 100 + 50^2 0.5 = 1350 kg m^2 (kp = 2 zeta omega_n J,
ki = omega_n^2 J), no brake. Its speed command is the paper's hoisting law turned into
drum speed, omega_cmd(t) = -L'(t) / r (the rope length L(t) of the built-in's path,
sampled every 0.05 s, the built-in's step; piecewise linear between). The path stays the
reference the payload is measured against (summary.json's rmse_m).

    python examples/winch/make_paper_straight_winch.py [OUT.toml]
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

from cranedyn.scenario import builtin_scenario, scenario_to_toml
from cranedyn.scenario.build import build
from cranedyn.scenario.toml_io import toml_value

R = 0.3  # m, drum radius
J = 100.0 + 50.0**2 * 0.5  # kg m^2, drum + gear^2 x motor
WN = 10.0  # rad/s, the speed loop's natural frequency (zeta = 1)


def text() -> str:
    """The scenario file's text."""
    sc = builtin_scenario("paper-straight")
    law = build(sc).parts.rope_length
    ts = np.round(np.arange(0.0, sc.scenario.t_end + 1e-9, 0.05), 10)
    speeds = [round(-float(law(float(t))[1]) / R, 12) + 0.0 for t in ts]
    body = scenario_to_toml(sc, inline_tables=True)
    body = body.replace('"paper-straight"', '"paper-straight-winch"', 2)
    body = body.replace(
        f"description = {toml_value(sc.scenario.description)}",
        'description = "paper-straight with the hoist driven by a winch: drum speed command '
        "-L'(t)/r, PI speed loop, 400 N m motor through a 50:1 gear\"",
        1,
    )
    head = (
        "# paper-straight with the hoist driven by a winch (docs/winch.md): written by\n"
        "# examples/winch/make_paper_straight_winch.py; the drum speed command is the\n"
        "# built-in's hoisting law, -L'(t) / r, every 0.05 s.\n"
    )
    winch = (
        "\n[winch]\n"
        f"drum_radius = {R!r}        # m\n"
        "drum_inertia = 100.0      # kg m^2\n"
        "motor_inertia = 0.5       # kg m^2, motor side\n"
        "gear_ratio = 50.0         # motor speed / drum speed\n"
        "rated_torque = 400.0      # N m, motor side\n"
        "base_speed = 157.0        # rad/s, motor side\n"
        f"kp = {2.0 * WN * J!r}           # N m s/rad: 2 zeta omega_n J\n"
        f"ki = {WN * WN * J!r}         # N m/rad: omega_n^2 J\n"
        "brake_torque = 0.0        # N m: no brake\n"
        "falls = 1\n"
        "[winch.command]           # rad/s, + hoists: -L'(t) / r\n"
        f"times = {toml_value([float(t) for t in ts])}\n"
        f"speeds = {toml_value(speeds)}\n"
    )
    return head + body + winch


if __name__ == "__main__":
    here = pathlib.Path(__file__).with_name("paper-straight-winch.toml")
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here
    out.write_text(text())
    print(f"wrote {out}")
