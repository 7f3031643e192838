"""The crane's steel structure: 3D Timoshenko beam FE model, the T8063 generator,
static and modal solves, the reduced (modal + static-correction) model and stresses.

SI units throughout (m, kg, s, N, Pa). The public interface (see docs/structure.md):

    model = t8063(**overrides)            # or build_tower_crane(T8063) / TowerCraneParams(...)
    K, M = assemble(model)                # scipy.sparse CSR, 6 DOFs per node
    res = static_solve(model, f)          # res.u, res.reactions
    omega, Phi = modes(model, n)          # mass-normalised, shift-invert Lanczos
    red = reduce(model, n_modes=100, static_correction=True, damping_ratio=0.01)
    X_P, J, dJdx = red.track_jacobian(x)  # trolley point on the jib, u_P = J eta
    red.node_displacement("cab", eta); red.stresses(eta); red.von_mises(u_full)
    stress_map(red).von_mises_block(etas)  # (k, e) [Pa], the per-output stresses of a run

Second order, crane data and checks (docs/structure.md secs. 10-13):

    second_order.second_order_static(model, f, self_weight=1.0)   # (K + K_G(N(u))) u = f
    second_order.buckling(model, N_ref, n)                         # K phi = -lambda K_G phi
    reduce(model, ..., geometric_load=f_hung)                      # modes of K + K_G
    crane.PRESETS["T8063" | "T8063-paper"], balance.balance(params)
    check.strength_check(model, params.load_chart, check.CheckFactors())
"""

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .assembly import assemble, distributed_load, gravity_load, nodal_load, point_load
    from .crane import T8063, T8063_SIZES, TowerCraneParams, build_tower_crane, make_section, t8063
    from .describe import describe_modes
    from .material import Q345, Material
    from .modal import ReducedStructure, reduce
    from .model import StructureModel, Track
    from .sections import Section, angle, box, circular_hollow, solid_round
    from .solve import StaticResult, modes, static_solve
    from .stress import (
        ModalBasis,
        StressMap,
        StressRecovery,
        StressResult,
        element_end_forces,
        section_forces,
        stress_map,
        von_mises,
    )

# Where each public name lives. The submodules are imported on first use (PEP 562):
# ``scenario.loadchart`` needs only ``structure.chart``, and importing this package used to
# cost 1.2 s of CPU (scipy.sparse/linalg, numba through .stress) for every `cranedyn` command
# that only validates a scenario (issue 12).
_WHERE = {
    "assemble": "assembly",
    "distributed_load": "assembly",
    "gravity_load": "assembly",
    "nodal_load": "assembly",
    "point_load": "assembly",
    "T8063": "crane",
    "T8063_SIZES": "crane",
    "TowerCraneParams": "crane",
    "build_tower_crane": "crane",
    "make_section": "crane",
    "t8063": "crane",
    "describe_modes": "describe",
    "Q345": "material",
    "Material": "material",
    "ReducedStructure": "modal",
    "reduce": "modal",
    "StructureModel": "model",
    "Track": "model",
    "Section": "sections",
    "angle": "sections",
    "box": "sections",
    "circular_hollow": "sections",
    "solid_round": "sections",
    "StaticResult": "solve",
    "modes": "solve",
    "static_solve": "solve",
    "ModalBasis": "stress",
    "StressMap": "stress",
    "StressRecovery": "stress",
    "StressResult": "stress",
    "element_end_forces": "stress",
    "section_forces": "stress",
    "stress_map": "stress",
    "von_mises": "stress",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_WHERE])


__all__ = [
    "Q345",
    "T8063",
    "T8063_SIZES",
    "Material",
    "ModalBasis",
    "ReducedStructure",
    "Section",
    "StaticResult",
    "StressMap",
    "StressRecovery",
    "StressResult",
    "StructureModel",
    "TowerCraneParams",
    "Track",
    "angle",
    "assemble",
    "box",
    "build_tower_crane",
    "circular_hollow",
    "describe_modes",
    "distributed_load",
    "element_end_forces",
    "gravity_load",
    "make_section",
    "modes",
    "nodal_load",
    "point_load",
    "reduce",
    "section_forces",
    "solid_round",
    "static_solve",
    "stress_map",
    "t8063",
    "von_mises",
]
