"""Generator of the ALE-ANCF cable element's polynomial coefficient code (sympy).

Run ``python -m cranedyn.cable.generate`` to rewrite ``_generated.py``; a test checks
that the committed file equals what this script produces.

Everything here follows from the scalar Hermite shape functions (docs/model.md §1)

    N1 = 1 - 3 xi^2 + 2 xi^3        N2 = l (xi - 2 xi^2 + xi^3)
    N3 = 3 xi^2 - 2 xi^3            N4 = l (xi^3 - xi^2)
    r(p, t) = sum_k N_k(xi, l) q_k,   xi = (p - s1) / l,   l = s2 - s1,

where the q_k are the four nodal vectors [r_1, r_1', r_2, r_2'] (3 each): every
element matrix is (scalar 4x4 matrix) ⊗ I3, so only scalar matrices are generated.

Moving material coordinates. At a fixed material point p the shape functions change
with s1(t), s2(t) through xi and l. Substituting xi = (p - s1)/(s2 - s1) and
differentiating at fixed p gives

    dN/ds1 = N_xi (xi - 1)/l - N_l,        dN/ds2 = -N_xi xi/l + N_l,

and the second derivatives d2N/ds_a ds_b. The material velocity and acceleration are

    v = sum N_k qd_k + sum Nd_k q_k,                Nd  = dN/ds1 s1d + dN/ds2 s2d
    a = sum N_k qdd_k + r_dd,  r_dd = sum (2 Nd_k qd_k + Ndd_k q_k)
    Ndd = d2N/ds1^2 s1d^2 + 2 d2N/ds1ds2 s1d s2d + d2N/ds2^2 s2d^2 + dN/ds1 s1dd + dN/ds2 s2dd

Integrated element matrices (all exact, per unit rhoA, dp = l dxi):

    M_kj   = l ∫ N_k N_j dxi                       consistent mass
    G{a}_kj = l ∫ N_k dN_j/ds_a dxi                 ALE gyroscopic / convective terms
    H{ab}_kj = l ∫ N_k d2N_j/ds_a ds_b dxi          ALE second-order terms
    P{ab}_kj = l ∫ dN_k/ds_a dN_j/ds_b dxi          convective kinetic energy
    f_k    = l ∫ N_k dxi                            distributed load
    g{a}_k = l ∫ dN_k/ds_a dxi                      convective momentum

so that Q_AG = rhoA [ 2 (G1 s1d + G2 s2d) qd + (H11 s1d^2 + 2 H12 s1d s2d + H22 s2d^2
+ G1 s1dd + G2 s2dd) q ].

Pointwise functions of (xi, l) are generated for N, its derivatives in p (N_p = N_xi/l,
N_pp = N_xixi/l^2), dN/ds_a, d2N/ds_a ds_b, and d(N_p)/ds_a, d2(N_p)/ds_a ds_b (the
convective parts of the material rates of r', used by axial Kelvin-Voigt damping and
by remeshing, which places a new node at a moving material point).

The bending energy density as a function of the invariants c = r'.r', d = r''.r'',
e = r'.r'' is W_b = EI/2 (c d - e^2) c^(-m) (m = 2: the paper's K = |r' x r''|/|r'|^2;
m = 3: the exact curvature |r' x r''|/|r'|^3), and the axial one W_a = EA/2 (sqrt(c) - 1)^2.
Their first and second partial derivatives in (c, d, e) are generated too: for any m
(``energy_partials``, the reference), and for the bending part alone at m = 2 and m = 3
as polynomials in ic = 1/c (``bending_partials_paper`` / ``_exact``: integer powers, no
pow() per Gauss point; W_dd = W_de = 0 there, so they are not returned).
"""

from __future__ import annotations

import pathlib
import re

import sympy as sp

xi, l, p, s1, s2 = sp.symbols("xi l p s1 s2", real=True)
c, d, e, EA, EI, m = sp.symbols("c d e EA EI m", positive=True)

N = [
    1 - 3 * xi**2 + 2 * xi**3,
    l * (xi - 2 * xi**2 + xi**3),
    3 * xi**2 - 2 * xi**3,
    l * (xi**3 - xi**2),
]


def _at_fixed_p(expr):
    """expr(xi, l) rewritten in (p, s1, s2) so it can be differentiated at fixed p."""
    return expr.subs({xi: (p - s1) / (s2 - s1), l: s2 - s1}, simultaneous=True)


def _back(expr):
    """Rewrite an expression of (p, s1, s2) back in (xi, l), taking s1 = 0 w.l.o.g."""
    return sp.simplify(expr.subs({s1: 0, s2: l}).subs(p, xi * l))


def shape_derivatives() -> dict[str, list[sp.Expr]]:
    """Pointwise scalar functions of (xi, l); each a list of 4 expressions."""
    Np = [sp.diff(n, xi) / l for n in N]
    Npp = [sp.diff(n, xi, 2) / l**2 for n in N]
    fixed = [_at_fixed_p(n) for n in N]
    dN1 = [_back(sp.diff(f, s1)) for f in fixed]
    dN2 = [_back(sp.diff(f, s2)) for f in fixed]
    dN11 = [_back(sp.diff(f, s1, 2)) for f in fixed]
    dN12 = [_back(sp.diff(f, s1, s2)) for f in fixed]
    dN22 = [_back(sp.diff(f, s2, 2)) for f in fixed]
    fixed_p = [_at_fixed_p(n) for n in Np]
    dNp1 = [_back(sp.diff(f, s1)) for f in fixed_p]
    dNp2 = [_back(sp.diff(f, s2)) for f in fixed_p]
    dNp11 = [_back(sp.diff(f, s1, 2)) for f in fixed_p]
    dNp12 = [_back(sp.diff(f, s1, s2)) for f in fixed_p]
    dNp22 = [_back(sp.diff(f, s2, 2)) for f in fixed_p]
    return {
        "N": N,
        "N_p": Np,
        "N_pp": Npp,
        "dN_ds1": dN1,
        "dN_ds2": dN2,
        "d2N_ds1ds1": dN11,
        "d2N_ds1ds2": dN12,
        "d2N_ds2ds2": dN22,
        "dNp_ds1": dNp1,
        "dNp_ds2": dNp2,
        "d2Np_ds1ds1": dNp11,
        "d2Np_ds1ds2": dNp12,
        "d2Np_ds2ds2": dNp22,
    }


def _integrate(expr):
    return sp.factor(sp.integrate(sp.expand(expr), (xi, 0, 1)))


def element_matrices(
    pw: dict[str, list[sp.Expr]],
) -> tuple[dict[str, list[list[sp.Expr]]], dict[str, list[sp.Expr]]]:
    mats = {}
    mats["mass"] = [[_integrate(l * N[k] * N[j]) for j in range(4)] for k in range(4)]
    mats["G1"] = [[_integrate(l * N[k] * pw["dN_ds1"][j]) for j in range(4)] for k in range(4)]
    mats["G2"] = [[_integrate(l * N[k] * pw["dN_ds2"][j]) for j in range(4)] for k in range(4)]
    for ab in ("11", "12", "22"):
        key = {"11": "d2N_ds1ds1", "12": "d2N_ds1ds2", "22": "d2N_ds2ds2"}[ab]
        mats["H" + ab] = [[_integrate(l * N[k] * pw[key][j]) for j in range(4)] for k in range(4)]
    for a, b in (("1", "1"), ("1", "2"), ("2", "2")):
        mats["P" + a + b] = [
            [_integrate(l * pw["dN_ds" + a][k] * pw["dN_ds" + b][j]) for j in range(4)]
            for k in range(4)
        ]
    vecs = {
        "load": [_integrate(l * N[k]) for k in range(4)],
        "g1": [_integrate(l * pw["dN_ds1"][k]) for k in range(4)],
        "g2": [_integrate(l * pw["dN_ds2"][k]) for k in range(4)],
    }
    return mats, vecs


def energy_partials() -> dict[str, sp.Expr]:
    """First and second partials of W = W_axial(c) + W_bending(c, d, e)."""
    Wa = EA / 2 * (sp.sqrt(c) - 1) ** 2
    Wb = EI / 2 * (c * d - e**2) * c ** (-m)
    W = Wa + Wb
    var = {"c": c, "d": d, "e": e}
    out = {"W": W}
    for n1, v1 in var.items():
        out["W_" + n1] = sp.simplify(sp.diff(W, v1))
    names = list(var)
    for i, n1 in enumerate(names):
        for n2 in names[i:]:
            out["W_" + n1 + n2] = sp.simplify(sp.diff(W, var[n1], var[n2]))
    return out


BENDING_KEYS = ["W", "W_c", "W_d", "W_e", "W_cc", "W_cd", "W_ce", "W_ee"]
CURVATURE_EXPONENT = {"paper": 2, "exact": 3}


def bending_partials(m_value: int) -> dict[str, sp.Expr]:
    """The partials of W_bending = EI/2 (c d - e^2) c^(-m) at a fixed integer m, written
    in ic = 1/c (polynomials in ic, d, e); W_dd = W_de = 0 identically."""
    ic = sp.Symbol("ic", positive=True)
    Wb = EI / 2 * (c * d - e**2) * c ** (-m_value)
    var = {"c": c, "d": d, "e": e}
    out = {"W": Wb}
    for n1, v1 in var.items():
        out["W_" + n1] = sp.diff(Wb, v1)
    names = list(var)
    for i, n1 in enumerate(names):
        for n2 in names[i:]:
            out["W_" + n1 + n2] = sp.diff(Wb, var[n1], var[n2])
    assert out["W_dd"] == 0 and out["W_de"] == 0
    return {k: sp.factor(sp.expand(out[k].subs(c, 1 / ic))) for k in BENDING_KEYS}


# ----------------------------------------------------------------------------- emit

HEADER = '''"""GENERATED by ``python -m cranedyn.cable.generate`` — do not edit by hand.

Scalar coefficient functions of the ALE-ANCF cable element; see ``generate.py`` for
the definitions (docs/model.md §1). Lengths in m; matrices are per unit rhoA (kg/m).
"""

from math import sqrt

import numpy as np
from numba import njit

'''


def _code(expr) -> str:
    expr = sp.sympify(expr)
    if expr.is_number:
        return repr(float(expr))
    return sp.pycode(expr, fully_qualified_modules=False)


# Compiled twins of the numpy functions, for one element (the hoisting rope's top element
# changes length at every step: numpy's per-call overhead on one-element arrays would
# dominate). They evaluate the same printed expressions, with every power replaced by
# a precomputed value (``_powers_as_names``), so the arithmetic is the same operation
# for operation; the powers xi**3, l**3 come from numpy (its pow is not the C
# library's, and differs in the last bit), xi**2 and l**2 are products (numpy squares).
_POWERS = [
    (r"\bxi\*\*3\b", "xi3[g]"),
    (r"\bxi\*\*2\b", "xi2[g]"),
    (r"\bxi\b", "xi[g]"),
    (r"\bl\*\*3\b", "l3"),
    (r"\bl\*\*2\b", "l2"),
]


def _powers_as_names(code: str) -> str:
    for pattern, name in _POWERS:
        code = re.sub(pattern, name, code)
    if "**" in code:
        raise ValueError(f"a power the compiled twins do not precompute: {code}")
    return code


def _emit_pointwise_compiled(name, exprs):
    lines = [
        "@njit(cache=True)",
        f"def {name}_1(xi, xi2, xi3, l, l2, l3, out):",
        f'    """``{name}`` of one element of length l at the points xi (ng,) into out (ng, 4);',
        '    xi2, xi3, l2, l3: xi**2, xi**3, l**2, l**3 as numpy computes them."""',
        "    for g in range(xi.shape[0]):",
    ]
    for k, ex in enumerate(exprs):
        lines.append(f"        out[g, {k}] = {_powers_as_names(_code(sp.expand(ex)))}")
    return "\n".join(lines) + "\n\n\n"


def _emit_array_compiled(name, entries, shape):
    lines = [
        "@njit(cache=True)",
        f"def {name}_1(l, l2, l3, out):",
        f'    """``{name}`` of one element of length l into out {shape}; l2, l3: l**2, l**3."""',
    ]
    for idx, ex in entries:
        lines.append(f"    out[{idx}] = {_powers_as_names(_code(ex))}")
    return "\n".join(lines) + "\n\n\n"


def _emit_pointwise(name, exprs, doc):
    lines = ["\n", f"def {name}(xi, l):", f'    """{doc}  Returns shape (..., 4)."""']
    lines.append("    xi = np.asarray(xi, dtype=float)")
    lines.append("    l = np.asarray(l, dtype=float)")
    lines.append("    xi, l = np.broadcast_arrays(xi, l)")
    lines.append("    out = np.empty(xi.shape + (4,))")
    for k, ex in enumerate(exprs):
        lines.append(f"    out[..., {k}] = {_code(sp.expand(ex))}")
    lines.append("    return out")
    return "\n".join(lines) + "\n\n\n" + _emit_pointwise_compiled(name, exprs)


def _emit_matrix(name, mat, doc):
    lines = [f"def {name}(l):", f'    """{doc}  Returns shape (..., 4, 4)."""']
    lines.append("    l = np.asarray(l, dtype=float)")
    lines.append("    out = np.empty(l.shape + (4, 4))")
    for k in range(4):
        for j in range(4):
            lines.append(f"    out[..., {k}, {j}] = {_code(mat[k][j])}")
    lines.append("    return out")
    entries = [(f"{k}, {j}", mat[k][j]) for k in range(4) for j in range(4)]
    return "\n".join(lines) + "\n\n\n" + _emit_array_compiled(name, entries, "(4, 4)")


def _emit_vector(name, vec, doc):
    lines = [f"def {name}(l):", f'    """{doc}  Returns shape (..., 4)."""']
    lines.append("    l = np.asarray(l, dtype=float)")
    lines.append("    out = np.empty(l.shape + (4,))")
    for k in range(4):
        lines.append(f"    out[..., {k}] = {_code(vec[k])}")
    lines.append("    return out")
    entries = [(f"{k}", vec[k]) for k in range(4)]
    return "\n".join(lines) + "\n\n\n" + _emit_array_compiled(name, entries, "(4,)")


def _emit_scalar_function(head, keys, parts):
    """A compiled scalar function: the ``head`` lines (decorator, signature, docstring,
    set-up), then ``k = <expression>`` for each key and the return of all keys."""
    lines = list(head) + [f"    {k} = {_code(parts[k])}" for k in keys]
    lines.append("    return " + ", ".join(keys))
    return "\n".join(lines) + "\n"


def _emit_energy(parts):
    keys = ["W", "W_c", "W_d", "W_e", "W_cc", "W_cd", "W_ce", "W_dd", "W_de", "W_ee"]
    return _emit_scalar_function(
        [
            "@njit(cache=True, fastmath=False)",
            "def energy_partials(c, d, e, EA, EI, m):",
            "    \"\"\"Strain energy density W(c, d, e) [J/m] and its partials, c = r'.r', d = r''.r'', e = r'.r''.",
            "",
            "    W = EA/2 (sqrt(c) - 1)^2 + EI/2 (c d - e^2) c^(-m);  returns",
            "    (W, W_c, W_d, W_e, W_cc, W_cd, W_ce, W_dd, W_de, W_ee).",
            '    """',
        ],
        keys,
        parts,
    )


def _emit_bending(name, m_value, parts):
    return _emit_scalar_function(
        [
            "",
            "",
            "@njit(cache=True, fastmath=False)",
            f"def bending_partials_{name}(c, d, e, EI):",
            f'    """``energy_partials(c, d, e, 0, EI, {m_value})`` (the bending part at m = {m_value}) in',
            "    ic = 1/c with integer powers: (W, W_c, W_d, W_e, W_cc, W_cd, W_ce, W_ee);",
            '    W_dd = W_de = 0."""',
            "    ic = 1.0 / c",
        ],
        BENDING_KEYS,
        parts,
    )


def render() -> str:
    pw = shape_derivatives()
    mats, vecs = element_matrices(pw)
    src = [HEADER]
    docs = {
        "N": "Hermite shape functions N_k(xi, l) [-, m, -, m].",
        "N_p": "dN_k/dp at fixed s (p: material arc length) [1/m, -, 1/m, -].",
        "N_pp": "d2N_k/dp2 at fixed s.",
        "dN_ds1": "dN_k/ds1 at fixed material point p.",
        "dN_ds2": "dN_k/ds2 at fixed material point p.",
        "d2N_ds1ds1": "d2N_k/ds1^2 at fixed p.",
        "d2N_ds1ds2": "d2N_k/ds1 ds2 at fixed p.",
        "d2N_ds2ds2": "d2N_k/ds2^2 at fixed p.",
        "dNp_ds1": "d(N_p)_k/ds1 at fixed p (convective rate of r').",
        "dNp_ds2": "d(N_p)_k/ds2 at fixed p.",
        "d2Np_ds1ds1": "d2(N_p)_k/ds1^2 at fixed p.",
        "d2Np_ds1ds2": "d2(N_p)_k/ds1 ds2 at fixed p.",
        "d2Np_ds2ds2": "d2(N_p)_k/ds2^2 at fixed p.",
    }
    for name, exprs in pw.items():
        src.append(_emit_pointwise("shape_" + name, exprs, docs[name]))
    mdocs = {
        "mass": "Consistent mass l ∫ N_k N_j dxi [m].",
        "G1": "l ∫ N_k dN_j/ds1 dxi.",
        "G2": "l ∫ N_k dN_j/ds2 dxi.",
        "H11": "l ∫ N_k d2N_j/ds1^2 dxi.",
        "H12": "l ∫ N_k d2N_j/ds1ds2 dxi.",
        "H22": "l ∫ N_k d2N_j/ds2^2 dxi.",
        "P11": "l ∫ dN_k/ds1 dN_j/ds1 dxi.",
        "P12": "l ∫ dN_k/ds1 dN_j/ds2 dxi.",
        "P22": "l ∫ dN_k/ds2 dN_j/ds2 dxi.",
    }
    for name, mat in mats.items():
        src.append(_emit_matrix("matrix_" + name, mat, mdocs[name]))
    vdocs = {
        "load": "l ∫ N_k dxi [m, m^2, m, m^2].",
        "g1": "l ∫ dN_k/ds1 dxi.",
        "g2": "l ∫ dN_k/ds2 dxi.",
    }
    for name, vec in vecs.items():
        src.append(_emit_vector("vector_" + name, vec, vdocs[name]))
    src.append(_emit_energy(energy_partials()))
    for name, m_value in CURVATURE_EXPONENT.items():
        src.append(_emit_bending(name, m_value, bending_partials(m_value)))
    return "".join(src)


TARGET = pathlib.Path(__file__).with_name("_generated.py")


def main() -> None:
    TARGET.write_text(render())
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()
