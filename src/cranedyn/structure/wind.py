"""Wind load on the lattice members of the structure (EN 13001-2 / FEM 1.001 style) and
its projection onto the reduced model (docs/wind.md, "Wind on the structure").

Every member (beam element) of length L, axis e, projected width D (``projected_width``)
and mid-height z gets, for a horizontal wind of direction d = (cos b, sin b, 0) in the
structure's frame (b = the wind direction minus the slew angle),

    F = q(z) c_f D L sin^2(theta) eta d,   q = rho U(z)^2 / 2,   sin^2 theta = 1 - (e.d)^2,

the EN 13001-2 rule for wind inclined to a member's axis (the force in the wind's
direction from the normal component), lumped half to each end node. c_f: the force
coefficient of the member's shape and aerodynamic slenderness L/D (``force_coefficient``,
FEM 1.001 Table T.2.2.2.1, values below); eta: the shielding factor of the leeward frame
of a lattice part (``shielding_factor``, FEM 1.001 Table T.2.2.2.3, by spacing ratio a/b
and solidity ratio phi; 1 for the windward frame).

Reduced model: ``with_wind_correction(reduced, loads, K, M)`` adds the static responses
K^-1 f of given load vectors to the basis (Gram-Schmidt in the M inner product and
Rayleigh-Ritz, as ``modal.reduce`` does for the track loads), so that the reduced static
response Phi diag(omega^-2) Phi^T f equals the full model's K^-1 f for any load in their
span: for the wind loads of a set of directions b_j, exactly at those directions.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from .assembly import gravity_load
from .modal import ReducedStructure, with_static_responses
from .model import NDOF_NODE, StructureModel

if TYPE_CHECKING:  # (typing only: cranedyn.wind imports system, which imports structure)
    from ..wind import WindField

RHO_AIR = 1.25  # kg/m^3 (EN 13001-2)

# FEM 1.001 Table T.2.2.2.1: force coefficients by aerodynamic slenderness l/b
SLENDERNESS = np.array([5.0, 10.0, 20.0, 30.0, 40.0, 50.0])
CF_FLAT = np.array([1.30, 1.35, 1.60, 1.65, 1.70, 1.90])  # rolled sections, boxes, angles
CF_ROUND_SUB = np.array([0.75, 0.80, 0.90, 0.95, 1.00, 1.10])  # circular, D U < 6 m^2/s
CF_ROUND_SUPER = np.array([0.60, 0.65, 0.70, 0.70, 0.75, 0.80])  # circular, D U >= 6 m^2/s
# FEM 1.001 Table T.2.2.2.3: shielding factor eta by spacing ratio a/b (rows) and
# solidity ratio phi (columns)
SPACING = np.array([0.5, 1.0, 2.0, 4.0, 5.0, 6.0])
SOLIDITY = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
ETA = np.array(
    [
        [0.75, 0.40, 0.32, 0.21, 0.15, 0.10],
        [0.92, 0.75, 0.59, 0.43, 0.25, 0.10],
        [0.95, 0.80, 0.63, 0.50, 0.33, 0.20],
        [1.00, 0.88, 0.76, 0.66, 0.55, 0.45],
        [1.00, 0.95, 0.88, 0.81, 0.75, 0.68],
        [1.00, 1.00, 1.00, 1.00, 1.00, 1.00],
    ]
)
# lattice parts and their axes: members of a part shield each other across the wind
PART_AXES = {"mast": (0.0, 0.0, 1.0), "jib": (1.0, 0.0, 0.0), "counter_jib": (1.0, 0.0, 0.0)}


def projected_width(kind: str, dims: tuple) -> float:
    """D [m]: the outer diameter (chs, solid_round), the depth h (box), the leg b (angle)."""
    return float(dims[0])


def force_coefficient(kind: str, slenderness: float, DU: float) -> float:
    """c_f [-] of a member of section kind at slenderness L/D and D U [m^2/s]."""
    s = float(np.clip(slenderness, SLENDERNESS[0], SLENDERNESS[-1]))
    if kind in ("chs", "solid_round"):
        table = CF_ROUND_SUB if DU < 6.0 else CF_ROUND_SUPER
    else:
        table = CF_FLAT
    return float(np.interp(s, SLENDERNESS, table))


def shielding_factor(spacing: float, solidity: float) -> float:
    """eta [-] (bilinear in the table; clamped at its edges)."""
    a = float(np.clip(spacing, SPACING[0], SPACING[-1]))
    p = float(np.clip(solidity, SOLIDITY[0], SOLIDITY[-1]))
    col = np.array([np.interp(p, SOLIDITY, row) for row in ETA])
    return float(np.interp(a, SPACING, col))


def member_coefficients(
    model: StructureModel,
    U: np.ndarray,
    direction: float,
    rho: float = RHO_AIR,
    shielding: bool = True,
) -> np.ndarray:
    """k (e,) [N s^2/m^2]: each member's force along the wind per squared speed,
    rho c_f D L sin^2(theta) eta / 2 (module docstring), with c_f of D U at the members'
    speeds U (e,) [m/s] (the round members' Reynolds switch) and the direction [rad] in
    the structure's frame."""
    X = model.nodes
    el = model.elements
    d = np.array([np.cos(direction), np.sin(direction), 0.0])
    xi, xj = X[el[:, 0]], X[el[:, 1]]
    Lv = xj - xi
    L = np.linalg.norm(Lv, axis=1)
    e = Lv / L[:, None]
    mid = 0.5 * (xi + xj)
    sin2 = 1.0 - (e @ d) ** 2
    D = np.array(
        [
            projected_width(model.sections[s].kind, model.sections[s].dims)
            for s in model.element_section
        ]
    )
    kinds = [model.sections[s].kind for s in model.element_section]
    cf = np.array([force_coefficient(k, li / di, di * ui) for k, li, di, ui in zip(kinds, L, D, U)])
    eta = np.ones(len(el))
    if shielding:
        groups = np.asarray(model.element_group)
        for part, axis in PART_AXES.items():
            sel = groups == part
            if not sel.any():
                continue
            a = np.asarray(axis)
            dp = d - (d @ a) * a  # the wind across the part's axis
            if np.linalg.norm(dp) < 0.3:  # along the part: no frame behind a frame
                continue
            dp /= np.linalg.norm(dp)
            side = np.cross(a, dp)  # in the frames' plane, normal to the axis
            nodes = np.unique(el[sel])
            c = X[nodes].mean(axis=0)
            depth = np.ptp(X[nodes] @ dp)  # frame spacing a
            width = np.ptp(X[nodes] @ side)  # frame width b
            length = np.ptp(X[nodes] @ a)
            off = (mid[sel] - c) @ dp
            front = off < -0.25 * depth
            rear = off > 0.25 * depth
            area = np.sum((D * L * np.sqrt(sin2))[sel][front])  # windward frame's members
            phi = area / max(width * length, 1e-12)
            eta_rear = shielding_factor(depth / max(width, 1e-12), phi)
            idx = np.flatnonzero(sel)[rear]
            eta[idx] = eta_rear
    return 0.5 * rho * cf * D * L * sin2 * eta


def member_heights(model: StructureModel) -> np.ndarray:
    """The members' mid-heights z (e,) [m]."""
    X, el = model.nodes, model.elements
    return 0.5 * (X[el[:, 0], 2] + X[el[:, 1], 2])


def member_wind_load(
    model: StructureModel,
    speed: Callable[[np.ndarray], np.ndarray],
    direction: float,
    rho: float = RHO_AIR,
    shielding: bool = True,
) -> np.ndarray:
    """The wind load vector (ndof,) [N] of the module docstring for the mean speed
    profile speed(z) [m/s] (z [m] from the ground) and direction [rad] in the
    structure's frame."""
    el = model.elements
    d = np.array([np.cos(direction), np.sin(direction), 0.0])
    U = np.asarray(speed(member_heights(model)), float)
    F = member_coefficients(model, U, direction, rho, shielding) * U**2  # (e,) [N]
    f = np.zeros(model.ndof)
    for k in (0, 1):
        for i in range(3):
            np.add.at(f, NDOF_NODE * el[:, k] + i, 0.5 * F * d[i])
    return f


class StructureWind:
    """The structure's wind load in a run, in modal coordinates (docs/wind.md, "Wind on
    the structure in the time loop").

    With the along-wind speed u_m(t) of the field at each member's mid-height z_m (mean
    profile x U_ref(t) + gust + the turbulence's u' at z_m, ``WindField.components``) and
    the members' coefficients k_m(b) (``member_coefficients``: c_f of the mean speed at
    z_m, frozen), the load of ``member_wind_load`` is f(t) = sum_m k_m u_m |u_m| d(b) lumped
    half to each end node, and its modal force

        Phi^T f = (cos b Px + sin b Py)^T (k(b) * u |u|),   Px = (Phi_x(i) + Phi_x(j)) / 2,

    Px, Py (e, n) the end nodes' mean translations of the basis. b = beta - theta (the
    wind's direction in the structure's frame at slew angle theta). The lateral and
    vertical turbulence (v', w') are not in the member load (the direction is the mean
    wind's).

    model: StructureModel; Phi (ndof, n) the crane's basis; field: cranedyn.wind.WindField;
    rho [kg/m^3]; speed(z) [m/s]: the members' speeds for c_f (default the mean profile).
    """

    def __init__(
        self,
        model: StructureModel,
        Phi: np.ndarray,
        field: WindField,
        rho: float = RHO_AIR,
        shielding: bool = True,
        speed: Callable[[np.ndarray], np.ndarray] | None = None,
    ):
        el = model.elements
        Phi = np.asarray(Phi, float)
        self.model, self.field, self.rho, self.shielding = model, field, rho, shielding
        self.z = member_heights(model)
        self.Px = 0.5 * (Phi[NDOF_NODE * el[:, 0]] + Phi[NDOF_NODE * el[:, 1]])
        self.Py = 0.5 * (Phi[NDOF_NODE * el[:, 0] + 1] + Phi[NDOF_NODE * el[:, 1] + 1])
        # the speeds of c_f's Reynolds switch: speed(z) [m/s], default the mean profile
        self.U_mean = np.asarray((speed or field.profile.speed_at)(self.z), float)
        self._k: tuple = (None, None)  # (b, k(b)): the last direction's coefficients

    def coefficients(self, b: float) -> np.ndarray:
        """k(b) (e,) [N s^2/m^2] (memoised for the last b)."""
        if self._k[0] != b:
            self._k = (b, member_coefficients(self.model, self.U_mean, b, self.rho, self.shielding))
        return self._k[1]

    def member_forces(self, t: float, theta: float = 0.0) -> np.ndarray:
        """Each member's force along the wind (e,) [N] at t [s], slew angle theta [rad]."""
        b = float(self.field.direction) - theta
        u = self.field.components(t, self.z)[0][:, 0]
        return self.coefficients(b) * u * np.abs(u)

    def modal_force(self, t: float, theta: float = 0.0) -> np.ndarray:
        """Phi^T f(t) (n,) [N m/(m sqrt(kg))]: the load's modal force."""
        b = float(self.field.direction) - theta
        w = self.member_forces(t, theta)
        return np.cos(b) * (self.Px.T @ w) + np.sin(b) * (self.Py.T @ w)

    def resultant(self, t: float, theta: float = 0.0) -> np.ndarray:
        """The load's resultant (3,) [N] in the inertial frame: along the mean wind e."""
        beta = float(self.field.direction)
        return float(np.sum(self.member_forces(t, theta))) * np.array(
            [np.cos(beta), np.sin(beta), 0.0]
        )


def with_wind_correction(
    reduced: ReducedStructure,
    loads: np.ndarray,
    K: sp.spmatrix,
    M: sp.spmatrix,
    rank_tol: float = 1e-9,
) -> ReducedStructure:
    """``reduced`` with the static responses of ``loads`` (ndof, s) [N] added to its
    basis (module docstring); modes, damping ratio and gravity load as before."""
    model = reduced.model
    Phi, omega = with_static_responses(model, np.asarray(reduced.Phi), loads, K, M, rank_tol)
    Phi.setflags(write=False)
    zeta = np.full(len(omega), float(reduced.zeta[0]))
    fgrav = gravity_load(model, reduced.g, M=M)
    return ReducedStructure(model, Phi, omega, zeta, Phi.T @ fgrav, reduced.n_modes, reduced.g)


def wind_loads(
    model: StructureModel,
    speed: Callable[[np.ndarray], np.ndarray],
    directions: Sequence[float],
    rho: float = RHO_AIR,
) -> np.ndarray:
    """The load vectors (ndof, len(directions)) [N] of ``member_wind_load``."""
    return np.column_stack([member_wind_load(model, speed, b, rho) for b in directions])
