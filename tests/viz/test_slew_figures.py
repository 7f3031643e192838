"""Figures and the ParaView export of a slewing run (viz/slewing.py, io/vtk.py)."""

import math

import numpy as np
import pytest

from cranedyn.io.vtk import export_vtk, read_pvd, turned_structure
from cranedyn.runner import run_scenario
from cranedyn.scenario import builtin_scenario, load_scenario, scenario_to_toml
from cranedyn.viz import SLEW_FIGURE_STEMS, load_results, plot_results
from cranedyn.viz import slewing as SL

from .._shared import shared_folder


def _slew_run(out, rigid: bool, t_stop: float):
    text = scenario_to_toml(builtin_scenario("slew-90"), inline_tables=True)
    if rigid:
        text = text.replace('model = "T8063"', 'model = "rigid"', 1)
    path = out.parent / f"{out.name}-slew.toml"
    path.write_text(text)
    assert run_scenario(load_scenario(path), out, t_stop=t_stop).status == "completed"


@pytest.fixture(scope="module")
def slew_rigid_dir(tmp_path_factory):
    """slew-90 on the rigid track to 12 s (the jib has turned by ~16 deg); run once per
    test run (tests/_shared.py), a copy per process."""
    return shared_folder(
        "viz-slew-rigid-dir",
        lambda out: _slew_run(out, True, 12.0),
        tmp_path_factory.mktemp("slew") / "run",
    )


@pytest.fixture(scope="module")
def slew_flex_dir(tmp_path_factory):
    """slew-90 on the T8063 to 2.5 s (the slew has started at 1 s)."""
    return shared_folder(
        "viz-slew-flex-dir",
        lambda out: _slew_run(out, False, 2.5),
        tmp_path_factory.mktemp("slew") / "run",
    )


def test_slewing_figures_are_written(slew_rigid_dir):
    paths = plot_results(slew_rigid_dir)
    names = {p.stem for p in paths}
    assert set(SLEW_FIGURE_STEMS) <= names
    for s in SLEW_FIGURE_STEMS:
        assert (slew_rigid_dir / "figures" / f"{s}.png").stat().st_size > 5000


def test_plan_view_draws_the_recorded_paths(slew_rigid_dir):
    """The plan view's lines are the recorded payload path and the trolley point
    x_T (cos theta, sin theta) (exact: the same numbers)."""
    r = load_results(slew_rigid_dir)
    fig = SL.plan_view(r)
    ax = fig.axes[0]
    lines = {ln.get_label(): ln for ln in ax.lines}
    x, y = lines["simulated"].get_data()
    assert np.array_equal(x, r.series("payload_x")) and np.array_equal(y, r.series("payload_y"))
    tx, ty = lines["trolley"].get_data()
    th = r.series("slew_angle")
    assert th[-1] > math.radians(10)
    assert np.allclose(tx, r.series("trolley_x") * np.cos(th), rtol=0, atol=1e-12)
    assert np.allclose(ty, r.series("trolley_x") * np.sin(th), rtol=0, atol=1e-12)
    sway = SL.sway_components(r)
    rad = sway.axes[0].lines[0].get_data()[1]
    assert np.allclose(rad, np.degrees(r.series("sway_radial")), rtol=0, atol=1e-12)


def test_planar_run_has_no_slewing_figures(rigid_dir):
    r = load_results(rigid_dir)
    assert not SL.slewing(r)
    assert all(fn(r) is None for fn in SL.SLEW_FIGURES.values())
    paths = plot_results(rigid_dir)
    assert not ({p.stem for p in paths} & set(SLEW_FIGURE_STEMS))


def test_turned_structure_is_a_rotation():
    """Positions of the turning nodes rotated, the mast's kept; displacements rotated;
    the turning nodes' velocity gains theta' e_z x p (1e-12: the same arithmetic)."""
    rng = np.random.default_rng(0)
    X, u, v = rng.normal(size=(3, 5, 3))
    upper = np.array([True, False, True, True, False])
    th, w = 0.7, 0.05
    Xo, uo, vo = turned_structure(X, u, v, upper, th, w)
    c, s = math.cos(th), math.sin(th)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    for k in range(5):
        assert np.allclose(Xo[k], R @ X[k] if upper[k] else X[k], atol=1e-12)
        assert np.allclose(uo[k], R @ u[k], atol=1e-12)
        spin = np.cross([0, 0, w], R @ (X[k] + u[k])) if upper[k] else 0.0
        assert np.allclose(vo[k], R @ v[k] + spin, atol=1e-12)
    # zero angle and rate: the planar export's numbers
    X0, u0, v0 = turned_structure(X, u, v, upper, 0.0, 0.0)
    assert np.array_equal(X0, X) and np.array_equal(u0, u) and np.array_equal(v0, v)


def test_vtk_shows_the_turning_crane(slew_flex_dir, tmp_path):
    import meshio

    from cranedyn.system.slewing import mast_nodes

    r = load_results(slew_flex_dir)
    pvd = export_vtk(slew_flex_dir, every=10, out_dir=tmp_path)
    entries = read_pvd(pvd)
    last = [e for e in entries if e[1] == 0][-1]
    i = int(last[2].split("_")[1].split(".")[0])
    th = float(r.series("slew_angle")[i])
    assert th > 1e-4  # the slew has begun
    mesh = meshio.read(tmp_path / last[2])
    X = np.asarray(r.structure.model.nodes, float)
    upper = ~mast_nodes(r.structure.model)
    c, s = math.cos(th), math.sin(th)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert np.allclose(mesh.points[upper], X[upper] @ R.T, atol=1e-9)
    assert np.array_equal(mesh.points[~upper], X[~upper])
    assert upper.any() and (~upper).any()
