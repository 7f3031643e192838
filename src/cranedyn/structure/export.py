"""Export of the structural model: the fixed JSON schema and VTK (meshio line cells).

JSON schema (SI units, node indices 0-based); other codes read these keys:

    {"material": {"E", "G", "rho"},
     "sections": {NAME: {"A", "Iy", "Iz", "J", "Avy", "Avz"}},
     "nodes": [[x, y, z], ...],
     "elements": [{"nodes": [i, j], "section": NAME, "vecxz": [vx, vy, vz]}],
     "supports": [{"node": i, "fixed": [1,1,1,1,1,1]}],
     "point_masses": [{"node": i, "mass": m}]}

vecxz lies in the element's local x-z plane (OpenSees geomTransf); Iy, Iz are about the
local y, z axes. cranedyn's own extras (named points, track, part labels, section kinds
and dimensions, material nu/fy) sit under the extra top-level key "cranedyn", which a
reader of the fixed schema can ignore; ``from_json`` reads them back when present.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import meshio
import numpy as np
from numpy.typing import ArrayLike

from .material import Material
from .model import StructureModel, Track
from .sections import Section

SCHEMA_KEYS = ("material", "sections", "nodes", "elements", "supports", "point_masses")


def to_json_dict(model: StructureModel) -> dict[str, Any]:
    """The model as a dict in the fixed schema (plus the 'cranedyn' extras)."""
    mat = model.material
    d = {
        "material": {"E": mat.E, "G": mat.G, "rho": mat.rho},
        "sections": {k: s.as_dict() for k, s in model.sections.items()},
        "nodes": model.nodes.tolist(),
        "elements": [
            {"nodes": [int(i), int(j)], "section": s, "vecxz": list(map(float, v))}
            for (i, j), s, v in zip(model.elements, model.element_section, model.vecxz)
        ],
        "supports": [{"node": n, "fixed": list(f)} for n, f in model.supports],
        "point_masses": [{"node": n, "mass": m} for n, m in model.point_masses],
    }
    tr = model.track
    d["cranedyn"] = {
        "name": model.name,
        "units": "SI (m, kg, s, N, Pa)",
        "material": {"name": mat.name, "nu": mat.nu, "fy": mat.fy},
        "section_shapes": {
            k: {
                "kind": s.kind,
                "dims": list(s.dims),
                "points": [list(p) for p in s.points],
                "torsion_modulus": s.torsion_modulus,
            }
            for k, s in model.sections.items()
        },
        "element_group": list(model.element_group),
        "point_mass_labels": list(model.point_mass_labels),
        "named_points": {
            k: {"nodes": list(n), "weights": list(w)} for k, (n, w) in model.named_points.items()
        },
        "track": None
        if tr is None
        else {
            "x": tr.x.tolist(),
            "nodes": tr.nodes.tolist(),
            "weights": tr.weights.tolist(),
            "chord_elements": tr.chord_elements.tolist(),
            "description": tr.description,
        },
    }
    return d


def write_json(model: StructureModel, path: str | os.PathLike[str]) -> Path:
    """Write ``to_json_dict(model)`` to path (JSON); returns the path."""
    path = Path(path)
    path.write_text(json.dumps(to_json_dict(model), indent=1))
    return path


def from_json_dict(d: Mapping[str, Any]) -> StructureModel:
    """Rebuild a StructureModel from the schema (extras used when present)."""
    missing = [k for k in SCHEMA_KEYS if k not in d]
    if missing:
        raise ValueError(f"JSON model lacks keys {missing}; required: {list(SCHEMA_KEYS)}")
    ex = d.get("cranedyn", {})
    m = d["material"]
    E, G = float(m["E"]), float(m["G"])
    emat = ex.get("material", {})
    mat = Material(
        emat.get("name", "material"),
        E,
        E / (2 * G) - 1,
        float(m["rho"]),
        float(emat.get("fy", 345e6)),
    )
    shapes = ex.get("section_shapes", {})
    secs = {}
    for k, s in d["sections"].items():
        sh = shapes.get(k, {})
        secs[k] = Section(
            k,
            sh.get("kind", "generic"),
            tuple(sh.get("dims", ())),
            A=float(s["A"]),
            Iy=float(s["Iy"]),
            Iz=float(s["Iz"]),
            J=float(s["J"]),
            Avy=float(s["Avy"]),
            Avz=float(s["Avz"]),
            points=tuple(map(tuple, sh.get("points", ()))),
            torsion_modulus=float(sh.get("torsion_modulus", 0.0)),
        )
    els = d["elements"]
    tr = ex.get("track")
    track = (
        None
        if not tr
        else Track(
            tr["x"], tr["nodes"], tr["weights"], tr["chord_elements"], tr.get("description", "")
        )
    )
    return StructureModel(
        np.array(d["nodes"], float),
        np.array([e["nodes"] for e in els], int),
        [e["section"] for e in els],
        np.array([e["vecxz"] for e in els], float),
        secs,
        material=mat,
        supports=[(s["node"], s["fixed"]) for s in d["supports"]],
        point_masses=[(p["node"], p["mass"]) for p in d["point_masses"]],
        named_points={k: (v["nodes"], v["weights"]) for k, v in ex.get("named_points", {}).items()},
        element_group=tuple(ex.get("element_group", ())),
        track=track,
        name=ex.get("name", "structure"),
        point_mass_labels=tuple(ex.get("point_mass_labels", ())),
    )


def read_json(path: str | os.PathLike[str]) -> StructureModel:
    """The model written by ``write_json``."""
    return from_json_dict(json.loads(Path(path).read_text()))


# File extension -> meshio format: the file is always what its name says, because
# ParaView (and meshio.read) choose the reader from the extension.
VTK_FORMATS = {".vtu": "vtu", ".vtk": "vtk"}  # XML UnstructuredGrid, legacy VTK


def vtk_format(path: str | os.PathLike[str]) -> str:
    """The meshio format for ``path``'s extension; ValueError naming the allowed ones."""
    suffix = Path(path).suffix.lower()
    if suffix not in VTK_FORMATS:
        raise ValueError(
            f"{str(path)!r}: a VTK file must end in .vtu (XML, what ParaView "
            f"prefers) or .vtk (legacy), not {suffix or 'no extension'!r}"
        )
    return VTK_FORMATS[suffix]


def write_vtk(
    model: StructureModel,
    path: str | os.PathLike[str],
    *,
    u: ArrayLike | None = None,
    von_mises: ArrayLike | None = None,
    extra_point_data: Mapping[str, ArrayLike] | None = None,
    extra_cell_data: Mapping[str, ArrayLike] | None = None,
) -> Path:
    """Write the model as VTK line cells (meshio); fields for ParaView.

    The format follows the extension: .vtu is XML UnstructuredGrid (binary, zlib),
    .vtk is legacy VTK; any other extension is a ValueError (nothing written).

    point data: 'displacement' (n,3) [m] and 'rotation' (n,3) [rad] from u (ndof,),
    'displacement_magnitude' [m]; cell data: 'von_mises' [Pa], 'section' (index into
    the sorted section names), 'group' (index of the part label), 'length' [m].
    """
    path = Path(path)
    file_format = vtk_format(path)
    pd, cd = {}, {}
    if u is not None:
        U = np.asarray(u, float).reshape(model.n_nodes, 6)
        pd["displacement"] = U[:, :3]
        pd["rotation"] = U[:, 3:]
        pd["displacement_magnitude"] = np.linalg.norm(U[:, :3], axis=1)
    names = sorted(model.sections)
    groups = list(dict.fromkeys(model.element_group))
    cd["section"] = [np.array([names.index(s) for s in model.element_section], np.int32)]
    cd["group"] = [np.array([groups.index(g) for g in model.element_group], np.int32)]
    cd["length"] = [model.element_lengths()]
    if von_mises is not None:
        cd["von_mises"] = [np.asarray(von_mises, float)]
    for k, v in (extra_point_data or {}).items():
        pd[k] = np.asarray(v)
    for k, v in (extra_cell_data or {}).items():
        cd[k] = [np.asarray(v)]
    mesh = meshio.Mesh(
        model.nodes, [("line", model.elements.astype(np.int64))], point_data=pd, cell_data=cd
    )
    mesh.write(path, file_format=file_format)
    return path
