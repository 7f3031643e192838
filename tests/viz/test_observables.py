"""Observables chosen in the scenario file ([output] points) are recorded with their
units and the right values: checked against the recorded state itself (rope nodes,
modal coordinates times the mode shapes), so the tolerances are round-off."""

import numpy as np
import pytest
import xarray as xr

from cranedyn.io.results import load_results
from cranedyn.runner import RunRefused, run_scenario
from cranedyn.scenario import ScenarioError, builtin_toml, load_scenario_text

POINTS = (
    '[{ type = "structure", name = "n5", node = 5 }, '
    '{ type = "structure", name = "jt", node = "jib_tip", quantity = "velocity" }, '
    '{ type = "structure", name = "near", near = [40.0, 0.0, 60.0], components = "xz" }, '
    '{ type = "rope", name = "s30", s = 30.0 }, '
    '{ type = "rope", name = "s30h", s = 30.5 }, '
    '{ type = "rope", name = "hookv", hook = true, quantity = "velocity" }]'
)


def _scenario(points=POINTS):
    text = builtin_toml("paper-straight")
    return load_scenario_text(text.replace("[output]\n", f"[output]\npoints = {points}\n", 1))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("points")
    assert run_scenario(_scenario(), out, t_stop=1.5).status == "completed"
    return out


def test_points_are_recorded_with_units(run_dir):
    with xr.open_dataset(run_dir / "results.nc", engine="h5netcdf") as ds:
        for name, unit in (
            ("n5_dx", "m"),
            ("n5_dz", "m"),
            ("jt_vz", "m/s"),
            ("near_dx", "m"),
            ("s30_x", "m"),
            ("hookv_vz", "m/s"),
        ):
            assert ds[name].attrs["units"] == unit, name
        assert "near_dy" not in ds  # components = "xz"
    header = (run_dir / "timeseries.csv").read_text().splitlines()[0]
    assert "n5_dx [m]" in header and "hookv_vz [m/s]" in header
    # the paper's columns are where they were, the chosen ones after them
    assert header.startswith("time [s],payload_x [m],payload_y [m],payload_z [m],ideal_x [m]")
    assert header.index("work_damping [J]") < header.index("n5_dx [m]")


def test_structure_point_is_phi_row_times_eta(run_dir):
    """A node's displacement is its rows of Phi times eta - eta_ref; its velocity the
    rows times eta_dot; ``near`` picks the node nearest to the coordinates."""
    r = load_results(run_dir)
    st = r.structure
    eta = r.eta - r.eta_reference

    def same(name, expected):  # to round-off of the products (16 digits, 10 kept)
        assert np.abs(expected).max() > 0, name
        atol = 1e-10 * np.abs(expected).max()
        np.testing.assert_allclose(r.series(name), expected, rtol=0, atol=atol)

    u5 = eta @ st.Phi[6 * 5 : 6 * 5 + 3].T
    for k, c in enumerate("xyz"):
        same(f"n5_d{c}", u5[:, k])
    nodes = np.asarray(st.model.nodes)
    j = int(np.argmin(np.linalg.norm(nodes - [40.0, 0.0, 60.0], axis=1)))
    uj = eta @ st.Phi[6 * j : 6 * j + 3].T
    same("near_dx", uj[:, 0])
    same("near_dz", uj[:, 2])
    # the jib tip's velocity: J eta_dot, J = the tip's weighted rows (model.point)
    tip_nodes, w = st.model.point("jib_tip")
    J = sum(wk * st.Phi[6 * n : 6 * n + 3] for n, wk in zip(tip_nodes, w))
    same("jt_vz", (r.eta_dot @ J.T)[:, 2])


def test_rope_points_are_the_rope_nodes(run_dir):
    """hook = the last rope node; s = 30 m is the Lagrangian node 30 m above the hook
    (60 elements of 1 m; no remesh reaches it in 1.5 s); s = 30.5 m lies on the
    element between it and the next node down (the rope is straight to ~mm)."""
    r = load_results(run_dir)
    hook_up = r.rope_from_hook()  # (time, node from the hook, 3)
    n = len(r.time)
    vel = np.asarray(r.ds["rope_velocity"].values, float)
    last = [int(np.isfinite(vel[i]).all(axis=1).sum()) - 1 for i in range(n)]
    hook_v = np.array([vel[i, last[i]] for i in range(n)])
    for k, c in enumerate("xyz"):
        np.testing.assert_array_equal(r.series(f"payload_{c}"), hook_up[:, 0, k])
        np.testing.assert_array_equal(r.series(f"hookv_v{c}"), hook_v[:, k])
        np.testing.assert_allclose(r.series(f"s30_{c}"), hook_up[:, 30, k], rtol=0, atol=1e-12)
    mid = 0.5 * (hook_up[:, 30] + hook_up[:, 29])
    s30h = np.column_stack([r.series(f"s30h_{c}") for c in "xyz"])
    assert np.abs(s30h - mid).max() < 5e-3


def test_bad_points_are_refused_with_their_key(tmp_path):
    with pytest.raises(ScenarioError, match=r"output\.points"):
        _scenario('[{ type = "rope", name = "x" }]')
    with pytest.raises(ScenarioError, match="used twice or reserved"):
        _scenario('[{ type = "structure", name = "cab", node = 3 }]')
    with pytest.raises(RunRefused, match="'nowhere'"):
        run_scenario(
            _scenario('[{ type = "structure", name = "nowhere", node = "no_such_point" }]'),
            tmp_path,
            t_stop=0.1,
        )
