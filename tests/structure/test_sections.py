"""Section properties vs textbook formulas, an independent numerical integration and handbook values."""

import numpy as np
import pytest

from cranedyn.structure.sections import angle, angle_leg_axes, box, circular_hollow, solid_round


def _grid_integrate(inside, ymin, ymax, zmin, zmax, n=2000):
    """Midpoint-rule integration of 1, y^2, z^2, yz over the region {inside(y, z)}.

    Independent of the closed forms: a pixel count of the shape. With n=2000 cells per
    side the boundary error is O(1/n) relative (~1e-3), hence the 5e-3 tolerances.
    """
    y = ymin + (np.arange(n) + 0.5) * (ymax - ymin) / n
    z = zmin + (np.arange(n) + 0.5) * (zmax - zmin) / n
    Y, Z = np.meshgrid(y, z, indexing="ij")
    dA = (ymax - ymin) * (zmax - zmin) / n**2
    ins = inside(Y, Z)
    A = ins.sum() * dA
    yc, zc = (Y * ins).sum() * dA / A, (Z * ins).sum() * dA / A
    Iz = (((Y - yc) ** 2) * ins).sum() * dA
    Iy = (((Z - zc) ** 2) * ins).sum() * dA
    Iyz = (((Y - yc) * (Z - zc)) * ins).sum() * dA
    return A, yc, zc, Iy, Iz, Iyz


def test_chs_textbook():
    D, t = 0.2731, 0.02
    s = circular_hollow("c", D, t)
    d = D - 2 * t
    assert pytest.approx(np.pi * (D**2 - d**2) / 4, rel=1e-14) == s.A
    assert s.Iy == s.Iz == pytest.approx(np.pi * (D**4 - d**4) / 64, rel=1e-14)
    assert pytest.approx(np.pi * (D**4 - d**4) / 32, rel=1e-14) == s.J
    assert s.torsion_modulus == pytest.approx(s.J / (D / 2), rel=1e-14)  # tau = T r / J at r = D/2
    # thin-wall limit of Cowper's kappa: 2(1+nu)/(4+3nu) = 0.530 for nu = 0.3
    thin = circular_hollow("t", 1.0, 1e-4)
    assert thin.Avy / thin.A == pytest.approx(2 * 1.3 / 4.9, rel=1e-3)
    # against a pixel integration of the annulus (tolerance: O(1/n) boundary error)
    A, _, _, Iy, _Iz, _ = _grid_integrate(
        lambda y, z: (y**2 + z**2 <= (D / 2) ** 2) & (y**2 + z**2 >= (d / 2) ** 2),
        -D / 2,
        D / 2,
        -D / 2,
        D / 2,
    )
    assert pytest.approx(s.A, rel=5e-3) == A and Iy == pytest.approx(s.Iy, rel=5e-3)


def test_solid_round_textbook():
    s = solid_round("r", 0.05)
    assert pytest.approx(np.pi * 0.05**2 / 4, rel=1e-14) == s.A
    assert s.Iy == pytest.approx(np.pi * 0.05**4 / 64, rel=1e-14)
    assert pytest.approx(np.pi * 0.05**4 / 32, rel=1e-14) == s.J
    assert s.Avz / s.A == pytest.approx(6 * 1.3 / (7 + 1.8), rel=1e-14)  # Cowper: 0.886
    assert s.torsion_modulus == pytest.approx(np.pi * 0.05**3 / 16, rel=1e-14)


def test_box_textbook_and_bredt():
    h, b, tw, tf = 0.4, 0.3, 0.012, 0.02
    s = box("b", h, b, tw, tf)
    assert pytest.approx(b * h - (b - 2 * tw) * (h - 2 * tf), rel=1e-14) == s.A
    assert s.Iy == pytest.approx((b * h**3 - (b - 2 * tw) * (h - 2 * tf) ** 3) / 12, rel=1e-14)
    assert s.Iz == pytest.approx((h * b**3 - (h - 2 * tf) * (b - 2 * tw) ** 3) / 12, rel=1e-14)
    A, _, _, Iy, Iz, _ = _grid_integrate(
        lambda y, z: ~((np.abs(y) < b / 2 - tw) & (np.abs(z) < h / 2 - tf)),
        -b / 2,
        b / 2,
        -h / 2,
        h / 2,
    )
    assert (A, Iy, Iz) == pytest.approx((s.A, s.Iy, s.Iz), rel=5e-3)
    # thin square tube: Bredt's J = 4 Am^2 t / perimeter = a^3 t (mid-line side a)
    a, t = 0.3, 0.003
    sq = box("sq", a + t, a + t, t)
    assert pytest.approx(a**3 * t, rel=1e-12) == sq.J
    # exact St-Venant J of a thin square tube differs from Bredt by O(t/a): ~1 % here
    assert sq.Avz == pytest.approx(sq.A / 2, rel=1e-12)  # EN 1993: A h/(b+h)


@pytest.mark.parametrize("b,t", [(0.1, 0.01), (0.2, 0.024), (0.09, 0.006)])
def test_angle_vs_numerical_integration(b, t):
    s = angle("L", b, t)
    p = angle_leg_axes(b, t)
    # pixel integration of the L shape in leg axes (heel at the origin)
    A, uc, _vc, Ivv, Iuu, Iuv = _grid_integrate(
        lambda u, v: (u <= t) | (v <= t), 0, b, 0, b, n=3000
    )
    assert pytest.approx(s.A, rel=2e-3) == A
    assert uc == pytest.approx(p["c"], rel=2e-3)
    assert Iuu == pytest.approx(p["I_leg"], rel=5e-3)
    # principal values = eigenvalues of the numerical inertia tensor
    ev = np.linalg.eigvalsh(np.array([[Iuu, -Iuv], [-Iuv, Ivv]]))
    assert ev[0] == pytest.approx(s.Iy, rel=5e-3)  # minor: about the axis across the bisector
    assert ev[1] == pytest.approx(s.Iz, rel=5e-3)  # major: about the bisector
    # the recovery points are the outline corners: heel at distance c*sqrt(2) from the centroid
    heel = np.array(s.points[0])
    assert np.hypot(*heel) == pytest.approx(p["c"] * np.sqrt(2), rel=1e-12)
    assert heel[0] == pytest.approx(0.0, abs=1e-15) and heel[1] < 0


def test_angle_vs_handbook():
    # EN 10056-1 / Arcelor tables, L100x100x10 (root radius 12 mm): A = 19.2 cm^2, c = 2.82 cm,
    # I_leg = 177 cm^4, I_u = 280 cm^4, I_v = 73.0 cm^4. The model has no root fillet, which adds
    # ~0.3 cm^2 of area near the heel: agreement within 3 % is what the fillet allows.
    s = angle("L100x10", 0.1, 0.01)
    p = angle_leg_axes(0.1, 0.01)
    assert pytest.approx(19.2e-4, rel=0.03) == s.A
    assert p["c"] == pytest.approx(2.82e-2, rel=0.03)
    assert p["I_leg"] == pytest.approx(177e-8, rel=0.03)
    assert s.Iz == pytest.approx(280e-8, rel=0.03)
    assert s.Iy == pytest.approx(73.0e-8, rel=0.03)
    assert pytest.approx((2 * 0.1 - 0.01) * 0.01**3 / 3, rel=1e-14) == s.J


def test_bad_dimensions_raise():
    with pytest.raises(ValueError):
        circular_hollow("x", 0.1, 0.06)
    with pytest.raises(ValueError):
        angle("x", 0.1, 0.2)
