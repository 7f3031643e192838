"""Drag in motion: the aerodynamic damping of a free swing in still air against the
linearised (energy-equivalent) hook drag, and the energy balance in a gusty wind."""

import numpy as np
import pytest

from cranedyn.cable import Cable, CableSection
from cranedyn.cable.drag import RopeAero
from cranedyn.integrate import newmark
from cranedyn.wind import MeanProfile, OperatingGust, WindField

G, L, M, CDA = 9.81, 40.0, 1000.0, 10.0
# a light, stiff rope: the hook is (nearly) a rigid pendulum's bob (rope mass 2 kg)
ROPE = CableSection(EA=15.7e6, EI=10.0, rhoA=0.05)


def _model(aero, n=4, rope=ROPE):
    cab = Cable.straight((0, 0, 0), (0, 0, -L), n, rope)
    cab.fix(0).add_point_mass(-1, M).set_gravity((0, 0, -G))
    if aero is not None:
        cab.set_aero(aero)
    return cab.build()


def _swung(q, angle):
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    Q = q.reshape(-1, 6).copy()
    Q[:, :3] = Q[:, :3] @ R.T
    Q[:, 3:] = Q[:, 3:] @ R.T
    return Q.ravel()


def _peaks(t, x):
    """Local maxima of |x| refined by a parabola through three samples."""
    a = np.abs(x)
    i = np.where((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    y0, y1, y2 = a[i - 1], a[i], a[i + 1]
    d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    return t[i] + d * (t[1] - t[0]), y1 - 0.25 * (y0 - y2) * d


@pytest.fixture(scope="module")
def still_air_swing():
    q = _model(None).static_equilibrium()
    model = _model(RopeAero(d=0.0, hook_CdA=CDA))  # drag on the hook only
    th0 = 0.1
    res = model.simulate(model.state(_swung(q, th0)), t_end=30.0, dt=0.1, scheme=newmark(0.25, 0.5))
    return model, res, th0


def test_free_swing_decays_as_the_linearised_hook_drag(still_air_swing):
    # Quadratic drag f = -c_A |v| v on a pendulum of amplitude A (arc), v = A w sin(w t):
    # per cycle it dissipates c_A (A w)^3 8/(3 w), which the linear damper
    # c_eq = 8 c_A A w / (3 pi) also dissipates; averaging gives dA/dt = -c_eq A/(2M), so
    #     1/theta(t) = 1/theta_0 + 4 c_A L w t / (3 pi M),   w = sqrt(g/L).
    # Neglected, relative to the decay rate: the averaging's second order (the decay per
    # cycle, 2 %, squared), the amplitude's frequency shift theta^2/16 = 6e-4, the rope's
    # mass 2e-3 of the hook's, trapezoidal period error (w h)^2/12 = 2e-4; the peak
    # amplitude errs by (1 - theta/theta_0) ~ 0.12 of that: bound 1e-3 (measured 1.4e-4
    # over 60 s at h = 0.05 s). A hook drag off by 1/2 or 2 errs by ~6 %.
    _, res, th0 = still_air_swing
    tip = res.q[:, -6:-3]
    theta = np.arctan2(tip[:, 0], -tip[:, 2])
    tk, pk = _peaks(res.t, theta)
    Lr = float(np.linalg.norm(tip[0]))  # the stretched length
    cA = 0.5 * 1.25 * CDA
    w = np.sqrt(G / Lr)
    lin = 1.0 / (1.0 / th0 + 4 * cA * Lr * w / (3 * np.pi * M) * tk)
    assert len(tk) >= 4
    assert pk[-1] < 0.9 * th0  # it does decay
    np.testing.assert_allclose(pk, lin, rtol=1e-3)


def test_still_air_energy_loss_equals_the_drag_work(still_air_swing):
    model, res, _ = still_air_swing
    _energy_balance(model, res, bound=1e-3)


def _energy_balance(model, res, bound):
    # E(t) - E(0) = W_wind(t) = int (P_rope + P_hook) dt, the drag's power on the material
    # (no drives: the top is pinned). The trapezoidal rule conserves the energy of a
    # conservative system to O(h^2) (no drift, test_dynamics); the work integral by the
    # trapezoid of P at the steps is consistent with it to O(h^2). Bound: a fraction of
    # the total work |W| (measured in the gust case: 2.4e-4 at h = 0.1 s, 5.9e-5 at 0.05 s).
    ws = model.workspace()
    E = np.array([sum(ws.energies(t, q, v).values()) for t, q, v in zip(res.t, res.q, res.v)])
    P = np.array(
        [
            (lambda d: d["rope_power"] + d["hook_power"])(ws.drag(t, q, v))
            for t, q, v in zip(res.t, res.q, res.v)
        ]
    )
    W = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(res.t))])
    scale = np.abs(W).max()
    assert scale > 0
    err = np.abs(E - E[0] - W).max()
    assert err < bound * scale, err / scale
    return err / scale


# slow (~8 s: 140 steps of a rope with drag on the general force path): make test-all runs it
@pytest.mark.slow
def test_energy_balance_in_a_gusty_wind():
    # mean wind with a height profile (dV/dz in the tangents) and an IEC gust, drag on the
    # rope (sliding-free) and on the hook; start at the still-air equilibrium. The rope has
    # the T8063's mass per length: on the 0.05 kg/m rope the drag's relaxation time
    # rhoA / (c_n |w|) = 0.2 s is 2 steps, and the trapezoidal rule diverged at t = 13 s
    # (docs/wind.md, known limits)
    wind = WindField(
        MeanProfile(12.0, z_ref=10.0), direction=0.4, gust=OperatingGust(6.0, start=2.0)
    )

    def sampler(t, p):
        return wind.velocity(t, p + np.array([0.0, 0.0, 50.0]))  # the top 50 m up

    heavy = CableSection(EA=15.7e6, EI=10.0, rhoA=2.466)
    model = _model(RopeAero(d=0.02, hook_CdA=CDA, Cdt=0.02, wind=sampler), rope=heavy)
    q = _model(None, rope=heavy).static_equilibrium()
    res = model.simulate(model.state(q), t_end=14.0, dt=0.1, scheme=newmark(0.25, 0.5))
    _energy_balance(model, res, bound=1e-3)
