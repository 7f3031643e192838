"""The results file of a crane run, written and read here (``cranedyn run`` writes,
``cranedyn plot`` / ``export`` and ``Results`` read).

Recording a crane run and writing it: NetCDF (xarray, units on every variable),
a CSV of the main time series, summary.json and the exact scenario used.

The recorder is called at every output time with the current model and state. Its
memory is bounded: it buffers a few hundred output rows and then appends them to a
NetCDF file (h5netcdf) along an unlimited time dimension (the rope-node dimension is
unlimited too: node positions are NaN-padded to the largest count seen), flushing the
file after every append. The file is ``results.nc.part`` in the output folder when the
recorder is given one (``Recorder(path, out_dir=...)``), otherwise in a private
temporary folder; ``write_results`` appends the last rows, sets the run's attributes
and moves it to ``results.nc``. So the outputs of a run that fails or is interrupted
(Ctrl-C) are always written, valid and readable, and a run killed outright leaves a
readable ``results.nc.part`` up to its last flush (every ``flush_every`` rows or
``flush_seconds`` of wall time, whichever comes first; ``cranedyn recover`` turns it
into a results folder). ``summary`` and the CSV are computed from the file in chunks,
never from all rows in memory. A write that fails mid-run (a full disk) is handled by
``Recorder.abort``: the file is closed at its last complete append, so it stays
readable. summary.json is strict JSON: NaN and infinities are written as null.
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import pathlib
import shutil
import tempfile
import time
import weakref
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import h5netcdf
import h5py
import numpy as np

from .. import __version__
from ..motion.paths import Path as PayloadPath
from ..path_error import PathErrorStats, Polyline, path_polyline
from ..scenario import ScenarioError, load_any_scenario
from ..scenario.build import Setup, build
from ..structure.material import Q345
from ..structure.modal import ReducedStructure
from ..structure.stress import StressMap, stress_map
from ..system.as_built import AsBuilt
from ..system.observables import Frame, Observable, default_observables
from ..system.track import RigidTrack
from .cache import entry_path

if TYPE_CHECKING:  # xarray (with pandas, ~0.6 s to import) only where it is used: reading
    import xarray as xr

# (name, unit, long name) of the scalar series, in CSV column order
SERIES = [
    ("payload_x", "m", "payload (hook) x position"),
    ("payload_y", "m", "payload (hook) y position"),
    ("payload_z", "m", "payload (hook) z position"),
    ("ideal_x", "m", "ideal payload x position"),
    ("ideal_z", "m", "ideal payload z position"),
    ("path_error", "m", "distance between actual and ideal payload positions"),
    ("trolley_x", "m", "trolley position along the jib"),
    ("rope_length", "m", "free rope length L(t)"),
    ("rope_elements", "1", "number of rope elements"),
    ("rope_tension", "N", "rope force at the trolley |lambda|"),
    ("jib_tip_dx", "m", "jib tip displacement x"),
    ("jib_tip_dz", "m", "jib tip displacement z"),
    ("cab_dx", "m", "driver's cab displacement x"),
    ("cab_dz", "m", "driver's cab displacement z"),
    ("max_von_mises", "Pa", "peak von Mises stress over all members"),
    ("energy_total", "J", "total mechanical energy (kinetic + gravity + strain)"),
    ("energy_kinetic", "J", "kinetic energy (rope, structure, trolley)"),
    ("work_trolley", "J", "work done by the trolley drive"),
    ("work_hoist", "J", "work done by the hoist (incl. energy carried by the rope)"),
    ("work_damping", "J", "energy dissipated by structural damping"),
]


# the per-node and per-mode fields: name -> (units, long_name)
ROPE_FIELDS = {
    "rope_position": ("m", "rope node positions (top first; NaN-padded)"),
    "rope_velocity": ("m/s", "rope node velocities (top first; NaN-padded)"),
}
MODAL_FIELDS = {
    "eta": ("m kg^0.5", "modal coordinates of the structure"),
    "eta_dot": ("m kg^0.5/s", "modal velocities of the structure"),
}


class _Store:
    """Output rows appended to a NetCDF-4 file (h5netcdf) along an unlimited time dimension."""

    CHUNK = 256  # rows per HDF5 chunk of the time series (= the recorder's flush_every)
    # HDF5 chunk cache per dataset: appends write whole chunks, so a small cache will do
    # (the default 1 MiB per dataset would hold ~20 MiB of recent chunks for nothing)
    CACHE_BYTES = 2**17

    def __init__(self, path: pathlib.Path, series: Sequence[tuple[str, str, str]] = SERIES):
        self.path = pathlib.Path(path)
        self.series = list(series)  # (name, unit, long name) of the scalar series
        # the file, opened with h5py: h5netcdf writes the empty layout (``_write_layout``:
        # the netCDF dimensions, variables and attributes) and nothing after it, as the
        # appends only write rows and grow the unlimited dimensions (``_grow``); opening
        # the file with h5netcdf reads its whole structure (~30 ms, a few % of a
        # paper-straight run), and an append-mode h5netcdf file writes nothing itself
        self.h5: h5py.File | None = None
        # the datasets, opened once and kept while the file is open: an h5py object
        # freed on a full disk makes HDF5 retry its failing writes (and can crash)
        self._ds: dict[str, h5py.Dataset] = {}
        self.n = 0  # rows on disk
        self.n_nodes = 0  # size of the rope_node dimension
        self.n_modes: int | None = None
        self.closed = False
        # called when an append fails, before the error propagates
        self.on_error: Callable[[], object] | None = None

    def _create(self, n_modes: int) -> None:
        """The empty file (its dimensions, variables and attributes, no rows), opened for
        the appends: a copy of the cached empty file of this layout (``_layout_template``)
        when there is one, else written here (and cached for the next run)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        template = _layout_template(self.series, n_modes)
        if template is not None:
            try:
                shutil.copyfile(template, self.path)
                self.h5 = h5py.File(self.path, "r+", rdcc_nbytes=self.CACHE_BYTES)
                self.h5["time"]  # a readable layout (else: written here)
                self.n_modes = n_modes
                return
            except Exception:  # unreadable or removed meanwhile: write the layout here
                if self.h5 is not None:
                    self.h5.close()
                self.h5 = None
        self._write_layout(self.path, n_modes)
        _cache_layout(self.path, self.series, n_modes)
        self.h5 = h5py.File(self.path, "r+", rdcc_nbytes=self.CACHE_BYTES)
        self.n_modes = n_modes

    def _dimension_axes(self, dim: str) -> list[tuple[str, int]]:
        """(dataset, its axis along ``dim``) of every dataset on the unlimited dimension
        ``dim`` ("time" or "rope_node") of ``_write_layout``'s file: the variables on it
        and its dimension scale ("time" is its own scale; "rope_node", a dimension without
        a variable, has a scale dataset of that name). What h5netcdf's
        ``resize_dimension`` resizes (tests/system/test_results_layout.py compares)."""
        if dim == "time":
            names = ["time", *(name for name, _, _ in self.series), *ROPE_FIELDS]
            names += [*(MODAL_FIELDS if self.n_modes else ()), "peak_stress_element"]
            return [(name, 0) for name in names]
        assert dim == "rope_node", dim
        return [("rope_node", 0), *((name, 1) for name in ROPE_FIELDS)]

    def _write_layout(self, path: pathlib.Path, n_modes: int) -> None:
        """Write the empty file of this store's layout at ``path`` (closed after)."""
        # track_order: what h5netcdf sets on the files it opens itself (netCDF4-C needs it)
        h5 = h5py.File(path, "w", rdcc_nbytes=self.CACHE_BYTES, track_order=True)
        f = h5netcdf.File(h5, "w")
        f.dimensions = {"time": None, "rope_node": None, "xyz": 3}
        v = f.create_variable("time", ("time",), float, chunks=(self.CHUNK,))
        v.attrs["units"] = "s"
        f.create_variable(
            "xyz", ("xyz",), data=np.array(["x", "y", "z"], dtype=object), dtype=h5py.string_dtype()
        )
        for name, u, ln in self.series:
            v = f.create_variable(name, ("time",), float, chunks=(self.CHUNK,))
            v.attrs.update(units=u, long_name=ln)
        for name, (u, ln) in ROPE_FIELDS.items():
            v = f.create_variable(
                name, ("time", "rope_node", "xyz"), float, fillvalue=np.nan, chunks=(64, 64, 3)
            )
            v.attrs.update(units=u, long_name=ln)
        if n_modes:
            f.dimensions["mode"] = n_modes
            for name, (u, ln) in MODAL_FIELDS.items():
                v = f.create_variable(name, ("time", "mode"), float, chunks=(64, n_modes))
                v.attrs.update(units=u, long_name=ln)
        v = f.create_variable("peak_stress_element", ("time",), np.int64, chunks=(self.CHUNK,))
        v.attrs.update(units="1", long_name="element with the peak von Mises stress")
        f.attrs.update(software="cranedyn", cranedyn_version=__version__)
        f.close()
        h5.close()

    def append(
        self, rows: list, peak: list, eta: list, nodes: list, eta_dot: list, node_v: list
    ) -> None:
        try:
            self._append(rows, peak, eta, nodes, eta_dot, node_v)
        except BaseException:
            # before this frame's h5py objects are freed (freeing them makes HDF5 write
            # again): give HDF5 room, if the owner has some (the runner's reserve file)
            if self.on_error is not None:
                self.on_error()
            raise

    def _append(self, rows, peak, eta, nodes, eta_dot, node_v) -> None:
        if self.closed:
            raise RuntimeError(f"{self.path} is complete: a finished recorder takes no more rows")
        if self.h5 is None:
            self._create(eta[0].size if eta else 0)
        h5, i0, k = self.h5, self.n, len(rows)
        assert h5 is not None
        i1 = i0 + k
        self._grow("time", i1)
        nmax = max(len(x) for x in nodes)
        if nmax > self.n_nodes:
            self._grow("rope_node", nmax)
            self.n_nodes = nmax
        w = self._write_rows
        w("time", i0, np.array([r["time"] for r in rows], float))
        for name, _, _ in self.series:
            w(name, i0, np.array([r[name] for r in rows], float))
        for name, per_row in (("rope_position", nodes), ("rope_velocity", node_v)):
            block = np.full((k, nmax, 3), np.nan)
            for j, x in enumerate(per_row):
                block[j, : len(x)] = x
            w(name, i0, block)
        if self.n_modes:
            w("eta", i0, np.array(eta, float))
            w("eta_dot", i0, np.array(eta_dot, float))
        w("peak_stress_element", i0, np.array(peak, np.int64))
        h5.flush()  # HDF5's buffers to disk: a killed run leaves a readable file
        self.n = i1

    def _grow(self, dim: str, n: int) -> None:
        """Resize the unlimited dimension ``dim`` to n: what h5netcdf's
        ``resize_dimension`` does (its scale and every variable on it, along their axis
        on it), on the datasets this store keeps open (h5netcdf resolves each variable's
        HDF5 object reference at every resize: ~1 ms per append)."""
        for name, axis in self._dimension_axes(dim):
            ds = self._dataset(name)
            shape = list(ds.shape)
            if shape[axis] != n:
                shape[axis] = n
                ds.id.set_extent(tuple(shape))

    def _write_rows(self, name: str, i0: int, data: np.ndarray) -> None:
        """Write ``data`` (k, ...) as the rows i0 .. i0 + k - 1 of variable ``name``
        (from index 0 along its other axes): h5py's ``ds[i0:i0 + k, :m] = data`` at the
        level it ends in (a hyperslab of the file space and the array as memory), without
        its per-call selection parsing (~45 variables per append)."""
        ds = self._dataset(name)
        data = np.ascontiguousarray(data, dtype=ds.dtype)
        fspace = ds.id.get_space()
        fspace.select_hyperslab((i0,) + (0,) * (data.ndim - 1), data.shape)
        ds.id.write(h5py.h5s.create_simple(data.shape), fspace, data)

    def abort(self) -> None:
        """After a failed append: cut the file back to the rows of the last complete
        append and close it. On a full disk, HDF5 needs a little room to close the file
        (its metadata): the runner frees its reserve file first (``Ballast``). A file
        that still cannot be closed is left as it was at its last flush (``readable``
        says whether that opens); its h5py objects are kept alive, so that freeing them
        does not make HDF5 retry the failing writes."""
        if self.h5 is not None:
            with contextlib.suppress(Exception):
                self._grow("time", self.n)
            try:
                self.h5.close()
            except Exception:
                _UNCLOSABLE.append((self.h5, self._ds))
            self.h5 = None
            self._ds = {}
        self.closed = True

    def readable(self) -> bool:
        """Whether the file on disk opens and its time axis reads (after an abort)."""
        if not self.path.exists():
            return self.n == 0
        try:
            with h5py.File(self.path, "r") as f:
                np.asarray(f["time"][: self.n])
            return True
        except Exception:
            return False

    def read(self, names, i0: int, i1: int) -> dict:
        """Columns ``names`` of rows i0:i1 (flushed rows only)."""
        # the h5py datasets directly: h5netcdf's indexing checks every unlimited
        # dimension's size on each access, which costs more than the read itself
        return {n: np.asarray(self._dataset(n)[i0:i1]) for n in names}

    def _dataset(self, name: str) -> h5py.Dataset:
        ds = self._ds.get(name)
        if ds is None:
            ds = self._ds[name] = self._reader()[name]
        return ds

    def _reader(self) -> h5py.File:
        if self.h5 is None and self.closed and self.path.exists():
            self.h5 = h5py.File(self.path, "r", rdcc_nbytes=self.CACHE_BYTES)
        assert self.h5 is not None, "no rows on disk to read"
        return self.h5

    def _close(self) -> None:
        """Close the file."""
        if self.h5 is not None:
            self.h5.close()
        self.h5 = None
        self._ds = {}  # after the close (which closed them): no write when they are freed

    def finish(self, target: pathlib.Path, attrs: dict, update_closed: bool = True) -> None:
        """Set the global attributes, close and move the file to ``target``.
        A store closed before (``abort``, a recovered file) gets its attributes set
        by reopening it, unless update_closed is false (after a failed write: the
        file is only moved)."""
        if self.h5 is None and not self.closed:
            self._create(0)
        if self.closed:  # finished before: only move the file
            self._close()
            if update_closed and attrs and self.path.exists():
                with h5netcdf.File(self.path, "a") as f:
                    f.attrs.update(attrs)
        else:
            assert self.h5 is not None
            if all(isinstance(v, str) and k.islower() and k[0] != "_" for k, v in attrs.items()):
                # what h5netcdf's attributes do with a str in a NETCDF4 file: h5py's
                # (reserved netCDF names, _* and upper case, and other values: h5netcdf)
                self.h5.attrs.update(attrs)
            else:
                with h5netcdf.File(self.h5, "a") as f:
                    f.attrs.update(attrs)
            self._close()
        self.closed = True
        target = pathlib.Path(target)
        if target != self.path:
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.move(str(self.path), str(target))
            self.path = target


_UNCLOSABLE: list = []  # (h5py file, its datasets) whose close failed (``_Store.abort``)


# --- the empty results file of a layout, cached ---------------------------------------
# Writing the layout takes h5netcdf ~0.1 s (0.5 s on a loaded machine): each new variable
# on the unlimited time dimension looks up every variable already attached to it, so the
# cost grows with the square of the ~30 variables, about a tenth of a paper-straight run.
# The empty file depends only on the layout (the series, the number of modes) and on the
# code and libraries that write it, so it is written once into the cache folder
# (``io.cache``) and copied at the start of each run (~1 ms).


def _layout_key(series: Sequence[tuple[str, str, str]], n_modes: int) -> dict:
    return {
        "series": [list(x) for x in series],
        "n_modes": int(n_modes),
        "chunk": _Store.CHUNK,
        "versions": [
            __version__,
            h5py.__version__,
            h5py.version.hdf5_version,
            h5netcdf.__version__,
        ],
    }


def _layout_path(series: Sequence[tuple[str, str, str]], n_modes: int) -> pathlib.Path:
    return entry_path("results-layout", _layout_key(series, n_modes), ("io",), suffix=".nc")


def _layout_template(series: Sequence[tuple[str, str, str]], n_modes: int) -> pathlib.Path | None:
    """The cached empty file of this layout, None if there is none yet."""
    try:
        p = _layout_path(series, n_modes)
        return p if p.is_file() else None
    except OSError:
        return None


def _cache_layout(file: pathlib.Path, series: Sequence[tuple[str, str, str]], n_modes: int) -> None:
    """Keep a copy of the just-written empty ``file`` as the layout's template (best
    effort: an unwritable cache folder only costs the next run the layout again)."""
    try:
        target = _layout_path(series, n_modes)
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f"{target.name}.{os.getpid()}.tmp")
        shutil.copyfile(file, tmp)
        os.replace(tmp, target)  # atomic: a concurrent run sees the old file or the new
    except OSError:
        pass


class Ballast:
    """A reserve file of ``size`` bytes in the output folder, claimed when a run starts
    (the free space was checked) and given back (``release``) just before the final
    writes or when a write fails mid-run: on a disk that filled up in between, that is
    the room to close results.nc cleanly and write the CSV of the rows kept."""

    NAME = ".cranedyn-reserve"

    def __init__(self, folder: str | os.PathLike[str], size: int):
        self.path = pathlib.Path(folder) / self.NAME
        self.size = int(size)
        try:
            fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            try:
                try:
                    os.posix_fallocate(fd, 0, self.size)
                except (AttributeError, OSError):
                    block = b"\0" * 2**16
                    for _ in range(0, self.size, len(block)):
                        os.write(fd, block)
            finally:
                os.close(fd)
        except OSError:
            self.release()  # no room for it: the run goes on without a reserve

    def release(self) -> None:
        with contextlib.suppress(OSError):
            self.path.unlink()


def _discard(store: _Store, tmp) -> None:
    with contextlib.suppress(Exception):
        store._close()
    if tmp is not None:
        shutil.rmtree(tmp, ignore_errors=True)


class RowView(Sequence):
    """The recorded rows (dicts: time and the SERIES scalars), read back from the
    file where they were flushed: ``len``, indexing and iteration as a list."""

    def __init__(self, recorder: Recorder):
        self._rec = recorder

    def __len__(self) -> int:
        return self._rec._store.n + len(self._rec._buf)

    def __getitem__(self, i):
        n = len(self)
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(n))]
        i = i + n if i < 0 else i
        if not 0 <= i < n:
            raise IndexError("row index out of range")
        st = self._rec._store
        self._rec._resolve_stresses()  # the buffered rows' stress columns, if pending
        if i >= st.n:
            return self._rec._buf[i - st.n][0]
        if i == 0:
            return self._rec._first
        if i == n - 1:
            return self._rec._last
        cols = st.read(["time"] + [s[0] for s in st.series], i, i + 1)
        return {k: float(v[0]) for k, v in cols.items()}

    def __iter__(self):
        names = ["time"] + [s[0] for s in self._rec._store.series]
        for cols in self._rec.columns(names):
            for j in range(cols["time"].size):
                yield {k: float(v[j]) for k, v in cols.items()}


class Recorder:
    """Records the output rows of a run; ``path`` gives the ideal payload (x, z) at t.

    out_dir: stream to ``out_dir/results.nc.part`` (else a private temporary folder);
    flush_every: rows kept in memory before they are appended to the file.

    The member stresses (``max_von_mises``, ``peak_stress_element``) of the buffered
    rows are computed together, when the buffer is flushed or a buffered row is read
    (``StressMap.von_mises_block``: one matrix-matrix product for the block instead of
    one matrix-vector product per row; the same values).
    """

    def __init__(
        self,
        path: PayloadPath | None,
        out_dir: str | os.PathLike[str] | None = None,
        flush_every: int = 256,
        flush_seconds: float = 10.0,
        *,
        observables: Sequence[Observable] | None = None,
    ):
        self.path = path
        self._position3d = getattr(path, "position3d", None)  # a 3D (slewing) path's point
        # a planar path's point at one time in Python floats (``Path.at``: the numbers of
        # ``sample``, without its arrays: ~3 instead of ~15 us per output)
        self._at = getattr(path, "at", None)
        # what is recorded of the crane besides the rope, trolley, energies and stresses:
        # the paper's points (payload_*, jib_tip_d*, cab_d*: columns of SERIES) and the
        # ``observables`` given (their columns follow SERIES)
        self.observables = (*default_observables(), *(observables or ()))
        # per observable: its (column name, component) pairs, for the per-output loop
        self._columns = [
            (obs, tuple((c.name, c.component) for c in obs.columns)) for obs in self.observables
        ]
        core = {name for name, _, _ in SERIES}
        extra = [
            (c.name, c.unit, c.long_name)
            for obs in self.observables
            for c in obs.columns
            if c.name not in core
        ]
        names = [name for name, _, _ in extra]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"observables: column(s) {dup} given twice")
        self.started = time.perf_counter()
        self.flush_every = int(flush_every)
        # a slow run also flushes every flush_seconds [s] of wall time, so a run that is
        # killed loses at most that much of its outputs
        self.flush_seconds = float(flush_seconds)
        self._flushed_at = self.started
        tmp = None
        if out_dir is None:
            tmp = tempfile.mkdtemp(prefix="cranedyn-run-")
            file = pathlib.Path(tmp) / "results.nc.part"
        else:
            file = pathlib.Path(out_dir) / "results.nc.part"
        self._store = _Store(file, SERIES + extra)
        # a recorder dropped unfinished closes its file (and removes a private folder)
        weakref.finalize(self, _discard, self._store, tmp)
        # [row, peak element, eta, rope nodes, eta_dot, rope node velocities] not yet on disk
        self._buf: list[list] = []
        self._pending: list[list] = []  # buffered entries whose stresses are still to be computed
        self._pending_structure: Any = None  # their structure (ReducedStructure or AsBuilt)
        # rows 0 and -1 (kept: the runner looks at them)
        self._first: dict[str, float] | None = None
        self._last: dict[str, float] | None = None
        self.rows = RowView(self)
        self._stress_map: tuple[object, StressMap | None] = (None, None)

    @property
    def series(self) -> list[tuple[str, str, str]]:
        """(name, unit, long name) of the scalar series recorded, in CSV column order."""
        return self._store.series

    def stress_map(self, structure: ReducedStructure | AsBuilt) -> StressMap:
        """The precomputed stress map of this structure (built on first use)."""
        sm = self._stress_map[1]
        if self._stress_map[0] is not structure or sm is None:
            sm = stress_map(structure)
            self._stress_map = (structure, sm)
        return sm

    def __call__(self, model, state, work: dict) -> None:
        st = model.parts.structure
        eta, q = model.split(state.q)
        eta_dot, qd = model.split(state.v)
        nodes = model.rope.positions(q)
        hook = nodes[-1]
        assert self.path is not None, "a recorder over a file records no more rows"
        L = model.rope_length_at(state.t)[0]
        # a slewing run's path is 3D (motion.paths3d): the error is to its 3D point, and
        # its planar view (x, z) is that point's x and z (``_Path3D.sample``: the same
        # sample3d at the same t), so the path is evaluated once
        if self._position3d is None:
            (xi, zi), _, _ = self.path(state.t) if self._at is None else self._at(state.t)
            ideal = np.array([xi, 0.0, zi])
        else:
            ideal = self._position3d(state.t)
            xi, zi = ideal[0], ideal[2]
        # |d| as np.linalg.norm forms it for a vector (sqrt(d . d)), without its dispatch
        d = hook - ideal
        lam = np.asarray(state.lam, float).ravel()
        row = {
            "time": state.t,
            "ideal_x": float(xi),
            "ideal_z": float(zi),
            "path_error": math.sqrt(float(d.dot(d))),
            "trolley_x": model.track_at(state.t)[4][0],
            "rope_length": L,
            "rope_elements": model.mesh.n_elements,
            "rope_tension": math.sqrt(float(lam.dot(lam))),
        }
        frame = Frame(model, state, eta, q, eta_dot, qd)
        for obs, cols in self._columns:
            v = obs(frame)
            for name, k in cols:
                row[name] = v[k]
        row["max_von_mises"] = np.nan  # with the block (``_resolve_stresses``)
        k = -1
        e = model.energies(state.t, state.q, state.v)
        row["energy_total"] = e["total"]
        row["energy_kinetic"] = e["rope_kinetic"] + e["structure_kinetic"] + e["trolley_kinetic"]
        row["work_trolley"] = work["trolley"]
        row["work_hoist"] = work["hoist"]
        row["work_damping"] = work["structure_damping"]
        # node velocities: the time derivative of the node coordinates (positions() is a
        # linear selection); for the top node that is the trolley point's velocity
        entry = [
            row,
            k,
            np.array(eta),
            nodes.copy(),
            np.array(eta_dot),
            model.rope.positions(qd).copy(),
        ]
        self._buf.append(entry)
        if st.n:
            if st is not self._pending_structure:
                self._resolve_stresses()
                self._pending_structure = st
            self._pending.append(entry)
        if self._first is None:
            self._first = row
        self._last = row
        # the first row is written at once: the file and its layout exist on disk from
        # the start of the run (while its free space is known to be there)
        if (
            len(self._buf) >= self.flush_every
            or self._store.n == 0
            or time.perf_counter() - self._flushed_at >= self.flush_seconds
        ):
            self.flush()

    def _resolve_stresses(self) -> None:
        """max_von_mises and peak_stress_element of the pending rows, as one block."""
        if not self._pending:
            return
        vm = self.stress_map(self._pending_structure).von_mises_block(
            np.array([entry[2] for entry in self._pending])
        )
        peak = np.nanmax(vm, axis=1)
        where = np.nanargmax(vm, axis=1)
        self._track_member_peaks(vm)
        for entry, p, k in zip(self._pending, peak.tolist(), where.tolist()):
            entry[0]["max_von_mises"] = p
            entry[1] = k
        self._pending.clear()

    # --- each member's peak stress over the run (issue 15; steel) ---------------------
    member_peak_von_mises: np.ndarray | None = None  # (e,) [Pa], NaN-skipping running max
    _member_model: Any = None

    def _track_member_peaks(self, vm: np.ndarray) -> None:
        """Fold the block's stresses (k, e) [Pa] into each member's peak over time."""
        blk = np.nanmax(np.where(np.isnan(vm), -np.inf, vm), axis=0)
        prev = self.member_peak_von_mises
        self.member_peak_von_mises = (
            blk if prev is None or prev.shape != blk.shape else np.fmax(prev, blk)
        )
        self._member_model = getattr(self._pending_structure, "model", None)

    def member_utilisation_summary(self, allowable_stress: float) -> dict:
        """Summary fields of each member's peak utilisation over the run (peak von Mises
        / allowable [-]): per member (element order), per member group (section role)
        and the worst member; empty if no stresses were recorded."""
        peaks = self.member_peak_von_mises
        model = self._member_model
        if peaks is None or model is None or not allowable_stress > 0:
            return {}
        u = peaks / allowable_stress
        sec = np.array(model.element_section)
        groups = {
            str(name): float(np.max(u[sec == name]))
            for name in dict.fromkeys(model.element_section)
        }
        i = int(np.argmax(u))
        return {
            "peak_utilisation": float(u[i]),
            "peak_utilisation_member": {
                "element": i,
                "section": model.element_section[i],
                "part": model.element_group[i],
            },
            "peak_utilisation_by_member_group": groups,
            "member_peak_utilisation": [round(float(v), 5) for v in u],
        }

    def flush(self) -> None:
        """Append the buffered rows to the file (and flush it to disk)."""
        self._resolve_stresses()
        self._flushed_at = time.perf_counter()
        if self._buf and not self._store.closed:
            rows, peak, eta, nodes, eta_dot, node_v = zip(*self._buf)
            self._store.append(
                list(rows), list(peak), list(eta), list(nodes), list(eta_dot), list(node_v)
            )
            self._buf.clear()

    def abort(self) -> int:
        """After a failed write (OSError from ``flush``): drop the rows not on disk, cut
        the file back to its last complete append and close it. Returns the number of
        output rows lost. The rows on disk stay readable (``rows``, ``summary``)."""
        lost = len(self._buf)
        self._buf.clear()
        self._pending.clear()
        self._store.abort()
        n = self._store.n
        self._last = None
        if n and self._store.readable():
            cols = self._store.read(["time"] + [s[0] for s in self.series], n - 1, n)
            self._last = {k: float(v[0]) for k, v in cols.items()}
        else:
            self._first = None
        return lost

    @property
    def file(self) -> pathlib.Path:
        """The file the rows go to (results.nc.part until ``write_results``)."""
        return self._store.path

    def file_readable(self) -> bool:
        return self._store.readable()

    @classmethod
    def from_file(cls, file: str | os.PathLike[str], path: PayloadPath | None = None) -> Recorder:
        """A finished recorder over an existing results file (``results.nc.part`` of a
        killed run): its rows are the first ``n`` whose time is finite and increasing
        (rows beyond an interrupted append are cut off, in the file too)."""
        rec = cls(path, out_dir=pathlib.Path(file).parent)
        st = rec._store
        st.path = pathlib.Path(file)
        with h5netcdf.File(st.path, "a") as f:
            t = np.asarray(f.variables["time"][:], float) if "time" in f.variables else np.zeros(0)
            ok = np.isfinite(t) & (np.abs(t) < 1e30)  # netCDF fill values are 9.97e36
            n = int(np.argmin(ok)) if not ok.all() else t.size
            if n > 1:
                inc = np.diff(t[:n]) > 0
                n = 1 + (int(np.argmin(inc)) if not inc.all() else n - 1)
            if n != t.size:
                f.resize_dimension("time", n)
            st.n = n
            known = {"time", "peak_stress_element", *(name for name, _, _ in SERIES)}
            st.series = list(SERIES) + [  # the observables beyond the paper's, in file order
                (name, str(v.attrs.get("units", "")), str(v.attrs.get("long_name", "")))
                for name, v in f.variables.items()
                if v.dimensions == ("time",) and name not in known
            ]
            st.n_modes = f.dimensions["mode"].size if "mode" in f.dimensions else 0
            st.n_nodes = f.dimensions["rope_node"].size if "rope_node" in f.dimensions else 0
        st.closed = True
        if n:
            names = ["time"] + [s[0] for s in st.series]
            rec._first = {k: float(v[0]) for k, v in st.read(names, 0, 1).items()}
            rec._last = {k: float(v[0]) for k, v in st.read(names, n - 1, n).items()}
        return rec

    def columns(self, names: Sequence[str], chunk: int = 8192) -> Iterator[dict[str, np.ndarray]]:
        """Yield dicts of column arrays (names from time, SERIES, peak_stress_element),
        ``chunk`` rows at a time, over all rows recorded so far."""
        self.flush()
        n = self._store.n
        for i0 in range(0, n, chunk):
            yield self._store.read(names, i0, min(n, i0 + chunk))

    # ------------------------------------------------------------------ output
    def dataset(self, attrs: dict | None = None) -> xr.Dataset:
        """All rows as an xarray Dataset (loads everything: for short runs and tests)."""
        import xarray as xr

        names = ["time"] + [n for n, _, _ in self.series] + ["peak_stress_element", *ROPE_FIELDS]
        self.flush()
        has_eta = bool(self._store.n_modes) if self._store.n else False
        if has_eta:
            names += list(MODAL_FIELDS)
        cols = self._store.read(names, 0, self._store.n) if self._store.n else {}
        t = cols.get("time", np.zeros(0))
        data: dict[str, tuple[str | tuple[str, ...], np.ndarray, dict[str, str]]] = {
            name: ("time", cols.get(name, np.zeros(0)), {"units": u, "long_name": ln})
            for name, u, ln in self.series
        }
        for name, (u, ln) in ROPE_FIELDS.items():
            data[name] = (
                ("time", "rope_node", "xyz"),
                cols.get(name, np.zeros((0, 0, 3))),
                {"units": u, "long_name": ln},
            )
        if has_eta:
            for name, (u, ln) in MODAL_FIELDS.items():
                data[name] = (("time", "mode"), cols[name], {"units": u, "long_name": ln})
        data["peak_stress_element"] = (
            "time",
            cols.get("peak_stress_element", np.zeros(0, np.int64)),
            {"units": "1", "long_name": "element with the peak von Mises stress"},
        )
        return xr.Dataset(
            data,
            coords={"time": ("time", t, {"units": "s"}), "xyz": ["x", "y", "z"]},
            attrs={"software": "cranedyn", "cranedyn_version": __version__, **(attrs or {})},
        )

    def summary(
        self, motion_end: float, extra: dict | None = None, allowable_stress: float | None = None
    ) -> dict:
        """Path-error RMS, peaks and extent of the run, computed over the file in chunks;
        with ``allowable_stress`` [Pa] also the first output time at which the peak
        member stress exceeds it (``first_above_allowable_s``, None if never)."""
        peaks = ("jib_tip_dz", "cab_dx", "max_von_mises", "rope_tension")
        stats = self._path_error_stats(motion_end)
        first_over = None
        sq = [0.0, 0.0]  # sum of squared path errors: all, during the motion
        cnt = [0, 0]
        emax = math.nan
        best = {k: math.nan for k in peaks}
        t_last = 0.0
        ideal_names = self._ideal_names()
        for c in self.columns(["time", "path_error", *peaks, *_PAYLOAD, *ideal_names]):
            t, err = c["time"], c["path_error"]
            stats.add(t, _xyz(c, _PAYLOAD), _xyz(c, ideal_names))
            during = t <= motion_end + 1e-9
            sq[0] += float(np.sum(err**2))
            cnt[0] += err.size
            sq[1] += float(np.sum(err[during] ** 2))
            cnt[1] += int(during.sum())
            if np.isfinite(err).any():
                m = float(np.nanmax(err))
                emax = m if not (emax >= m) else emax
            for k in peaks:
                v = np.asarray(c[k], float)
                if np.isfinite(v).any():
                    cand = float(v[np.nanargmax(np.abs(v))])
                    if not (abs(best[k]) >= abs(cand)):
                        best[k] = cand
            if allowable_stress is not None and first_over is None:
                over = np.asarray(c["max_von_mises"], float) > allowable_stress
                if over.any():
                    first_over = float(t[np.argmax(over)])
            t_last = float(t[-1])
        n = len(self.rows)
        out = {
            "rmse_m": math.sqrt(sq[0] / cnt[0]) if cnt[0] else math.nan,
            "rmse_during_motion_m": math.sqrt(sq[1] / cnt[1]) if cnt[1] else math.nan,
            "max_path_error_m": emax,
            "peak_jib_tip_dz_m": best["jib_tip_dz"],
            "peak_cab_dx_m": best["cab_dx"],
            "peak_von_mises_Pa": best["max_von_mises"],
            "peak_rope_tension_N": best["rope_tension"],
            "rope_elements_first_last": (
                [int(self.rows[0]["rope_elements"]), int(self.rows[-1]["rope_elements"])]
                if n
                else [0, 0]
            ),
            "t_end_reached_s": t_last if n else 0.0,
            "comparison_points": n,
        }
        out.update(stats.result())
        if allowable_stress is not None:
            out["first_above_allowable_s"] = first_over
            out.update(self.member_utilisation_summary(allowable_stress))
        out.update(extra or {})
        return out

    def _ideal_names(self) -> tuple[str, ...]:
        """The columns of the ideal payload point: (x, y, z) of a 3D path when recorded
        (a slewing run), else the planar (x, z)."""
        names = {n for n, _, _ in self.series}
        return _IDEAL_3D if all(n in names for n in _IDEAL_3D) else _IDEAL

    def _path_error_stats(self, motion_end: float) -> PathErrorStats:
        """The path-error measures' accumulator (``cranedyn.path_error``): the ideal
        path's curve from the scenario's path, or, over a file without one (``cranedyn
        recover``), from the ideal positions recorded; the moving window from the
        path's start (the first output without one) to ``motion_end`` [s]."""
        n = len(self.rows)
        if not n:
            return PathErrorStats(None)
        t_first, t_last = float(self.rows[0]["time"]), float(self.rows[-1]["time"])
        if self.path is not None:
            sampled = self.path if self._position3d is None else _Sampled3D(self.path)
            line = path_polyline(sampled, t_last)
            t_start = float(self.path.t_start)
        else:
            names = self._ideal_names()
            ideal = [_xyz(c, names) for c in self.columns(list(names))]
            line = Polyline(np.concatenate(ideal))
            t_start = t_first
        end = motion_end if math.isfinite(motion_end) else t_last
        return PathErrorStats(line, (t_start, end))


# the columns of the payload and of the ideal path (planar: the ideal y is 0; a 3D
# path's ideal point is recorded as payload_ideal_x, _y, _z: ``observables.IdealPayload3D``)
_PAYLOAD = ("payload_x", "payload_y", "payload_z")
_IDEAL = ("ideal_x", "ideal_z")
_IDEAL_3D = ("payload_ideal_x", "payload_ideal_y", "payload_ideal_z")


class _Sampled3D:
    """A 3D path (``motion.paths3d``) as the sampled path of ``path_polyline``: its
    points (x, y, z) [m] (its ``sample`` is the planar view (x, z), the inertial x and z
    of a point that slews out of the x-z plane)."""

    def __init__(self, path: Any) -> None:
        self.path = path
        self.t_start = float(path.t_start)
        self.t_end = float(path.t_end)

    def sample(self, t: Any, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        out: tuple[np.ndarray, np.ndarray, np.ndarray] = self.path.sample3d(t)
        return out


def _xyz(cols: dict[str, np.ndarray], names: Sequence[str]) -> np.ndarray:
    """Rows (x, y, z) [m] of the columns ``names`` ((x, z): y = 0)."""
    if len(names) == 2:
        x, z = (np.asarray(cols[k], float) for k in names)
        return np.column_stack([x, np.zeros_like(x), z])
    return np.column_stack([np.asarray(cols[k], float) for k in names])


def slew_summary(recorder: Recorder, motion_end: float) -> dict:
    """The slewing run's summary keys (issue 13): ``rmse_3d_m`` [m] (the RMS of the 3D
    path error, over the whole run), ``peak_sway_radial_deg`` / ``_tangential_deg``
    (largest |sway| over the run) and ``residual_sway_radial_deg`` / ``_tangential_deg``
    (largest |sway| after the motion ends at ``motion_end`` [s]; NaN if the run stops
    before) [degrees], from the recorded columns (``observables.Sway``)."""
    sq, cnt = 0.0, 0
    peak = {"radial": 0.0, "tangential": 0.0}
    resid = {"radial": math.nan, "tangential": math.nan}
    for c in recorder.columns(["time", "path_error", "sway_radial", "sway_tangential"]):
        err = np.asarray(c["path_error"], float)
        sq += float(np.nansum(err**2))
        cnt += int(np.isfinite(err).sum())
        after = c["time"] > motion_end + 1e-9
        for k in peak:
            v = np.abs(np.asarray(c[f"sway_{k}"], float))
            if v.size and np.isfinite(v).any():
                peak[k] = max(peak[k], float(np.nanmax(v)))
            if after.any():
                r = float(np.nanmax(v[after]))
                resid[k] = r if not (resid[k] >= r) else resid[k]
    out = {"rmse_3d_m": math.sqrt(sq / cnt) if cnt else math.nan}
    for k in ("radial", "tangential"):
        out[f"peak_sway_{k}_deg"] = math.degrees(peak[k])
        out[f"residual_sway_{k}_deg"] = math.degrees(resid[k])
    return out


def reeving_summary(recorder: Recorder, falls: int) -> dict:
    """A reeved run's summary keys (issue 14, docs/hoisting.md): ``falls``, the largest
    tension in any fall ``peak_fall_tension_N``, of the winch line (the winch's rope
    pull) ``peak_winch_line_tension_N`` and the runs' jib compression
    ``peak_jib_compression_N`` [N] over the run (``system.hoist_observables``)."""
    names = [f"fall_tension_{k + 1}" for k in range(falls)]
    peak = {"fall": 0.0, "winch": 0.0, "jib": 0.0}
    for c in recorder.columns([*names, "winch_line_tension", "jib_compression"]):
        for key, cols in (
            ("fall", names),
            ("winch", ["winch_line_tension"]),
            ("jib", ["jib_compression"]),
        ):
            for col in cols:
                v = np.asarray(c[col], float)
                if v.size and np.isfinite(v).any():
                    peak[key] = max(peak[key], float(np.nanmax(v)))
    return {
        "falls": falls,
        "peak_fall_tension_N": peak["fall"],
        "peak_winch_line_tension_N": peak["winch"],
        "peak_jib_compression_N": peak["jib"],
    }


def strict_json(obj: Any) -> Any:
    """``obj`` with every NaN / infinity replaced by None (JSON null) and numpy scalars
    and arrays made plain Python, so that ``json.dumps(..., allow_nan=False)`` holds."""
    if isinstance(obj, dict):
        return {str(k): strict_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [strict_json(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return strict_json(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, pathlib.PurePath):
        return str(obj)
    return obj


def dump_summary(summary: dict) -> str:
    """summary.json's text: strict JSON (NaN -> null)."""
    return json.dumps(strict_json(summary), indent=2, allow_nan=False)


SUMMARY_RESERVE = 64 * 1024  # [B] summary.json's room, claimed when a run starts


def write_summary(out: str | os.PathLike[str], summary: dict) -> pathlib.Path:
    """Write out/summary.json (strict JSON). The file written at the start of a run
    (``reserve_summary``) is overwritten in place, so the final summary needs no new
    disk space when it fits the reserve (a run that fills the disk still says how it
    ended)."""
    path = pathlib.Path(out) / "summary.json"
    data = (dump_summary(summary) + "\n").encode()
    try:
        fd = os.open(path, os.O_WRONLY)
    except FileNotFoundError:
        path.write_bytes(data)
        return path
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
        os.ftruncate(fd, len(data))
    finally:
        os.close(fd)
    return path


def reserve_summary(out: str | os.PathLike[str], summary: dict) -> pathlib.Path:
    """summary.json at the start of a run (``summary``: its status "running"), padded
    with white space (still valid JSON) to SUMMARY_RESERVE bytes: see ``write_summary``."""
    path = pathlib.Path(out) / "summary.json"
    text = (dump_summary(summary) + "\n").encode()
    path.write_bytes(text + b" " * max(0, SUMMARY_RESERVE - len(text) - 1) + b"\n")
    return path


def scenario_file_text(scenario_toml: str) -> str:
    return f"# cranedyn {__version__}: the exact scenario of this run\n" + scenario_toml


def write_csv(out: str | os.PathLike[str], recorder: Recorder) -> pathlib.Path:
    """out/timeseries.csv from the recorder's file, in chunks (removed again if the
    write fails part-way: no truncated CSV is left)."""
    cols = ["time"] + [n for n, _, _ in recorder.series]
    units = ["s"] + [u for _, u, _ in recorder.series]
    csv = pathlib.Path(out) / "timeseries.csv"
    try:
        with csv.open("w") as f:
            f.write(",".join(f"{c} [{u}]" for c, u in zip(cols, units)) + "\n")
            for chunk in recorder.columns(cols):
                table = np.column_stack([np.asarray(chunk[c], float) for c in cols])
                f.writelines(",".join(f"{x:.9g}" for x in r) + "\n" for r in table.tolist())
    except OSError:
        with contextlib.suppress(OSError):
            csv.unlink()
        raise
    return csv


def write_results(
    out: pathlib.Path,
    recorder: Recorder,
    summary: dict,
    scenario_toml: str | None,
    attrs: dict | None = None,
) -> dict:
    """results.nc, timeseries.csv, summary.json and scenario.toml in ``out``; returns paths.

    results.nc is the recorder's file, completed and moved (so this can be called once
    per recorder); the CSV is written from it in chunks. scenario_toml None: keep the
    scenario.toml already there (written when the run started)."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    csv = write_csv(out, recorder)
    nc = out / "results.nc"
    recorder._store.finish(
        nc, {"software": "cranedyn", "cranedyn_version": __version__, **(attrs or {})}
    )
    write_summary(out, summary)
    if scenario_toml is not None:
        (out / "scenario.toml").write_text(scenario_file_text(scenario_toml))
    return {
        "netcdf": nc,
        "csv": csv,
        "summary": out / "summary.json",
        "scenario": out / "scenario.toml",
    }


def estimate_bytes(n_rows: int, n_nodes: int, n_modes: int) -> float:
    """Bytes [B] that results.nc and timeseries.csv of n_rows outputs take (rope node
    fields chunked by 64 rows x 64 nodes, as ``_Store`` writes them; ~13 characters a
    CSV number)."""
    rows64 = 64 * math.ceil(max(n_rows, 1) / 64)
    nodes64 = 64 * math.ceil(max(n_nodes, 1) / 64)
    nc = 8 * rows64 * (len(SERIES) + 2 + 2 * nodes64 * 3 + 2 * n_modes)
    csv = 13 * n_rows * (len(SERIES) + 1)
    return float(nc + csv + 2**16)  # + metadata


# ================================================================ reading a results folder
# (``cranedyn plot``, ``cranedyn export``, the tests): results.nc, summary.json and
# scenario.toml, with clear errors for a bad folder. The structure is rebuilt from the
# folder's scenario.toml only when asked for (``Results.structure``); its build is
# cached on disk, so this is fast after the first time.

ALLOWABLE_STRESS_PA = Q345.allowable()  # Q345 yield / safety factor 1.5, when summary.json lacks it


class ResultsError(Exception):
    """A results folder that is missing, incomplete or unreadable."""


@dataclass
class Results:
    """The contents of a results folder, loaded into memory.

    ds        the results.nc dataset (xarray, loaded; the file is closed)
    summary   summary.json as a dict ({} if absent)
    folder    the folder
    notes     messages about what could not be done (shown by the CLI)
    """

    folder: pathlib.Path
    ds: xr.Dataset
    summary: dict
    notes: list[str] = field(default_factory=list)

    # ---------------------------------------------------------------- basics
    @property
    def time(self) -> np.ndarray:
        return np.asarray(self.ds["time"].values, float)

    def series(self, name: str) -> np.ndarray:
        return np.asarray(self.ds[name].values, float)

    def units(self, name: str) -> str:
        return str(self.ds[name].attrs.get("units", ""))

    @property
    def has_structure(self) -> bool:
        """True for a flexible-structure run (modal coordinates recorded)."""
        return "eta" in self.ds.data_vars and self.ds["eta"].shape[-1] > 0

    @property
    def eta(self) -> np.ndarray:
        return np.asarray(self.ds["eta"].values, float)

    def rope(self, i: int) -> np.ndarray:
        """Rope node positions (n_i, 3) [m] at output i (top first, padding dropped)."""
        p = np.asarray(self.ds["rope_position"].values[i], float)
        return p[np.isfinite(p).all(axis=1)]

    @property
    def name(self) -> str:
        return str(self.ds.attrs.get("scenario", self.summary.get("scenario", self.folder.name)))

    @property
    def allowable(self) -> float:
        return float(self.summary.get("allowable_stress_Pa", ALLOWABLE_STRESS_PA))

    # ---------------------------------------------------------------- the crane
    @functools.cached_property
    def setup(self) -> Setup:
        """The run's Setup rebuilt from scenario.toml (ResultsError if impossible)."""
        path = self.folder / "scenario.toml"
        if not path.is_file():
            raise ResultsError(f"{path}: missing (needed to rebuild the crane structure)")
        try:
            scenario = load_any_scenario(path, builtins=False)
        except (ScenarioError, OSError, ValueError) as err:
            raise ResultsError(f"{path}: cannot load the scenario: {err}") from None
        return build(scenario)

    @functools.cached_property
    def structure(self) -> ReducedStructure | AsBuilt | None:
        """The reduced structure of a flexible run (as built or not), or None (rigid track)."""
        if not self.has_structure:
            return None
        st = self.setup.parts.structure
        nm = self.ds["eta"].shape[-1]
        n = int(st.n) if isinstance(st, (ReducedStructure, AsBuilt)) else 0
        if not isinstance(st, (ReducedStructure, AsBuilt)) or n != nm:
            raise ResultsError(
                f"{self.folder}: the rebuilt structure has {n} modal coordinates "
                f"but results.nc has {nm} (was the scenario or cranedyn changed since the run?)"
            )
        return st

    def track_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) [m] end points of the rigid trolley track."""
        try:
            st = self.setup.parts.structure
            if isinstance(st, RigidTrack):
                x0, x1, h = st.x_min, st.x_max, st.height
            else:  # a flexible run's track: its extent is not drawn from here
                x0, x1 = 0.0, 80.0
                h = float(self.summary.get("track_height_m", 0.0))
        except ResultsError:
            tx = self.series("trolley_x")
            x0, x1 = float(np.nanmin(tx)), float(np.nanmax(tx))
            h = float(self.summary.get("track_height_m", np.nanmax(self.rope(0)[:, 2])))
        return np.array([x0, x1]), np.array([h, h])

    # ------------------------------------------------------- structure fields
    @functools.cached_property
    def eta_reference(self) -> np.ndarray:
        """The modal state displacements are measured from: eta_g (the self-weight state)
        for an as-built crane (``[structure] as_built = true``), else 0 (the stress-free
        geometry), as the recorded jib_tip_dz / cab_dx are."""
        st = self.flexible
        if isinstance(st, AsBuilt):
            return np.asarray(st.base.eta_gravity, float)
        return np.zeros(st.n)

    @property
    def flexible(self) -> ReducedStructure | AsBuilt:
        """The structure, for the fields that exist only for a flexible run."""
        st = self.structure
        if st is None:
            raise ResultsError(f"{self.folder}: a rigid-track run has no structure fields")
        return st

    @property
    def reference_state(self) -> str:
        """Words for what the structure's displacements are measured from."""
        return (
            "the as-built (self-weight) state"
            if np.any(self.eta_reference)
            else "the stress-free geometry"
        )

    def node_displacements(self, i: int) -> np.ndarray:
        """Node translations (n_nodes, 3) [m] at output i, from ``eta_reference``; the
        nodes' coordinates (model.nodes) are the reference state's positions."""
        st = self.flexible
        return st.full_displacement(self.eta[i] - self.eta_reference).reshape(st.model.n_nodes, -1)[
            :, :3
        ]

    @functools.cached_property
    def eta_dot(self) -> np.ndarray:
        """d eta/dt [m kg^0.5/s]: the integrator's, as recorded (``eta_dot``); for results
        written before it was recorded, finite differences in time (2nd-order central
        inside, one-sided at the ends)."""
        if "eta_dot" in self.ds.data_vars:
            return np.asarray(self.ds["eta_dot"].values, float)
        eta, t = self.eta, self.time
        if len(t) < 2:
            return np.zeros_like(eta)
        return np.gradient(eta, t, axis=0)

    def node_velocities(self, i: int) -> np.ndarray:
        """Node velocities (n_nodes, 3) [m/s] at output i (Phi eta_dot)."""
        st = self.flexible
        return st.full_displacement(self.eta_dot[i]).reshape(st.model.n_nodes, -1)[:, :3]

    def von_mises(self, i: int) -> np.ndarray:
        """Peak von Mises stress of each element (n_elements,) [Pa] at output i."""
        return np.asarray(self.flexible.stresses(self.eta[i]).sigma_vm, float)

    # ------------------------------------------------------------- rope fields
    def rope_from_hook(self) -> np.ndarray:
        """Rope positions (time, rope_node, 3) re-indexed from the hook (row 0 = hook), NaN-padded.

        Remeshing adds and removes nodes at the top (trolley) end, so a node counted from
        the hook keeps its identity between remeshes."""
        p = np.asarray(self.ds["rope_position"].values, float)
        out = np.full_like(p, np.nan)
        for i in range(p.shape[0]):
            r = p[i][np.isfinite(p[i]).all(axis=1)]
            out[i, : len(r)] = r[::-1]
        return out

    @functools.cached_property
    def _rope_below_top(self) -> np.ndarray:
        """As rope_from_hook without the top node (which is matched with the top node)."""
        p = self._rope_hook.copy()
        for i in range(p.shape[0]):
            n = int(np.isfinite(p[i]).all(axis=1).sum())
            p[i, n - 1] = np.nan
        return p

    @functools.cached_property
    def _rope_top(self) -> np.ndarray:
        """The rope's top node (at the trolley) (time, 3) [m]."""
        return np.asarray(self.ds["rope_position"].values[:, 0], float)

    def rope_fields(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(positions, displacement, velocity) of the rope nodes at output i, top first [m, m, m/s].

        displacement: from the node's position at the first output (nodes matched from the
        hook end, the top node with the top node); NaN for a node that did not exist then.
        velocity: the integrator's node velocities as recorded (``rope_velocity``); for
        results written before it was recorded, finite differences in time of the
        positions of the same node (central, second order, where both neighbours in time
        have it, else one-sided; NaN if neither)."""
        hp = self._rope_below_top
        n = int(np.isfinite(hp[i]).all(axis=1).sum())  # nodes below the top
        j = np.arange(n)
        top = self._rope_top[:, None, :]  # the top node is always the trolley point
        pos = np.vstack([top[i], hp[i, :n][::-1]])
        disp = np.vstack([top[i] - top[0], (hp[i, :n] - hp[0, :n])[::-1]])
        if "rope_velocity" in self.ds.data_vars:
            vel = np.asarray(self.ds["rope_velocity"].values[i, : n + 1], float)
        else:
            vel = np.vstack([self._fd(top, i, np.array([0])), self._fd(hp, i, j)[::-1]])
        return pos, disp, vel

    def _fd(self, p: np.ndarray, i: int, j: np.ndarray) -> np.ndarray:
        """d/dt of p[:, j] (time, node, 3) at output i (NaN where undefined)."""
        t = self.time
        nan = np.full((len(j), 3), np.nan)
        cur = p[i, j]
        prev = p[i - 1, j] if i > 0 else nan
        nxt = p[i + 1, j] if i + 1 < len(t) else nan
        dtb = t[i] - t[i - 1] if i > 0 else np.nan
        dtf = t[i + 1] - t[i] if i + 1 < len(t) else np.nan
        hb, hf = np.isfinite(prev).all(axis=1), np.isfinite(nxt).all(axis=1)
        vel = nan.copy()
        both = hb & hf
        if both.any():
            vel[both] = (
                (nxt[both] - cur[both]) * dtb / dtf + (cur[both] - prev[both]) * dtf / dtb
            ) / (dtb + dtf)
        vel[hb & ~hf] = (cur[hb & ~hf] - prev[hb & ~hf]) / dtb
        vel[hf & ~hb] = (nxt[hf & ~hb] - cur[hf & ~hb]) / dtf
        return vel

    @functools.cached_property
    def _rope_hook(self) -> np.ndarray:
        return self.rope_from_hook()


def load_results(folder: str | os.PathLike[str]) -> Results:
    """Read a results folder (ResultsError with a clear message if it is missing or bad)."""
    folder = pathlib.Path(folder)
    if not folder.exists():
        raise ResultsError(f"results folder {str(folder)!r} does not exist")
    if not folder.is_dir():
        raise ResultsError(
            f"{str(folder)!r} is not a folder (give the --out folder of `cranedyn run`)"
        )
    nc = folder / "results.nc"
    if not nc.is_file():
        raise ResultsError(
            f"no results.nc in {str(folder)!r} (is it the --out folder of `cranedyn run`?)"
        )
    import xarray as xr  # here, not at module import: a run writes with h5py alone

    try:
        with xr.open_dataset(nc, engine="h5netcdf") as ds:
            ds = ds.load()
    except Exception as err:  # any reader failure: a corrupt or foreign file
        raise ResultsError(f"cannot read {nc}: {type(err).__name__}: {err}") from None
    missing = [
        v for v in ("time", "payload_x", "payload_z", "rope_position") if v not in ds.variables
    ]
    if missing:
        raise ResultsError(f"{nc} is not a cranedyn crane result (missing {', '.join(missing)})")
    if ds.sizes.get("time", 0) == 0:
        raise ResultsError(f"{nc} holds no output times")
    summary: dict = {}
    sj = folder / "summary.json"
    if sj.is_file():
        try:
            summary = json.loads(sj.read_text())
        except (OSError, ValueError):
            summary = {}
    return Results(folder, ds, summary)
