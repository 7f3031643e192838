"""3D linear two-node Timoshenko beam element (12 DOF), vectorised over elements.

DOF order per element: [ux1, uy1, uz1, rx1, ry1, rz1, ux2, uy2, uz2, rx2, ry2, rz2]
in the element's local axes (x along the element from node 1 to node 2). Units: SI
(N, m, rad, kg).

Local axes (OpenSees ``geomTransf`` convention): ``vecxz`` is any vector lying in the
local x-z plane, not parallel to x; local y = vecxz x x (normalised), z = x x y.

Stiffness (Przemieniecki 1968, "Theory of Matrix Structural Analysis", sec. 5.6),
exact for the linear Timoshenko beam with end loads. For bending in the local x-y
plane (dofs uy, rz; second moment Iz, shear area Avy) with shear parameter

    Phi_y = 12 E Iz / (G Avy L^2),      a = E Iz / ((1 + Phi_y) L^3),

    k[uy1,uy1] = 12 a          k[uy1,rz1] = 6 a L            k[uy1,uy2] = -12 a
    k[uy1,rz2] = 6 a L         k[rz1,rz1] = (4 + Phi_y) a L^2 k[rz1,rz2] = (2 - Phi_y) a L^2

and in the x-z plane (uz, ry; Iz -> Iy, Avy -> Avz) with the L-terms of opposite sign,
because a positive ry rotates +z towards -x (ry = -dw/dx). Axial EA/L, torsion GJ/L.

Consistent mass from the same (exact static) interpolation functions, with rotary
inertia (Przemieniecki sec. 11.6; Friedman & Kosmatka 1993); for the x-y plane,
with P = Phi_y, m = rho A L / (1 + P)^2, r = rho Iz / ((1 + P)^2 L):

  translational part m * [[ 13/35 + 7P/10 + P^2/3,  (11/210 + 11P/120 + P^2/24) L,  9/70 + 3P/10 + P^2/6, -(13/420 + 3P/40 + P^2/24) L ],
                          [ .,  (1/105 + P/60 + P^2/120) L^2,  (13/420 + 3P/40 + P^2/24) L, -(1/140 + P/60 + P^2/120) L^2 ],
                          [ .,  .,  13/35 + 7P/10 + P^2/3, -(11/210 + 11P/120 + P^2/24) L ],
                          [ .,  .,  .,  (1/105 + P/60 + P^2/120) L^2 ]]
  rotary part        r * [[ 6/5, (1/10 - P/2) L, -6/5, (1/10 - P/2) L ],
                          [ ., (2/15 + P/6 + P^2/3) L^2, -(1/10 - P/2) L, (-1/30 - P/6 + P^2/6) L^2 ],
                          [ ., ., 6/5, -(1/10 - P/2) L ],
                          [ ., ., ., (2/15 + P/6 + P^2/3) L^2 ]]

(order [v1, th1, v2, th2]); axial rho A L/6 [[2,1],[1,2]], torsion rho Ip L/6 [[2,1],[1,2]]
with Ip = Iy + Iz the polar moment. tests/structure/test_beam.py re-derives both
matrices by Gauss quadrature of the interpolation functions.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

# dof indices inside the 12-vector
_UX = (0, 6)
_RX = (3, 9)
_XY = (1, 5, 7, 11)  # uy1, rz1, uy2, rz2
_XZ = (2, 4, 8, 10)  # uz1, ry1, uz2, ry2


def local_axes(xi: np.ndarray, xj: np.ndarray, vecxz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lengths (e,) [m] and rotation matrices R (e,3,3) whose rows are local x, y, z.

    xi, xj: (e,3) end coordinates [m]; vecxz: (e,3) vector in the local x-z plane.
    Raises ValueError for a zero-length element or vecxz parallel to the element.
    """
    d = np.asarray(xj, float) - np.asarray(xi, float)
    L = np.linalg.norm(d, axis=1)
    if np.any(L <= 0):
        raise ValueError(f"zero-length element(s): {np.flatnonzero(L <= 0)[:10].tolist()}")
    ex = d / L[:, None]
    ey = np.cross(np.asarray(vecxz, float), ex)
    ny = np.linalg.norm(ey, axis=1)
    if np.any(ny < 1e-8 * np.linalg.norm(vecxz, axis=1)):
        raise ValueError(
            f"vecxz parallel to element axis: {np.flatnonzero(ny < 1e-8)[:10].tolist()}"
        )
    ey /= ny[:, None]
    ez = np.cross(ex, ey)
    return L, np.stack([ex, ey, ez], axis=1)


def transformation(R: np.ndarray) -> np.ndarray:
    """12x12 block-diagonal T (e,12,12) with u_local = T u_global."""
    e = R.shape[0]
    T = np.zeros((e, 12, 12))
    for b in range(4):
        T[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = R
    return T


def _bending_stiffness(EI, kGA, L, sign):
    """4x4 bending block (e,4,4) in order [v1, th1, v2, th2]; sign=-1 for the x-z plane."""
    P = 12 * EI / (kGA * L**2)
    a = EI / ((1 + P) * L**3)
    s = sign
    k = np.empty(L.shape + (4, 4))
    k[:, 0] = np.stack([12 * a, s * 6 * a * L, -12 * a, s * 6 * a * L], -1)
    k[:, 1] = np.stack([s * 6 * a * L, (4 + P) * a * L**2, -s * 6 * a * L, (2 - P) * a * L**2], -1)
    k[:, 2] = np.stack([-12 * a, -s * 6 * a * L, 12 * a, -s * 6 * a * L], -1)
    k[:, 3] = np.stack([s * 6 * a * L, (2 - P) * a * L**2, -s * 6 * a * L, (4 + P) * a * L**2], -1)
    return k


def _bending_mass(rhoA, rhoI, EI, kGA, L, sign):
    """4x4 consistent mass block (translational + rotary) in order [v1, th1, v2, th2]."""
    P = 12 * EI / (kGA * L**2)
    m = rhoA * L / (1 + P) ** 2
    r = rhoI / ((1 + P) ** 2 * L)
    s = sign
    m11 = 13 / 35 + 7 * P / 10 + P**2 / 3
    m12 = (11 / 210 + 11 * P / 120 + P**2 / 24) * L
    m13 = 9 / 70 + 3 * P / 10 + P**2 / 6
    m14 = (13 / 420 + 3 * P / 40 + P**2 / 24) * L
    m22 = (1 / 105 + P / 60 + P**2 / 120) * L**2
    m24 = (1 / 140 + P / 60 + P**2 / 120) * L**2
    r11 = 6 / 5 + 0 * P
    r12 = (1 / 10 - P / 2) * L
    r22 = (2 / 15 + P / 6 + P**2 / 3) * L**2
    r24 = (-1 / 30 - P / 6 + P**2 / 6) * L**2
    M = np.empty(L.shape + (4, 4))
    M[:, 0] = np.stack(
        [m * m11 + r * r11, s * (m * m12 + r * r12), m * m13 - r * r11, s * (-m * m14 + r * r12)],
        -1,
    )
    M[:, 1] = np.stack(
        [M[:, 0, 1], m * m22 + r * r22, s * (m * m14 - r * r12), -m * m24 + r * r24], -1
    )
    M[:, 2] = np.stack([M[:, 0, 2], M[:, 1, 2], m * m11 + r * r11, -s * (m * m12 + r * r12)], -1)
    M[:, 3] = np.stack([M[:, 0, 3], M[:, 1, 3], M[:, 2, 3], m * m22 + r * r22], -1)
    return M


def _place(out, block, idx):
    ii = np.asarray(idx)
    out[:, ii[:, None], ii[None, :]] += block


def local_stiffness(
    E: ArrayLike,
    G: ArrayLike,
    A: ArrayLike,
    Iy: ArrayLike,
    Iz: ArrayLike,
    J: ArrayLike,
    Avy: ArrayLike,
    Avz: ArrayLike,
    L: ArrayLike,
) -> np.ndarray:
    """Local Timoshenko stiffness matrices (e,12,12) [N/m, N, N m]; all inputs (e,) arrays, SI."""
    E, G, A, Iy, Iz, J, Avy, Avz, L = np.broadcast_arrays(
        *map(np.atleast_1d, (E, G, A, Iy, Iz, J, Avy, Avz, L))
    )
    k = np.zeros(L.shape + (12, 12))
    _place(k, (E * A / L)[:, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]]), _UX)
    _place(k, (G * J / L)[:, None, None] * np.array([[1.0, -1.0], [-1.0, 1.0]]), _RX)
    _place(k, _bending_stiffness(E * Iz, G * Avy, L, +1.0), _XY)
    _place(k, _bending_stiffness(E * Iy, G * Avz, L, -1.0), _XZ)
    return k


def local_mass(
    rho: ArrayLike,
    E: ArrayLike,
    G: ArrayLike,
    A: ArrayLike,
    Iy: ArrayLike,
    Iz: ArrayLike,
    Avy: ArrayLike,
    Avz: ArrayLike,
    L: ArrayLike,
) -> np.ndarray:
    """Local consistent mass matrices (e,12,12) [kg, kg m, kg m^2] with rotary inertia."""
    rho, E, G, A, Iy, Iz, Avy, Avz, L = np.broadcast_arrays(
        *map(np.atleast_1d, (rho, E, G, A, Iy, Iz, Avy, Avz, L))
    )
    m = np.zeros(L.shape + (12, 12))
    two = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6
    _place(m, (rho * A * L)[:, None, None] * two, _UX)
    _place(m, (rho * (Iy + Iz) * L)[:, None, None] * two, _RX)
    _place(m, _bending_mass(rho * A, rho * Iz, E * Iz, G * Avy, L, +1.0), _XY)
    _place(m, _bending_mass(rho * A, rho * Iy, E * Iy, G * Avz, L, -1.0), _XZ)
    return m


def to_global(k_local: np.ndarray, T: np.ndarray) -> np.ndarray:
    """T^T k T for each element (e,12,12)."""
    return np.einsum("eji,ejk,ekl->eil", T, k_local, T, optimize=True)


def _bending_geometric(L, P):
    """4x4 geometric stiffness per unit axial force, [v1, th1, v2, th2] order, x-y sign.

    G = int_0^L N'(x)^T N'(x) dx over the Timoshenko interpolation N of the transverse
    displacement v (the exact static shape functions used for the mass, shear parameter
    P = Phi); derived with SymPy in docs/structure.md ("Geometric stiffness"):

        g11 = (6/5 + 2P + P^2) / (L (1+P)^2)          g12 = 1 / (10 (1+P)^2)
        g22 = (2/15 + P/6 + P^2/12) L / (1+P)^2       g24 = -(1/30 + P/6 + P^2/12) L / (1+P)^2

    (Przemieniecki 1968, sec. 15.3; P = 0 gives the Euler-Bernoulli 1/(30L) [36 3L ...]).
    """
    d = (1 + P) ** 2
    g11 = (6 / 5 + 2 * P + P**2) / (L * d)
    g12 = 1 / (10 * d) + 0 * L
    g22 = (2 / 15 + P / 6 + P**2 / 12) * L / d
    g24 = -(1 / 30 + P / 6 + P**2 / 12) * L / d
    g = np.empty(L.shape + (4, 4))
    g[:, 0] = np.stack([g11, g12, -g11, g12], -1)
    g[:, 1] = np.stack([g12, g22, -g12, g24], -1)
    g[:, 2] = np.stack([-g11, -g12, g11, -g12], -1)
    g[:, 3] = np.stack([g12, g24, -g12, g22], -1)
    return g


def local_geometric_stiffness(
    N: ArrayLike,
    E: ArrayLike,
    G: ArrayLike,
    A: ArrayLike,
    Iy: ArrayLike,
    Iz: ArrayLike,
    Avy: ArrayLike,
    Avz: ArrayLike,
    L: ArrayLike,
    *,
    kind: str = "consistent",
) -> np.ndarray:
    """Local geometric stiffness matrices (e,12,12) [N/m, N, N m] for axial forces N (e,) [N].

    N > 0 in tension (stiffening), N < 0 in compression (softening). The element's
    second-order stiffness is k + k_G (docs/structure.md, "Geometric stiffness"):

    * ``kind="consistent"``: for each bending plane N * G with G of ``_bending_geometric``
      (the x-z plane with the L-terms of opposite sign, as in ``local_stiffness``), and
      the Wagner torsion term N Ip / (A L) [[1, -1], [-1, 1]] on rx (Ip = Iy + Iz);
    * ``kind="pdelta"``: the chord-rotation ("string") term N / L [[1, -1], [-1, 1]] on
      the transverse translations only -- the P-Delta transformation of OpenSees, which
      leaves out the curvature of the member between its ends (P-delta).

    The axial DOFs get nothing: a second-order term in the axial strain is of higher order.
    """
    N, E, G, A, Iy, Iz, Avy, Avz, L = np.broadcast_arrays(
        *map(np.atleast_1d, (N, E, G, A, Iy, Iz, Avy, Avz, L))
    )
    kg = np.zeros(L.shape + (12, 12))
    two = np.array([[1.0, -1.0], [-1.0, 1.0]])
    if kind == "pdelta":
        s = (N / L)[:, None, None] * two
        _place(kg, s, (1, 7))
        _place(kg, s, (2, 8))
        return kg
    if kind != "consistent":
        raise ValueError(f"kind must be 'consistent' or 'pdelta', got {kind!r}")
    Py = 12 * E * Iz / (G * Avy * L**2)
    Pz = 12 * E * Iy / (G * Avz * L**2)
    gy = _bending_geometric(L, Py)
    gz = _bending_geometric(L, Pz)
    flip = np.array([1.0, -1.0, 1.0, -1.0])  # ry = -dw/dx: the L-terms change sign
    gz = gz * flip[:, None] * flip[None, :]
    _place(kg, N[:, None, None] * gy, _XY)
    _place(kg, N[:, None, None] * gz, _XZ)
    _place(kg, (N * (Iy + Iz) / (A * L))[:, None, None] * two, _RX)
    return kg
