"""Element kernel throughput: elastic forces + tangent stiffness of ALE-ANCF elements per
second (axial rule 5 points + bending rule 4 points), a hanging-rope-like state.

Compares ``LengthTables.elastic`` (the per-step path: cached shape tables, fused
kernel, symmetric assembly) with ``element.elastic_forces`` (the stand-alone API that
also returns the strain energy and rebuilds the tables), and gives the forces-only
kernel (``LengthTables.elastic_forces_only``: Newton's residual check on a converged
iterate, no tangent). Run:
.venv/bin/python bench/kernels.py
"""

from __future__ import annotations

import numpy as np

import _common
from cranedyn.cable.element import LengthTables, Quadrature, elastic_forces
from cranedyn.cable.section import CableSection

SEC = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)


def state(ne: int, L: float = 60.0):
    rng = np.random.default_rng(0)
    l = np.full(ne, L / ne)
    s = np.concatenate([[0.0], np.cumsum(l)])
    nodes = np.zeros((ne + 1, 6))
    nodes[:, 2] = -s * 1.001
    nodes[:, 5] = -1.001
    nodes += 1e-3 * rng.standard_normal(nodes.shape)
    qe = np.concatenate([nodes[:-1], nodes[1:]], axis=1).reshape(ne, 4, 3)
    return qe, l


def main():
    rows = []
    for ne in (60, 240, 960):
        qe, l = state(ne)
        tab = LengthTables(Quadrature()).update(l)
        tab.elastic(qe, SEC.EA, SEC.EI)
        elastic_forces(qe, l, SEC.EA, SEC.EI)
        n = max(1, 12000 // ne)
        t_new = _common.best_of(lambda: tab.elastic(qe, SEC.EA, SEC.EI), repeat=7, number=n)
        t_old = _common.best_of(lambda: elastic_forces(qe, l, SEC.EA, SEC.EI), repeat=7, number=n)
        tab.elastic_forces_only(qe, SEC.EA, SEC.EI)
        t_f = _common.best_of(
            lambda: tab.elastic_forces_only(qe, SEC.EA, SEC.EI), repeat=7, number=n
        )
        rows.append(
            {
                "n_elements": ne,
                "step_path_us": round(1e6 * t_new, 1),
                "step_path_elements_per_s": round(ne / t_new),
                "forces_only_us": round(1e6 * t_f, 1),
                "elastic_forces_us": round(1e6 * t_old, 1),
                "elastic_forces_elements_per_s": round(ne / t_old),
            }
        )
    print(_common.table(rows, list(rows[0])))
    print("->", _common.write("kernels", {"quadrature": {"axial": 5, "bending": 4}, "rows": rows}))


if __name__ == "__main__":
    main()
