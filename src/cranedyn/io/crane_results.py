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


class StressMap:
    """Peak von Mises stresses of the reduced structure, set up once per structure.

    ``structure.stress.von_mises`` computes, for a full displacement u, the local end
    forces f = k_local T u_e - f_sw and then the stresses at the recovery points.
    Everything but the last step is linear in eta and fixed for a run, so the map is
    precomputed: f = (k_local T) (Phi eta)[dofs] - f_sw with k_local T, the dof index
    and f_sw stored, and the section groups' point tables kept. The result is the
    same as ``ReducedStructure.stresses(eta)`` (to round-off; tests/perf checks it).
    """

    def __init__(self, structure, self_weight: float = 1.0, g: float = 9.81):
        from ..structure.assembly import element_dofs, element_geometry, local_matrices

        model = structure.model
        self.Phi = np.ascontiguousarray(structure.Phi)
        _, _, T = element_geometry(model)
        kl, ml = local_matrices(model)
        self.kT = np.ascontiguousarray(np.matmul(kl, T))
        self.dofs = element_dofs(model)
        rz = np.zeros((model.n_elements, 12))
        rz[:, 2] = rz[:, 8] = 1.0
        self.f_sw = (self_weight * (-g) * np.einsum("eij,ej->ei", np.matmul(ml, T), rz)
                     if self_weight else np.zeros((model.n_elements, 12)))
        # per-element section data, recovery points padded (by repeating the first
        # point) to a common count, so one vectorised expression covers all members
        secnames = np.array(model.element_section)
        e = model.n_elements
        kmax = max(len(sec.points) for sec in model.sections.values())
        self.y = np.zeros((e, kmax))
        self.z = np.zeros((e, kmax))
        cols = {k: np.zeros(e) for k in ("A", "Iy", "Iz", "Wt", "Avy", "Avz")}
        for name, sec in model.sections.items():
            idx = np.flatnonzero(secnames == name)
            if not len(idx):
                continue
            P = np.asarray(sec.points, float)
            P = np.concatenate([P, np.repeat(P[:1], kmax - len(P), axis=0)])
            self.y[idx], self.z[idx] = P[:, 0], P[:, 1]
            for k, v in (("A", sec.A), ("Iy", sec.Iy), ("Iz", sec.Iz), ("Wt", sec.torsion_modulus),
                         ("Avy", sec.Avy), ("Avz", sec.Avz)):
                cols[k][idx] = v
        self.A, self.Iy, self.Iz = cols["A"][:, None], cols["Iy"][:, None, None], cols["Iz"][:, None, None]
        self.Wt, self.Avy, self.Avz = cols["Wt"][:, None], cols["Avy"][:, None], cols["Avz"][:, None]
        self.n_elements = e

    def end_forces(self, eta: np.ndarray) -> np.ndarray:
        """Local end forces (e, 12) [N, N m], as ``stress.element_end_forces``."""
        ue = (self.Phi @ np.asarray(eta, float))[self.dofs]
        return np.matmul(self.kT, ue[:, :, None])[:, :, 0] - self.f_sw

    def von_mises(self, eta: np.ndarray) -> np.ndarray:
        """Peak von Mises stress (e,) [Pa] of every member."""
        f = self.end_forces(eta)
        F = np.stack([-f[:, :6], f[:, 6:]], axis=1)  # (e, 2, 6)
        N, Vy, Vz, Tq, My, Mz = (F[:, :, c] for c in range(6))
        sig = ((N / self.A)[..., None] + My[..., None] * self.z[:, None, :] / self.Iy
               - Mz[..., None] * self.y[:, None, :] / self.Iz)
        tau = np.abs(Tq) / self.Wt + np.hypot(Vy / self.Avy, Vz / self.Avz)
        return np.sqrt(sig**2 + 3 * tau[..., None] ** 2).max(axis=(1, 2))


@dataclass
class Recorder:
    """Collects output rows; ``path`` gives the ideal payload (x, z) at t."""

    path: object
    rows: list = field(default_factory=list)
    eta: list = field(default_factory=list)
    rope_nodes: list = field(default_factory=list)
    peak_stress_element: list = field(default_factory=list)
    started: float = field(default_factory=time.perf_counter)
    _stress_map: tuple = field(default=(None, None), repr=False)

    def stress_map(self, structure) -> StressMap:
        """The precomputed stress map of this structure (built on first use)."""
        if self._stress_map[0] is not structure:
            self._stress_map = (structure, StressMap(structure))
        return self._stress_map[1]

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
            vm = self.stress_map(st).von_mises(eta)
            k = int(np.nanargmax(vm))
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
