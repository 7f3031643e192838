"""Reeved hoist rope (n falls as one bundle + the runs' series compliance): statics and
the hook's vertical bounce against closed forms (docs/hoisting.md §4)."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import consistent_state, newmark
from cranedyn.motion.profiles import Constant
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)
from cranedyn.system.reeving import Reeving, RopePath

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
H = 68.0  # track height [m]
G = 9.81
X_T = 40.0  # trolley position [m]
M_HUNG = 12500.0 + 3103.0  # payload + hook block [kg]


def reeved(n, L, mass=M_HUNG, rope=ROPE, Ls=1.0, trolley=None, hoist=None, path=None):
    """(reeving, parts, model) of n falls of unstretched length L [m] on the rigid track."""
    rv = Reeving(n, rope, RopePath() if path is None else path)
    p = CraneParts(
        RigidTrack(H),
        rv.bundle_section(),
        Constant(X_T) if trolley is None else trolley,
        Constant(L) if hoist is None else hoist,
        mass,
        rule=RemeshRule(Ls),
        reeving=rv,
    )
    return rv, p, CraneModel(p, RopeMesh.initial(L, p.rule))


@pytest.mark.parametrize("n", [2, 4])
def test_statics_tension_per_fall_and_hook_stretch(n):
    L = 30.0
    rv, _p, model = reeved(n, L)
    st = static_start(model)
    m_falls = n * ROPE.rhoA * L  # the n falls' rope [kg]
    # the multiplier is the bundle's pull on the trolley: hung mass + the falls' weight
    # (the runs lie along the jib: their weight is the jib's); 1e-10: Newton's tolerance
    W = G * (M_HUNG + m_falls)
    np.testing.assert_allclose(st.lam, [0.0, 0.0, -W], rtol=1e-10, atol=1e-6)
    # per fall at the trolley: the hung weight / n (frictionless sheaves)
    T = rv.fall_tensions(float(np.linalg.norm(st.lam)))
    np.testing.assert_allclose(T, W / n, rtol=1e-10)  # as the multiplier
    # hook stretch, closed form: each fall, carrying M g / n plus its own weight below,
    # stretches (M g L / n + rhoA g L^2 / 2) / EA; the runs (tension T = W / n over
    # L_runs) stretch T L_runs / EA, shared by the n falls
    runs = rv.path.runs_length(X_T)
    drop = (M_HUNG * G * L / n + ROPE.rhoA * G * L**2 / 2) / ROPE.EA + W * runs / (n * n * ROPE.EA)
    hook = model.rope.positions(st.q)[-1]
    # the linear law holds above the slack strain (strain 1e-3 >> 1e-4): exact up to the
    # Newton tolerance tol_q 1e-10 m of the runs' fixed point and the solve
    np.testing.assert_allclose(hook, [X_T, 0.0, H - L - drop], atol=1e-9)
    assert drop > 0.03  # it is the reeved stretch: ~0.1-0.3 m


def test_fall_tensions_with_sheave_efficiency_form_the_geometric_series():
    rv = Reeving(4, ROPE, efficiency=0.98)
    N = 1.0e5
    hoisting = rv.fall_tensions(N, fall_rate=-0.5)  # the winch hauls in
    lowering = rv.fall_tensions(N, fall_rate=+0.5)
    assert hoisting.sum() == pytest.approx(N, rel=1e-14)
    np.testing.assert_allclose(hoisting[1:] / hoisting[:-1], 1 / 0.98, rtol=1e-14)
    np.testing.assert_allclose(lowering[1:] / lowering[:-1], 0.98, rtol=1e-14)
    # the reeving efficiency of the textbooks (e.g. FEM 1.001, EN 13001-3-2):
    # the load over n times the pull of the last fall, (1 - eta^n) / (n (1 - eta))
    eta = 0.98
    assert N / (4 * hoisting[-1]) == pytest.approx((1 - eta**4) / (4 * (1 - eta)), rel=1e-14)
    runs = rv.run_tensions(N, -0.5)
    assert runs["in_run"] == pytest.approx(hoisting[-1] / eta, rel=1e-14)
    assert runs["winch_line"] == pytest.approx(hoisting[-1] / eta**2, rel=1e-14)
    np.testing.assert_allclose(rv.fall_tensions(N, 0.0), N / 4, rtol=1e-15)  # at rest
    jib = rv.jib_loads(N, -0.5)  # the runs' pull on root sheave / jib head / trolley
    assert jib["root_sheave_x"] == runs["in_run"] and jib["jib_head_x"] == -runs["out_run"]
    assert jib["trolley_x"] == pytest.approx(runs["out_run"] - runs["in_run"], rel=1e-14)
    assert jib["jib_compression"] == runs["in_run"] > runs["out_run"]  # hoisting


def _bounce_frequency(n, L, rope, dt, periods):
    """Hook of M_HUNG released from the equilibrium of a 1 % lighter hook: measured
    frequency [rad/s] from the zero crossings about the new equilibrium."""
    rv, p, model = reeved(n, L, rope=rope, Ls=2.0)
    lighter = CraneModel(reeved(n, L, mass=0.99 * M_HUNG, rope=rope, Ls=2.0)[1], model.mesh)
    s0 = static_start(lighter)
    z_eq = model.rope.positions(static_start(model).q)[-1, 2]
    state = consistent_state(model.workspace(), 0.0, s0.q, np.zeros_like(s0.q))
    k = rv.hook_stiffness(L, X_T)
    m_f = n * rope.rhoA * L
    a = rv.compliance(X_T) * k  # the top's share of the hook's motion
    # Rayleigh: the falls move linearly from a y' at the trolley to y' at the hook
    w_ref = np.sqrt(k / (M_HUNG + m_f / 3 * (1 + a + a * a)))
    t_end = periods * 2 * np.pi / w_ref
    r = run(p, model.mesh, t_end, dt, newmark(0.25, 0.5), state=state)  # trapezoidal
    t = np.array([s.t for _, s in r.states])
    z = np.array([m.rope.positions(s.q)[-1, 2] for m, s in r.states]) - z_eq
    i = np.where((z[:-1] < 0) & (z[1:] >= 0))[0]
    tc = t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i])
    w = 2 * np.pi / np.mean(np.diff(tc))
    return w, w_ref, rv, k


@pytest.mark.parametrize("n", [2, 4])
def test_hook_bounce_frequency_against_closed_form(n):
    # k = n^2 EA / (n L + L_runs): n falls of unstretched length L in parallel, the runs
    # (winch line + in-run + out-run = 6 + 79 m) in series, sharing their stretch among
    # n falls (docs/hoisting.md §4). Tolerance 1e-3: the trapezoidal rule lengthens the
    # period by (w h)^2 / 12 = 2e-4 at w h = 0.05 (4-fall: w = 9.8 rad/s, h = 5 ms),
    # Rayleigh's falls-mass estimate errs by ~(m_f / M)^2 / 90 < 1e-5, the rope's own
    # axial modes (> 100 rad/s) add ripple that the 8-period mean averages out.
    L = 30.0
    w, w_ref, _rv, _k = _bounce_frequency(n, L, ROPE, dt=0.005, periods=8)
    assert w == pytest.approx(w_ref, rel=1e-3)
    # the runs matter: the falls alone (k = n EA / L) would be 30-40 % stiffer
    w_falls_only = np.sqrt(n * ROPE.EA / L / M_HUNG)
    assert abs(w_falls_only / w - 1) > 0.1
