"""T8063 sanity checks (docs/model.md sec. 3) and equilibrium of the crane model."""

import numpy as np
import pytest

from cranedyn.structure import (
    describe_modes,
    gravity_load,
    modes,
    point_load,
    static_solve,
    t8063,
    von_mises,
)
from cranedyn.structure.assembly import rigid_translation
from cranedyn.structure.crane import TowerCraneParams


def test_counts_and_geometry(crane):
    m, _, _ = crane
    # the paper's model: 701 nodes, 1500 elements
    assert 650 <= m.n_nodes <= 750 and 1350 <= m.n_elements <= 1600
    assert m.point_position("jib_tip")[0] == pytest.approx(80.0)
    assert m.point_position("counter_jib_end")[0] == pytest.approx(-22.0)
    # hook height: jib bottom chords at 68 m, i.e. ~2 m above the 66 m hook height
    assert m.point_position("jib_tip")[2] == pytest.approx(68.0)
    assert np.allclose(m.point_position("mast_top"), (0, 0, 66.0))
    cab = m.point_position("cab")
    assert 64.0 < cab[2] < 70.0 and abs(cab[0]) < 3 and abs(cab[1]) < 3
    assert m.track.x_min == pytest.approx(1.0) and m.track.x_max == pytest.approx(80.0)
    # every section is used and every element length is positive
    assert set(m.element_section) == set(m.sections)
    assert (
        m.element_lengths().min() > 0.05
    )  # the shortest: 0.1 m head-beam stubs between mast and jib chords


def test_mass_and_rigid_kinetic_energy(crane):
    m, _, M = crane
    total = m.total_mass()
    for d in np.eye(3):
        r = rigid_translation(m, d)
        assert r @ (M @ r) == pytest.approx(total, rel=1e-12)
    cw = sum(
        mm for (n, mm), lab in zip(m.point_masses, m.point_mass_labels) if lab == "counterweight"
    )
    assert cw * 9.81 == pytest.approx(100e3, rel=1e-12)
    assert 1.0e5 < total < 2.5e5  # 100-250 t: the order of an 80 m flat-top crane with 66 m of mast


def test_reactions_equal_weight(crane):
    m, K, M = crane
    f = gravity_load(m, M=M)
    R = static_solve(m, f, K).reactions.reshape(-1, 6)
    W = 9.81 * m.total_mass()
    assert R[:, 2].sum() == pytest.approx(W, rel=1e-9)
    assert abs(R[:, 0].sum()) < 1e-9 * W and abs(R[:, 1].sum()) < 1e-9 * W
    # overturning moment about the base centre: reactions balance the weight's moment
    fr = f.reshape(-1, 6)
    mom = np.cross(m.nodes, R[:, :3] + fr[:, :3]).sum(0) + (R[:, 3:] + fr[:, 3:]).sum(0)
    assert np.abs(mom).max() < 1e-8 * W * 80


def test_first_mast_bending_mode_and_descriptions(crane):
    m, K, M = crane
    w, Phi = modes(m, 12, K, M)
    f = w / (2 * np.pi)
    desc = [d for d, _ in describe_modes(m, Phi, M)]
    mast_x = [fi for fi, d in zip(f, desc) if d.startswith("1st mast bending in x")]
    mast_y = [fi for fi, d in zip(f, desc) if d.startswith("1st mast bending in y")]
    assert mast_x and mast_y
    assert 0.2 <= mast_x[0] <= 0.5 and 0.2 <= mast_y[0] <= 0.5  # docs/model.md sec. 3
    assert any("jib vertical bending" in d for d in desc)
    assert f[0] > 0.05  # the slewing (mast torsion) mode is the lowest, ~0.1 Hz


def test_jib_tip_deflection_and_stresses(crane):
    m, K, M = crane
    P = point_load(m, "jib_tip", (0, 0, -36e3))
    u = static_solve(m, P, K).u
    nodes, w = m.point("jib_tip")
    dz = -np.asarray(w) @ u.reshape(-1, 6)[list(nodes), 2]
    assert 0.1 <= dz <= 1.0  # "of the order of tenths of a metre"
    fg = gravity_load(m, M=M)
    s = von_mises(m, static_solve(m, fg + P, K).u, self_weight=1.0)
    assert s.sigma_vm.max() < m.material.allowable(1.5)  # 345 MPa / 1.5 = 230 MPa


def test_bad_parameters_name_the_field():
    with pytest.raises(ValueError, match="jib_length"):
        t8063(jib_length=-1)
    with pytest.raises(ValueError, match="unknown"):
        t8063(jib_lenght=80)
    with pytest.raises(ValueError, match="kind must be one of"):
        t8063(sizes={"jib_post": ("tee", 0.1, 0.01)})
    p = TowerCraneParams(jib_length=50.0, counter_jib_length=15.0, mast_height=30.0)
    from cranedyn.structure import build_tower_crane

    small = build_tower_crane(p)
    assert small.point_position("jib_tip")[0] == pytest.approx(50.0)
