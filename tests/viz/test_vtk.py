import meshio
import numpy as np
import pytest

from cranedyn.io.vtk import export_vtk, read_pvd
from cranedyn.viz import load_results

EVERY = 4


@pytest.fixture(scope="module")
def flex_vtk(flex_dir):
    return export_vtk(flex_dir, every=EVERY)


def _indices(n):
    idx = list(range(0, n, EVERY))
    return idx if idx[-1] == n - 1 else idx + [n - 1]


def test_pvd_lists_all_vtu(flex_dir, flex_vtk):
    r = load_results(flex_dir)
    entries = read_pvd(flex_vtk)
    files = {f for _, _, f in entries}
    assert files == {p.name for p in flex_vtk.parent.glob("*.vtu")}
    idx = _indices(len(r.time))
    assert len(entries) == 2 * len(idx)
    for part, prefix in ((0, "structure"), (1, "rope")):
        got = [(t, f) for t, p, f in entries if p == part]
        assert [f for _, f in got] == [f"{prefix}_{i:05d}.vtu" for i in idx]
        assert np.allclose([t for t, _ in got], r.time[idx])


def test_structure_vtu(flex_dir, flex_vtk):
    r = load_results(flex_dir)
    st = r.structure
    n, e = st.model.nodes.shape[0], st.model.elements.shape[0]
    eta_dot = r.ds["eta_dot"].values  # the integrator's modal velocities, as recorded
    for i in _indices(len(r.time)):
        m = meshio.read(flex_vtk.parent / f"structure_{i:05d}.vtu")
        assert m.points.shape == (n, 3)
        np.testing.assert_allclose(m.points, st.model.nodes)
        assert [c.type for c in m.cells] == ["line"] and m.cells[0].data.shape == (e, 2)
        np.testing.assert_array_equal(m.cells[0].data, st.model.elements)
        u = st.full_displacement(r.eta[i] - r.eta_reference).reshape(n, 6)[:, :3]
        np.testing.assert_allclose(m.point_data["displacement"], u, rtol=1e-12, atol=1e-15)
        v = st.full_displacement(eta_dot[i]).reshape(n, 6)[:, :3]
        np.testing.assert_allclose(m.point_data["velocity"], v, rtol=1e-12, atol=1e-15)
        vm = m.cell_data["von_mises"][0]
        assert vm.shape == (e,)
        np.testing.assert_allclose(vm, st.stresses(r.eta[i]).sigma_vm, rtol=1e-12)
        # recorded per block of outputs (a matrix-matrix product: another summation order);
        # member strains are differences of displacements ~1e3 x larger: round-off ~1e-11
        assert np.nanmax(vm) == pytest.approx(r.series("max_von_mises")[i], rel=1e-10)
        # the named points agree with the recorded series
        for name, series in (("jib_tip", "jib_tip_dz"), ("cab", "cab_dx")):
            nodes, w = st.model.point(name)
            d = np.asarray(w) @ m.point_data["displacement"][list(nodes)]
            assert d["xyz".index(series[-1])] == pytest.approx(
                r.series(series)[i], rel=1e-9, abs=1e-12
            )


def test_reference_state(flex_dir):
    """The built-in scenario is as built: displacements from the self-weight state."""
    r = load_results(flex_dir)
    as_built = getattr(r.setup.scenario.structure, "as_built", False)
    if as_built:
        np.testing.assert_allclose(r.eta_reference, r.structure.base.eta_gravity)
    else:
        assert not np.any(r.eta_reference)


def test_rope_vtu(flex_dir, flex_vtk):
    r = load_results(flex_dir)
    rp = r.ds["rope_position"].values
    for i in _indices(len(r.time)):
        m = meshio.read(flex_vtk.parent / f"rope_{i:05d}.vtu")
        ne = int(r.series("rope_elements")[i])
        assert m.points.shape == (ne + 1, 3)
        np.testing.assert_allclose(m.points, rp[i, : ne + 1])
        assert [c.type for c in m.cells] == ["line"]
        np.testing.assert_array_equal(
            m.cells[0].data, np.column_stack([np.arange(ne), np.arange(1, ne + 1)])
        )
        assert m.point_data["displacement"].shape == (ne + 1, 3)
        assert m.point_data["velocity"].shape == (ne + 1, 3)
        # no remeshing in this short run: displacement from the first output, node by node
        np.testing.assert_allclose(
            m.point_data["displacement"], rp[i, : ne + 1] - rp[0, : ne + 1], atol=1e-12
        )
        assert np.isfinite(m.point_data["velocity"]).all()


def test_recorded_velocities_are_the_time_derivatives(flex_dir):
    """The recorded velocities (rope nodes, modal) against central differences of the
    recorded positions. The difference is the differences' truncation error,
    h^2/6 x_ttt with h = 0.05 s: the hook follows the trolley's jerk-limited start
    (jerk 0.5 m/s^3), x_ttt <= ~1 m/s^3, so ~4e-4 m/s; the bound 2e-3 m/s is 5x that
    (speeds reach ~0.5 m/s here, so a wrong velocity would show)."""
    r = load_results(flex_dir)
    t, rp = r.time, r.ds["rope_position"].values
    h = t[1] - t[0]
    for i in range(1, len(t) - 1):
        ne = int(r.series("rope_elements")[i])
        _, _, vel = r.rope_fields(i)
        fd = (rp[i + 1, : ne + 1] - rp[i - 1, : ne + 1]) / (2 * h)
        np.testing.assert_allclose(vel, fd, rtol=0, atol=2e-3)
    top_v = r.ds["rope_velocity"].values[:, 0]  # the trolley point
    assert np.abs(top_v[:, 0]).max() > 0.2  # the crane does move in this window
    # modal velocities: the structure's slow response, same argument on eta [m kg^0.5]
    eta_fd = (r.eta[2:] - r.eta[:-2]) / (2 * h)
    scale = np.abs(r.ds["eta_dot"].values).max()
    assert np.abs(r.ds["eta_dot"].values[1:-1] - eta_fd).max() < 0.05 * scale


def test_rigid_vtk(rigid_dir):
    pvd = export_vtk(rigid_dir, every=10)
    entries = read_pvd(pvd)
    assert entries and all(p == 1 and f.startswith("rope_") for _, p, f in entries)
    assert not list(pvd.parent.glob("structure_*.vtu"))
    m = meshio.read(pvd.parent / entries[-1][2])
    assert set(m.point_data) == {"displacement", "velocity"}


def test_every_must_be_positive(rigid_dir):
    with pytest.raises(ValueError, match="every"):
        export_vtk(rigid_dir, every=0)
