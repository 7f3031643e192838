"""ParaView time series of a crane run: ``export_vtk(folder)`` -> folder/paraview/crane.pvd.

For every exported output time i (every ``every``-th) it writes, with meshio:

structure_NNNNN.vtu  (flexible structure only) the beam elements as VTK line cells on
                     the model's node coordinates [m], with point data
                     ``displacement`` [m] (u = Phi (eta - eta_ref), from the reference
                     state: the as-built self-weight state, whose positions are the node
                     coordinates, when ``[structure] as_built = true``, else the stress-free
                     geometry; the same as the recorded jib_tip_dz and cab_dx; apply
                     ParaView's "Warp By Vector" to see the deformed shape) and
                     ``velocity`` [m/s] (Phi eta_dot, the recorded modal velocities; finite
                     differences in time of eta for results recorded without them), and
                     cell data ``von_mises`` [Pa] (peak von Mises stress of
                     each element, ``ReducedStructure.stresses(eta).sigma_vm``).
rope_NNNNN.vtu       the rope nodes at their actual positions [m] (top first) joined by
                     line cells (one per rope element: a polyline), with point data
                     ``displacement`` [m] (from the node's position at the first output,
                     nodes matched from the hook end since remeshing happens at the top;
                     NaN for a node created since) and ``velocity`` [m/s] (the recorded
                     node velocities; finite differences of the same node's positions for
                     results recorded without them).

A slewing run (results with ``slew_angle``) shows the turning crane: at each time the
structure's nodes outside the mast (``system.slewing.mast_nodes``: the upper
structure and the slewing ring) are turned about z by the slew angle theta,
X -> R_z(theta) X, the mast's own nodes stay where they stand; the recorded
displacements and velocities, which live in the slewing frame (docs/crane.md §7), are
turned to the inertial frame, R_z(theta) u, and the turning nodes' velocity gains the
frame's theta' e_z x R_z(theta) (X + u). The rope is recorded in the inertial frame
already.

bodies_NNNNN.vtu     ([payload] runs only, ``io.payload_vtk``) the hook block and the
                     payload as hexahedra (their boxes' corners at the recorded pose)
                     and the slings as lines, with cell data ``part`` and ``tension`` [N].

crane.pvd lists them as a collection: one DataSet per file with its ``timestep`` [s]
and ``part`` (0 structure, 1 rope, 2 bodies), so ParaView shows them as one animated
multiblock.
"""

from __future__ import annotations

import os
import pathlib
import xml.etree.ElementTree as ET
from xml.sax.saxutils import quoteattr

import numpy as np

from .results import Results, load_results

PVD_NAME = "crane.pvd"


def _pvd(entries) -> str:
    """The .pvd XML for entries (timestep, part, file name)."""
    lines = [
        '<?xml version="1.0"?>',
        '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
        "  <Collection>",
    ]
    for t, part, name in entries:
        lines.append(
            f'    <DataSet timestep="{t:.9g}" group="" part="{part}" file={quoteattr(name)}/>'
        )
    lines += ["  </Collection>", "</VTKFile>", ""]
    return "\n".join(lines)


def turned_structure(
    X: np.ndarray, u: np.ndarray, v: np.ndarray, upper: np.ndarray, theta: float, theta_d: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions, displacements, velocities) (n, 3) of the structure's nodes in the
    inertial frame at slew angle theta [rad], rate theta_d [rad/s], from the reference
    positions X [m] and the slewing-frame displacements u [m] and velocities v [m/s]
    (module docstring); ``upper``: mask of the nodes that turn."""
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    Xo = np.where(upper[:, None], X @ R.T, X)
    uo, vo = u @ R.T, v @ R.T
    p = (X + u) @ R.T  # the turning nodes' actual positions
    spin = theta_d * np.column_stack([-p[:, 1], p[:, 0], np.zeros(len(p))])
    vo = np.where(upper[:, None], vo + spin, vo)
    return Xo, uo, vo


def export_vtk(
    folder: str | os.PathLike[str],
    every: int = 1,
    out_dir: str | os.PathLike[str] | None = None,
    results: Results | None = None,
) -> pathlib.Path:
    """Write the ParaView time series of a results folder; returns the .pvd path.

    every: export every N-th output time (the last one always included).
    out_dir: target folder (default folder/paraview); old .vtu/.pvd files there are removed.
    ResultsError (cranedyn.io.results) if the folder is missing or unreadable."""
    import meshio  # heavy and only for this export: imported when it is asked for

    if int(every) < 1:
        raise ValueError(f"every = {every}: must be a positive integer")
    r = results if results is not None else load_results(folder)
    out = pathlib.Path(out_dir) if out_dir is not None else r.folder / "paraview"
    out.mkdir(parents=True, exist_ok=True)
    for old in list(out.glob("structure_*.vtu")) + list(out.glob("rope_*.vtu")) + [out / PVD_NAME]:
        if old.exists():
            old.unlink()
    # [payload]: the bodies and slings (io.payload_vtk); None for every other run
    from .payload_vtk import BODY_PREFIX, body_frames

    for old in out.glob(f"{BODY_PREFIX}*.vtu"):
        old.unlink()
    bodies = body_frames(r)
    t = r.time
    idx = list(range(0, len(t), int(every)))
    if idx[-1] != len(t) - 1:
        idx.append(len(t) - 1)
    st = r.structure
    entries = []
    turning = "slew_angle" in r.ds
    if st is not None:
        X = np.asarray(st.model.nodes, float)
        cells = [("line", np.asarray(st.model.elements, int))]
        if turning:
            from ..system.slewing import mast_nodes  # only for a slewing run

            upper = ~mast_nodes(st.model)
            theta, theta_d = r.series("slew_angle"), r.series("slew_rate")
    for i in idx:
        if st is not None:
            name = f"structure_{i:05d}.vtu"
            u, v = r.node_displacements(i), r.node_velocities(i)
            Xi = X
            if turning:
                Xi, u, v = turned_structure(X, u, v, upper, float(theta[i]), float(theta_d[i]))
            meshio.Mesh(
                Xi,
                cells,
                point_data={"displacement": u, "velocity": v},
                cell_data={"von_mises": [r.von_mises(i)]},
            ).write(out / name)
            entries.append((t[i], 0, name))
        pos, disp, vel = r.rope_fields(i)
        n = len(pos)
        seg = (
            np.column_stack([np.arange(n - 1), np.arange(1, n)]) if n > 1 else np.zeros((0, 2), int)
        )
        name = f"rope_{i:05d}.vtu"
        meshio.Mesh(pos, [("line", seg)], point_data={"displacement": disp, "velocity": vel}).write(
            out / name
        )
        entries.append((t[i], 1, name))
        if bodies is not None:  # [payload]
            name = f"{BODY_PREFIX}{i:05d}.vtu"
            bp, bc, bd = bodies.mesh(i)
            meshio.Mesh(bp, bc, cell_data=bd).write(out / name)
            entries.append((t[i], 2, name))
    pvd = out / PVD_NAME
    pvd.write_text(_pvd(entries))
    return pvd


def read_pvd(path: str | os.PathLike[str]) -> list[tuple[float, int, str]]:
    """(timestep, part, file) of each DataSet of a .pvd file."""
    root = ET.parse(path).getroot()
    return [
        (float(d.get("timestep", "nan")), int(d.get("part", 0)), d.get("file", ""))
        for d in root.iter("DataSet")
    ]
