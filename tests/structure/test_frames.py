"""A 3D portal frame (a four-legged table) vs a slope-deflection hand calculation, and
support-reaction equilibrium under gravity."""

import itertools

import numpy as np
import pytest

from cranedyn.structure.assembly import gravity_load, nodal_load
from cranedyn.structure.material import Q345
from cranedyn.structure.model import StructureModel
from cranedyn.structure.sections import Section, box
from cranedyn.structure.solve import static_solve

E = Q345.E


def _rigid_axial(sec: Section) -> Section:
    """The same bending section with axial and shear stiffness x1e6: the hand calculation
    below is classical slope-deflection (no axial or shear deformation)."""
    return Section(
        sec.name,
        sec.kind,
        sec.dims,
        sec.A * 1e6,
        sec.Iy,
        sec.Iz,
        sec.J,
        sec.Avy * 1e6,
        sec.Avz * 1e6,
        sec.points,
        sec.torsion_modulus,
    )


def _table(h, bx, by, col, beam, n_col=1, n_beam=1):
    """Four fixed-base columns of height h at the corners of a bx x by rectangle, joined at
    the top by four beams; members subdivided into n elements (extra nodes are harmless)."""
    nodes, els, secs, vxz = [], [], [], []

    def add(p):
        nodes.append(p)
        return len(nodes) - 1

    corners = [(0, 0), (bx, 0), (bx, by), (0, by)]
    base = [add((x, y, 0.0)) for x, y in corners]
    top = [add((x, y, h)) for x, y in corners]

    def member(a, b, n, sec, v):
        pa, pb = np.array(nodes[a]), np.array(nodes[b])
        ids = [a] + [add(tuple(pa + (pb - pa) * k / n)) for k in range(1, n)] + [b]
        for i, j in itertools.pairwise(ids):
            els.append((i, j))
            secs.append(sec)
            vxz.append(v)

    for b_, t_ in zip(base, top):
        member(b_, t_, n_col, "col", (1.0, 0.0, 0.0))  # local z = +X: Iy bends in the y-z plane
    for a, b in zip(top, top[1:] + top[:1]):
        member(a, b, n_beam, "beam", (0.0, 0.0, 1.0))  # local z up: Iy is the in-plane stiffness
    sections = {"col": col, "beam": beam}
    return StructureModel(
        np.array(nodes),
        np.array(els),
        secs,
        np.array(vxz),
        sections,
        supports=[(b, (1,) * 6) for b in base],
    ), top


def _slope_deflection_sway(H, h, b, EIc, EIb):
    """Sway of a fixed-base single-bay portal under a lateral load H at the beam level.

    Slope-deflection with both joints rotating theta (antisymmetric) and sway Delta:
      column: M_base = 2k_c (theta - 3 Delta/h),  M_top = 2k_c (2 theta - 3 Delta/h),  k_c = EI_c/h
      beam:   M_end = 2k_b (2 theta + theta) = 6 k_b theta,  k_b = EI_b/b
      joint:  M_top + M_end = 0;   storey shear: H = -2 (M_top + M_base)/h
    """
    kc, kb = EIc / h, EIb / b
    theta_per_delta = 6 * kc / (h * (4 * kc + 6 * kb))
    H_per_delta = 24 * kc / h**2 - 12 * kc * theta_per_delta / h
    delta = H / H_per_delta
    return delta, theta_per_delta * delta


@pytest.mark.parametrize("n_col,n_beam", [(1, 1), (4, 3)])
def test_portal_sway_vs_slope_deflection(n_col, n_beam):
    h, bx, by = 4.0, 6.0, 5.0
    col = _rigid_axial(box("col", 0.3, 0.25, 0.01, 0.015))  # Iy != Iz: the two directions differ
    beam = _rigid_axial(box("beam", 0.45, 0.2, 0.008, 0.014))
    mdl, top = _table(h, bx, by, col, beam, n_col, n_beam)
    H = 40e3
    # load in x: two portals in the x-z plane; with vecxz = +X the column's local z is +X,
    # so x-sway bends it about local y (EI_y); the beams along x bend in plane about local y too
    f = np.zeros(mdl.ndof)
    for t in top:
        nodal_load(mdl, t, force=(H / 4, 0, 0), f=f)
    u = static_solve(mdl, f).u.reshape(-1, 6)
    d_hand, th_hand = _slope_deflection_sway(H / 2, h, bx, E * col.Iy, E * beam.Iy)
    # slope-deflection neglects axial/shear strain, which the x1e6 stiffer sections make ~1e-6
    assert u[top, 0] == pytest.approx(np.full(4, d_hand), rel=1e-5)
    assert u[top, 4] == pytest.approx(
        np.full(4, th_hand), rel=1e-5
    )  # column tops tilt +z -> +x: +ry
    # load in y: the columns now bend about local z (EI_z); the beams along y bend in plane (EI_y)
    f = np.zeros(mdl.ndof)
    for t in top:
        nodal_load(mdl, t, force=(0, H / 4, 0), f=f)
    u = static_solve(mdl, f).u.reshape(-1, 6)
    d_hand, th_hand = _slope_deflection_sway(H / 2, h, by, E * col.Iz, E * beam.Iy)
    assert u[top, 1] == pytest.approx(np.full(4, d_hand), rel=1e-5)
    assert -u[top, 3] == pytest.approx(np.full(4, th_hand), rel=1e-5)  # +z -> +y is -rx


def test_reactions_balance_weight_and_moment():
    col = box("col", 0.3, 0.25, 0.01, 0.015)
    beam = box("beam", 0.45, 0.2, 0.008, 0.014)
    mdl, top = _table(4.0, 6.0, 5.0, col, beam, 3, 4)
    mdl = StructureModel(
        mdl.nodes,
        mdl.elements,
        mdl.element_section,
        mdl.vecxz,
        mdl.sections,
        supports=mdl.supports,
        point_masses=[(top[1], 500.0)],
    )
    f = gravity_load(mdl)
    res = static_solve(mdl, f)
    R = res.reactions.reshape(-1, 6)
    W = 9.81 * mdl.total_mass()
    assert R[:, 2].sum() == pytest.approx(W, rel=1e-10)  # supports push up with the full weight
    assert abs(R[:, 0].sum()) < 1e-9 * W and abs(R[:, 1].sum()) < 1e-9 * W
    # moment about the origin: reactions balance the weight's moment (centre of mass)
    ftot = f.reshape(-1, 6)
    mom = np.cross(mdl.nodes, R[:, :3] + ftot[:, :3]).sum(0) + (R[:, 3:] + ftot[:, 3:]).sum(0)
    assert np.abs(mom).max() < 1e-8 * W * 6.0
