"""Wind on the steel structure (``structure.wind``): member loads against hand
calculations, and the reduced model's static response against the full FE model's."""

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from cranedyn.structure import t8063
from cranedyn.structure.assembly import assemble
from cranedyn.structure.modal import reduce
from cranedyn.structure.wind import (
    force_coefficient,
    member_wind_load,
    shielding_factor,
    wind_loads,
    with_wind_correction,
)
from cranedyn.wind import MeanProfile

PROFILE = MeanProfile(20.0, z_ref=68.0)


@pytest.fixture(scope="module")
def crane():
    model = t8063()
    K, M = assemble(model)
    red = reduce(model, 20, static_correction=False, gravity_correction=True, K=K, M=M)
    return model, K, M, red


def test_tables():
    assert force_coefficient("chs", 50.0, 1.0) == 1.10
    assert force_coefficient("chs", 50.0, 7.0) == 0.80
    assert force_coefficient("angle", 15.0, 1.0) == pytest.approx(0.5 * (1.35 + 1.60))
    assert shielding_factor(1.0, 0.3) == 0.59
    assert shielding_factor(99.0, 0.3) == 1.0


# slow (shares the T8063 fixture of the reduced-model test): make test-all runs it
@pytest.mark.slow
def test_member_load_resultant_without_shielding(crane):
    # the resultant is sum q c D L sin^2 theta along the wind, member by member
    model = crane[0]
    b = 0.7
    f = member_wind_load(model, PROFILE.speed_at, b, shielding=False).reshape(-1, 6)
    d = np.array([np.cos(b), np.sin(b), 0.0])
    X, el = model.nodes, model.elements
    tot = 0.0
    for k, (i, j) in enumerate(el):
        sec = model.sections[model.element_section[k]]
        L = np.linalg.norm(X[j] - X[i])
        e = (X[j] - X[i]) / L
        U = PROFILE.speed_at(0.5 * (X[i, 2] + X[j, 2]))
        D = sec.dims[0]
        tot += (
            0.5
            * 1.25
            * U**2
            * force_coefficient(sec.kind, L / D, D * U)
            * D
            * L
            * (1 - (e @ d) ** 2)
        )
    np.testing.assert_allclose(f[:, :3].sum(axis=0), tot * d, rtol=1e-12)
    fs = member_wind_load(model, PROFILE.speed_at, b).reshape(-1, 6)
    assert 0.5 * tot < fs[:, :3].sum(axis=0) @ d < tot  # the leeward frames are shielded


# slow (~20 s: T8063 assembly, 20 eigenmodes, 11 full solves): make test-all runs it
@pytest.mark.slow
def test_reduced_static_response_equals_the_full_model(crane):
    model, K, M, red = crane
    free = model.free_dofs()
    lu = spla.splu(K[free][:, free].tocsc())

    def full(f):
        u = np.zeros(model.ndof)
        u[free] = lu.solve(f[free])
        return u

    def reduced(r, f):
        return r.Phi @ (r.Phi.T @ f / r.omega**2)

    dirs = np.deg2rad(np.arange(0.0, 360.0, 45.0))
    F = wind_loads(model, PROFILE.speed_at, dirs)
    aug = with_wind_correction(red, F, K, M)
    assert aug.n <= red.n + len(dirs)
    np.testing.assert_allclose(aug.omega[:20], red.omega[:20], rtol=1e-9)  # modes kept
    for j in range(len(dirs)):
        u = full(F[:, j])
        err = np.abs(reduced(aug, F[:, j]) - u).max() / np.abs(u).max()
        # exact up to the solver's round-off and the Gram-Schmidt rank tolerance 1e-9
        assert err < 1e-7, (j, err)
        # without the correction vectors (20 modes + gravity) the error is far larger
        assert np.abs(reduced(red, F[:, j]) - u).max() > 100 * err * np.abs(u).max()
    # between the directions the load is not in the span (the shielding's front/rear
    # switch and sin^2 theta): measured 4.1e-6, 6.2e-7, 5.1e-6 against 3.0e-5, 1.8e-5,
    # 3.4e-5 without the correction (and at the 8 directions: 6e-11 against 1.7e-5..1.4e-4)
    for b in np.deg2rad([22.5, 100.0, 200.0]):
        f = wind_loads(model, PROFILE.speed_at, [b])[:, 0]
        u = full(f)
        e_aug = np.abs(reduced(aug, f) - u).max() / np.abs(u).max()
        e_red = np.abs(reduced(red, f) - u).max() / np.abs(u).max()
        assert e_aug < e_red
