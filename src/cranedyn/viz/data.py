"""Reading a results folder written by ``cranedyn run`` (results.nc, summary.json,
scenario.toml) for plotting and export, with clear errors for a bad folder.

The structure (a ``ReducedStructure``, or ``None`` for the rigid track) is rebuilt
from the folder's scenario.toml only when asked for (``Results.structure``); its
build is cached on disk, so this is fast after the first time.
"""

from __future__ import annotations

import functools
import json
import pathlib
from dataclasses import dataclass, field

import numpy as np

ALLOWABLE_STRESS_PA = 345e6 / 1.5  # Q345 yield / safety factor 1.5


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
    ds: object
    summary: dict
    notes: list = field(default_factory=list)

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
    def setup(self):
        """The run's Setup rebuilt from scenario.toml (ResultsError if impossible)."""
        path = self.folder / "scenario.toml"
        if not path.is_file():
            raise ResultsError(f"{path}: missing (needed to rebuild the crane structure)")
        from ..scenario import ScenarioError, load_any_scenario
        from ..scenario.build import build

        try:
            scenario = load_any_scenario(path, builtins=False)
        except (ScenarioError, OSError, ValueError) as err:
            raise ResultsError(f"{path}: cannot load the scenario: {err}") from None
        return build(scenario)

    @functools.cached_property
    def structure(self):
        """The ReducedStructure of a flexible run, or None (rigid track)."""
        if not self.has_structure:
            return None
        st = self.setup.parts.structure
        nm = self.ds["eta"].shape[-1]
        if getattr(st, "n", 0) != nm:
            raise ResultsError(
                f"{self.folder}: the rebuilt structure has {getattr(st, 'n', 0)} modal coordinates "
                f"but results.nc has {nm} (was the scenario or cranedyn changed since the run?)"
            )
        return st

    def track_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) [m] end points of the rigid trolley track."""
        try:
            st = self.setup.parts.structure
            x0, x1 = float(getattr(st, "x_min", 0.0)), float(getattr(st, "x_max", 80.0))
            h = float(getattr(st, "height", self.summary.get("track_height_m", 0.0)))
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
        st = self.structure
        try:
            from ..system.as_built import AsBuilt
        except ImportError:  # pragma: no cover - older cranedyn
            AsBuilt = ()
        if AsBuilt and isinstance(st, AsBuilt):
            return np.asarray(st.base.eta_gravity, float)
        return np.zeros(st.n)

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
        st = self.structure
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
        st = self.structure
        return st.full_displacement(self.eta_dot[i]).reshape(st.model.n_nodes, -1)[:, :3]

    def von_mises(self, i: int) -> np.ndarray:
        """Peak von Mises stress of each element (n_elements,) [Pa] at output i."""
        return np.asarray(self.structure.stresses(self.eta[i]).sigma_vm, float)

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


def load_results(folder) -> Results:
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
    import xarray as xr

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
    summary = {}
    sj = folder / "summary.json"
    if sj.is_file():
        try:
            summary = json.loads(sj.read_text())
        except (OSError, ValueError):
            summary = {}
    return Results(folder, ds, summary)
