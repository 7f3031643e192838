"""Aerodynamic drag on the rope (cross-flow principle) and on the hook (docs/wind.md).

Relative velocity of the air past a material point of the rope, with the wind V(t, r)
and the material velocity of the (possibly sliding) rope,

    w = V(t, r) - v_m,   v_m = S qd + (dS/ds1 s1d + dS/ds2 s2d) q,   r = S q,

split along the rope's tangent t = a/|a| (a = r' = S' q): alpha = w.t, w_t = alpha t,
w_n = w - alpha t. Force per unit stretched length (Cdn on the projected width d, Cdt on
the wetted perimeter pi d):

    f = c_n |w_n| w_n + c_t |alpha| alpha t,   c_n = rho Cdn d / 2,  c_t = rho Cdt pi d / 2,

so per unit unstretched length g = |a| f, and the generalised force on the element's
nodal vectors is Q_k = l ∫ N_k g dxi (Gauss rule). Tangents, with P = I - t t^T:

    dg/dw = |a| [c_n (|w_n| P + w_n w_n^T / |w_n|) + 2 c_t |alpha| t t^T]
    dg/da = h t^T + (dh/dt) P,   h = f,
    dh/dt = -c_n [alpha w_n w_n^T / |w_n| + |w_n| (t w^T + alpha I)]
            + c_t [2 |alpha| t w^T + |alpha| alpha I]
    dw/dq_j = (dV/dz) e_z^T N_j - C_j I  (C_j: the convective coefficient dN_j/ds . sd),
    dw/dqd_j = -N_j I,   da/dq_j = N'_j I.

Hook (a point): f_h = c_A |w| w, c_A = rho CdA / 2, w = V(r_h) - v_h,
df_h/dw = c_A (|w| I + w w^T / |w|).

The drag is an external load: it enters the force vector F = Q_int - Q_ext with a minus
sign, scaled by the load factor like gravity (statics ramps both).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import njit

from . import _generated as gen

# t [s], points (n, 3) [m] -> wind velocity V (n, 3) [m/s] and dV/dz (n, 3) [1/s]
WindSampler = Callable[[float, np.ndarray], tuple[np.ndarray, np.ndarray]]

RHO_AIR = 1.25  # kg/m^3, EN 13001-2 / FEM 1.001 design air density


@dataclass(frozen=True)
class RopeAero:
    """Aerodynamics of a rope and its hook: air density rho [kg/m^3], normal and
    tangential drag coefficients Cdn, Cdt [-] on the diameter d [m], the hook's drag
    area CdA [m^2] on node ``hook_node`` (None: no hook drag), the wind (a
    ``WindSampler``; e.g. ``cranedyn.wind.WindField.velocity``; None: still air) and the
    Gauss points per element."""

    d: float
    wind: WindSampler | None = None
    rho: float = RHO_AIR
    Cdn: float = 1.2
    Cdt: float = 0.01
    hook_CdA: float = 0.0
    hook_node: int | None = -1
    n_gauss: int = 5

    def __post_init__(self) -> None:
        for name in ("d", "rho", "Cdn", "Cdt", "hook_CdA"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        if self.n_gauss < 1:
            raise ValueError(f"n_gauss must be >= 1, got {self.n_gauss}")

    @property
    def cn(self) -> float:
        """c_n = rho Cdn d / 2 [kg/m^2]."""
        return 0.5 * self.rho * self.Cdn * self.d

    @property
    def ct(self) -> float:
        """c_t = rho Cdt pi d / 2 [kg/m^2]."""
        return 0.5 * self.rho * self.Cdt * np.pi * self.d

    @property
    def cA(self) -> float:
        """c_A = rho CdA / 2 [kg/m]."""
        return 0.5 * self.rho * self.hook_CdA

    def sample(self, t: float, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """V, dV/dz at points (n, 3) (zeros in still air)."""
        pts = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        if self.wind is None:
            z = np.zeros_like(pts)
            return z, z.copy()
        V, dV = self.wind(t, pts)
        return np.ascontiguousarray(V, dtype=float), np.ascontiguousarray(dV, dtype=float)


@dataclass(frozen=True)
class DragShapes:
    """Shape functions at the drag's Gauss points of every element: N, N' (ne, ng, 4),
    the convective coefficients Cn = dN/ds1 s1d + dN/ds2 s2d (ne, ng, 4) [1/s] and
    the weights l w (ne, ng) [m]."""

    N: np.ndarray
    Na: np.ndarray
    Cn: np.ndarray
    wl: np.ndarray

    @classmethod
    def of(cls, l: np.ndarray, s1d: np.ndarray, s2d: np.ndarray, n_gauss: int) -> DragShapes:
        """The shapes of elements of lengths l (ne,) [m] with end rates s1d, s2d [m/s]."""
        from .element import gauss_rule

        xi, w = gauss_rule(n_gauss)
        X, L = xi[None, :], l[:, None]
        N = np.ascontiguousarray(gen.shape_N(X, L))
        Na = np.ascontiguousarray(gen.shape_N_p(X, L))
        Cn = np.ascontiguousarray(
            gen.shape_dN_ds1(X, L) * s1d[:, None, None]
            + gen.shape_dN_ds2(X, L) * s2d[:, None, None]
        )
        return cls(N, Na, Cn, np.ascontiguousarray(w[None, :] * L))

    def points(self, qe: np.ndarray) -> np.ndarray:
        """Positions of the Gauss points (ne, ng, 3) [m]."""
        return np.einsum("egk,eki->egi", self.N, qe)


@njit(cache=True)
def _rope_drag_kernel(qe, ve, N, Na, Cn, wl, V, dV, cn, ct, lf, tangent, Q, K, C, P):
    """Accumulate -lf Q_drag into Q (ne, 4, 3), its tangents -lf dQ/dq, -lf dQ/dqd into
    K, C (ne, 12, 12) when ``tangent``, and the drag's power on the material into P[0]
    [W] (module docstring)."""
    ne, ng = wl.shape
    a = np.empty(3)
    vm = np.empty(3)
    w = np.empty(3)
    t = np.empty(3)
    wn = np.empty(3)
    g = np.empty(3)
    Gw = np.empty((3, 3))
    Ga = np.empty((3, 3))
    Ht = np.empty((3, 3))
    Pm = np.empty((3, 3))
    Gq = np.empty((3, 3))
    for el in range(ne):
        for p in range(ng):
            for i in range(3):
                a[i] = 0.0
                vm[i] = 0.0
                for k in range(4):
                    a[i] += Na[el, p, k] * qe[el, k, i]
                    vm[i] += N[el, p, k] * ve[el, k, i] + Cn[el, p, k] * qe[el, k, i]
                w[i] = V[el, p, i] - vm[i]
            na = np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
            for i in range(3):
                t[i] = a[i] / na
            al = w[0] * t[0] + w[1] * t[1] + w[2] * t[2]
            for i in range(3):
                wn[i] = w[i] - al * t[i]
            nwn = np.sqrt(wn[0] * wn[0] + wn[1] * wn[1] + wn[2] * wn[2])
            aal = abs(al)
            for i in range(3):
                g[i] = na * (cn * nwn * wn[i] + ct * aal * al * t[i])
            wgt = lf * wl[el, p]
            for k in range(4):
                for i in range(3):
                    Q[el, k, i] -= wgt * N[el, p, k] * g[i]
            P[0] += wl[el, p] * (g[0] * vm[0] + g[1] * vm[1] + g[2] * vm[2])
            if not tangent:
                continue
            inv = 1.0 / nwn if nwn > 0.0 else 0.0
            for i in range(3):
                for j in range(3):
                    Pm[i, j] = (1.0 if i == j else 0.0) - t[i] * t[j]
            for i in range(3):
                for j in range(3):
                    Gw[i, j] = na * (
                        cn * (nwn * Pm[i, j] + wn[i] * wn[j] * inv) + 2.0 * ct * aal * t[i] * t[j]
                    )
                    Ht[i, j] = -cn * (al * wn[i] * wn[j] * inv + nwn * t[i] * w[j]) + ct * (
                        2.0 * aal * t[i] * w[j]
                    )
                Ht[i, i] += -cn * nwn * al + ct * aal * al
            for i in range(3):  # Ga = h t^T + Ht P  (h = g / na)
                for j in range(3):
                    s = g[i] / na * t[j]
                    for m in range(3):
                        s += Ht[i, m] * Pm[m, j]
                    Ga[i, j] = s
            for i in range(3):  # Gq = Gw (dV/dz) e_z^T: only the z column
                for j in range(3):
                    Gq[i, j] = 0.0
                for m in range(3):
                    Gq[i, 2] += Gw[i, m] * dV[el, p, m]
            for k in range(4):
                for j in range(4):
                    nn = wgt * N[el, p, k] * N[el, p, j]
                    nc = wgt * N[el, p, k] * Cn[el, p, j]
                    na_ = wgt * N[el, p, k] * Na[el, p, j]
                    for i in range(3):
                        for m in range(3):
                            K[el, 3 * k + i, 3 * j + m] -= (
                                nn * Gq[i, m] - nc * Gw[i, m] + na_ * Ga[i, m]
                            )
                            C[el, 3 * k + i, 3 * j + m] += nn * Gw[i, m]


@njit(cache=True)
def _point_drag(w, dV, cA, lf, F, Kb, Cb):
    """F (3,) += -lf c_A |w| w; Kb, Cb (3, 3) += -lf df/dw (dV/dz) e_z^T, +lf df/dw.
    Returns the force c_A |w| w's factor |w| (for the power)."""
    nw = np.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    inv = 1.0 / nw if nw > 0.0 else 0.0
    for i in range(3):
        F[i] -= lf * cA * nw * w[i]
    for i in range(3):
        for j in range(3):
            D = cA * ((nw if i == j else 0.0) + w[i] * w[j] * inv)
            Cb[i, j] += lf * D
            Kb[i, 2] -= lf * D * dV[j]
    return nw


def rope_drag(
    aero: RopeAero,
    t: float,
    qe: np.ndarray,
    ve: np.ndarray,
    shapes: DragShapes,
    load_factor: float,
    Q: np.ndarray,
    K: np.ndarray | None,
    C: np.ndarray | None,
) -> float:
    """Add the rope's drag (-load_factor Q_drag) to the element forces Q (ne, 4, 3) [N]
    and its tangents to K, C (ne, 12, 12) when given (both or neither); returns the
    drag's power on the rope's material [W] (at load factor 1)."""
    pts = shapes.points(qe)
    ne, ng = shapes.wl.shape
    V, dV = aero.sample(t, pts.reshape(-1, 3))
    tangent = K is not None and C is not None
    empty = np.zeros((0, 12, 12))
    P = np.zeros(1)
    _rope_drag_kernel(
        qe, ve, shapes.N, shapes.Na, shapes.Cn, shapes.wl,
        V.reshape(ne, ng, 3), dV.reshape(ne, ng, 3), aero.cn, aero.ct, float(load_factor),
        tangent, Q, K if tangent else empty, C if tangent else empty, P,
    )  # fmt: skip
    return float(P[0])


def hook_drag(
    aero: RopeAero, t: float, r: np.ndarray, v: np.ndarray, load_factor: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The hook's drag as contributions (F, K, C) of its node: F (3,) = -lf f_h [N],
    K (3, 3) [N/m], C (3, 3) [N s/m]; and the drag's power f_h . v [W] (lf = 1)."""
    V, dV = aero.sample(t, np.asarray(r, float).reshape(1, 3))
    w = V[0] - np.asarray(v, float)
    F = np.zeros(3)
    Kb = np.zeros((3, 3))
    Cb = np.zeros((3, 3))
    nw = _point_drag(w, dV[0], aero.cA, float(load_factor), F, Kb, Cb)
    return F, Kb, Cb, float(aero.cA * nw * w @ v)
