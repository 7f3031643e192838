"""The tables of docs/structure.md (presets, balance, P-Delta, buckling, modes), computed.

    PYTHONPATH=src python bench/structure_tables.py > /tmp/tables.md

Full FE model of each preset (``cranedyn.structure``); SI units in, MN m / t / % out.
"""

from __future__ import annotations

import numpy as np

from cranedyn.constants import G
from cranedyn.structure import assemble, build_tower_crane, gravity_load, static_solve
from cranedyn.structure.balance import balance
from cranedyn.structure.check import trolley_load
from cranedyn.structure.crane import PRESETS
from cranedyn.structure.describe import describe_modes
from cranedyn.structure.second_order import axial_forces, buckling, second_order_static
from cranedyn.structure.solve import modes


def _point(m, u, name):
    nd, w = m.point(name)
    return np.asarray(w) @ u.reshape(-1, 6)[list(nd), :3]


def main() -> None:
    print("### Balance (`cranedyn structure balance`)\n")
    print(
        "| preset | ballast [t] | x_c [m] | M without ballast | M unloaded | max hung-load "
        "moment (r) | M loaded | balanced ballast [t] |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, p in PRESETS.items():
        b = balance(p)
        print(
            f"| {name} | {b.counterweight / G / 1e3:.2f} | {b.counterweight_x:.2f} | "
            f"{b.without_ballast / 1e6:.3f} | {b.unloaded / 1e6:.3f} | "
            f"{b.max_load_moment / 1e6:.3f} ({b.max_load_radius:.1f} m) | {b.loaded / 1e6:.3f} | "
            f"{b.balanced_counterweight / G / 1e3:.2f} |"
        )
    print("\nmoments in MN m about the mast axis, positive towards the jib\n")

    print("### P-Delta amplification and buckling\n")
    print(
        "| preset | load | mast top, linear [m] | 2nd order | jib tip, linear [m] | "
        "2nd order | lambda_1 (self-weight) | 1/(1-1/lambda_1) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, p in PRESETS.items():
        m = build_tower_crane(p)
        K, M = assemble(m)
        fg = gravity_load(m, M=M)
        lam, _ = buckling(m, axial_forces(m, static_solve(m, fg, K).u, 1.0), 1, K=K)
        for label, W in (
            ("self-weight", 0.0),
            ("+ 36 kN at the tip", 36e3),
            ("+ 36 kN + hook at the tip", 66.44e3),
        ):
            f = fg + trolley_load(m, 80.0, W)
            r = second_order_static(m, f, self_weight=1.0, K=K)
            a = [np.linalg.norm(_point(m, u, "mast_top")) for u in (r.u_linear, r.u)]
            b = [np.linalg.norm(_point(m, u, "jib_tip")) for u in (r.u_linear, r.u)]
            print(
                f"| {name} | {label} | {a[0]:.4f} | {100 * (a[1] / a[0] - 1):+.2f} % | "
                f"{b[0]:.4f} | {100 * (b[1] / b[0] - 1):+.2f} % | {lam[0]:.2f} | "
                f"{1 / (1 - 1 / lam[0]):.4f} |"
            )
    print("\n(displacement magnitudes; 36 kN and the hook block at the jib-tip trolley station)\n")

    print("### Modes with and without geometric stiffness (self-weight + hook at 14 m)\n")
    for name, p in PRESETS.items():
        m = build_tower_crane(p)
        K, M = assemble(m)
        fg = gravity_load(m, M=M)
        r = second_order_static(m, fg + trolley_load(m, 14.0, 30.44e3), self_weight=1.0, K=K)
        w1, P1 = modes(m, 8, K, M)
        w2, _ = modes(m, 8, (K + r.K_G).tocsr(), M)
        desc = describe_modes(m, P1, M)
        print(f"{name}:\n")
        print("| mode | first order [Hz] | with K_G [Hz] | change | description |")
        print("|---|---|---|---|---|")
        for k in range(8):
            f1, f2 = w1[k] / 2 / np.pi, w2[k] / 2 / np.pi
            print(
                f"| {k + 1} | {f1:.4f} | {f2:.4f} | {100 * (f2 / f1 - 1):+.2f} % | {desc[k][0]} |"
            )
        print()


if __name__ == "__main__":
    main()
