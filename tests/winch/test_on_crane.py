"""The winch driving the crane's rope: on a rigid track it is the fixed-sheave case, on
the flexible T8063 the energy balance holds with the jib's modes and the trolley."""

import numpy as np
import pytest

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.scenario.build import reduced_t8063
from cranedyn.system import CraneParts, RemeshRule, RopeMesh
from cranedyn.system.track import RigidTrack
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)  # the T8063's: EA = 15.7 MN
M_HOOK = 30440.0 / 9.81


def _winch(command):
    # an illustrative drive for the T8063's hook (docs/winch.md, bench/winch_figure.py)
    return WinchDrive(
        drum_radius=0.3,
        drum_inertia=100.0,
        motor_inertia=0.5,
        gear_ratio=50.0,
        rated_torque=240.0,
        base_speed=157.0,
        kp=2e4,
        ki=6e4,
        brake_torque=2.5e4,
        brake_slip_speed=0.05,
        command=command,
    )


def _trap(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


def test_rigid_track_at_rest_is_the_fixed_sheave():
    """The same equations through the crane's trolley point (RigidTrack, trolley at
    rest) and through a fixed sheave at that point: equal to round-off."""
    rule = RemeshRule(2.0)
    mesh = RopeMesh.initial(10.0, rule, 5)
    w = _winch(SpeedCommand((0.05, 0.15), (0.0, 2.0)))
    parts = CraneParts(RigidTrack(20.0), ROPE, Constant(14.0), Constant(10.0), M_HOOK, rule=rule)
    on_crane = run(WinchRope.on_crane(parts, mesh, w), 0.3, 2e-3, generalized_alpha(0.9))
    fixed = run(
        WinchRope(mesh, ROPE, w, M_HOOK, sheave=(14.0, 0.0, 20.0), rule=rule),
        0.3,
        2e-3,
        generalized_alpha(0.9),
    )
    assert on_crane.omega.max() > 0.3  # accelerating (J = 1350 kg m^2 behind the gear)
    for name in ("omega", "tension", "hook_z", "motor_power"):
        a, b = getattr(on_crane, name), getattr(fixed, name)
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9 * np.abs(b).max())


def test_refuses_what_is_not_in_the_path():
    parts = CraneParts(
        RigidTrack(20.0), ROPE, Constant(14.0), Constant(10.0), M_HOOK, trolley_mass=500.0
    )
    with pytest.raises(ValueError, match="trolley mass"):
        WinchRope.on_crane(
            parts, RopeMesh.initial(10.0, RemeshRule(), 5), _winch(SpeedCommand((0.0,), (0.0,)))
        )
    parts = CraneParts(RigidTrack(20.0), ROPE, Constant(14.0), Constant(12.0), M_HOOK)
    with pytest.raises(ValueError, match="starts at 12 m"):
        WinchRope.on_crane(
            parts, RopeMesh.initial(10.0, RemeshRule(), 5), _winch(SpeedCommand((0.0,), (0.0,)))
        )


@pytest.mark.slow  # the T8063's modes (~5 s to build in a fresh cache) and 600 steps (~20 s)
def test_energy_balance_on_the_flexible_t8063():
    """Hoisting 3103 kg at 0.9 m/s from the deforming jib while the trolley runs out at
    0.5 m/s: dE = W_motor - W_brake + X + W_trolley - D (docs/winch.md, "Energy";
    structure: 20 modes + static corrections, zeta = 1 %). rho_inf = 1: no numerical
    dissipation. Measured: |error| = 0.023 J = 3.3e-7 of the motor work (68 kJ; the
    trolley's work -181 J, damping 0.57 J, the convected X = -2898 J: mostly the rope's
    potential energy at the jib's height, rhoA g z_Q s', carried onto the drum; 2
    remeshes); bound 2e-6 (6x)."""
    structure = reduced_t8063(20, True, 0.01)
    rule = RemeshRule(1.0)
    parts = CraneParts(
        structure,
        ROPE,
        ConstantSpeed(14.0, 0.5, t_start=0.2, ramp=1.0),
        Constant(30.0),
        M_HOOK,
        rule=rule,
    )
    w = _winch(SpeedCommand((0.2, 1.2), (0.0, 3.0)))
    rec = run(
        WinchRope.on_crane(parts, RopeMesh.initial(30.0, rule), w),
        3.0,
        5e-3,
        generalized_alpha(1.0),
    )
    t = rec.t
    W_m = _trap(rec.motor_power, t)
    W_b = _trap(rec.brake_torque * rec.omega, t)
    X = _trap(rec.hoist_flux, t)
    W_t = _trap(rec.trolley_power, t)
    D = _trap(rec.structure_damping, t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_m > 1e4 and abs(W_t) > 10.0 and D > 0 and rec.remeshes >= 1
    err = dE - (W_m - W_b + X + W_t - D)
    assert abs(err) < 2e-6 * W_m, (err, W_m, W_t, D, X)


@pytest.mark.slow  # paper-straight in full: 900 steps of the dense path (~1-4 min)
def test_paper_straight_driven_by_the_winch_gives_the_prescribed_path():
    """The winch commanded with the prescribed law's own rate, -L'(t)/r, on a stiff
    loop (omega_n = 10 rad/s, zeta = 1) must reproduce the prescribed run: measured
    (bench/winch_paper_straight.py) rmse_m 1.4437675 against 1.4437809 m, the rope
    length within 4.4 mm of L(t), the hooks within 4.8 mm. Bounds: 1 mm on the RMSE
    and 1 cm on the length (the loop's tracking error, ~ L''/omega_n^2 at the ramps)."""
    from cranedyn.scenario import builtin_scenario
    from cranedyn.scenario.build import build

    setup = build(builtin_scenario("paper-straight"))
    parts = setup.parts
    r, J, wn = 0.3, 100.0 + 50.0**2 * 0.5, 10.0
    ts = np.arange(0.0, 45.0 + 1e-9, 0.05)
    cmd = SpeedCommand(tuple(ts), tuple(-parts.rope_length(t)[1] / r for t in ts))
    w = WinchDrive(
        drum_radius=r,
        drum_inertia=100.0,
        motor_inertia=0.5,
        gear_ratio=50.0,
        rated_torque=400.0,
        base_speed=157.0,
        kp=2.0 * wn * J,
        ki=wn * wn * J,
        command=cmd,
    )
    rec = run(WinchRope.on_crane(parts, setup.mesh, w), 45.0, 0.05, setup.scheme, setup.options)
    ideal = np.array([setup.path(t)[0] for t in rec.t])
    rmse = np.sqrt(np.mean((rec.hook_x - ideal[:, 0]) ** 2 + (rec.hook_z - ideal[:, 1]) ** 2))
    assert abs(rmse - 1.4437808592) < 1e-3, rmse
    L = np.array([parts.rope_length(t)[0] for t in rec.t])
    assert np.max(np.abs(rec.rope_length - L)) < 1e-2
    assert rec.remeshes == 20  # as the prescribed run's


def test_more_than_one_fall_on_the_crane_is_refused_until_the_reeving():
    parts = CraneParts(RigidTrack(20.0), ROPE, Constant(14.0), Constant(10.0), M_HOOK)
    with pytest.raises(ValueError, match="needs the reeving"):
        WinchRope.on_crane(
            parts, RopeMesh.initial(10.0, RemeshRule(), 5), _winch(SpeedCommand((0.0,), (0.0,))), 2
        )
