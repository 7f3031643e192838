"""Hook block and payload on the reeved hoist rope (n falls as one bundle + the runs'
series compliance, docs/hoisting.md §2): statics and the vertical bounce against closed
forms.

Statics. The trolley carries everything that hangs: lambda = -(m_h + m_p + m_falls) g e_z.
The bundle's bottom node (the block's rope point) hangs

    drop = (M g L / n + rhoA g L^2 / 2) / EA + W L_runs / (n^2 EA)     (M = m_h + m_p)

below L (each fall carries M g / n plus its own weight below; the runs' stretch at
T = W / n shared by the n falls: tests/hoist's closed form, now with the bodies' mass).
Below the node: the pin (zero-length spring k_p = m_h (2 pi f_r)^2, stretched by M g /
k_p), the block's rope point -> hook point, the sling (L_s (1 + m_p g / EA_s)) and the
payload's attachment -> centre.

Bounce. The vertical motion is a chain trolley -k_1- node -k_p- block (m_h) -k_s-
payload (m_p) with k_1 = n^2 EA / (n L + L_runs) (``Reeving.hook_stiffness``), the node
massless (the falls' mass by Rayleigh on the block: m_f / 3 (1 + a + a^2), a = c k_1,
as tests/hoist), k_s = EA_s / L_s:

    M = diag(m_h + m_f,eff, m_p),  K = [[k + k_s, -k_s], [-k_s, k_s]],  k = 1/(1/k_1 + 1/k_p)
"""

import numpy as np
import pytest
from scipy.linalg import eigh

from cranedyn.cable import CableSection
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import consistent_state, simulate
from cranedyn.motion.profiles import Constant
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh
from cranedyn.system.payload import (
    HookBlock,
    PayloadSpec,
    RigidBody,
    Sling,
    StructuredPayloadSystem,
)
from cranedyn.system.reeving import Reeving, RopePath

from . import rig

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0, tension_only=True)
H, G, X_T, L = 68.0, 9.81, 40.0, 30.0
M_H, M_P = 1500.0, 4000.0  # hook block, payload [kg]
L_S, EA_S = 2.0, 5e7  # the sling [m], [N]
F_R = 300.0  # rigidity frequency [Hz]: the bars' share of the bounce ~ (f / f_r)^2 ~ 1e-5
ROPE_POINT, HOOK_POINT, ATTACH = (0.0, 0.0, 0.3), (0.0, 0.0, -0.3), (0.0, 0.0, 0.25)


def _system(n: int, scale: float = 1.0) -> tuple[Reeving, StructuredPayloadSystem]:
    """A 2- or 4-fall bundle of L on the rigid track with a hook block and a payload on
    one vertical sling (masses times ``scale``; box bodies: the points' offsets do not
    depend on the mass)."""
    rv = Reeving(n, ROPE, RopePath())
    p = CraneParts(
        RigidTrack(H), rv.bundle_section(), Constant(X_T), Constant(L), 0.0,
        rule=RemeshRule(L / 3.0), reeving=rv,
    )  # fmt: skip
    crane = CraneModel(p, RopeMesh.initial(L, p.rule, 3))
    hook = HookBlock(RigidBody.box(scale * M_H, (0.6, 0.4, 0.6)), ROPE_POINT, (HOOK_POINT,))
    spec = PayloadSpec(
        RigidBody.box(scale * M_P, (1.0, 1.0, 0.5)),
        (Sling(ATTACH, L_S, EA_S),),
        hook,
        rigidity_frequency=F_R,
    )
    return rv, StructuredPayloadSystem(crane, spec)


@pytest.mark.parametrize("n", [2, 4])
def test_reeved_hook_block_and_payload_hang_by_the_closed_form(n):
    rv, sys_ = _system(n)
    st = sys_.static_start()
    m_f = n * ROPE.rhoA * L
    W = G * (M_H + M_P + m_f)
    # the multiplier: everything that hangs (1e-9 relative: the Newton tolerance)
    np.testing.assert_allclose(st.lam, [0.0, 0.0, -W], rtol=0, atol=1e-9 * W)
    np.testing.assert_allclose(rv.fall_tensions(float(np.linalg.norm(st.lam))), W / n, rtol=1e-9)
    runs = rv.path.runs_length(X_T)
    M = M_H + M_P
    drop = (M * G * L / n + ROPE.rhoA * G * L**2 / 2) / ROPE.EA + W * runs / (n * n * ROPE.EA)
    node = st.q[sys_.i_node : sys_.i_node + 3]
    # the bundle with the bodies hangs as tests/hoist's with a point mass: exact up to the
    # runs' fixed point (1e-12 m) and Newton's tolerance (1e-9 m)
    np.testing.assert_allclose(node, [X_T, 0.0, H - L - drop], atol=1e-9)
    assert W * runs / (n * n * ROPE.EA) > 0.01  # the runs' stretch is in it (1.9-8.5 cm)
    # below the node, the pin, the block, the sling and the payload: the pin's and the
    # sling's stretch exact; the bars' give, the load per body mass over the rigidity
    # rate, (M / m_h) g / (2 pi f_r)^2 = 2.7e-5 m in the block and as much again in the
    # payload (measured 2.0e-5 and 4.7e-5 m): 1e-4 m
    k_pin = M_H * (2 * np.pi * F_R) ** 2
    z_block = node[2] - M * G / k_pin - ROPE_POINT[2]
    hook = sys_.hook_position(st.q)
    np.testing.assert_allclose(hook, [X_T, 0.0, z_block], atol=1e-4)
    z_pay = z_block + HOOK_POINT[2] - L_S * (1 + M_P * G / EA_S) - ATTACH[2]
    np.testing.assert_allclose(sys_.payload_pose(st.q)[0], [X_T, 0.0, z_pay], atol=1e-4)


def _bounce_reference(rv: Reeving, n: int) -> np.ndarray:
    """The chain's two vertical frequencies [rad/s] (module docstring)."""
    k1 = rv.hook_stiffness(L, X_T)
    k_pin = M_H * (2 * np.pi * F_R) ** 2
    k = 1.0 / (1.0 / k1 + 1.0 / k_pin)
    a = rv.compliance(X_T) * k1
    m_f = n * ROPE.rhoA * L / 3 * (1 + a + a * a)
    k_s = EA_S / L_S
    w2 = eigh(np.array([[k + k_s, -k_s], [-k_s, k_s]]), np.diag([M_H + m_f, M_P]))[0]
    return np.sqrt(w2)


@pytest.mark.parametrize("n", [2, 4])
def test_reeved_hook_block_bounce_frequency_against_the_chain(n):
    # released from the equilibrium of 1 % lighter bodies (mostly the low mode); the
    # frequency of the payload's vertical motion from its zero crossings about the full
    # equilibrium, against the low mode of the chain passed through generalized-alpha's
    # own frequency map (rig.numerical_frequency: 3e-4 at w h = 0.09). Tolerance 2e-3:
    # the Rayleigh falls' mass (m_f / M ~ 3 %, its error ~ (m_f / M)^2 / 90 ~ 1e-5), the
    # bars' compliance (f / f_r)^2 ~ 1e-5, the high mode's ripple (amplitude ratio
    # ~ (w1 / w2)^2 ~ 1 %) on the crossing times, averaged over 3 periods (~1e-3).
    # Measured: 1.7e-4 (2 falls), 4.7e-4 (4 falls).
    rv, sys_ = _system(n)
    eq = sys_.static_start()
    light = _system(n, 0.99)[1].static_start()
    s0 = consistent_state(sys_, 0.0, light.q, np.zeros_like(light.q))
    w_ref = _bounce_reference(rv, n)
    h = 0.01
    scheme = generalized_alpha(0.9)
    w_num = rig.numerical_frequency(scheme, w_ref[0], h)[0]
    t_end = 4.2 * 2 * np.pi / w_ref[0]
    z_eq = sys_.payload_pose(eq.q)[0][2]
    outs, _, _ = simulate(sys_, s0, t_end, h, scheme, output_every=1)
    t = np.array([s.t for s in outs])
    z = np.array([sys_.payload_pose(s.q)[0][2] for s in outs]) - z_eq
    i = np.where((z[:-1] < 0) & (z[1:] >= 0))[0]
    tc = t[i] - z[i] * (t[i + 1] - t[i]) / (z[i + 1] - z[i])
    w = 2 * np.pi / np.mean(np.diff(tc))
    assert len(tc) >= 4
    assert w == pytest.approx(w_num, rel=2e-3)
    # the sling and the runs matter: the bodies as one mass on the falls alone would be
    # > 10 % off
    assert abs(np.sqrt(n * ROPE.EA / L / (M_H + M_P)) / w - 1) > 0.1
