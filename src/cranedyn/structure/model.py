"""The frozen structural model: geometry, sections, supports, masses, named points, track.

All arrays are read-only copies; units SI (m, kg). Node indices are 0-based and each
node carries 6 DOFs [ux, uy, uz, rx, ry, rz] (global axes), DOF index 6*node + k.
"""

from __future__ import annotations

import bisect
from collections.abc import Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike, DTypeLike

from .material import Q345, Material
from .sections import Section

NDOF_NODE = 6

PointRef: TypeAlias = "str | int | np.integer"
"""A point of the model: a name of ``named_points`` or a node index."""
WeightedNodes: TypeAlias = "tuple[Sequence[int], Sequence[float]]"
"""(nodes, weights) of a point: the weighted average sum_k w_k X_{n_k}."""


def _frozen(a: ArrayLike, dtype: DTypeLike) -> np.ndarray:
    a = np.array(a, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)  # eq=False: hash by identity (arrays are unhashable)
class Track:
    """The line the trolley runs on, as a polyline of *stations*.

    Each station is a weighted combination of nodes (e.g. the centreline of the two
    bottom chords: weights 0.5/0.5), so a station's position is sum_k w_k X_{n_k} and
    its displacement sum_k w_k u_{n_k}. The trolley's coordinate ``x`` [m] is the
    global x of the point (distance from the mast axis along the jib); between stations
    a and b = a+1 the point is r_P = (1 - xi) r_a + xi r_b, xi = (x - x_a)/l_ab
    (docs/model.md sec. 4).

    x        (s,)   station coordinates [m], strictly increasing
    nodes    (s,k)  node indices of each station
    weights  (s,k)  weights, each row sums to 1
    chord_elements (s-1, k) element index of each chord segment between stations
             (the beam element a-b the trolley wheel k rides on), -1 if none
    """

    x: np.ndarray
    nodes: np.ndarray
    weights: np.ndarray
    chord_elements: np.ndarray
    description: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", _frozen(self.x, float))
        object.__setattr__(self, "nodes", _frozen(self.nodes, int))
        object.__setattr__(self, "weights", _frozen(self.weights, float))
        object.__setattr__(self, "chord_elements", _frozen(self.chord_elements, int))
        if np.any(np.diff(self.x) <= 0):
            raise ValueError("track stations must have strictly increasing x")
        # the stations' x as Python floats, derived once (``locate`` bisects them: a
        # look-up per time step, without numpy's per-call overhead)
        object.__setattr__(self, "_x_floats", tuple(float(v) for v in self.x))

    @property
    def x_min(self) -> float:
        return float(self.x[0])

    @property
    def x_max(self) -> float:
        return float(self.x[-1])

    def locate(self, x: float) -> tuple[int, float, float]:
        """Segment index a (stations a, a+1), weight xi = (x - x_a)/l_ab and l_ab [m].

        Raises ValueError outside [x_min, x_max] (with a 1e-9 m tolerance).
        """
        x = float(x)
        xs: tuple[float, ...] = self._x_floats  # type: ignore[attr-defined]
        if not (xs[0] - 1e-9 <= x <= xs[-1] + 1e-9):
            raise ValueError(f"trolley x = {x} m outside the track [{xs[0]:.3f}, {xs[-1]:.3f}] m")
        # np.searchsorted(x, side="right") - 1, clipped to a segment: the same index
        a = min(max(bisect.bisect_right(xs, x) - 1, 0), len(xs) - 2)
        l_ab = xs[a + 1] - xs[a]
        return a, (x - xs[a]) / l_ab, l_ab

    def point_weights(self, x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Nodes (2k,), weights (2k,) of r_P(x) and their x-derivatives d(weights)/dx [1/m]."""
        a, xi, l_ab = self.locate(x)
        nodes = np.concatenate([self.nodes[a], self.nodes[a + 1]])
        w = np.concatenate([(1 - xi) * self.weights[a], xi * self.weights[a + 1]])
        dw = np.concatenate([-self.weights[a], self.weights[a + 1]]) / l_ab
        return nodes, w, dw


@dataclass(frozen=True, eq=False)  # eq=False: hash by identity, usable as a cache key
class StructureModel:
    """A linear beam model of a steel structure (frozen).

    nodes            (n,3)  node coordinates [m]
    elements         (e,2)  node indices of each element (i -> j = local x)
    element_section  (e,)   section name of each element (a key of ``sections``)
    vecxz            (e,3)  vector in the local x-z plane of each element (OpenSees geomTransf)
    sections         name -> Section
    material         the material (one for all elements)
    supports         ((node, (fx, fy, fz, frx, fry, frz)), ...): 1 = DOF fixed
    point_masses     ((node, mass [kg]), ...): translational lumped masses
    named_points     name -> ((node, ...), (weight, ...)): points as weighted node averages
    element_group    (e,)   part label of each element (e.g. 'mast', 'jib')
    track            the trolley track, or None
    """

    # sequences are accepted and stored as tuples (and arrays as read-only copies)
    nodes: np.ndarray
    elements: np.ndarray
    element_section: Sequence[str]
    vecxz: np.ndarray
    sections: Mapping[str, Section]
    _: KW_ONLY  # the rest by keyword
    material: Material = Q345
    supports: Sequence[tuple[int, Sequence[int]]] = ()
    point_masses: Sequence[tuple[int, float]] = ()
    named_points: Mapping[str, WeightedNodes] = field(default_factory=dict)
    element_group: Sequence[str] = ()
    track: Track | None = None
    name: str = "structure"
    point_mass_labels: Sequence[str] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _frozen(self.nodes, float))
        object.__setattr__(self, "elements", _frozen(self.elements, int))
        object.__setattr__(self, "vecxz", _frozen(self.vecxz, float))
        object.__setattr__(self, "element_section", tuple(self.element_section))
        object.__setattr__(self, "sections", dict(self.sections))  # a copy; treat as read-only
        object.__setattr__(
            self,
            "named_points",
            {
                k: (tuple(int(i) for i in v[0]), tuple(float(w) for w in v[1]))
                for k, v in dict(self.named_points).items()
            },
        )
        object.__setattr__(
            self, "supports", tuple((int(n), tuple(int(b) for b in f)) for n, f in self.supports)
        )
        object.__setattr__(
            self, "point_masses", tuple((int(n), float(m)) for n, m in self.point_masses)
        )
        grp = tuple(self.element_group) or ("structure",) * len(self.elements)
        object.__setattr__(self, "element_group", grp)
        n, e = len(self.nodes), len(self.elements)
        if self.nodes.ndim != 2 or self.nodes.shape[1] != 3:
            raise ValueError(f"nodes must be (n,3), got {self.nodes.shape}")
        if self.elements.shape != (e, 2) or (
            e and (self.elements.min() < 0 or self.elements.max() >= n)
        ):
            raise ValueError("elements must be (e,2) with node indices in [0, n)")
        if len(self.element_section) != e or self.vecxz.shape != (e, 3) or len(grp) != e:
            raise ValueError(
                "element_section, vecxz and element_group must have one entry per element"
            )
        missing = set(self.element_section) - set(self.sections)
        if missing:
            raise ValueError(f"element_section names not in sections: {sorted(missing)}")
        for nd, f in self.supports:
            if not (0 <= nd < n) or len(f) != 6:
                raise ValueError(f"bad support {nd}: {f}")
        for nd, m in self.point_masses:
            if not (0 <= nd < n) or m < 0:
                raise ValueError(f"bad point mass at node {nd}: {m}")

    # --- sizes and lookups -------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_elements(self) -> int:
        return len(self.elements)

    @property
    def ndof(self) -> int:
        return NDOF_NODE * len(self.nodes)

    def section_arrays(self) -> dict[str, np.ndarray]:
        """Per-element section properties (e,) arrays: A, Iy, Iz, J, Avy, Avz."""
        names = list(self.sections)
        idx = np.array([names.index(s) for s in self.element_section], int)
        out = {}
        for key in ("A", "Iy", "Iz", "J", "Avy", "Avz"):
            vals = np.array([getattr(self.sections[nm], key) for nm in names], float)
            out[key] = vals[idx] if len(idx) else np.zeros(0)
        return out

    def fixed_dofs(self) -> np.ndarray:
        """Sorted global indices of the supported DOFs."""
        d = [NDOF_NODE * n + k for n, f in self.supports for k in range(6) if f[k]]
        return np.unique(np.array(d, int))

    def free_dofs(self) -> np.ndarray:
        """Sorted global indices of the DOFs not supported."""
        return np.setdiff1d(np.arange(self.ndof), self.fixed_dofs())

    def point(self, name_or_index: PointRef) -> WeightedNodes:
        """(nodes, weights) of a named point, or of a node index."""
        if isinstance(name_or_index, (int, np.integer)):
            if not 0 <= int(name_or_index) < self.n_nodes:
                raise ValueError(f"node index {name_or_index} outside [0, {self.n_nodes})")
            return (int(name_or_index),), (1.0,)
        try:
            return self.named_points[name_or_index]
        except KeyError:
            raise ValueError(
                f"unknown point {name_or_index!r}; named points: {sorted(self.named_points)}"
            ) from None

    def point_position(self, name_or_index: PointRef) -> np.ndarray:
        """Undeformed position (3,) [m] of a named point or node."""
        nd, w = self.point(name_or_index)
        return np.asarray(w) @ self.nodes[list(nd)]

    def element_lengths(self) -> np.ndarray:
        """Element lengths (e,) [m]."""
        return np.linalg.norm(
            self.nodes[self.elements[:, 1]] - self.nodes[self.elements[:, 0]], axis=1
        )

    def total_mass(self) -> float:
        """Steel mass sum rho A L plus point masses [kg]."""
        return float(self.steel_mass() + sum(m for _, m in self.point_masses))

    def steel_mass(self) -> float:
        """Steel mass sum rho A L [kg] (without point masses)."""
        return float(
            self.material.rho * np.sum(self.section_arrays()["A"] * self.element_lengths())
        )

    def group_mass(self) -> dict[str, float]:
        """Steel mass per element group [kg]."""
        m = self.material.rho * self.section_arrays()["A"] * self.element_lengths()
        grp = np.array(self.element_group)
        return {g: float(m[grp == g].sum()) for g in dict.fromkeys(self.element_group)}
