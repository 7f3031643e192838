"""Steady uniform wind on a hanging rope + hook: the FE static equilibrium against the
equilibrium of an extensible string under gravity and cross-flow drag, integrated as an
initial-value problem from the hook up (docs/wind.md, "Hanging rope in a steady wind").

With p the unstretched length from the hook, T(p) the force of the rope above p on the
part below, and the load per unstretched length q(p) = rhoA g + (1 + eps) f(w = U, t),
t = T/|T|, eps = |T|/EA:

    dT/dp = -q(p),  T(0) = -(m g + c_A |U| U),   dr/dp = (1 + eps) t,  r(0) = r_hook.

The FE rope has a bending stiffness, which the string lacks: its effect on the shape is
proportional to EI (measured: max 7e-7 m at EI = 10 N m^2, 7.5e-9 m at 0.1 N m^2 on 16
and 32 elements alike), so EI = 0.1 N m^2 here. The mesh error (cubic Hermite elements
on a smooth string) is 3.5e-7 m on 4 elements, 2.9e-8 on 8, 8.7e-9 on 16 (at the EI floor).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cranedyn.cable import Cable, CableSection
from cranedyn.cable.drag import RopeAero

G = 9.81
L, M_HOOK, CDA, U = 40.0, 1000.0, 2.0, np.array([25.0, 0.0, 0.0])
ROPE = CableSection(EA=15.7e6, EI=0.1, rhoA=2.466)
AERO = dict(d=0.02, Cdn=1.2, Cdt=0.02, hook_CdA=CDA, rho=1.25)


def _uniform(t, p):
    return np.tile(U, (len(p), 1)), np.zeros((len(p), 3))


def _string_reference(aero: RopeAero, p_eval: np.ndarray) -> np.ndarray:
    """Positions relative to the hook at unstretched lengths p_eval from the hook."""
    g = np.array([0.0, 0.0, -G])

    def rhs(p, y):
        T = y[:3]
        nT = np.linalg.norm(T)
        t = T / nT
        eps = nT / ROPE.EA
        al = U @ t
        wn = U - al * t
        f = aero.cn * np.linalg.norm(wn) * wn + aero.ct * abs(al) * al * t
        q = ROPE.rhoA * g + (1 + eps) * f
        return np.concatenate([-q, (1 + eps) * t])

    T0 = -(M_HOOK * g + aero.cA * np.linalg.norm(U) * U)
    sol = solve_ivp(
        rhs,
        (0.0, L),
        np.concatenate([T0, np.zeros(3)]),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        t_eval=p_eval,
    )
    assert sol.success
    return sol.y[3:].T


@pytest.mark.parametrize("n_elements", [4, 16])
def test_hanging_rope_in_steady_wind_matches_the_string_ivp(n_elements):
    aero = RopeAero(wind=_uniform, **AERO)
    cab = Cable.straight((0, 0, 0), (0, 0, -L), n_elements, ROPE)
    cab.fix(0).add_point_mass(-1, M_HOOK).set_gravity((0, 0, -G)).set_aero(aero)
    model = cab.build()
    # gravity alone first (the stress-free rope has no lateral stiffness), then the wind
    still = Cable.straight((0, 0, 0), (0, 0, -L), n_elements, ROPE)
    still.fix(0).add_point_mass(-1, M_HOOK).set_gravity((0, 0, -G))
    q_g = still.build().static_equilibrium()
    q = model.static_equilibrium(q0=q_g, load_steps=2)
    r = model.positions(q)
    s = np.linspace(0.0, L, n_elements + 1)  # unstretched length from the top
    ref = _string_reference(aero, (L - s)[::-1])[::-1]  # relative to the hook
    fe = r - r[-1]
    offset = r[-1] - r[0]
    ref_offset = -ref[0]
    # the hook's offset: 3.7 m downwind; bounds 3x the measured errors (docstring)
    tol = 1e-6 if n_elements == 4 else 3e-8
    assert offset[0] > 2.5
    np.testing.assert_allclose(offset, ref_offset, atol=tol)
    np.testing.assert_allclose(fe, ref, atol=tol)
    # the drag's resultant: hook c_A U^2 and the rope's cross-flow load
    d = model.workspace().drag(0.0, q, np.zeros_like(q))
    np.testing.assert_allclose(d["hook_force"], aero.cA * 25.0**2 * np.array([1, 0, 0]), rtol=1e-12)
