"""The built-in cable demo: the T8063's 60 m hoisting rope and hook as a free pendulum.

A 60 m steel rope (Table 2 of the paper: radius 10 mm, E = 50 GPa, rho = 7850 kg/m^3)
pinned at the trolley, hook of 30.44 kN at its end, released from rest at a small
angle from its static equilibrium under gravity. The period is compared with the
heavy-extensible-string reference of ``cranedyn.verify.references``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..constants import G
from ..integrate import generalized_alpha
from ..verify.references import hanging_string_frequencies
from .model import Cable, CableResult
from .section import CableSection

ROPE_LENGTH = 60.0  # [m]
HOOK_MASS = 30440.0 / G  # [kg]
GRAVITY = G  # [m/s^2]


@dataclass(frozen=True)
class DemoResult:
    result: CableResult
    period: float  # measured [s]
    period_reference: float  # [s]
    wall_time: float  # [s]
    amplitude: float  # initial swing angle [rad]


def rope_pendulum(
    n_elements: int = 10,
    t_end: float = 35.0,
    dt: float = 0.02,
    amplitude: float = 0.02,
    rho_inf: float = 0.9,
) -> DemoResult:
    """Run the demo; lengths m, times s, angle rad."""
    if not (isinstance(n_elements, int) and 1 <= n_elements <= 1000):
        raise ValueError(f"elements = {n_elements!r}: must be an integer in [1, 1000]")
    if not (0 < amplitude <= 0.5):
        raise ValueError(f"amplitude = {amplitude!r}: must be in (0, 0.5] rad")
    if not (dt > 0 and t_end > dt):
        raise ValueError(f"dt = {dt!r}, t_end = {t_end!r}: need 0 < dt < t_end [s]")
    rope = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    cab = Cable.straight((0, 0, 0), (0, 0, -ROPE_LENGTH), n_elements, rope)
    cab.fix(0).add_point_mass(-1, HOOK_MASS).set_gravity((0, 0, -GRAVITY))
    model = cab.build()
    t0 = time.perf_counter()
    q = model.static_equilibrium().reshape(-1, 6)
    c, s = np.cos(amplitude), np.sin(amplitude)
    R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    q0 = np.concatenate([q[:, :3] @ R.T, q[:, 3:] @ R.T], axis=1).ravel()
    res = model.simulate(model.state(q0), t_end, dt, generalized_alpha(rho_inf))
    wall = time.perf_counter() - t0
    x = res.positions[:, -1, 0]
    i = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    crossings = res.t[i] - x[i] * (res.t[i + 1] - res.t[i]) / (x[i + 1] - x[i])
    period = float(np.mean(np.diff(crossings))) if crossings.size >= 2 else float("nan")
    omega = hanging_string_frequencies(
        ROPE_LENGTH, rope.rhoA, HOOK_MASS, g=GRAVITY, EA=rope.EA, n=1
    )[0]
    return DemoResult(res, period, float(2 * np.pi / omega), wall, amplitude)
