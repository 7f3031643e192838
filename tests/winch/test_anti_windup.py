"""Anti-windup of the winch's speed loop (system/winch.py, docs/winch.md "Anti-windup").

A heavy drum (J = 4350 kg m^2 with the motor and the hook) is commanded from rest to
2.5 rad/s in 0.05 s: the motor sits at its torque limit (constant torque, then constant
power) for ~0.6 s. Without anti-windup the integral winds up over that time and the drum
overshoots by 0.65 rad/s; with the clamp the integral keeps its value from the clip's
start (about the load's torque) and the recovery obeys the bound derived in the docs:

    after the last clipped instant t1 (command constant, loop linear, rope stiff):
    V = J e^2 / 2 + (I - tau_L)^2 / (2 k_i) does not grow (k_p dissipates), so
    |omega - omega_cmd| <= sqrt(e1^2 + (I1 - tau_L)^2 / (k_i J))   for t >= t1,

J = J_drum + G^2 J_motor + m r^2 (the hook on a stiff rope moves with the drum),
tau_L = r m g, e1 and I1 = tau - k_p e1 the error and the integral at t1 (from the run).
The rope (EA = 1e9 N) adds its small bounce energy to V (passive, not counted).
"""

from dataclasses import replace

import numpy as np
import pytest

from cranedyn.cable.section import CableSection
from cranedyn.integrate.scheme import generalized_alpha
from cranedyn.system.rope import RemeshRule
from cranedyn.system.winch_rope import WinchRope, run

from . import test_step_response as S

J_DRUM = 4000.0


def _run(anti_windup):
    base = S._model()
    w = replace(base.winch, anti_windup=anti_windup, drum_inertia=J_DRUM)
    sec = CableSection(EA=1e9, EI=1.0, rhoA=S.RHOA)
    m = WinchRope(base.mesh, sec, w, hook_mass=S.M_HOOK, rule=RemeshRule(Ls=2.5))
    return run(m, 2.4, 4e-3, generalized_alpha(1.0))


# slow: two runs of 600 steps (~20 s); the quick sibling is the clamp's own rule below
@pytest.mark.slow
def test_saturation_then_recovery_within_the_derived_bound():
    out = {}
    for aw in (False, True):
        rec = _run(aw)
        lim = np.minimum(
            S.G * S.TAU_R, S.G * S.TAU_R * S.W_BASE / np.maximum(S.G * np.abs(rec.omega), 1e-9)
        )
        clipped = np.abs(rec.drum_torque) >= lim * (1 - 1e-12)
        k = int(np.nonzero(clipped)[0].max()) + 1  # the first unclipped output after
        assert clipped[: k - 1].sum() > 100  # a long saturation (> 0.4 s)
        e1 = S.W_CMD - rec.omega[k]
        I1 = rec.drum_torque[k] - S.KP * e1
        J = J_DRUM + S.G**2 * S.J_MOTOR + S.M_HOOK * S.R**2
        tau_L = S.R * S.M_HOOK * S.GRAV
        bound = np.sqrt(e1**2 + (I1 - tau_L) ** 2 / (S.KI * J))
        err = np.abs(rec.omega[k:] - S.W_CMD).max()
        over = float((rec.omega - S.W_CMD).max())
        out[aw] = (bound, err, over, I1)
        # the Lyapunov bound holds after the last clip in both cases (it is the loop's)
        assert err <= bound * (1 + 1e-3), (aw, err, bound)
    (_b0, _, over0, I0), (b1, _, over1, I1) = out[False], out[True]
    # measured: without anti-windup the integral is 20.7 kN m at t1 and the drum
    # overshoots by 0.65 rad/s; with it 5.0 kN m (the load's 4.9) and 0.065 rad/s,
    # within the bound 0.50 rad/s, which is below the windup's overshoot
    assert abs(I1 - S.R * S.M_HOOK * S.GRAV) < 0.05 * S.R * S.M_HOOK * S.GRAV
    assert over1 <= b1 < over0
    assert I0 > 3 * I1


def test_the_clamp_keeps_the_integral_of_the_steps_start():
    """unwound_reference: clipped high and the integral grew -> Theta_0 with I = held;
    clipped high but I fell, or not clipped, or anti-windup off -> None."""
    base = S._model()
    w = replace(base.winch, anti_windup=True)
    t, phi0, theta0, tau0 = 1.0, 0.0, 0.0, 4905.0
    theta = w.command(t)[1]
    phi = theta - 0.5  # 0.5 rad behind the command: I = 1e4 N m, tau_pi far past the limit
    held = 2000.0
    th = w.unwound_reference(t, phi, 0.1, phi0, tau0, theta0, held)
    assert th is not None
    assert w.integral(t, phi, phi0, th) == pytest.approx(held, rel=1e-12)
    assert w.unwound_reference(t, phi, 0.1, phi0, tau0, theta0, 2e4) is None  # I fell
    assert w.unwound_reference(t, theta, S.W_CMD, phi0, 0.0, theta0, -1.0) is None
    assert base.winch.unwound_reference(t, phi, 0.1, phi0, tau0, theta0, held) is None


def test_without_anti_windup_the_loop_is_unchanged_to_the_bit():
    base = S._model()
    a = run(base, 0.3, 2e-3, generalized_alpha(1.0))
    b = run(replace(base, winch=replace(base.winch, anti_windup=False)), 0.3, 2e-3,
            generalized_alpha(1.0))  # fmt: skip
    assert np.array_equal(a.omega, b.omega) and np.array_equal(a.tension, b.tension)
