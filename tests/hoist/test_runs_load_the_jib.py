"""The runs' tension loads the jib (docs/hoisting.md §3): the reeved T8063's static
deflection equals the full FE model's under gravity, the falls' pull at the trolley and
the runs' pull on root sheave and jib head."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.integrate import newmark
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.scenario.build import reduced_t8063
from cranedyn.structure import assemble, gravity_load, static_solve
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RopeMesh, run, static_start
from cranedyn.system.reeving import Reeving

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
M_HUNG = 12500.0 + 30440.0 / 9.81  # [kg]


@pytest.fixture(scope="module")
def structure():
    return reduced_t8063(100, True, 0.01)


def _full(structure, loads):
    """Jib tip and cab displacement [m] of the full FE model under gravity + point loads
    [(x on the track, force (3,))], spread on the track stations as docs/model.md §4."""
    sm = structure.model
    K, _ = assemble(sm)
    f = gravity_load(sm)
    for x, F in loads:
        nodes, w, _ = sm.track.point_weights(x)
        for n, wk in zip(nodes, w):
            f[6 * n : 6 * n + 3] += wk * np.asarray(F)
    u = static_solve(sm, f, K=K).u.reshape(-1, 6)
    return {
        name: np.asarray(sm.point(name)[1]) @ u[np.asarray(sm.point(name)[0]), :3]
        for name in ("jib_tip", "cab")
    }


@pytest.mark.parametrize("x_trolley", [20.0, 60.0])
def test_reeved_statics_equal_full_fe_with_the_runs_pull(structure, x_trolley):
    rv = Reeving(4, ROPE)
    L = 40.0
    p = CraneParts(
        structure,
        rv.bundle_section(),
        Constant(x_trolley),
        Constant(L),
        M_HUNG,
        rule=RemeshRule(2.0),
        reeving=rv,
    )
    model = CraneModel(p, RopeMesh.initial(L, p.rule))
    st = static_start(model)
    eta = st.q[: structure.n]
    N = float(np.linalg.norm(st.lam))
    T = N / 4  # the line tension in the runs (frictionless)
    xr, xh = rv.path.root_sheave_x, rv.path.jib_head_x
    with_runs = _full(structure, [(x_trolley, st.lam), (xr, [T, 0, 0]), (xh, [-T, 0, 0])])
    # lambda: the force of the bundle on the trolley
    without = _full(structure, [(x_trolley, st.lam)])
    reduced = {name: structure.node_displacement(name, eta) for name in ("jib_tip", "cab")}
    # the reduced basis (100 modes + vertical static corrections at every track station +
    # gravity) reproduces the jib tip's vertical response to the runs' eccentric pair to
    # round-off and the cab's to the basis' truncation (1.2e-6 m measured), the pair's
    # axial shortening (1 mm) to ~16 % (docs/hoisting.md §3): bound the vertical at 1e-6
    # of the tip's deflection (2.6e-6 m), the horizontal at 0.3 mm
    tol_z = 1e-6 * abs(with_runs["jib_tip"][2])
    for name in with_runs:
        np.testing.assert_allclose(reduced[name][2], with_runs[name][2], atol=tol_z)
        np.testing.assert_allclose(reduced[name][0], with_runs[name][0], atol=3e-4)
    # the runs' pull is a real part of the deflection: ~1 cm at the jib tip for 38 kN
    dz = with_runs["jib_tip"][2] - without["jib_tip"][2]
    assert abs(dz) > 5e-3 and abs(reduced["jib_tip"][2] - without["jib_tip"][2]) > 5e-3


# slow: 2 x 500 steps of the flexible T8063 (~7 s with the structure built); the rigid
# track's balance (test_reeved_energy_and_presets.py) runs in the default suite
@pytest.mark.slow
@pytest.mark.parametrize("speed", [0.5, -0.5])
def test_flexible_reeved_energy_balance_equals_work_of_drives(structure, speed):
    # the runs' jib term goes through the constraint, so the structure's work on the runs
    # and the runs' strain energy close the balance (1 % modal damping metered as D)
    rv = Reeving(4, ROPE)
    p = CraneParts(
        structure,
        rv.bundle_section(),
        ConstantSpeed(20.0, 1.0, ramp=2.0),
        ConstantSpeed(30.0, speed, ramp=1.0),
        M_HUNG,
        rule=RemeshRule(1.0),
        reeving=rv,
    )
    r = run(p, RopeMesh.initial(30.0, p.rule), 5.0, 0.01, newmark(), output_every=50)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    # measured 2.8e-6 (paying out), 4.5e-6 (reeling in) of the 3.3e5 J of work; bound 1e-4
    # as the unreeved crane's
    assert np.abs((E - E[0]) - W - jumps).max() < 1e-4 * np.abs(W).max()
