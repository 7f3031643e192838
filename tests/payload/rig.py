"""Shared set-up of the payload tests: a light rope on a rigid track (so that the hook and
payload are the masses of the closed forms), the generalized-alpha amplification of a
linear oscillator (the integrator's own period error and dissipation) and a sine fit."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import State, consistent_state
from cranedyn.integrate.scheme import AlphaScheme
from cranedyn.motion.profiles import Constant
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh
from cranedyn.system.limits import LimitReached, PlausibilityLimits
from cranedyn.system.payload import PayloadSpec, PayloadSystem
from cranedyn.system.payload_loop import run_with_payload

G = 9.81
H = 30.0  # track height [m]
X_T = 20.0  # trolley position [m]
# a rope of negligible mass (0.01 kg/m: 5e-5 of the hook's mass over 5 m) and bending
# stiffness (EI / (T L^2) ~ 1e-8), stiff axially (stretch ~ 1 mm): the closed forms'
# massless inextensible link up to those orders
ROPE = CableSection(EA=1e8, EI=1e-2, rhoA=1e-2, tension_only=True)


def crane(rope_length: float, hook_mass: float, n_elements: int = 2) -> CraneModel:
    p = CraneParts(
        RigidTrack(H), ROPE, Constant(X_T), Constant(rope_length), hook_mass,
        rule=RemeshRule(rope_length),
    )  # fmt: skip
    return CraneModel(p, RopeMesh.initial(rope_length, p.rule, n_elements))


def system(rope_length: float, hook_mass: float, spec: PayloadSpec) -> PayloadSystem:
    return PayloadSystem(crane(rope_length, hook_mass), spec)


def swing_state(
    sys: PayloadSystem, st: State, w_rope: np.ndarray, w_bodies: list[np.ndarray]
) -> State:
    """The static state st set in rigid motion: the rope turning about the trolley point
    at the angular velocity w_rope (3,) [rad/s] (nodes and gradients), each body i about
    its pivot point (the rope's bottom node for the first body) at w_bodies[i] on top of
    the velocity of that point. A rigid velocity field: the stiff bars and slings start
    unstrained in rate, so none of their modes is excited."""
    x = st.q
    v = np.zeros_like(x)
    nc = sys.n_c
    ns = sys.crane.n_struct
    nodes = x[ns:nc].reshape(-1, 6)
    top = nodes[0, :3]
    vn = np.zeros_like(nodes)
    vn[:, :3] = np.cross(w_rope, nodes[:, :3] - top)
    vn[:, 3:] = np.cross(w_rope, nodes[:, 3:])
    v[ns:nc] = vn.ravel()
    pivot, v_pivot = nodes[-1, :3], vn[-1, :3]
    for b, w in enumerate(w_bodies):
        P = sys.points(x, b)
        vb = v_pivot + np.cross(w, P - pivot)
        i0 = sys.start[b]
        v[i0 : i0 + 12] = vb.ravel()
        pivot, v_pivot = P.mean(axis=0), vb.mean(axis=0)
    return consistent_state(sys, st.t, x, v)


def run_to_limit(
    sys: PayloadSystem, state: State, t_end: float, dt: float, limits: PlausibilityLimits
) -> LimitReached:
    """The LimitReached that ends ``run_with_payload`` of the rig ``sys`` from ``state``
    (generalized-alpha rho = 0.8, every step an output); fails the test if none does."""
    crane = sys.crane
    with pytest.raises(LimitReached) as err:
        run_with_payload(
            crane.parts, crane.mesh, t_end, dt, generalized_alpha(0.8), 1, spec=sys.spec,
            state=state, limits=limits,
        )  # fmt: skip
    return err.value


def amplification(scheme: AlphaScheme, wh: float) -> np.ndarray:
    """Eigenvalues of the one-step map of the scheme on x'' + w^2 x = 0 at w h = wh:
    unknowns (x, v, qdd, a) at t_{n+1} from those at t_n (docs/model.md §5, h = 1)."""
    am, af, b, g = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    w2 = wh * wh
    # rows: x1 - b a1 = x0 + v0 + (1/2 - b) a0;  v1 - g a1 = v0 + (1 - g) a0;
    # qdd1 + w2 x1 = 0;  (1 - am) a1 - (1 - af) qdd1 = af qdd0 - am a0
    L = np.array([[1, 0, 0, -b], [0, 1, 0, -g], [w2, 0, 1, 0], [0, 0, -(1 - af), 1 - am]], float)
    R = np.array([[1, 1, 0, 0.5 - b], [0, 1, 0, 1 - g], [0, 0, 0, 0], [0, 0, af, -am]], float)
    lam = np.linalg.eigvals(np.linalg.solve(L, R))
    return lam[np.argsort(-np.abs(lam))][:2]  # the principal (oscillating) pair


def numerical_frequency(scheme: AlphaScheme, w: float, h: float) -> tuple[float, float]:
    """(frequency [rad/s], amplitude ratio per step) the scheme gives an oscillator of w."""
    lam = amplification(scheme, w * h)[0]
    return abs(np.angle(lam)) / h, abs(lam)


def fit_frequency(t: np.ndarray, y: np.ndarray, w0: float) -> float:
    """w [rad/s] of the least-squares fit y ~ A sin(w t) + B cos(w t) + C (from w0)."""

    def res(p):
        return p[0] * np.sin(p[3] * t) + p[1] * np.cos(p[3] * t) + p[2] - y

    amp = float(np.max(np.abs(y - y.mean())))
    out = least_squares(res, [amp, 0.0, float(y.mean()), w0], x_scale="jac", xtol=1e-14)
    return float(abs(out.x[3]))
