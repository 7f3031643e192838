"""The hoisting rope: fixed-length elements below one variable-length element, remeshed.

Material coordinate p grows downwards from the trolley sheave (top node, point Q) to
the hook (bottom node, p = s_end, constant). The top node's material coordinate
s_top(t) = s_end - L(t) follows the hoist (L: free rope length [m]); every other node
is Lagrangian. Only the top element [s_top, s_1] changes length (docs/model.md §2):

* split, when it is longer than ``split * Ls``: a node is placed at the material
  point p = s_1 - Ls, giving a fixed element of length Ls below a shorter variable one;
* merge, when it is shorter than ``merge * Ls``: node 1 is removed and the top element
  becomes [s_top, s_2].

A new node takes the position, gradient, velocity and acceleration of the material
point it is placed at, interpolated from the old element including the convective
terms of the moving s_top (``cable.element.material_point_kinematics``' formulas).
The split is exact: a cubic on [s_top, s_1] is the same cubic on the two parts, so
positions, velocities and energies do not change. A merge replaces two cubics by one
and changes the energy slightly; the simulation reports each jump. Rope mass,
rhoA (s_end - s_top), is the same before and after either operation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..cable import _generated as gen
from ..cable.drag import RopeAero
from ..cable.element import Quadrature
from ..cable.model import CableModel
from ..cable.section import CableSection
from .protocols import DriveLaw


@dataclass(frozen=True)
class RemeshRule:
    """Standard element length Ls [m] and the split/merge thresholds (multiples of Ls)."""

    Ls: float = 1.0
    split: float = 1.5
    merge: float = 0.5

    def __post_init__(self):
        if not (self.Ls > 0 and np.isfinite(self.Ls)):
            raise ValueError(f"rope.element_length = {self.Ls!r}: must be > 0 [m]")
        if not (self.split > 1.0):
            raise ValueError(f"rope.split_factor = {self.split!r}: must be > 1")
        if not (0.0 < self.merge < 1.0):
            raise ValueError(f"rope.merge_factor = {self.merge!r}: must be in (0, 1)")
        # after a split the top element is split - 1 long; it must not merge at once
        if not (self.split - 1.0 >= self.merge):
            raise ValueError(
                f"rope.split_factor - 1 = {self.split - 1:g} must be >= rope.merge_factor = "
                f"{self.merge:g}, or a split would be followed by an immediate merge"
            )


@dataclass(frozen=True)
class RopeMesh:
    """Material coordinates [m] of the Lagrangian nodes 1..N (the last is the hook, s_end)."""

    s_fixed: tuple

    @property
    def s_end(self) -> float:
        return self.s_fixed[-1]

    @property
    def n_elements(self) -> int:
        return len(self.s_fixed)

    @classmethod
    def initial(cls, length: float, rule: RemeshRule, n_elements: int | None = None) -> RopeMesh:
        """Mesh of a rope of free length [m] with s_top = 0 at t = 0.

        With n_elements given, all elements are length/n (the paper's 60 m in 60
        elements); otherwise elements of Ls from the hook up and a top element of
        length in [merge Ls, split Ls).
        """
        if not (length > 0):
            raise ValueError(f"rope length = {length!r}: must be > 0 [m]")
        if n_elements is None:
            n = max(1, int(np.floor(length / rule.Ls + 1e-12)))
            top = length - (n - 1) * rule.Ls
            if top >= rule.split * rule.Ls:
                n += 1
                top -= rule.Ls
            s = top + rule.Ls * np.arange(n)
        else:
            s = np.linspace(0.0, length, n_elements + 1)[1:]
        return cls(tuple(float(x) for x in s))


def hoist_material(
    mesh: RopeMesh, rope_length: DriveLaw
) -> Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Material motion t -> (s, sd, sdd) of all nodes from the free-length law L(t)."""
    # [top node, fixed nodes]: templates copied and their first entry set (asked at every
    # step: cheaper than concatenating lists, the same arrays)
    s0 = np.concatenate([[0.0], np.array(mesh.s_fixed, float)])
    z0 = np.zeros_like(s0)
    s_end = mesh.s_end

    def material(t):
        L, Ld, Ldd = rope_length(t)
        s, sd, sdd = s0.copy(), z0.copy(), z0.copy()
        s[0], sd[0], sdd[0] = s_end - L, -Ld, -Ldd
        return s, sd, sdd

    return material


def rope_model(
    mesh: RopeMesh,
    section: CableSection,
    rope_length: DriveLaw,
    hook_mass: float,
    gravity: tuple[float, float, float] | np.ndarray,
    curvature: str = "paper",
    quadrature: Quadrature = Quadrature(),
    q0: np.ndarray | None = None,
    aero: RopeAero | None = None,
) -> CableModel:
    """The CableModel of the rope on this mesh (top node free: it is constrained by the
    crane); aero: drag on the rope and the hook (``cable.drag``; None: no air)."""
    nn = mesh.n_elements + 1
    pm = np.zeros(nn)
    pm[-1] = hook_mass
    return CableModel(
        q0=np.zeros(6 * nn) if q0 is None else np.asarray(q0, float),
        material=hoist_material(mesh, rope_length),
        section=section,
        curvature=curvature,
        quadrature=quadrature,
        point_masses=pm,
        point_loads=(),
        gravity=np.asarray(gravity, float),
        prescriptions=(),
        aero=aero,
    )


def _interpolate_top(arrays, s_top, sd, sdd, s1, p):
    """Kinematic data of the material point p on the top element [s_top, s1].

    arrays = (q, v, qdd, a) rope coordinate vectors; returns the new node's 6-vectors.
    """
    q, v, qdd, a = (x[:12].reshape(4, 3) for x in arrays)
    l = s1 - s_top
    xi = (p - s_top) / l
    N, Np = gen.shape_N(xi, l), gen.shape_N_p(xi, l)
    Nd, Npd = gen.shape_dN_ds1(xi, l) * sd, gen.shape_dNp_ds1(xi, l) * sd
    Ndd = gen.shape_d2N_ds1ds1(xi, l) * sd**2 + gen.shape_dN_ds1(xi, l) * sdd
    Npdd = gen.shape_d2Np_ds1ds1(xi, l) * sd**2 + gen.shape_dNp_ds1(xi, l) * sdd

    def node(x, rate, acc):
        # position-like, rate-like or acceleration-like field of the material point
        if acc is not None:
            return np.concatenate(
                [N @ acc + 2 * Nd @ rate + Ndd @ x, Np @ acc + 2 * Npd @ rate + Npdd @ x]
            )
        if rate is not None:
            return np.concatenate([N @ rate + Nd @ x, Np @ rate + Npd @ x])
        return np.concatenate([N @ x, Np @ x])

    return node(q, None, None), node(q, v, None), node(q, v, qdd), node(q, v, a)


def split_top(
    mesh: RopeMesh,
    rule: RemeshRule,
    arrays: tuple[np.ndarray, ...],
    s_top: float,
    sd: float,
    sdd: float,
) -> tuple[RopeMesh, tuple[np.ndarray, ...]]:
    """Split the top element; arrays (q, v, qdd, a) of the rope -> new mesh and arrays."""
    s1 = mesh.s_fixed[0]
    p = s1 - rule.Ls
    new = _interpolate_top(arrays, s_top, sd, sdd, s1, p)
    out = tuple(np.concatenate([x[:6], n, x[6:]]) for x, n in zip(arrays, new))
    return RopeMesh((p,) + tuple(mesh.s_fixed)), out


def merge_top(
    mesh: RopeMesh, arrays: tuple[np.ndarray, ...]
) -> tuple[RopeMesh, tuple[np.ndarray, ...]]:
    """Remove node 1 (the top element absorbs the fixed element below it)."""
    if mesh.n_elements < 2:
        raise ValueError("cannot merge: the rope has a single element")
    out = tuple(np.concatenate([x[:6], x[12:]]) for x in arrays)
    return RopeMesh(tuple(mesh.s_fixed[1:])), out


def remesh_top_block(
    mesh: RopeMesh,
    rule: RemeshRule,
    arrays: tuple[np.ndarray, ...],
    i0: int,
    i1: int,
    top: tuple[float, float, float, float],
) -> tuple[RopeMesh, tuple[np.ndarray, ...]] | None:
    """One split or merge of the top element of a rope whose coordinates are the block
    [i0:i1] of the state vectors ``arrays`` (q, v, qdd, a), when the top element's
    length leaves the rule's range (module docstring): ``top`` is (s_top, s_top',
    s_top'', l_top) [m, m/s, m/s^2, m]. Returns the new mesh and the full vectors with
    the block replaced, or None (the length in range: nothing to do)."""
    s_top, sd, sdd, l_top = top
    block = tuple(x[i0:i1] for x in arrays)
    if l_top > rule.split * rule.Ls:
        mesh, new = split_top(mesh, rule, block, s_top, sd, sdd)
    elif l_top < rule.merge * rule.Ls and mesh.n_elements > 1:
        mesh, new = merge_top(mesh, block)
    else:
        return None
    return mesh, tuple(np.concatenate([x[:i0], r, x[i1:]]) for x, r in zip(arrays, new))
