"""Observables: what a run records of the crane, declared as outputs (as Exudyn's sensors).

An :class:`Observable` has a name and columns (each with its unit) and gives, for one
output instant (a :class:`Frame`: the crane model, the state and its coordinates split
once into structure and rope parts), its 3-vector (x, y, z); the recorder writes the
chosen components as time series of results.nc and timeseries.csv. Implementations:

* :class:`StructurePoint`: a node of the structure (a named point such as "jib_tip",
  or a node index): its displacement u = J (eta - eta_ref) [m] (J: the node's rows of
  Phi, eta_ref = eta_g for an as-built crane, else 0: ``ReducedStructure`` /
  ``AsBuilt.node_displacement``) or its velocity J eta_dot [m/s]. A rigid track does
  not move: 0.
* :class:`RopeHook`: the rope's bottom node (the hook): position [m] or velocity [m/s].
* :class:`RopePoint`: the rope's material point at material coordinate s [m]
  (docs/model.md §2: s = s_top(t) at the sheave, growing towards the hook): the
  element's cubic r(xi) = N(xi) q_e at xi = (s - s_1) / l, and its velocity
  v = N qd_e + (dN/ds_1 s_1' + dN/ds_2 s_2') q_e (``material_point_kinematics``); NaN
  while s is not in the free rope (above the sheave).

``observables(points, structure)`` builds them from the scenario's specs
(``cranedyn.scenario.outputs``); ``DEFAULT_POINTS`` there are the paper's outputs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, NamedTuple, Protocol

import numpy as np

from ..cable.element import material_point_kinematics
from ..scenario.outputs import DEFAULT_POINTS, RopePointSpec, StructurePointSpec
from ..structure.modal import ReducedStructure
from .as_built import AsBuilt

if TYPE_CHECKING:  # annotations only: system.crane does not import this module
    from ..integrate.dynamics import State
    from .crane import CraneModel

__all__ = [
    "Column",
    "Frame",
    "IdealPayload3D",
    "Observable",
    "RopeHook",
    "RopePoint",
    "SlewDrive",
    "SlewState",
    "StructurePoint",
    "Sway",
    "default_observables",
    "nearest_node",
    "observables",
    "slewing_observables",
]

_AXES = "xyz"
_UNITS = {"displacement": "m", "position": "m", "velocity": "m/s"}
_PREFIX = {"displacement": "d", "position": "", "velocity": "v"}


class Column(NamedTuple):
    """One recorded series: its name, unit, long name and component (0 x, 1 y, 2 z)."""

    name: str
    unit: str
    long_name: str
    component: int


class Frame(NamedTuple):
    """One output instant: the model, the state, and the state's coordinates split once
    (``model.split``) for all observables: eta, eta_dot (structure) and q, qd (rope).
    (A NamedTuple: made at every output, it must cost next to nothing.)"""

    model: CraneModel
    state: State
    eta: np.ndarray
    q: np.ndarray
    eta_dot: np.ndarray
    qd: np.ndarray

    @classmethod
    def of(cls, model: CraneModel, state: State) -> Frame:
        eta, q = model.split(state.q)
        eta_dot, qd = model.split(state.v)
        return cls(model, state, eta, q, eta_dot, qd)


class Observable(Protocol):
    """What the recorder asks of an output."""

    @property
    def name(self) -> str: ...

    @property
    def columns(self) -> tuple[Column, ...]: ...

    def __call__(self, frame: Frame) -> np.ndarray:
        """The observable's 3-vector (x, y, z) in its unit at this output."""
        ...


def _columns(name: str, quantity: str, components: str, what: str) -> tuple[Column, ...]:
    return tuple(
        Column(
            f"{name}_{_PREFIX[quantity]}{c}",
            _UNITS[quantity],
            f"{what} {quantity} {c}",
            _AXES.index(c),
        )
        for c in components
    )


@dataclass(frozen=True)
class StructurePoint:
    """A node of the structure (named point or index): displacement [m] from the
    reference state, or velocity [m/s]; see the module docstring."""

    name: str
    point: str | int
    quantity: Literal["displacement", "velocity"] = "displacement"
    components: str = "xyz"
    long_name: str = ""
    # the point's modal rows J (3, n) per structure, for the velocity (the last used)
    _rows: list = field(default_factory=list, init=False, repr=False, compare=False)

    @property
    def columns(self) -> tuple[Column, ...]:
        return _columns(self.name, self.quantity, self.components, self.long_name or self.name)

    def __call__(self, frame: Frame) -> np.ndarray:
        st = frame.model.parts.structure
        if not isinstance(st, (ReducedStructure, AsBuilt)):  # the rigid track: at rest
            return np.zeros(3)
        if self.quantity == "displacement":
            return np.asarray(st.node_displacement(self.point, frame.eta), float)
        if not (self._rows and self._rows[0] is st):
            self._rows[:] = [st, st.point_jacobian(self.point)[1]]
        return self._rows[1] @ frame.eta_dot


@dataclass(frozen=True)
class RopeHook:
    """The rope's bottom node (the hook): position [m] or velocity [m/s]."""

    name: str
    quantity: Literal["position", "velocity"] = "position"
    components: str = "xyz"
    long_name: str = ""

    @property
    def columns(self) -> tuple[Column, ...]:
        return _columns(self.name, self.quantity, self.components, self.long_name or self.name)

    def __call__(self, frame: Frame) -> np.ndarray:
        x = frame.q if self.quantity == "position" else frame.qd
        return frame.model.rope.positions(x)[-1]  # a view: the recorder copies the values


@dataclass(frozen=True)
class RopePoint:
    """The rope's material point at material coordinate s [m]: position [m] or
    velocity [m/s] (NaN while it is not in the free rope); see the module docstring."""

    name: str
    s: float
    quantity: Literal["position", "velocity"] = "position"
    components: str = "xyz"
    long_name: str = ""

    @property
    def columns(self) -> tuple[Column, ...]:
        return _columns(
            self.name, self.quantity, self.components, self.long_name or f"rope at s = {self.s} m"
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        rope = frame.model.rope
        s, sd, sdd, lengths = rope.material_state(frame.state.t)
        if not (s[0] <= self.s <= s[-1]):
            return np.full(3, np.nan)
        e = int(np.clip(np.searchsorted(s, self.s, side="right") - 1, 0, len(lengths) - 1))
        xi = (self.s - s[e]) / lengths[e]
        n = rope.n_nodes
        q = frame.q.reshape(n, 6)[e : e + 2].reshape(4, 3)
        v = frame.qd.reshape(n, 6)[e : e + 2].reshape(4, 3)
        r, rd, _ = material_point_kinematics(
            q, v, np.zeros((4, 3)), lengths[e], xi, sd[e], sd[e + 1], sdd[e], sdd[e + 1]
        )
        return np.asarray(r[0] if self.quantity == "position" else rd[0], float)


def nearest_node(structure: ReducedStructure | AsBuilt, xyz: Sequence[float]) -> int:
    """The index of the structure node nearest to xyz [m] (reference coordinates)."""
    nodes = np.asarray(structure.model.nodes, float)
    return int(np.argmin(np.linalg.norm(nodes - np.asarray(xyz, float), axis=1)))


def observables(
    points: Iterable[StructurePointSpec | RopePointSpec],
    structure: object = None,
) -> tuple[Observable, ...]:
    """The observables of the scenario's point specs (``[output] points``).

    structure: the run's (ReducedStructure, AsBuilt or RigidTrack), to resolve ``near``
    to a node and to check node names and indices now (ValueError naming the point);
    None or a rigid track: no check (a rigid track's points do not move)."""
    flexible = structure if isinstance(structure, (ReducedStructure, AsBuilt)) else None
    out: list[Observable] = []
    for p in points:
        if isinstance(p, StructurePointSpec):
            point: str | int
            if p.near is not None:
                if flexible is None:
                    point = 0  # the rigid track: every point stays at rest
                else:
                    point = nearest_node(flexible, p.near)
            else:
                assert p.node is not None
                point = p.node
                if flexible is not None:
                    try:
                        flexible.model.point(point)
                    except ValueError as err:
                        raise ValueError(f"[output] points: {p.name!r}: {err}") from None
            out.append(StructurePoint(p.name, point, p.quantity, p.components))
        elif p.hook:
            out.append(RopeHook(p.name, p.quantity, p.components))
        else:
            assert p.s is not None
            out.append(RopePoint(p.name, p.s, p.quantity, p.components))
    return tuple(out)


def default_observables() -> tuple[Observable, ...]:
    """The paper's outputs: hook position (payload_x, _y, _z), jib tip and cab
    displacements (jib_tip_dx, _dz, cab_dx, _dz)."""
    return tuple(observables(DEFAULT_POINTS))


# --- slewing (issue 13; docs/crane.md §7) ------------------------------------------------
@dataclass(frozen=True)
class SlewState:
    """The slew angle theta [rad], rate [rad/s] and acceleration [rad/s^2] of the law."""

    name: str = "slew"

    @property
    def columns(self) -> tuple[Column, ...]:
        return (
            Column("slew_angle", "rad", "slew angle about z (counter-clockwise from above)", 0),
            Column("slew_rate", "rad/s", "slew rate", 1),
            Column("slew_accel", "rad/s^2", "slew acceleration", 2),
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        sl = frame.model.slew_at(frame.state.t)
        return np.zeros(3) if sl is None else np.array(sl[:3])


@dataclass(frozen=True)
class SlewDrive:
    """The slewing drive's torque about z [N m] and power [W] (``CraneWorkspace.slew_torque``)."""

    name: str = "slew_drive"

    @property
    def columns(self) -> tuple[Column, ...]:
        return (
            Column("slew_torque", "N m", "slewing drive torque about z", 0),
            Column("slew_power", "W", "slewing drive power (torque x slew rate)", 1),
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        m, s = frame.model, frame.state
        sl = m.slew_at(s.t)
        if sl is None:
            return np.zeros(3)
        tau = m.slew_torque(s.t, s.q, s.v, s.lam, s.qdd)
        return np.array([tau, tau * sl[1], 0.0])


@dataclass(frozen=True)
class Sway:
    """The rope chord's (top node to hook) angle from the vertical [rad] in the vertical
    plane through the jib (radial, positive outwards) and normal to it (tangential,
    positive in the slewing direction): d = R_z(-theta) (r_hook - r_top),
    radial = atan2(d_x, -d_z), tangential = atan2(d_y, -d_z)."""

    name: str = "sway"

    @property
    def columns(self) -> tuple[Column, ...]:
        return (
            Column("sway_radial", "rad", "rope sway angle in the jib's vertical plane", 0),
            Column("sway_tangential", "rad", "rope sway angle normal to the jib's plane", 1),
        )

    def __call__(self, frame: Frame) -> np.ndarray:
        pos = frame.model.rope.positions(frame.q)
        d = pos[-1] - pos[0]
        sl = frame.model.slew_at(frame.state.t)
        if sl is not None:
            d = sl[3].T @ d
        return np.array([np.arctan2(d[0], -d[2]), np.arctan2(d[1], -d[2]), 0.0])


@dataclass(frozen=True)
class IdealPayload3D:
    """The ideal payload position [m] of a 3D path (``motion.paths3d``: ``position3d``)."""

    path: object
    name: str = "payload_ideal"

    @property
    def columns(self) -> tuple[Column, ...]:
        return _columns(self.name, "position", "xyz", "ideal payload")

    def __call__(self, frame: Frame) -> np.ndarray:
        return np.asarray(self.path.position3d(frame.state.t), float)  # type: ignore[attr-defined]


def slewing_observables(path: object) -> tuple[Observable, ...]:
    """What a slewing run records besides the planar outputs: slew angle, rate,
    acceleration, torque and power, radial and tangential sway, the ideal payload in 3D
    (of ``path``, a 3D path) and the jib tip's tangential displacement in the slewing
    frame (``jib_tip_dy``; jib_tip_dx, _dz are in the slewing frame too)."""
    return (
        SlewState(),
        SlewDrive(),
        Sway(),
        IdealPayload3D(path),
        StructurePoint("jib_tip", "jib_tip", "displacement", "y", "jib tip (slewing frame)"),
    )
