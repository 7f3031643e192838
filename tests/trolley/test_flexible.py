"""The driven trolley on the flexible T8063 (docs/trolley.md): the trolley point
interpolated on the deforming jib at s_T, the trolley's mass riding on the modes, the
rope paid out at 0.5 m/s while the trolley runs out and is braked.

dE = W_motor - W_brake - W_roll + W_hoist - D (docs/trolley.md §4) with E the rope's,
hook's, modes', trolley's and drive's energy; structure: 20 modes + static corrections,
zeta = 1 %; rho_inf = 1 (no numerical dissipation)."""

import numpy as np
import pytest

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import CraneParts, RemeshRule, RopeMesh
from cranedyn.system.trolley_crane import TrolleyCrane, run
from cranedyn.system.trolley_drive import TrolleyDrive, trolley_speed_command
from cranedyn.system.winch import WinchDrive

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)  # the T8063's
M_HOOK = 30440.0 / 9.81


def _trap(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


@pytest.mark.slow  # the T8063's modes and 600 steps of the dense path (~1-3 min)
def test_flexible_t8063_run_and_energy_balance():
    """The trolley (2 t) run out 3.3 m at up to 1 m/s and braked, on the deforming jib
    while 3103 kg are paid out from 30 m at 0.5 m/s, 6 s at h = 0.01 s. Measured: motor
    work 1982 J, rolling loss 1786 J, brake 3.0 J, damping 2.2 J, the hoist's work
    -73.7 kJ (lowering), 2 remeshes; |dE - W| = 0.066 J = 3.3e-5 of the motor's work
    (8.9e-7 of the hoist's). Bound 1e-4 of the motor's work (3x). CPU 87 s on the
    loaded 2-core machine (600 steps, 1749 Newton iterations, 3 step halvings)."""
    from cranedyn.scenario.build import reduced_t8063

    structure = reduced_t8063(20, True, 0.01)
    rule = RemeshRule(1.0)
    parts = CraneParts(
        structure,
        ROPE,
        Constant(14.0),
        ConstantSpeed(30.0, 0.5, t_start=0.5, ramp=1.0),
        M_HOOK,
        trolley_mass=2000.0,
        rule=rule,
    )
    motor = WinchDrive(
        drum_radius=0.2, drum_inertia=2.0, motor_inertia=0.01, gear_ratio=30.0,
        rated_torque=40.0, base_speed=150.0, kp=1100.0, ki=1100.0, brake_torque=2000.0,
        brake_slip_speed=0.01,
        command=trolley_speed_command((0.2, 1.7, 4.0, 5.0), (0.0, 1.0, 1.0, 0.0), 0.2),
    )  # fmt: skip
    model = TrolleyCrane(parts, RopeMesh.initial(30.0, rule), TrolleyDrive(motor, 0.01, 0.01))
    rec = run(model, 6.0, 0.01, generalized_alpha(1.0))
    t = rec.t
    W_m = _trap(rec.motor_power, t)
    W_b = _trap(rec.brake_torque * rec.v / 0.2, t)
    W_r = _trap(rec.rolling_power, t)
    W_h = _trap(rec.hoist_power, t)
    D = _trap(rec.structure_damping, t)
    dE = rec.energy[-1] - rec.energy[0]
    assert rec.remeshes >= 1 and D > 0 and W_r > 0 and rec.brake[-1]
    assert 17.0 < rec.s[-1] < 18.5  # run out ~3.3 m, then braked
    err = dE - (W_m - W_b - W_r + W_h - D)
    assert abs(err) < 1e-4 * W_m, (err, W_m, W_h, D, W_r, W_b)
