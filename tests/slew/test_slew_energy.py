"""Energy balance with slewing: the change of kinetic + potential + strain energy equals
the work of the three drives (slew, trolley, hoist) minus the structure's damping, on a
combined run (docs/crane.md §7.5; the slew drive's power is theta' times its torque,
CraneWorkspace.slew_torque)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import newmark
from cranedyn.motion.profiles import ConstantSpeed, JerkLimited
from cranedyn.scenario import builtin_scenario
from cranedyn.scenario.build import build
from cranedyn.system import CraneParts, RemeshRule, RigidTrack, RopeMesh, run

OMEGA_TOP = 0.8 * 2 * np.pi / 60  # [rad/s]
ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)


def _balance(r):
    """max |E - E0 - W - remesh jumps| [J] and max |W| [J] over the outputs."""
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] + w["slew"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    return np.abs((E - E[0]) - W - jumps).max(), np.abs(W).max(), r.work[-1]


def test_rigid_slew_trolley_hoist_energy_equals_drive_work():
    # trapezoidal Newmark (no numerical dissipation), no damping: a 60 degree slew at
    # the top speed, the trolley running out and the rope paid out, all at once
    slew = JerkLimited(0.0, np.pi / 3, OMEGA_TOP, 0.04, 0.04, t_start=0.5)
    p = CraneParts(
        RigidTrack(66.5), ROPE, ConstantSpeed(14.0, 1.0, ramp=2.0),
        ConstantSpeed(30.0, 0.5, ramp=1.0), 3102.96, rule=RemeshRule(1.0), slew_law=slew,
    )  # fmt: skip
    r = run(p, RopeMesh.initial(30.0, p.rule, 30), 10.0, 0.01, newmark(), output_every=100)
    err, W, work = _balance(r)
    assert abs(work["slew"]) > 1e4 and abs(work["trolley"]) > 1e2 and abs(work["hoist"]) > 1e5
    # as the planar rigid crane's balance (tests/system): the trapezoidal metering of the
    # power and the time discretisation, measured 2.8e-7 of the work done; bound 1e-5
    assert err < 1e-5 * W, (err, W)


@pytest.mark.slow  # ~25 s: 300 steps of the 190-coordinate flexible crane with slewing
def test_flexible_slew_trolley_hoist_energy_equals_drive_work():
    # the T8063 (modal damping 1 %, its work metered), a 45 degree slew at the top speed
    # with the trolley running out and the rope shortening; trapezoidal Newmark
    su = build(builtin_scenario("paper-straight"))
    slew = JerkLimited(0.0, np.pi / 4, OMEGA_TOP, 0.02, 0.02, t_start=0.5)
    p = dataclasses.replace(
        su.parts,
        trolley_law=ConstantSpeed(14.0, 1.0, ramp=2.0),
        rope_length=ConstantSpeed(60.0, -0.5, ramp=1.0),
        slew_law=slew,
    )
    r = run(p, su.mesh, 15.0, 0.05, newmark(), options=su.options, output_every=20)
    err, W, work = _balance(r)
    # the work peaks at the top speed: 1/2 I_z W^2 = 1.8e5 J for the upper structure's
    # I_z = 5.2e7 kg m^2, the slew drive takes most of it back when it stops
    assert W > 1e5 and abs(work["slew"]) > 1e4
    # measured 5.3e-5 of the largest work done (2.2e5 J; the trapezoidal metering of
    # the power and of the damping at dt = 0.05 s, the modified Newton's tolerance);
    # bound 5e-4
    assert err < 5e-4 * W, (err, W)
