"""The hook's bounce frequency of the reeving built from ALE sheaves
(system/sheave_reeving.py, docs/sheave.md §9) against the bundle's closed form
(docs/hoisting.md §4): the linearised eigenfrequencies at the static state, on the
constraint manifold (the null space of the sheaves' rows), and the mode with the largest
share of its kinetic energy in the block's vertical motion.

The closed form k = n^2 EA/(n L + L_runs) takes the runs straight and massless; the
sheave model's runs sag, which softens them (Irvine's shallow-cable stiffness EA/(1 +
lambda^2/12), lambda^2 = (w c/T)^2 c EA/(T c)) and couples their in-plane modes to the
bounce. Both closed forms are printed.

Run: .venv/bin/python bench/sheave_bounce.py [--falls 2 4] [--fall-length 30]
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import scipy.linalg as la

from cranedyn.cable.section import CableSection
from cranedyn.system.reeving import RopePath
from cranedyn.system.sheave_reeving import reeved_sheave_rope

G = 9.81


def bounce(falls: int, fall_length: float, mass: float, x_T: float) -> dict[str, float]:
    sec = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
    rr = reeved_sheave_rope(falls, sec, fall_length, mass, x_T)
    rope = rr.rope
    x, _ = rope.static_equilibrium()
    ev = rope.evaluate(x, 0 * x, 0 * x)
    assert ev.tangent is not None
    Z = la.null_space(rope.G)
    K = Z.T @ ev.tangent.K @ Z
    w2, V = la.eigh(0.5 * (K + K.T), Z.T @ ev.tangent.M @ Z)
    share = mass * (Z @ V)[rope.body0 + 2, :] ** 2  # the block's vertical kinetic energy
    i = int(np.argmax(share))
    path = RopePath()
    n, L, EA, rA = falls, fall_length, sec.EA, sec.rhoA
    L_runs = path.runs_length(x_T)
    T = (mass + n * rA * L) * G / n

    def omega(c_runs: float) -> float:
        k = 1.0 / (L / (n * EA) + c_runs / n**2)
        a = k * c_runs / n**2
        return math.sqrt(k / (mass + n * rA * L / 3 * (1 + a + a * a)))

    runs = (path.winch_line, x_T - path.root_sheave_x, path.jib_head_x - x_T)
    irvine = sum(c / EA * (1 + (rA * G * c / T) ** 2 * EA / T / 12) for c in runs)
    return {
        "f_sheaves": math.sqrt(w2[i]) / (2 * math.pi),
        "block_share": float(share[i]),
        "f_closed": omega(L_runs / EA) / (2 * math.pi),
        "f_closed_irvine": omega(irvine) / (2 * math.pi),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--falls", type=int, nargs="+", default=[2, 4])
    ap.add_argument("--fall-length", type=float, default=30.0)
    ap.add_argument("--mass", type=float, default=15600.0)
    ap.add_argument("--trolley-x", type=float, default=20.0)
    args = ap.parse_args()
    for n in args.falls:
        r = bounce(n, args.fall_length, args.mass, args.trolley_x)
        print(
            f"{n} falls: sheaves {r['f_sheaves']:.5f} Hz (block share {r['block_share']:.3f}); "
            f"closed form {r['f_closed']:.5f} Hz ({r['f_sheaves'] / r['f_closed'] - 1:+.2e}); "
            f"with Irvine's sag {r['f_closed_irvine']:.5f} Hz "
            f"({r['f_sheaves'] / r['f_closed_irvine'] - 1:+.2e})"
        )


if __name__ == "__main__":
    main()
