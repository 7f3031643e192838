"""Recording a crane run and writing it: NetCDF (xarray, units on every variable),
a CSV of the main time series, summary.json and the exact scenario used.

The recorder is called at every output time with the current model and state; it
keeps scalars and small arrays only (the rope's nodes padded to the largest count
seen), so writing partial results after a failure or Ctrl-C is always possible.
"""

from __future__ import annotations

import json
import math
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from .. import __version__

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


@dataclass
class Recorder:
    """Collects output rows; ``path`` gives the ideal payload (x, z) at t."""

    path: object
    rows: list = field(default_factory=list)
    eta: list = field(default_factory=list)
    rope_nodes: list = field(default_factory=list)
    peak_stress_element: list = field(default_factory=list)
    started: float = field(default_factory=time.perf_counter)

    def __call__(self, model, state, work: dict) -> None:
        st = model.parts.structure
        eta, q = model.split(state.q)
        hook = model.rope.positions(q)[-1]
        (xi, zi), _, _ = self.path(state.t)
        L = model.parts.rope_length(state.t)[0]
        row = {
            "time": state.t,
            "payload_x": hook[0], "payload_y": hook[1], "payload_z": hook[2],
            "ideal_x": float(xi), "ideal_z": float(zi),
            "path_error": float(np.linalg.norm(hook - np.array([xi, 0.0, zi]))),
            "trolley_x": model.parts.trolley_law(state.t)[0],
            "rope_length": L,
            "rope_elements": model.mesh.n_elements,
            "rope_tension": float(np.linalg.norm(state.lam)),
        }
        if st.n:
            tip = st.node_displacement("jib_tip", eta)
            cab = st.node_displacement("cab", eta)
            stress = st.stresses(eta)
            vm = np.asarray(stress.sigma_vm)
            k = int(np.nanargmax(vm.reshape(vm.shape[0], -1).max(axis=1)))
            row.update(jib_tip_dx=tip[0], jib_tip_dz=tip[2], cab_dx=cab[0], cab_dz=cab[2],
                       max_von_mises=float(np.nanmax(vm)))
            self.peak_stress_element.append(k)
        else:
            row.update(jib_tip_dx=0.0, jib_tip_dz=0.0, cab_dx=0.0, cab_dz=0.0, max_von_mises=np.nan)
            self.peak_stress_element.append(-1)
        e = model.energies(state.t, state.q, state.v)
        row["energy_total"] = e["total"]
        row["energy_kinetic"] = e["rope_kinetic"] + e["structure_kinetic"] + e["trolley_kinetic"]
        row["work_trolley"] = work["trolley"]
        row["work_hoist"] = work["hoist"]
        row["work_damping"] = work["structure_damping"]
        self.rows.append(row)
        self.eta.append(np.array(eta))
        self.rope_nodes.append(model.rope.positions(q).copy())

    # ------------------------------------------------------------------ output
    def dataset(self, attrs: dict | None = None) -> xr.Dataset:
        t = np.array([r["time"] for r in self.rows])
        data = {name: ("time", np.array([r[name] for r in self.rows], float), {"units": u, "long_name": ln})
                for name, u, ln in SERIES}
        nmax = max(len(n) for n in self.rope_nodes)
        nodes = np.full((len(t), nmax, 3), np.nan)
        for i, n in enumerate(self.rope_nodes):
            nodes[i, : len(n)] = n
        data["rope_position"] = (("time", "rope_node", "xyz"), nodes,
                                 {"units": "m", "long_name": "rope node positions (top first; NaN-padded)"})
        if self.eta and self.eta[0].size:
            data["eta"] = (("time", "mode"), np.array(self.eta),
                           {"units": "m kg^0.5", "long_name": "modal coordinates of the structure"})
        data["peak_stress_element"] = ("time", np.array(self.peak_stress_element),
                                       {"units": "1", "long_name": "element with the peak von Mises stress"})
        return xr.Dataset(data, coords={"time": ("time", t, {"units": "s"}), "xyz": ["x", "y", "z"]},
                          attrs={"software": "cranedyn", "cranedyn_version": __version__, **(attrs or {})})

    def summary(self, motion_end: float, extra: dict | None = None) -> dict:
        t = np.array([r["time"] for r in self.rows])
        err = np.array([r["path_error"] for r in self.rows])
        during = t <= motion_end + 1e-9

        def rmse(mask):
            return float(np.sqrt(np.mean(err[mask] ** 2))) if mask.any() else math.nan

        def peak(name):
            v = np.array([r[name] for r in self.rows], float)
            return float(v[np.nanargmax(np.abs(v))]) if np.isfinite(v).any() else math.nan

        out = {
            "rmse_m": rmse(np.ones_like(during)),
            "rmse_during_motion_m": rmse(during),
            "max_path_error_m": float(np.nanmax(err)) if err.size else math.nan,
            "peak_jib_tip_dz_m": peak("jib_tip_dz"),
            "peak_cab_dx_m": peak("cab_dx"),
            "peak_von_mises_Pa": peak("max_von_mises"),
            "peak_rope_tension_N": peak("rope_tension"),
            "rope_elements_first_last": [int(self.rows[0]["rope_elements"]), int(self.rows[-1]["rope_elements"])],
            "t_end_reached_s": float(t[-1]) if t.size else 0.0,
            "comparison_points": int(t.size),
        }
        out.update(extra or {})
        return out


def write_results(out: pathlib.Path, recorder: Recorder, summary: dict, scenario_toml: str,
                  attrs: dict | None = None) -> dict:
    """results.nc, timeseries.csv, summary.json and scenario.toml in ``out``; returns paths."""
    out.mkdir(parents=True, exist_ok=True)
    ds = recorder.dataset(attrs)
    nc = out / "results.nc"
    tmp = out / "results.nc.tmp"
    ds.to_netcdf(tmp, engine="h5netcdf")
    tmp.replace(nc)
    csv = out / "timeseries.csv"
    cols = ["time"] + [n for n, _, _ in SERIES]
    units = ["s"] + [u for _, u, _ in SERIES]
    with csv.open("w") as f:
        f.write(",".join(f"{c} [{u}]" for c, u in zip(cols, units)) + "\n")
        for r in recorder.rows:
            f.write(",".join(f"{float(r[c]):.9g}" for c in cols) + "\n")
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    (out / "scenario.toml").write_text(f"# cranedyn {__version__}: the exact scenario of this run\n"
                                       + scenario_toml)
    return {"netcdf": nc, "csv": csv, "summary": out / "summary.json", "scenario": out / "scenario.toml"}
