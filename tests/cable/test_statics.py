"""Static verification of cable models: patch tests, hanging rope, large-deflection cantilever."""

import numpy as np
import pytest

from cranedyn.cable import Cable, CableSection
from cranedyn.integrate import ConvergenceError, NewtonOptions
from cranedyn.verify.references import hanging_rope_elongation, hanging_rope_tension
from cranedyn.verify.rods import extensible_elastica_tip

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)  # the paper's Table 2 rope
M_HOOK = 30440.0 / 9.81  # trolley + hook self-weight of the T8063 [kg]


def _random_chain(rng, n=5):
    u = rng.normal(size=3)
    u /= np.linalg.norm(u)
    s = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 2.0, n))])
    return u, s


def test_stress_free_straight_cable_has_zero_force():
    rng = np.random.default_rng(11)
    u, s = _random_chain(rng)
    x0 = rng.normal(size=3)
    pos = x0 + s[:, None] * u
    model = Cable(pos, np.repeat(u[None], s.size, 0), s, ROPE).build()
    f = model.forces(0.0, model.q0, np.zeros(model.ndof))
    # round-off only: eps * EA ~ 3e-9 N
    assert np.abs(f.F).max() < 1e-7


@pytest.mark.parametrize("curvature", ["paper", "exact"])
def test_uniform_stretch_gives_tension_EA_eps_everywhere(curvature):
    rng = np.random.default_rng(12)
    u, s = _random_chain(rng)
    eps = 2.5e-3
    pos = (1 + eps) * s[:, None] * u
    model = Cable(
        pos, np.repeat((1 + eps) * u[None], s.size, 0), s, ROPE, curvature=curvature
    ).build()
    N = model.tension(0.0, model.q0, xi=np.linspace(0, 1, 7))
    np.testing.assert_allclose(N, ROPE.EA * eps, rtol=1e-10)
    F = model.forces(0.0, model.q0, np.zeros(model.ndof)).F.reshape(-1, 6)
    # interior nodes are in equilibrium; the ends carry -/+ EA eps u; gradients are free
    tol = 1e-9 * ROPE.EA * eps
    np.testing.assert_allclose(F[1:-1], 0.0, atol=tol)
    np.testing.assert_allclose(F[0, :3], -ROPE.EA * eps * u, atol=tol)
    np.testing.assert_allclose(F[-1, :3], ROPE.EA * eps * u, atol=tol)
    np.testing.assert_allclose(F[[0, -1], 3:], 0.0, atol=tol)


@pytest.mark.parametrize("n_elements", [1, 3, 20])
def test_hanging_rope_with_end_mass(n_elements):
    L = 60.0
    cab = Cable.straight((0, 0, 0), (0, 0, -L), n_elements, ROPE)
    cab.fix(0).add_point_mass(-1, M_HOOK).set_gravity((0, 0, -9.81))
    model = cab.build()
    q = model.static_equilibrium()
    elongation = -model.positions(q)[-1, 2] - L
    ref = hanging_rope_elongation(L, ROPE.rhoA, M_HOOK, ROPE.EA, g=9.81)
    # the exact solution (tension linear in p, position quadratic) lies in the cubic
    # Hermite space, so the only error is round-off; the bound is 1e-4
    assert elongation == pytest.approx(ref, rel=1e-4)
    assert elongation == pytest.approx(ref, rel=1e-9)
    # tension along the rope: weight below each point
    p = np.linspace(0, L, n_elements + 1)
    xi = np.array([0.0, 1.0])
    N = model.tension(0.0, q, xi=xi)
    p_pts = p[:-1, None] + xi[None, :] * np.diff(p)[:, None]
    np.testing.assert_allclose(
        N, hanging_rope_tension(p_pts, L, ROPE.rhoA, M_HOOK, g=9.81), rtol=1e-8
    )


def _cantilever_tip_error(n_elements, P, EA, EI=1.0, L=1.0):
    sec = CableSection(EA=EA, EI=EI, rhoA=1.0)
    cab = Cable.straight((0, 0, 0), (L, 0, 0), n_elements, sec)
    cab.fix(0, position=True, gradient=True).add_point_load(-1, (0.0, 0.0, -P))
    model = cab.build()
    q = model.static_equilibrium(load_steps=4)
    tip = model.positions(q)[-1]
    dx, dz = extensible_elastica_tip(P, L, EI, EA)
    return abs(-tip[2] - dz) / L, abs((L - tip[0]) - dx) / L


def test_large_deflection_cantilever_converges_at_fourth_order():
    # P L^2 / EI = 3: tip rotation ~ 60 degrees, tip drop 0.6 L (bending dominated).
    # Reference: Reissner's extensible elastica, which the paper-curvature element
    # discretises exactly (see cranedyn.verify.rods). Cubic Hermite elements give
    # displacement errors O(h^4). EA L^2 / EI = 1e3 keeps the meshes out of the
    # membrane-locking range (see the next test and docs/cable.md).
    # Observed (docs/cable.md): tip drop 5.5, 5.1, 4.5, 4.2 from 4 to 64 elements,
    # tending to 4; the horizontal shortening, which integrates the axial strain,
    # ~3.3 once its error has stopped changing sign (from 16 elements on).
    errors = np.array([_cantilever_tip_error(n, P=3.0, EA=1e3) for n in (4, 8, 16, 32, 64)])
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(orders[:, 0] >= 3.5), orders
    assert np.all(orders[2:, 1] >= 3.0), orders
    assert errors[-1, 0] < 1e-7


def test_slender_cantilever_locks_then_converges():
    # At rope-like slenderness EA L^2 / EI = 1e5 the fully integrated element shows
    # membrane locking on coarse meshes (rate ~2.4 from 2 to 4 elements), then the
    # asymptotic rate (>= 4) once l^2 EA/EI is resolved; documented, not hidden.
    errors = np.array([_cantilever_tip_error(n, P=3.0, EA=1e5)[0] for n in (2, 4, 8, 16, 32)])
    orders = np.log2(errors[:-1] / errors[1:])
    assert orders[0] < 3.0
    assert np.all(orders[-2:] >= 4.0), orders
    assert errors[-1] < 1e-6


def test_elastica_reference_agrees_with_inextensible_closed_form():
    from cranedyn.verify.references import elastica_cantilever_tip

    dx, dz = extensible_elastica_tip(1.0, 1.0, 1.0)
    dx_ref, dz_ref = elastica_cantilever_tip(1.0, 1.0, 1.0)
    assert (dx, dz) == pytest.approx((dx_ref, dz_ref), rel=1e-9)


def test_failed_static_solve_names_the_load_factor():
    sec = CableSection(EA=1e5, EI=1.0, rhoA=1.0)
    cab = Cable.straight((0, 0, 0), (1, 0, 0), 4, sec)
    cab.fix(0, position=True, gradient=True).add_point_load(-1, (0.0, 0.0, -50.0))
    model = cab.build()
    with pytest.raises(ConvergenceError, match="load factor"):
        model.static_equilibrium(options=NewtonOptions(max_iter=2))
