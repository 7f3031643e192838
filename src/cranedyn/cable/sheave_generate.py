"""Generator of the sheave rope's element code (sympy): docs/sheave.md §2.

Run ``python -m cranedyn.cable.sheave_generate`` to rewrite ``_sheave_generated.py``; a
test checks that the committed file equals what this script produces. Nothing here is a
new definition: everything follows from the Hermite shape functions N_k(xi, l) and their
derivatives at a fixed material point, ``generate.shape_derivatives`` (the one source of
``_generated.py``), and from the rope's kinetic and potential energy.

**Kinetic energy with free material coordinates.** The material velocity of an element
is v = sum N_k qd_k + sum_a (sum dN_k/ds_a q_k) sd_a, so per unit rhoA

    T_e / rhoA = 1/2 qd.M qd + sum_a sd_a qd.(G_a q) + 1/2 sum_ab sd_a sd_b q.(P_ab q)

with M, G_a, P_ab the integrals of ``generate.element_matrices`` (P_21 = P_12^T), all
functions of l = s2 - s1 alone. Every matrix is a scalar 4x4 matrix ⊗ I3, so T_e is a sum
over the three components of the same scalar form in that component's four nodal values;
the s_a couple the components only by adding up. ``inertia_component`` is Lagrange's
operator d/dt dT/d(qd, sd) - dT/d(q, s) of one component, obtained here symbolically
(the time derivative by the chain rule through q, qd, l, sd), and its exact Jacobians in
(q, s), (qd, sd) and (qdd, sdd). Lagrange's equations of T itself (not the virtual work
of the material acceleration, which differs from them at a point sheave, where the
material velocity jumps: docs/sheave.md §2) are what conserve T + V.

**Gravity.** V_e = -rhoA g . (f(l)^T q) with f = l ∫ N dxi: ``vector_f`` and its first
two l-derivatives.

**Strain energy** U_e = l ∫ W(r', r'') dxi as a function of the nodal vectors q and of l
at fixed q: r' = B q, r'' = C q with B = N_xi / l, C = N_xixi / l^2, which depend on l at
fixed xi (N2, N4 carry a factor l). ``point_B``, ``point_B_l``, ``point_B_ll``,
``point_C``, ``point_C_l``, ``point_C_ll``: B, dB/dl, d2B/dl2 and the same for C.

Lengths in m, matrices per unit rhoA (kg/m).
"""

from __future__ import annotations

import pathlib

import sympy as sp

from .generate import N, l, shape_derivatives, xi


def _integrate(expr: sp.Expr) -> sp.Expr:
    return sp.factor(sp.integrate(sp.expand(expr), (xi, 0, 1)))


Q = sp.symbols("q0:4", real=True)
V = sp.symbols("v0:4", real=True)
A = sp.symbols("a0:4", real=True)
SD = sp.symbols("sd1 sd2", real=True)
SDD = sp.symbols("sdd1 sdd2", real=True)


def kinetic_energy(pw: dict[str, list[sp.Expr]]) -> sp.Expr:
    """T_e / rhoA of one component (scalar nodal values q, rates v; material rates sd)."""
    dN = (pw["dN_ds1"], pw["dN_ds2"])
    M = [[_integrate(l * N[k] * N[j]) for j in range(4)] for k in range(4)]
    G = [[[_integrate(l * N[k] * dN[a][j]) for j in range(4)] for k in range(4)] for a in (0, 1)]
    P = [
        [
            [[_integrate(l * dN[a][k] * dN[b][j]) for j in range(4)] for k in range(4)]
            for b in (0, 1)
        ]
        for a in (0, 1)
    ]
    T = sp.Rational(1, 2) * sum(V[k] * M[k][j] * V[j] for k in range(4) for j in range(4))
    for a in (0, 1):
        T += SD[a] * sum(V[k] * G[a][k][j] * Q[j] for k in range(4) for j in range(4))
        for b in (0, 1):
            T += (
                sp.Rational(1, 2)
                * SD[a]
                * SD[b]
                * sum(Q[k] * P[a][b][k][j] * Q[j] for k in range(4) for j in range(4))
            )
    return sp.expand(T)


def _time_derivative(f: sp.Expr) -> sp.Expr:
    """d/dt f(q, v, l, sd) with qdot = v, vdot = a, ldot = sd2 - sd1, sddot = sdd."""
    out = sum(sp.diff(f, Q[k]) * V[k] + sp.diff(f, V[k]) * A[k] for k in range(4))
    out += sp.diff(f, l) * (SD[1] - SD[0])
    out += sum(sp.diff(f, SD[a]) * SDD[a] for a in (0, 1))
    return out


def lagrange_operator(T: sp.Expr) -> tuple[list[sp.Expr], list[list[list[sp.Expr]]]]:
    """L = d/dt dT/d(v, sd) - dT/d(q, s) (6 rows: q0..q3, s1, s2; dT/ds1 = -dT/dl,
    dT/ds2 = dT/dl) and its Jacobians [K, C, M] in (q, s), (v, sd), (a, sdd), each 6x6."""
    dT_ds = (-sp.diff(T, l), sp.diff(T, l))
    L = [sp.expand(_time_derivative(sp.diff(T, V[k])) - sp.diff(T, Q[k])) for k in range(4)]
    L += [sp.expand(_time_derivative(sp.diff(T, SD[a])) - dT_ds[a]) for a in (0, 1)]

    def d_ds(f: sp.Expr, a: int) -> sp.Expr:
        return -sp.diff(f, l) if a == 0 else sp.diff(f, l)

    K = [[sp.diff(f, Q[j]) for j in range(4)] + [d_ds(f, 0), d_ds(f, 1)] for f in L]
    C = [[sp.diff(f, V[j]) for j in range(4)] + [sp.diff(f, SD[0]), sp.diff(f, SD[1])] for f in L]
    M = [[sp.diff(f, A[j]) for j in range(4)] + [sp.diff(f, SDD[0]), sp.diff(f, SDD[1])] for f in L]
    return L, [K, C, M]


def _point_functions() -> dict[str, list[sp.Expr]]:
    B = [sp.diff(n, xi) / l for n in N]
    C = [sp.diff(n, xi, 2) / l**2 for n in N]
    return {
        "B": B,
        "B_l": [sp.diff(b, l) for b in B],
        "B_ll": [sp.diff(b, l, 2) for b in B],
        "C": C,
        "C_l": [sp.diff(c, l) for c in C],
        "C_ll": [sp.diff(c, l, 2) for c in C],
    }


HEADER = '''"""GENERATED by ``python -m cranedyn.cable.sheave_generate`` — do not edit by hand.

The sheave rope's element code (docs/sheave.md §2): Lagrange's operator of the kinetic
energy with free material coordinates (one component) and its Jacobians, per unit rhoA;
the load vector f(l) = l ∫ N dxi and its l-derivatives; the strain-gradient shape rows
B, C and their l-derivatives. See ``sheave_generate.py`` for the definitions. Lengths
in m.
"""

# fmt: off
# ruff: noqa

import numpy as np
from numba import njit

'''


def _code(expr: sp.Expr) -> str:
    expr = sp.sympify(expr)
    if expr.is_number:
        return repr(float(expr))
    return sp.pycode(expr, fully_qualified_modules=False)


_ARGS = {
    **{str(Q[k]): f"q[..., {k}]" for k in range(4)},
    **{str(V[k]): f"v[..., {k}]" for k in range(4)},
    **{str(A[k]): f"a[..., {k}]" for k in range(4)},
    "sd1": "sd[..., 0]",
    "sd2": "sd[..., 1]",
    "sdd1": "sdd[..., 0]",
    "sdd2": "sdd[..., 1]",
}


def _emit_inertia(L: list[sp.Expr], jac: list[list[list[sp.Expr]]]) -> str:
    flat = list(L) + [x for J in jac for row in J for x in row]
    subs, reduced = sp.cse(flat, symbols=sp.numbered_symbols("x"), optimizations="basic")
    lines = [
        "@njit(cache=True)",
        "def inertia_component(q, v, a, l, sd, sdd, L, K, C, M):",
        '    """Lagrange\'s operator of T_e / rhoA of one component: q, v, a (n, 4) the',
        "    component's nodal values and their first two rates, l (n,) [m], sd, sdd (n, 2)",
        "    the material rates of (s1, s2). Writes L (n, 6) [rows q0..q3, s1, s2] and its",
        '    Jacobians K = dL/d(q, s), C = dL/d(v, sd), M = dL/d(a, sdd), each (n, 6, 6)."""',
        "    for i in range(l.shape[0]):",
    ]
    for k in range(4):
        lines.append(f"        q{k} = q[i, {k}]")
        lines.append(f"        v{k} = v[i, {k}]")
        lines.append(f"        a{k} = a[i, {k}]")
    for name, col in (
        ("sd1", "sd[i, 0]"),
        ("sd2", "sd[i, 1]"),
        ("sdd1", "sdd[i, 0]"),
        ("sdd2", "sdd[i, 1]"),
    ):
        lines.append(f"        {name} = {col}")
    lines.append("        li = l[i]")
    ren = {l: sp.Symbol("li")}
    for sym, ex in subs:
        lines.append(f"        {sym} = {_code(ex.subs(ren))}")
    it = iter(reduced)
    for i in range(6):
        lines.append(f"        L[i, {i}] = {_code(next(it).subs(ren))}")
    for name in ("K", "C", "M"):
        for i in range(6):
            for j in range(6):
                lines.append(f"        {name}[i, {i}, {j}] = {_code(next(it).subs(ren))}")
    return "\n".join(lines) + "\n\n\n"


def _emit_kinetic(T: sp.Expr) -> str:
    lines = [
        "def kinetic_component(q: np.ndarray, v: np.ndarray, l: np.ndarray, sd: np.ndarray) -> np.ndarray:",
        '    """T_e / rhoA [m^3/s^2] of one component (q, v (ne, 4), l (ne,), sd (ne, 2))."""',
        "    l = np.asarray(l, dtype=float)",
    ]
    for k in range(4):
        lines.append(f"    q{k} = q[..., {k}]")
        lines.append(f"    v{k} = v[..., {k}]")
    lines.append("    sd1 = sd[..., 0]")
    lines.append("    sd2 = sd[..., 1]")
    lines.append(f"    return {_code(T)} + 0.0 * l")
    return "\n".join(lines) + "\n\n\n"


def _emit_vector(name: str, vec: list[sp.Expr]) -> str:
    lines = [
        f"def {name}(l: np.ndarray) -> np.ndarray:",
        f'    """{name} of elements of lengths l (ne,): (ne, 4)."""',
        "    l = np.asarray(l, dtype=float)",
        "    out = np.empty(l.shape + (4,))",
    ]
    for k in range(4):
        lines.append(f"    out[..., {k}] = {_code(sp.expand(vec[k]))}")
    lines.append("    return out")
    return "\n".join(lines) + "\n\n\n"


def _emit_point(name: str, exprs: list[sp.Expr]) -> str:
    lines = [
        f"def point_{name}(xi: np.ndarray, l: np.ndarray) -> np.ndarray:",
        f'    """{name} at the points xi (ng,) of elements of lengths l (ne,): (ne, ng, 4)."""',
        "    xi = np.asarray(xi, dtype=float)[None, :]",
        "    l = np.asarray(l, dtype=float)[:, None]",
        "    xi, l = np.broadcast_arrays(xi, l)",
        "    out = np.empty(xi.shape + (4,))",
    ]
    for k, ex in enumerate(exprs):
        lines.append(f"    out[..., {k}] = {_code(sp.expand(ex))} + 0.0 * xi")
    lines.append("    return out")
    return "\n".join(lines) + "\n\n\n"


def render() -> str:
    pw = shape_derivatives()
    T = kinetic_energy(pw)
    L, jac = lagrange_operator(T)
    src = [HEADER, _emit_inertia(L, jac), _emit_kinetic(T)]
    f = [_integrate(l * N[k]) for k in range(4)]
    src.append(_emit_vector("vector_f", f))
    src.append(_emit_vector("d_vector_f", [sp.diff(x, l) for x in f]))
    src.append(_emit_vector("d2_vector_f", [sp.diff(x, l, 2) for x in f]))
    for name, exprs in _point_functions().items():
        src.append(_emit_point(name, exprs))
    return "".join(src).rstrip("\n") + "\n"


TARGET = pathlib.Path(__file__).with_name("_sheave_generated.py")


def main() -> None:
    TARGET.write_text(render())
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()
