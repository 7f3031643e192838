"""The results file's empty layout is written once per layout and copied after: a copied
file has the same dimensions, variables (shapes, dtypes, chunks, attributes) and global
attributes as one written from scratch, and a missing template falls back to writing."""

import h5netcdf
import numpy as np

from cranedyn.io import results
from cranedyn.io.results import SERIES, _Store


def _layout(path):
    with h5netcdf.File(path, "r") as f:
        dims = {k: (d.size, d.isunlimited()) for k, d in f.dimensions.items()}
        var = {
            k: (v.dimensions, v.shape, str(v.dtype), v.chunks, dict(v.attrs))
            for k, v in f.variables.items()
        }
        return dims, var, dict(f.attrs)


def _same(x, y) -> bool:
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind == y.dtype.kind == "f":
        return np.array_equal(x, y, equal_nan=True)  # a fill value may be NaN
    return np.array_equal(x, y)


def _compare(a, b):
    assert a[0] == b[0] and a[2] == b[2]
    assert a[1].keys() == b[1].keys()
    for k in a[1]:
        x, y = a[1][k], b[1][k]
        assert x[:4] == y[:4], k
        assert x[4].keys() == y[4].keys()
        for n in x[4]:
            assert _same(x[4][n], y[4][n]), (k, n)


def test_copied_layout_equals_written(tmp_path, monkeypatch):
    monkeypatch.setenv("CRANEDYN_CACHE", str(tmp_path / "cache"))
    series = [*SERIES, ("extra_m", "m", "an extra column")]
    assert results._layout_template(series, 7) is None
    first = _Store(tmp_path / "a.nc", series)
    first._create(7)  # written here, and cached
    first._close()
    template = results._layout_template(series, 7)
    assert template is not None and template.is_file()
    second = _Store(tmp_path / "b.nc", series)
    second._create(7)  # copied from the template
    second._close()
    _compare(_layout(tmp_path / "a.nc"), _layout(tmp_path / "b.nc"))
    rows = [{"time": 0.5, **{name: 1.0 for name, _, _ in series}}]
    filled = _Store(tmp_path / "d.nc", series)
    filled._create(7)  # a copy takes the appends as a written file does
    nodes = [np.zeros((4, 3))]
    filled._append(rows, [3], [np.arange(7.0)], nodes, [np.ones(7)], nodes)
    filled._close()
    assert _layout(tmp_path / "d.nc")[0]["time"] == (1, True)
    with h5netcdf.File(tmp_path / "d.nc", "r") as f:
        assert f["extra_m"][0] == 1.0 and f["eta"][0, 6] == 6.0
    # another layout (modes) is another template; a removed template: written again
    assert results._layout_template(series, 8) is None
    template.unlink()
    third = _Store(tmp_path / "c.nc", series)
    third._create(7)
    third._close()
    _compare(_layout(tmp_path / "a.nc"), _layout(tmp_path / "c.nc"))


def test_grown_dimensions_are_h5netcdfs(tmp_path, monkeypatch):
    """The appends grow the unlimited dimensions with h5py alone (``_Store._grow``): the
    datasets and axes they resize are those h5netcdf's ``resize_dimension`` would (every
    variable on the dimension, and its scale), and the file reads back as netCDF."""
    monkeypatch.setenv("CRANEDYN_CACHE", str(tmp_path / "cache"))
    series = [*SERIES, ("extra_m", "m", "an extra column")]
    for n_modes in (0, 5):
        path = tmp_path / f"m{n_modes}.nc"
        store = _Store(path, series)
        store._create(n_modes)
        with h5netcdf.File(path, "r") as f:
            for dim in ("time", "rope_node"):
                want = {
                    (name, var.dimensions.index(dim))
                    for name, var in f.variables.items()
                    if dim in var.dimensions
                }
                if dim not in f.variables:  # a dimension without a variable: its scale
                    want.add((dim, 0))
                assert set(store._dimension_axes(dim)) == want, (n_modes, dim)
        rows = [{"time": t, **{name: t for name, _, _ in series}} for t in (0.0, 0.5)]
        etas = [np.full(n_modes, 2.0)] * 2 if n_modes else []
        store._append(
            rows, [1, 2], etas, [np.ones((3, 3)), np.ones((5, 3))], etas, [np.ones((3, 3))] * 2
        )
        store.finish(path, {"software": "cranedyn", "status": "completed"})
        with h5netcdf.File(path, "r") as f:
            assert f.dimensions["time"].size == 2 and f.dimensions["rope_node"].size == 5
            assert (
                f["rope_position"].shape == (2, 5, 3) and np.isnan(f["rope_position"][0, 3:]).all()
            )
            assert f["extra_m"][1] == 0.5 and f.attrs["status"] == "completed"
            if n_modes:
                assert f["eta"].shape == (2, n_modes)
