"""Cross-section properties of the beam members (SI units: m, m^2, m^4).

Every section is described in its *principal* local axes (y, z) with the origin at the
centroid, as the beam element expects: ``Iy`` is the second moment about the local y
axis (bending in the local x-z plane), ``Iz`` about the local z axis; ``Avy`` and
``Avz`` are the effective shear areas for shear forces along y and z (``kappa * A``).
The shear centre is taken at the centroid (exact for the doubly symmetric sections;
for the angle the offset of the shear centre to the heel is neglected, as is usual in
lattice-crane models where the angle carries mostly axial force).

``points`` are the stress-recovery points (y, z) [m] on the section outline, and
``torsion_modulus`` W_t [m^3] gives the peak shear stress due to torsion,
tau_T = T / W_t (see stress.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Section:
    """Properties of one cross-section in principal axes.

    kind              'chs' | 'solid_round' | 'box' | 'angle'
    dims              the defining dimensions [m] (documented per constructor)
    A                 area [m^2]
    Iy, Iz            second moments about local y and z [m^4]
    J                 St-Venant torsion constant [m^4]
    Avy, Avz          shear areas for shear along y and z [m^2]
    points            (k, 2) stress-recovery points (y, z) [m]
    torsion_modulus   W_t [m^3], tau_max = T / W_t
    """

    name: str
    kind: str
    dims: tuple
    A: float
    Iy: float
    Iz: float
    J: float
    Avy: float
    Avz: float
    points: tuple = field(repr=False, default=())
    torsion_modulus: float = 0.0

    @property
    def Ip(self) -> float:
        """Polar second moment about the centroid, Iy + Iz [m^4] (rotary inertia in torsion)."""
        return self.Iy + self.Iz

    def mass_per_length(self, rho: float) -> float:
        """Mass per unit length rho * A [kg/m]."""
        return rho * self.A

    def as_dict(self) -> dict:
        """The JSON-schema view {A, Iy, Iz, J, Avy, Avz} (SI)."""
        return {k: float(getattr(self, k)) for k in ("A", "Iy", "Iz", "J", "Avy", "Avz")}


def _ring_points(r: float, n: int = 8) -> tuple:
    t = 2.0 * np.pi * np.arange(n) / n
    return tuple((float(r * np.cos(a)), float(r * np.sin(a))) for a in t)


def circular_hollow(name: str, D: float, t: float, nu: float = 0.3) -> Section:
    """Circular hollow section (tube) of outer diameter D and wall thickness t [m].

    A = pi/4 (D^2 - d^2), I = pi/64 (D^4 - d^4), J = 2 I (exact for a circular tube).
    Shear coefficient from Cowper (1966) for a hollow circle, m = d / D:
        kappa = 6 (1+nu)(1+m^2)^2 / ((7+6nu)(1+m^2)^2 + (20+12nu) m^2)
    """
    if not (0 < t <= D / 2):
        raise ValueError(f"circular_hollow {name!r}: need 0 < t <= D/2, got D={D}, t={t}")
    d = D - 2 * t
    A = np.pi / 4 * (D**2 - d**2)
    I = np.pi / 64 * (D**4 - d**4)
    m = d / D
    kappa = (
        6 * (1 + nu) * (1 + m**2) ** 2 / ((7 + 6 * nu) * (1 + m**2) ** 2 + (20 + 12 * nu) * m**2)
    )
    return Section(
        name,
        "chs",
        (D, t),
        A,
        I,
        I,
        2 * I,
        kappa * A,
        kappa * A,
        _ring_points(D / 2),
        torsion_modulus=4 * I / D,
    )  # J / (D/2), J = 2I


def solid_round(name: str, D: float, nu: float = 0.3) -> Section:
    """Solid round bar of diameter D [m].

    A = pi D^2/4, I = pi D^4/64, J = pi D^4/32; Cowper's kappa = 6(1+nu)/(7+6nu).
    """
    if not D > 0:
        raise ValueError(f"solid_round {name!r}: need D > 0, got {D}")
    A = np.pi * D**2 / 4
    I = np.pi * D**4 / 64
    kappa = 6 * (1 + nu) / (7 + 6 * nu)
    return Section(
        name,
        "solid_round",
        (D,),
        A,
        I,
        I,
        2 * I,
        kappa * A,
        kappa * A,
        _ring_points(D / 2),
        torsion_modulus=np.pi * D**3 / 16,
    )


def box(name: str, h: float, b: float, tw: float, tf: float | None = None) -> Section:
    """Rectangular hollow (box) section [m].

    h   outer depth along local z, b outer width along local y,
    tw  thickness of the two webs (the walls parallel to z), tf of the two flanges
        (walls parallel to y; default tw).

    Iy = (b h^3 - (b-2tw)(h-2tf)^3)/12,  Iz = (h b^3 - (h-2tf)(b-2tw)^3)/12.
    Torsion (Bredt, thin-walled closed): J = 4 Am^2 / (2 (b-tw)/tf + 2 (h-tf)/tw),
    Am = (b-tw)(h-tf) the area enclosed by the wall mid-line; tau_T = T/(2 Am t_min).
    Shear areas after EN 1993-1-1 6.2.6(3)(c), generalised to unequal walls:
    Avz = A h/(b+h) (load parallel to the depth), Avy = A b/(b+h).
    """
    tf = tw if tf is None else tf
    if not (0 < tw < b / 2 and 0 < tf < h / 2):
        raise ValueError(f"box {name!r}: need 0 < tw < b/2 and 0 < tf < h/2")
    bi, hi = b - 2 * tw, h - 2 * tf
    A = b * h - bi * hi
    Iy = (b * h**3 - bi * hi**3) / 12
    Iz = (h * b**3 - hi * bi**3) / 12
    Am = (b - tw) * (h - tf)
    J = 4 * Am**2 / (2 * (b - tw) / tf + 2 * (h - tf) / tw)
    pts = (
        (b / 2, h / 2),
        (-b / 2, h / 2),
        (-b / 2, -h / 2),
        (b / 2, -h / 2),
        (0.0, h / 2),
        (0.0, -h / 2),
        (b / 2, 0.0),
        (-b / 2, 0.0),
    )
    return Section(
        name,
        "box",
        (h, b, tw, tf),
        A,
        Iy,
        Iz,
        J,
        A * b / (b + h),
        A * h / (b + h),
        pts,
        torsion_modulus=2 * Am * min(tw, tf),
    )


def angle_leg_axes(b: float, t: float) -> dict:
    """Equal-leg angle b x b x t [m] (no root fillet) in *leg* axes, closed form.

    The section is the union of two rectangles: leg 1 b x t along u (0..b, 0..t) and
    leg 2 t x (b-t) along v (0..t, t..b); the heel is at the origin.
    Returns A, the centroid distance c from the heel along each leg, I_leg (about an
    axis through the centroid parallel to a leg), I_uv (product of inertia).
    """
    rects = [(b, t, b / 2, t / 2), (t, b - t, t / 2, t + (b - t) / 2)]  # (width, height, cx, cy)
    A = sum(w * h for w, h, _, _ in rects)
    c = sum(w * h * cx for w, h, cx, _ in rects) / A
    cy = sum(w * h * cy for w, h, _, cy in rects) / A
    assert abs(c - cy) < 1e-12 * b  # symmetry of the equal angle
    Iuu = sum(w * h**3 / 12 + w * h * (cy_ - c) ** 2 for w, h, _, cy_ in rects)
    Iuv = sum(w * h * (cx - c) * (cy_ - c) for w, h, cx, cy_ in rects)
    return {"A": A, "c": c, "I_leg": Iuu, "I_uv": Iuv}


def angle(name: str, b: float, t: float) -> Section:
    """Equal-leg angle b x b x t [m], in principal axes (no root fillet).

    Local z is the axis of symmetry (the bisector of the legs, pointing from the heel
    towards the toes), local y is perpendicular to it. With I_leg and I_uv from
    ``angle_leg_axes`` (I_uv < 0 for legs along +u, +v):
    Iz = int y^2 dA = I_leg + |I_uv| (about the bisector: the major axis),
    Iy = int z^2 dA = I_leg - |I_uv| (about the axis across the bisector: the minor axis).
    J = (2b - t) t^3 / 3 (thin open section, mid-line length 2b - t); tau_T = T t / J.
    Shear areas: each leg lies at 45 deg to both principal axes, so by the web-area rule
    a leg contributes cos^2(45) of its area to each direction: Avy = Avz = A/2.
    Recovery points: the six outline corners (heel, the two toes, inner corner).
    """
    if not (0 < t < b):
        raise ValueError(f"angle {name!r}: need 0 < t < b, got b={b}, t={t}")
    p = angle_leg_axes(b, t)
    A, c, Il, Iuv = p["A"], p["c"], p["I_leg"], p["I_uv"]
    # outline corners in leg axes (heel at origin), shifted to the centroid
    corners = np.array([(0, 0), (b, 0), (b, t), (t, t), (t, b), (0, b)], float) - c
    # principal axes: z along the bisector (1,1)/sqrt2 (towards the toes), y = (1,-1)/sqrt2
    s = 1 / np.sqrt(2)
    yz = np.column_stack([(corners[:, 0] - corners[:, 1]) * s, (corners[:, 0] + corners[:, 1]) * s])
    J = (2 * b - t) * t**3 / 3
    return Section(
        name,
        "angle",
        (b, t),
        A,
        Il - abs(Iuv),
        Il + abs(Iuv),
        J,
        A / 2,
        A / 2,
        tuple(map(tuple, yz.tolist())),
        torsion_modulus=J / t,
    )
