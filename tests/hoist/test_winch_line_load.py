"""The winch line's pull on the tower head and the counter-jib (docs/hoisting.md §3):
with ``RopePath(winch_line_load=True)`` the line from the drum (the counter-jib's winch
nodes) to the root sheave loads the root sheave with -T e_w and the drum with +T e_w
through the trolley constraint. The reeved T8063's static deflection is compared with
the full FE model's under gravity, the falls' pull at the trolley, the runs' pair and
the winch line's pair."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.motion.profiles import Constant
from cranedyn.scenario.build import reduced_t8063
from cranedyn.structure import assemble, gravity_load, static_solve
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RopeMesh, static_start
from cranedyn.system.reeving import Reeving, RopePath, winch_drum_point

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
M_HUNG = 12500.0 + 30440.0 / 9.81  # [kg]
POINTS = ("jib_tip", "cab", "counter_jib_end")


@pytest.fixture(scope="module")
def structure():
    return reduced_t8063(100, True, 0.01)


def _full(structure, track_loads, node_loads):
    """Displacements [m] of POINTS of the full FE model under gravity, point loads on the
    track [(x, F (3,))] (spread on the stations, docs/model.md §4) and on nodes."""
    sm = structure.model
    K, _ = assemble(sm)
    f = gravity_load(sm)
    for x, F in track_loads:
        nodes, w, _ = sm.track.point_weights(x)
        for n, wk in zip(nodes, w):
            f[6 * n : 6 * n + 3] += wk * np.asarray(F)
    for n, F in node_loads:
        f[6 * n : 6 * n + 3] += np.asarray(F)
    u = static_solve(sm, f, K=K).u.reshape(-1, 6)
    return {
        name: np.asarray(sm.point(name)[1]) @ u[np.asarray(sm.point(name)[0]), :3]
        for name in POINTS
    }


def _reduced(structure, line):
    rv = Reeving(4, ROPE, RopePath(winch_line_load=line))
    L, x_T = 40.0, 40.0
    p = CraneParts(
        structure,
        rv.bundle_section(),
        Constant(x_T),
        Constant(L),
        M_HUNG,
        rule=RemeshRule(2.0),
        reeving=rv,
    )
    st = static_start(CraneModel(p, RopeMesh.initial(L, p.rule)))
    eta = st.q[: structure.n]
    disp = {name: structure.node_displacement(name, eta) for name in POINTS}
    return rv, x_T, st.lam, disp


def test_winch_line_pull_equals_full_fe(structure):
    rv, x_T, lam, red = _reduced(structure, True)
    _, _, lam0, red0 = _reduced(structure, False)
    T = float(np.linalg.norm(lam)) / 4  # the line tension (frictionless runs)
    sm = structure.model
    wn = [int(n) for (n, _m), lab in zip(sm.point_masses, sm.point_mass_labels) if lab == "winch"]
    Xd, _ = winch_drum_point(structure)
    Xr = structure.track_jacobian(rv.path.root_sheave_x)[0]
    e_w = (Xr - Xd) / np.linalg.norm(Xr - Xd)  # drum -> root sheave (horizontal here)
    xr, xh = rv.path.root_sheave_x, rv.path.jib_head_x
    runs = [(x_T, lam), (xr, [T, 0, 0]), (xh, [-T, 0, 0]), (xr, -T * e_w)]
    full = _full(structure, runs, [(n, T * e_w / len(wn)) for n in wn])
    full0 = _full(
        structure, [(x_T, lam0), (xr, [T, 0, 0]), (xh, [-T, 0, 0])], []
    )  # without the line
    # the reduced basis (100 modes + vertical static corrections at the track stations)
    # against the full model: vertical at the jib tip to 1e-6 of its deflection (the
    # runs' test, tests/hoist/test_runs_load_the_jib.py); at the counter-jib end, where
    # the line's pair acts, the basis reproduces the pair's own vertical response
    # (0.40 mm for T = 38 kN) to 1.4e-3 (measured with the pair alone): bound 5 um
    assert abs(red["jib_tip"][2] - full["jib_tip"][2]) < 1e-6 * abs(full["jib_tip"][2])
    assert abs(red["counter_jib_end"][2] - full["counter_jib_end"][2]) < 5e-6
    # the line's own effect, reduced against full: the counter-jib end's vertical change
    d_red = red["counter_jib_end"][2] - red0["counter_jib_end"][2]
    d_full = full["counter_jib_end"][2] - full0["counter_jib_end"][2]
    assert abs(d_full) > 1e-4  # ~0.4 mm: the pull is there
    assert d_red == pytest.approx(d_full, rel=1e-2)


# slow: 500 steps of the flexible T8063 (~10 s with the structure built); the line's pair
# changes only the constraint's constant row, whose account the default suite's reeved
# balances cover
@pytest.mark.slow
def test_flexible_energy_balance_with_the_winch_line_load(structure):
    """The balance of tests/hoist/test_runs_load_the_jib.py (dE = W_trolley + W_hoist - D,
    E with the runs' strain) with the winch line's pair on: bound 1e-4 of the work."""
    from cranedyn.integrate import newmark
    from cranedyn.motion.profiles import ConstantSpeed
    from cranedyn.system import run

    rv = Reeving(4, ROPE, RopePath(winch_line_load=True))
    p = CraneParts(
        structure,
        rv.bundle_section(),
        ConstantSpeed(20.0, 1.0, ramp=2.0),
        ConstantSpeed(30.0, -0.5, ramp=1.0),
        M_HUNG,
        rule=RemeshRule(1.0),
        reeving=rv,
    )
    r = run(p, RopeMesh.initial(30.0, p.rule), 5.0, 0.01, newmark(), output_every=50)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] - w["structure_damping"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    assert np.abs((E - E[0]) - W - jumps).max() < 1e-4 * np.abs(W).max()
