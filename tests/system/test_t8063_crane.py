"""The coupled crane on the reduced T8063 structure: statics against the full FE model,
and a short run of the paper's scenario end to end."""

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.motion.profiles import Constant
from cranedyn.scenario.build import reduced_t8063
from cranedyn.structure import assemble, gravity_load, static_solve
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RopeMesh, static_start

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
M_HOOK = 30440.0 / 9.81


@pytest.fixture(scope="module")
def structure():
    return reduced_t8063(100, True, 0.01)


@pytest.mark.parametrize("x_trolley", [14.0, 47.3, 80.0])
def test_static_crane_deflection_equals_full_static_solution(structure, x_trolley):
    p = CraneParts(
        structure, ROPE, Constant(x_trolley), Constant(60.0), M_HOOK, rule=RemeshRule(1.0)
    )
    model = CraneModel(p, RopeMesh.initial(60.0, p.rule, 20))
    st = static_start(model)
    eta = st.q[: structure.n]
    weight = 9.81 * (M_HOOK + ROPE.rhoA * 60.0)
    # the rope carries the whole hanging weight to the trolley (it hangs vertically:
    # no horizontal force in a static equilibrium)
    np.testing.assert_allclose(st.lam, [0.0, 0.0, -weight], rtol=1e-9, atol=1e-6 * weight)

    # the full FE model under gravity + the same force at the trolley point, spread on
    # the track stations with the interpolation weights of docs/model.md §4
    sm = structure.model
    K, _ = assemble(sm)
    f = gravity_load(sm)
    nodes, w, _ = sm.track.point_weights(x_trolley)
    for n, wk in zip(nodes, w):
        f[6 * n + 2] -= wk * weight
    u = static_solve(sm, f, K=K).u
    full = {
        name: np.asarray(sm.point(name)[1]) @ u.reshape(-1, 6)[np.asarray(sm.point(name)[0]), :3]
        for name in ("jib_tip", "cab")
    }
    reduced = {name: structure.node_displacement(name, eta) for name in ("jib_tip", "cab")}
    # with static-correction vectors for gravity and every track station the reduced
    # static response is exact (issue 3); what remains is the rope's tiny lateral
    # force from the jib's rotation under load (< 1e-6 of the weight)
    for name in full:
        np.testing.assert_allclose(
            reduced[name], full[name], atol=1e-6 * np.abs(full[name]).max() + 1e-9
        )
    assert abs(full["jib_tip"][2]) > 0.5  # a real deflection is being compared


def test_paper_straight_runs_end_to_end_for_two_seconds(tmp_path):
    from cranedyn.runner import run_scenario
    from cranedyn.scenario import builtin_scenario

    out = run_scenario(builtin_scenario("paper-straight"), tmp_path, t_stop=2.0)
    assert out.status == "completed"
    s = out.summary
    assert s["t_end_reached_s"] == pytest.approx(2.0)
    # at rest for the first second, the hook hangs where statics put it: the path error
    # is the static offset (stretch + jib deflection at 14 m), of the order of 0.1-1 m
    assert 0.05 < s["rmse_m"] < 2.0
    assert s["peak_von_mises_Pa"] < 345e6
    for name in ("results.nc", "timeseries.csv", "summary.json", "scenario.toml"):
        assert (tmp_path / name).stat().st_size > 0
