"""The coupled crane on a rigid track: statics, cross-checks, pendulum, energy, remeshing."""

import numpy as np
import pytest

from cranedyn.cable import Cable, CableSection
from cranedyn.integrate import generalized_alpha, newmark
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.system import (
    CraneModel,
    CraneParts,
    RemeshRule,
    RigidTrack,
    RopeMesh,
    run,
    static_start,
)
from cranedyn.verify.references import hanging_string_frequencies, variable_length_pendulum

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
M_HOOK = 30440.0 / 9.81  # [kg]
H = 66.5  # track height [m]


def parts(trolley, hoist, section=ROPE, Ls=1.0, hook=M_HOOK):
    return CraneParts(RigidTrack(H), section, trolley, hoist, hook, rule=RemeshRule(Ls))


def test_static_hook_hangs_under_trolley_with_tension_equal_to_weight():
    p = parts(Constant(20.0), Constant(60.0))
    model = CraneModel(p, RopeMesh.initial(60.0, p.rule, 60))
    st = static_start(model)
    weight = 9.81 * (M_HOOK + ROPE.rhoA * 60.0)
    # multiplier = force on the trolley from the rope [N]: the whole hanging weight
    np.testing.assert_allclose(st.lam, [0.0, 0.0, -weight], rtol=1e-10, atol=1e-6)
    hook = model.rope.positions(st.q)[-1]
    stretch = (M_HOOK * 9.81 * 60 + ROPE.rhoA * 9.81 * 60**2 / 2) / ROPE.EA
    np.testing.assert_allclose(hook, [20.0, 0.0, H - 60.0 - stretch], atol=1e-9)


def test_rigid_crane_equals_standalone_cable_with_prescribed_top():
    # same rope, same top motion (trolley running out, rope paid out), once through the
    # crane's Lagrange-multiplier constraint and once as a prescribed (eliminated) node
    trolley = ConstantSpeed(14.0, 1.0, ramp=2.0)
    hoist = ConstantSpeed(30.0, 0.4, ramp=1.0)
    p = parts(trolley, hoist, Ls=5.0)  # Ls = 5 m: no remesh within the 4 s compared
    mesh = RopeMesh.initial(30.0, p.rule, 6)
    r = run(p, mesh, 4.0, 0.01, generalized_alpha(0.8), output_every=10)
    assert not r.events

    r.states[0][0]

    def s_top(t):
        return (mesh.s_end - hoist(t)[0], -hoist(t)[1], -hoist(t)[2])

    s_fixed = np.array(mesh.s_fixed)
    cab = Cable(np.zeros((7, 3)), np.zeros((7, 3)), np.concatenate([[0.0], s_fixed]), ROPE)
    cab.set_material_motion(
        lambda t: (
            np.concatenate([[s_top(t)[0]], s_fixed]),
            np.concatenate([[s_top(t)[1]], 0 * s_fixed]),
            np.concatenate([[s_top(t)[2]], 0 * s_fixed]),
        )
    )
    cab.prescribe(
        0,
        position=lambda t: (
            np.array([trolley(t)[0], 0, H]),
            np.array([trolley(t)[1], 0, 0]),
            np.array([trolley(t)[2], 0, 0]),
        ),
    )
    cab.add_point_mass(-1, M_HOOK).set_gravity((0, 0, -9.81))
    standalone = cab.build()
    res = standalone.simulate(
        standalone.state(r.states[0][1].q), 4.0, 0.01, generalized_alpha(0.8), output_every=10
    )
    hook_crane = np.array([m.rope.positions(s.q)[-1] for m, s in r.states])
    # identical discrete equations, solved with the same Newton options (within 1e-8 m
    # with the default tol_q = 1e-6 m as with the former 1e-10 m)
    np.testing.assert_allclose(hook_crane, res.positions[:, -1], atol=1e-8)
    assert np.abs(hook_crane[-1, 0] - hook_crane[0, 0]) > 1.0  # it did move


def rotate_about(model, x, pivot, angle):
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    nodes = x.reshape(-1, 6).copy()
    nodes[:, :3] = (nodes[:, :3] - pivot) @ R.T + pivot
    nodes[:, 3:] = nodes[:, 3:] @ R.T
    return nodes.ravel()


def test_free_swing_period_of_60m_rope_with_hook():
    p = parts(Constant(30.0), Constant(60.0))
    model = CraneModel(p, RopeMesh.initial(60.0, p.rule, 20))
    st = static_start(model)
    from cranedyn.integrate import consistent_state

    x0 = rotate_about(model, st.q, np.array([30.0, 0, H]), 0.02)
    r = run(
        p,
        model.mesh,
        33.0,
        0.02,
        generalized_alpha(0.9),
        state=consistent_state(model, 0.0, x0, 0 * x0),
    )
    t = np.array([s.t for _, s in r.states])
    xh = np.array([m.rope.positions(s.q)[-1, 0] for m, s in r.states]) - 30.0
    i = np.where((xh[:-1] < 0) & (xh[1:] >= 0))[0]
    tc = t[i] - xh[i] * (t[i + 1] - t[i]) / (xh[i + 1] - xh[i])
    ref = 2 * np.pi / hanging_string_frequencies(60.0, ROPE.rhoA, M_HOOK, 9.81, ROPE.EA, n=1)[0]
    # the cable-element issue's reference; 20 elements, h = 0.02 s: ~1e-4 achievable
    assert np.mean(np.diff(tc)) == pytest.approx(ref, rel=5e-4)


def test_hoisting_at_constant_speed_matches_variable_length_pendulum():
    # A light, stiff rope (rhoA 1/1000 of steel's) so that the reference, a point mass
    # on a massless inextensible rope of prescribed length, applies: rope mass ratio
    # 8e-5, static stretch 2e-3 -- taken into the reference's length, L_ref = (1 + eps) L.
    light = CableSection(EA=ROPE.EA, EI=ROPE.EI, rhoA=ROPE.rhoA * 1e-3)
    v = 0.5  # hoisting up [m/s], rope 40 m -> 30 m in 20 s
    hoist = ConstantSpeed(40.0, -v, t_start=0.0, ramp=1.0)
    p = parts(Constant(30.0), hoist, section=light)
    model = CraneModel(p, RopeMesh.initial(40.0, p.rule, 40))
    st = static_start(model)
    from cranedyn.integrate import consistent_state

    theta0 = 0.05
    x0 = rotate_about(model, st.q, np.array([30.0, 0, H]), theta0)
    r = run(
        p,
        model.mesh,
        20.0,
        0.01,
        generalized_alpha(0.9),
        output_every=5,
        state=consistent_state(model, 0.0, x0, 0 * x0),
    )
    t = np.array([s.t for _, s in r.states])
    hook = np.array([m.rope.positions(s.q)[-1] for m, s in r.states])
    theta = np.arctan2(hook[:, 0] - 30.0, H - hook[:, 2])  # from the vertical, + towards +x
    assert theta[0] == pytest.approx(-theta0, rel=1e-6)
    eps = M_HOOK * 9.81 / light.EA
    ref = variable_length_pendulum(
        t,
        lambda tt: (1 + eps) * hoist(tt)[0],
        lambda tt: (1 + eps) * hoist(tt)[1],
        lambda tt: (1 + eps) * hoist(tt)[2],
        lambda tt: 0.0,
        theta[0],
        0.0,
        g=9.81,
    )
    # about 2 periods; the residual differences (rope mass, bending, stretch varying
    # with the swing) are ~1e-4 of the amplitude per period
    assert np.abs(theta - ref.theta).max() < 2e-3 * theta0
    assert len(r.events) >= 9  # the top element merged every 2 s


@pytest.mark.parametrize("speed", [-0.5, 0.5])
def test_energy_balance_equals_work_of_drives(speed):
    # kinetic + gravity + strain energy change = trolley work + hoist work (docs/model.md §2;
    # derivation in CraneModel.drive_power); trapezoidal Newmark, no damping
    p = parts(ConstantSpeed(14.0, 1.0, ramp=2.0), ConstantSpeed(40.0, speed, ramp=1.0))
    r = run(p, RopeMesh.initial(40.0, p.rule, 40), 10.0, 0.01, newmark(), output_every=100)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    # remeshing changes the energy by the reported jumps (merges only, ~1e-6 J)
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    # time discretisation of the metered power (trapezoidal in h) and of the motion:
    # measured ~1e-6 of the work done; bound 1e-4
    assert np.abs((E - E[0]) - W - jumps).max() < 1e-4 * np.abs(W).max()
    assert len(r.events) >= 4 and np.abs(W).max() > 1e5


def test_remeshing_conserves_mass_keeps_payload_continuous_and_small_energy_jumps():
    # pay out 10 m, then reel in 9 m (jerk-limited, so the hook's own motion is smooth)
    from cranedyn.motion.profiles import JerkLimited

    class OutAndIn:
        def __init__(self):
            self.out = JerkLimited(30.0, 40.0, 1.0, 0.5, 1.0, t_start=0.5)
            self.back = JerkLimited(40.0, 31.0, 1.0, 0.5, 1.0, t_start=self.out.t_end)

        def __call__(self, t):
            return self.out(t) if t <= self.out.t_end else self.back(t)

    hoist = OutAndIn()
    p = parts(Constant(30.0), hoist)
    mesh = RopeMesh.initial(30.0, p.rule, 30)
    h = 0.01
    r = run(p, mesh, 26.0, h, generalized_alpha(0.8))
    kinds = [ev.kind for ev in r.events]
    assert kinds.count("split") == 10 and kinds.count("merge") == 9
    for m, s in r.states[::50]:
        sm = m.rope.material(s.t)[0]
        assert ROPE.rhoA * (sm[-1] - sm[0]) == pytest.approx(ROPE.rhoA * hoist(s.t)[0], rel=1e-12)
        assert m.rope.total_mass(s.t) == pytest.approx(
            ROPE.rhoA * hoist(s.t)[0] + M_HOOK, rel=1e-12
        )
    # a split reproduces the cubic exactly: no energy change but round-off; a merge
    # replaces two cubics by one: a small jump (measured ~1e-7 J here)
    E_scale = M_HOOK * 9.81 * 30.0
    for ev in r.events:
        limit = 1e-12 if ev.kind == "split" else 1e-8
        assert abs(ev.energy_jump) < limit * E_scale, ev
    # the payload's motion is smooth across remeshes: the step-to-step change of its
    # acceleration near an event is no larger than elsewhere during the move
    t = np.array([s.t for _, s in r.states])
    z = np.array([m.rope.positions(s.q)[-1, 2] for m, s in r.states])
    dacc = np.abs(np.diff(z, 3)) / h**2
    tm = t[2:-1]
    near = np.zeros(tm.size, bool)
    for ev in r.events:
        near |= np.abs(tm - ev.t) <= 2.5 * h
    far = ~near & (np.min([np.abs(tm - ev.t) for ev in r.events], axis=0) > 5 * h)
    assert dacc[near].max() < 2.0 * dacc[far].max()


def _hook_path(Ls, dt, t_end=8.0):
    """Hook positions and the horizontal rope force at the trolley, every 0.08 s."""
    # trolley runs out while the rope is paid out from 20 m: remeshing throughout
    p = parts(ConstantSpeed(20.0, 1.0, ramp=2.0), ConstantSpeed(20.0, 0.5, ramp=2.0), Ls=Ls)
    r = run(
        p,
        RopeMesh.initial(20.0, p.rule, round(20.0 / Ls)),
        t_end,
        dt,
        generalized_alpha(0.8),
        output_every=round(0.08 / dt),
    )
    hook = np.array([m.rope.positions(s.q)[-1] for m, s in r.states])
    return hook, np.array([s.lam[0] for _, s in r.states]), len(r.events)


def test_results_converge_as_dt_and_Ls_are_refined():
    # self-convergence against the finest solution (Ls = 0.5 m, dt = 5 ms)
    ref_hook, ref_fx, n_ev = _hook_path(0.5, 0.005)
    assert n_ev >= 6

    def rms(a, b):
        return np.sqrt(np.mean(np.sum(np.atleast_2d((a - b).T).T ** 2, axis=-1)))

    # time step: generalized-alpha is second order; measured 5.2e-4, 1.6e-4 m
    d_dt = [rms(_hook_path(0.5, dt)[0], ref_hook) for dt in (0.04, 0.02)]
    assert d_dt[1] < 0.5 * d_dt[0] and d_dt[1] < 0.01  # well under a centimetre RMS
    # element length: the hook's path is tension dominated and does not see Ls (the
    # differences are ~1e-10 m); the rope's transverse waves do, in the horizontal
    # force at the trolley: measured 0.020, 0.0040, 0.0013 N RMS for Ls = 4, 2, 1 m
    d_Ls = [rms(_hook_path(Ls, 0.005)[1], ref_fx) for Ls in (4.0, 2.0, 1.0)]
    assert d_Ls[1] < 0.5 * d_Ls[0] and d_Ls[2] < 0.7 * d_Ls[1]
