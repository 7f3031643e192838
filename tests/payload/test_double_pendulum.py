"""Hook + payload as a double pendulum: the two small-oscillation frequencies against the
closed form.

Closed form. The rope (length L1 from the trolley point to the hook, massless and
inextensible to the orders of ``rig.ROPE``) turns by theta1, the payload's sling pyramid
and body, rigid together while the slings are taut, turn about the hook point by theta2;
the payload's centre of mass is at l2 below the hook and J is its central inertia about
the swing axis. In the plane, for small angles,

    T = 1/2 m1 (L1 th1')^2 + 1/2 m2 (L1 th1' + l2 th2')^2 + 1/2 J th2'^2
    V = 1/2 (m1 + m2) g L1 th1^2 + 1/2 m2 g l2 th2^2

    M = [[(m1 + m2) L1^2, m2 L1 l2], [m2 L1 l2, m2 l2^2 + J]],
    K = diag((m1 + m2) g L1, m2 g l2),      det(K - w^2 M) = 0.

For two point masses (J = 0), with mu = m2/m1, dividing by m1 L1^2 l2^2:

    w^4 - (1 + mu) g (L1 + l2)/(L1 l2) w^2 + (1 + mu) g^2/(L1 l2) = 0
    w^2 = (1 + mu) g (L1 + l2)/(2 L1 l2) [1 -+ sqrt(1 - 4 L1 l2 / ((1 + mu)(L1 + l2)^2))]

(the textbook double pendulum; the two point-mass test uses it as written).

Each mode is started alone (the closed form's mode shape as a rigid velocity field from
static equilibrium) and its frequency fitted to the hook's swing. The expected value is
the closed form's w passed through the integrator's own frequency map (the principal
eigenvalue of generalized-alpha's one-step matrix at w h: ``rig.numerical_frequency``,
a relative shift of up to 7e-4 here, at h = 0.05 s), so the test sees the model, not
the time step.
"""

from dataclasses import replace

import numpy as np
import pytest
from scipy.linalg import eigh

from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import simulate
from cranedyn.system.payload import HookBlock, PayloadSpec, RigidBody, Sling

from . import rig

M1, M2 = 1000.0, 2000.0  # hook, payload [kg]
ROPE_L = 5.0  # [m]
H_STEP = 0.05  # [s]
# Tolerance on w, relative: the model's departures from the closed form's massless,
# inextensible rope and rigid slings: rope mass 0.05 kg / 1000 kg = 5e-5; the rope's
# bending boundary layer sqrt(EI/T)/L1 = sqrt(1e-2 / 3e4) / 5 = 1.2e-4 of the length;
# amplitude (theta ~ 5e-3 rad) theta^2/16 ~ 2e-6; stiff-element compliance enters at
# second order (axial and swing motions decouple in the linearisation). Sum < 2e-4.
RTOL = 2e-4


def closed_form(L1, l2, m1, m2, J, g=rig.G):
    M = np.array([[(m1 + m2) * L1**2, m2 * L1 * l2], [m2 * L1 * l2, m2 * l2**2 + J]])
    K = np.diag([(m1 + m2) * g * L1, m2 * g * l2])
    w2, phi = eigh(K, M)
    return np.sqrt(w2), phi


def point_mass_closed_form(L1, l2, m1, m2, g=rig.G):
    mu = m2 / m1
    a = (1 + mu) * g * (L1 + l2) / (2 * L1 * l2)
    s = np.sqrt(1 - 4 * L1 * l2 / ((1 + mu) * (L1 + l2) ** 2))
    return np.sqrt(a * (1 - s)), np.sqrt(a * (1 + s))


def test_point_mass_formula_is_the_eigenproblem_with_J_zero():
    # the explicit roots and the 2 x 2 eigenproblem are the same closed form
    np.testing.assert_allclose(
        point_mass_closed_form(5.0, 3.0, 1000.0, 2000.0),
        closed_form(5.0, 3.0, 1000.0, 2000.0, 0.0)[0],
        rtol=1e-13,
    )


def _payload(dims):
    body = RigidBody.box(M2, dims)
    a, b, c = (0.5 * d for d in dims)
    slings = tuple(Sling((sx * a, sy * b, c), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))
    return body, PayloadSpec(body, slings)


@pytest.mark.parametrize("mode, hook_kind", [(0, "point"), (1, "point"), (1, "block")])
def test_double_pendulum_frequencies_match_closed_form(mode, hook_kind):
    # hook_kind "block": the hook as a rigid block of the same mass with the rope's pin and
    # the slings' hook point both at its centre of mass: no moment reaches it, its turn
    # is free and decoupled, and the closed form is the point hook's
    dims = (0.4, 0.4, 0.4)  # a compact payload: J = 53 kg m^2 against m2 l2^2 ~ 2.4e4
    body, spec = _payload(dims)
    if hook_kind == "block":
        block = HookBlock(RigidBody.box(M1, (0.5, 0.5, 0.5)), (0.0, 0.0, 0.0), ((0.0, 0.0, 0.0),))
        spec = replace(spec, hook=block)
    sys = rig.system(ROPE_L, M1 if hook_kind == "point" else 0.0, spec)
    st = sys.static_start()
    x = st.q
    top = np.array([rig.X_T, 0.0, rig.H])
    hook = sys.hook_position(x)
    com, _ = sys.payload_pose(x)
    L1 = float(np.linalg.norm(hook - top))  # stretched lengths at equilibrium
    l2 = float(np.linalg.norm(com - hook))
    J = float(body.inertia_matrix[1, 1])
    w, phi = closed_form(L1, l2, M1, M2, J)
    th = phi[:, mode] / np.max(np.abs(phi[:, mode])) * 5e-3 * w[mode]  # angle rates [rad/s]
    w_bodies = [np.array([0.0, -th[1], 0.0])]
    if hook_kind == "block":  # the block translates with the rope's end, its turn at rest
        w_bodies = [np.zeros(3), *w_bodies]
    s0 = rig.swing_state(sys, st, np.array([0.0, -th[0], 0.0]), w_bodies)
    scheme = generalized_alpha(0.8)
    T = 2 * np.pi / w[mode]
    outs, _, _ = simulate(sys, s0, 0.75 * T, H_STEP, scheme)  # 3/4 period: 4 parameters fitted
    t = np.array([s.t for s in outs])
    xh = np.array([sys.hook_position(s.q)[0] for s in outs]) - hook[0]
    w_fit = rig.fit_frequency(t, xh, 0.9 * w[mode])
    w_expected = rig.numerical_frequency(scheme, w[mode], H_STEP)[0]
    assert w_fit == pytest.approx(w_expected, rel=RTOL), (w_fit, w_expected, w[mode])
