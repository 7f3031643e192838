"""A snatch load: a hook falling on a slack rope and caught by it (tension-only law).

A light rope of unstretched length L0 hangs from a fixed point; the hook (point mass m)
starts at rest a height h above the point where the rope becomes taut, the rope
uniformly shortened (strain -h/L0, slack: no force). While slack the hook is in free
fall, z(t) = z0 - g t^2/2. Caught by the rope (stiffness k = EA/L0, mass neglected),
energy conservation from release to the lowest point, x the stretch there,

    m g (h + x) = k x^2 / 2   =>   x = (m g / k) (1 + sqrt(1 + 2 h k / (m g))),
    F_peak = k x = m g (1 + sqrt(1 + 2 h k / (m g))).

What the model adds and its size here: (1) the smoothing of the law stores
EA L0 delta^2/6 more at a given stretch (W = EA eps^2/2 + EA delta^2/6 above delta) and
pulls a little before eps = 0: a relative change of F_peak of order
EA L0 delta^2 / (m g h) + delta L0 / h = 7e-6 + 2e-3; (2) the rope's mass
(rho A L0 / m = 1e-3) is caught by its upper part before the hook is, and the
effective mass of a spring is a third of its own: O(1e-3); (3) generalized-alpha
(rho_inf = 0, see RHO_INF) at omega h = 0.032 dissipates O((omega h)^3) of the catch
mode's energy per step, ~3e-5 per step over ~50 steps, and the peak is sampled at the
steps: 1 - cos(omega dt / 2) = 1.3e-4. The sum is below 0.5 %; the test asserts 1 %.
"""

import numpy as np
import pytest

from cranedyn.cable import Cable, CableSection
from cranedyn.integrate.scheme import generalized_alpha

G = 9.81
L0, M, H = 10.0, 100.0, 0.5  # rope [m], hook [kg], free fall before the catch [m]
EA, RHOA = 1e6, 0.01  # [N], [kg/m]: k = 1e5 N/m, rope mass 0.1 kg
DELTA = 1e-4
# rho_inf = 0: full damping of the unresolved modes. A slack element has a zero-energy
# mode (|r'| shrinking along a straight element costs neither axial nor bending energy)
# and each slack-to-taut transition of the light rope nodes is an unresolved stiff
# impact; with rho_inf = 0.9 this light rope diverges (measured: the hook ends 18 m off
# free fall, even at dt = 1e-4 s), with rho_inf = 0.5 it is 0.13 m off at dt = 1e-3 s.
RHO_INF = 0.0


def _snatch(t_end, dt, tension_only=True):
    sec = CableSection(EA=EA, EI=1e-3, rhoA=RHOA, tension_only=tension_only, slack_strain=DELTA)
    n = 10
    # nodes at the shortened positions: the chord is L0 - h, the material length L0
    np.zeros(3)
    z = -np.linspace(0.0, L0 - H, n + 1)
    pos = np.column_stack([np.zeros(n + 1), np.zeros(n + 1), z])
    grad = np.tile([0.0, 0.0, -(L0 - H) / L0], (n + 1, 1))
    cab = Cable(pos, grad, np.linspace(0.0, L0, n + 1), sec)
    cab.fix(0, position=True)
    cab.add_point_mass(-1, M)
    cab.set_gravity((0.0, 0.0, -G))
    model = cab.build()
    res = model.simulate(model.state(), t_end=t_end, dt=dt, scheme=generalized_alpha(RHO_INF))
    return model, res


def test_hook_falls_freely_while_the_rope_is_slack():
    # until the hook has fallen h - 2 delta L0 no rope force reaches it but the blend's
    # (at most EA delta / 4 = 25 N, i.e. 0.25 m/s^2 on the hook, in the last few steps
    # where Gauss points of the hook's element enter the blend: 0.25/2 (2e-3 s)^2 =
    # 5e-7 m); free fall itself generalized-alpha integrates exactly (constant
    # acceleration). 1e-6 m of a 0.5 m fall; an axial force of the linear law would be
    # 50 kN here (last test), 1e5 times more.
    t_free = np.sqrt(2 * (H - 2 * DELTA * L0) / G)
    _model, res = _snatch(t_free, 1e-3)
    z = res.positions[:, -1, 2]
    z0 = -(L0 - H)
    assert np.abs(z - (z0 - G * res.t**2 / 2)).max() < 1e-6


def test_peak_force_of_the_catch_is_the_closed_form():
    k = EA / L0
    F_peak = M * G * (1 + np.sqrt(1 + 2 * H * k / (M * G)))
    t_catch = np.sqrt(2 * H / G)
    omega = np.sqrt(k / M)
    model, res = _snatch(t_catch + 1.2 * np.pi / omega, 1e-3)  # past the lowest point
    N = np.array([model.tension(t, q, xi=(1.0,))[-1, 0] for t, q in zip(res.t, res.q)])
    assert N.max() == pytest.approx(F_peak, rel=1e-2)  # see the module docstring
    # the linear law (a rope that pushes) gives no free fall: the shortened rope pushes
    # the hook down at once, F = EA h / L0 = 50 kN of compression at release
    model_lin, res_lin = _snatch(0.01, 1e-3, tension_only=False)
    N0 = model_lin.tension(0.0, res_lin.q[0], xi=(1.0,))[-1, 0]
    assert pytest.approx(-EA * H / L0, rel=1e-9) == N0
