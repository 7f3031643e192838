"""Energy balance of the rope hoisted by the winch, with the motor's work and the brake.

With the drum's equation (W1) and the rope's energy flux across the sheave (the hoist
power of ``system/crane.py``, P_hoist = -s_top' (F . r_Q' + e_top)), the energy

    E = rope kinetic + gravity + strain (hook included) + J omega^2 / 2

obeys dE/dt = tau omega - tau_brake omega + X,   X = P_hoist - r T omega,

X the energy the material carries across the sheave beyond r T omega: the drum reels in
material at s_top' = r omega while the tension's power there is T (1 + eps) r omega, and
the material leaving takes its strain (and potential, kinetic) energy along; X ~ r omega
T eps / 2 (~5e-4 of the motor's power here), stated and metered, not hidden.

The run: hoist at 1 rad/s, then a fault at t = 0.5 s: the motor drops out and the brake
stops the drum and the load. Generalized-alpha at rho_inf = 1 (the trapezoidal rule)
has no numerical dissipation; E and the work are metered at every step (trapezoidal).
Measured |E1 - E0 - (W_motor - W_brake + int X)| / W_motor: 1.36e-5 at h = 1e-3 s
(h = 2e-3 s: 5.5e-5: second order, the trapezoidal metering and the step's own error);
bound 4e-5 (3x). A wrong sign or size of the tension's
feedback on the drum (r T) breaks it by the drum's share of the work, ~1e-1.
"""

import numpy as np

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.rope import RemeshRule, RopeMesh
from cranedyn.system.winch import SpeedCommand, WinchDrive
from cranedyn.system.winch_rope import WinchRope, run


def _trapezoid(y, t):
    return float(np.sum(0.5 * np.diff(t) * (y[1:] + y[:-1])))


def test_energy_balance_with_motor_work_and_brake():
    sec = CableSection(EA=1e7, EI=1.0, rhoA=2.0)
    mesh = RopeMesh.initial(10.0, RemeshRule(Ls=2.5), n_elements=4)
    w = WinchDrive(
        drum_radius=0.5,
        drum_inertia=400.0,
        motor_inertia=1.0,
        gear_ratio=10.0,
        rated_torque=2000.0,
        base_speed=15.0,
        kp=2e4,
        ki=2e4,
        brake_torque=3e4,
        brake_slip_speed=0.05,
        fault_time=0.5,
        command=SpeedCommand((0.1, 0.2), (0.0, 1.0)),
    )
    model = WinchRope(mesh, sec, w, hook_mass=1000.0)
    rec = run(model, 0.9, 1e-3, generalized_alpha(1.0))
    W_motor = _trapezoid(rec.motor_power, rec.t)
    W_brake = _trapezoid(rec.brake_torque * rec.omega, rec.t)
    X = _trapezoid(rec.hoist_flux, rec.t)
    dE = rec.energy[-1] - rec.energy[0]
    assert W_motor > 1e3 and W_brake > 1e2  # both act
    assert abs(X) < 2e-3 * W_motor  # the convected term is small, as stated
    err = dE - (W_motor - W_brake + X)
    assert abs(err) < 4e-5 * W_motor, err / W_motor
    # the brake holds the load, creeping at the regularisation's closed-form speed
    # omega = -omega_slip atanh(r T / tau_hold) (system/winch.py, W4) once J omega' ~ 0;
    # the hook still bounces (5 Hz), so T and omega move together: 5 %
    creep = -0.05 * np.arctanh(0.5 * rec.tension[-1] / 3e4)
    assert abs(rec.omega[-1] - creep) < 0.05 * abs(creep), (rec.omega[-1], creep)
