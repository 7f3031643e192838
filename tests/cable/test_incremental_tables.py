"""The rope's tables that follow the element lengths, updated row by row when one
element's length changes (the hoisted top element), equal the tables summed whole, bit
for bit: the mass blocks (``CableWorkspace.mass_blocks``), the gravity vector
(``external_forces``) and the banded mass matrix (``linear.refresh_chain_columns``)."""

import numpy as np

from cranedyn.cable.model import Cable
from cranedyn.cable.section import CableSection
from cranedyn.integrate.linear import (
    CHAIN_BANDWIDTH,
    add_band_diagonal,
    add_chain_blocks,
    band_storage,
    refresh_chain_columns,
)


def _hoisting_rope(n_elements: int = 12):
    """A hanging rope whose top node's material coordinate moves (hoisting: only the top
    element's length changes), and a hook mass at the bottom."""
    sec = CableSection(EA=1e7, EI=1e2, rhoA=3.0)
    L = 30.0
    z = np.linspace(0.0, -L, n_elements + 1)
    pos = np.stack([0 * z, 0 * z, z], axis=1)
    grad = np.repeat([[0.0, 0.0, -1.0]], n_elements + 1, axis=0)
    s0 = -z

    def material(t):
        s = s0.copy()
        s[0] = 0.4 * t  # the top element shortens at 0.4 m/s
        sd = np.zeros_like(s0)
        sd[0] = 0.4
        return s, sd, np.zeros_like(s0)

    cab = Cable(pos, grad, s0, sec)
    cab.set_material_motion(material)
    cab.add_point_mass(-1, 500.0)
    cab.set_gravity()
    return cab.build()


def test_mass_and_gravity_updated_by_rows_equal_the_whole_tables():
    model = _hoisting_rope()
    ws = model.workspace()
    for t in (0.0, 0.05, 0.1, 0.1, 0.35, 1.0):
        Mb, diag = ws.mass_blocks(t)
        m4 = ws.mass_scalar_blocks(t)
        F = ws.external_forces(t)
        fresh = model.workspace()  # every table summed whole at t
        Mb0, diag0 = fresh.mass_blocks(t)
        assert np.array_equal(Mb, Mb0) and np.array_equal(diag, diag0)
        assert np.array_equal(m4, fresh.mass_scalar_blocks(t))
        assert np.array_equal(F, fresh.external_forces(t))
        assert not (Mb.flags.writeable or F.flags.writeable)
    # the rows were updated (not summed whole): the last change names the top element
    before, changed = ws.mass_change()
    assert before is not None and changed is not None and list(changed) == [0]


def test_band_columns_refreshed_equal_the_whole_band():
    rng = np.random.default_rng(3)
    ne, bw = 9, CHAIN_BANDWIDTH
    n = 6 * (ne + 1)
    blocks = rng.standard_normal((ne, 12, 12))
    diag = rng.standard_normal(n)
    ab = band_storage(n)
    add_chain_blocks(ab, blocks, 1.0, bw)
    add_band_diagonal(ab, diag, 1.0, bw)
    for changed in ([0], [4], [ne - 1], [2, 3]):
        new = blocks.copy()
        for e in changed:
            new[e] = rng.standard_normal((12, 12))
        whole = band_storage(n)
        add_chain_blocks(whole, new, 1.0, bw)
        add_band_diagonal(whole, diag, 1.0, bw)
        part = ab.copy(order="F")
        refresh_chain_columns(part, new, diag, np.array(changed, dtype=np.int64), bw)
        assert np.array_equal(part, whole)
