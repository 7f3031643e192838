"""The slings' material damping (``payload.sling_damping_time``, Kelvin-Voigt on the
axial strain rate; docs/payload.md §2): its exact tangents, and the energy check
counting its loss (the bodies' energy lost in a free bounce = the metered damping work,
up to the scheme's second-order discretisation of the dissipation)."""

import numpy as np
import pytest

from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import consistent_state
from cranedyn.system.observables import Frame
from cranedyn.system.payload import PayloadSpec, RigidBody, Sling
from cranedyn.system.payload_loop import run_with_payload
from cranedyn.system.payload_observables import PayloadEnergy

from . import rig

BODY = RigidBody.box(2000.0, (0.6, 0.6, 0.6))
# soft slings (EA 1e6 N: the bounce on them at ~26 rad/s), so the bounce is resolved
SLINGS = tuple(Sling((sx * 0.3, sy * 0.3, 0.3), 3.0, 1e6) for sx in (-1, 1) for sy in (-1, 1))
TAU = 0.02  # [s]: zeta = tau omega / 2 ~ 0.26 of the bounce


def bouncing(tau: float):
    spec = PayloadSpec(BODY, SLINGS, sling_damping_time=tau)
    sys_ = rig.system(5.0, 1000.0, spec)
    st = sys_.static_start()
    s0 = rig.swing_state(sys_, st, np.array([0.0, -0.02, 0.01]), [np.array([0.03, 0.04, 0.0])])
    v = s0.v.copy()
    v[sys_.n_c + 2 :: 3] += 0.3  # the payload's points moving up at 0.3 m/s: a bounce
    return spec, sys_, consistent_state(sys_, 0.0, s0.q, v)


@pytest.mark.parametrize("slack", [False, True])
def test_sling_damping_tangents_match_central_differences(slack):
    # K = df/dx and C = df/dv of the damping forces at a moving state (taut slings, and
    # one state with the slings in the tension-only blend |eps| < delta, where the
    # slope s(eps) varies): central differences of step 1e-7 (m, m/s) have a truncation
    # error ~1e-14 relative and round-off ~1e-9 of the entries; tolerance 1e-6 of max
    spec, sys_, s0 = bouncing(TAU)
    x, v = s0.q.copy(), s0.v.copy()
    if slack:  # the payload raised to put the slings' strain into the blend
        eps = sys_.sling_tensions(x)[0] / 1e6
        x[sys_.n_c + 2 :: 3] += 3.0 * eps * 0.99
        e = np.linalg.norm(sys_.sling_vectors(x), axis=1) / 3.0 - 1.0
        assert np.all(np.abs(e) < spec.slack_strain)
    loc = sys_._local
    f, K, C, power = sys_.sling_damping(x, v)
    assert power > 0.0
    h = 1e-7
    Kfd, Cfd = np.zeros_like(K), np.zeros_like(C)
    for j, g in enumerate(loc):
        for M, which in ((Kfd, 0), (Cfd, 1)):
            a, b = [x.copy(), v.copy()], [x.copy(), v.copy()]
            a[which][g] += h
            b[which][g] -= h
            M[:, j] = (sys_.sling_damping(*a)[0] - sys_.sling_damping(*b)[0]) / (2 * h)
    np.testing.assert_allclose(K, Kfd, atol=1e-6 * np.abs(K).max())
    np.testing.assert_allclose(C, Cfd, atol=1e-6 * np.abs(C).max())
    # the power is the forces' work on the points: D = f . v (dissipation, >= 0)
    assert power == pytest.approx(float(f @ v[loc]), rel=1e-12)


def test_free_bounce_loss_equals_the_metered_sling_damping_work():
    # no drive moves, no wind, rho_inf = 1 (the trapezoidal rule: no numerical
    # dissipation of its own, measured 5e-4 J over the same run without damping): the
    # energy the system loses is the slings' damping. The recorded residual
    # E - E(0) - W, W = - the metered damping work (the trapezoidal rule on D(t)), is
    # the difference between the scheme's discrete dissipation (D at the mid-step
    # velocity, in effect) and the meter's (the mean of the end values):
    # h c (v1 - v0)^2 / 4 per step, second order in h. Measured: 0.905 J of 90.5 J at
    # h = 5 ms, 0.233 J at 2.5 ms (ratio 3.89). So: |residual| <= 2e-2 of the work at
    # 5 ms, and the ratio of the residuals at h and h/2 is 4 within 10 %: the metered
    # work converges to the loss at the order of the scheme
    spec, sys_, s0 = bouncing(TAU)
    crane = sys_.crane
    out = {}
    for h in (0.005, 0.0025):
        obs, rows = PayloadEnergy(), []

        def on_output(ws, share, work, obs=obs, rows=rows):
            rows.append((obs(Frame.of(ws, share)), dict(work)))

        run_with_payload(
            crane.parts, crane.mesh, 0.5, h, generalized_alpha(1.0), 1, spec=spec,
            state=s0, on_output=on_output,
        )  # fmt: skip
        total = np.array([r[0][1] for r in rows])
        w_sd = rows[-1][1]["sling_damping"]
        res = rows[-1][0][2]
        assert res == pytest.approx(total[-1] - total[0] + w_sd, abs=1e-9 * abs(total[0]))
        out[h] = (total[0] - total[-1], w_sd, res)
    loss, w_sd, res = out[0.005]
    assert loss > 50.0  # most of the bounce's energy (~ 90 J) is damped in 0.5 s
    assert abs(res) <= 2e-2 * w_sd
    assert out[0.005][2] / out[0.0025][2] == pytest.approx(4.0, rel=0.1)


def test_zero_damping_time_adds_nothing():
    # the default (0): no damping force, tangent or power (every number unchanged)
    _, sys_, s0 = bouncing(0.0)
    assert not sys_.has_sling_damping
    assert "sling_damping" not in sys_.energy_account(s0)[2]
    _, sys_d, _ = bouncing(TAU)
    assert sys_d.has_sling_damping
    rest = np.zeros_like(s0.v)  # at rest the damping force is zero
    np.testing.assert_array_equal(sys_d.forces(0.0, s0.q, rest).F, sys_.forces(0.0, s0.q, rest).F)
    # moving: the forces differ by exactly the damping at the local points
    dF = sys_d.forces(0.0, s0.q, s0.v).F - sys_.forces(0.0, s0.q, s0.v).F
    fs = sys_d.sling_damping(s0.q, s0.v)[0]
    assert np.abs(fs).max() > 1.0
    np.testing.assert_allclose(dF[sys_._local], fs, rtol=0, atol=1e-9)
    assert not np.any(np.delete(dF, sys_._local))


def test_structured_step_with_sling_damping_equals_the_sparse_path():
    # the damping's K and C enter the structured Jacobian's bodies' block (beta' K,
    # gamma' C): with full Newton both paths give the same states (1e-10 m, as the
    # paths without damping and with drag, test_payload_wind.py)
    from cranedyn.integrate.dynamics import simulate
    from cranedyn.integrate.newton import NewtonOptions
    from cranedyn.system.payload import PayloadSystem, StructuredPayloadSystem

    spec, sys_, s0 = bouncing(TAU)
    finals = []
    for cls in (PayloadSystem, StructuredPayloadSystem):
        m = cls(sys_.crane, spec)
        _, last, _ = simulate(
            m, s0, 0.1, 0.005, generalized_alpha(0.8), NewtonOptions(reuse_jacobian=False)
        )
        finals.append(last)
    np.testing.assert_allclose(finals[1].q, finals[0].q, rtol=0, atol=1e-10)
    assert np.abs(finals[0].q - s0.q).max() > 1e-3  # it moved


def test_the_scenario_key_is_validated_and_built():
    import pathlib

    from cranedyn.scenario.errors import ScenarioError
    from cranedyn.scenario.payload import payload_spec
    from cranedyn.scenario.toml_io import load_scenario_text

    example = pathlib.Path(__file__).resolve().parents[2] / "examples/payload/beam-lift.toml"
    text = example.read_text()
    old = "sling_EA = 5e7              # N"
    assert old in text
    assert payload_spec(load_scenario_text(text)).sling_damping_time == 0.0  # the default
    s = load_scenario_text(text.replace(old, old + "\nsling_damping_time = 0.05", 1))
    assert payload_spec(s).sling_damping_time == 0.05
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(text.replace(old, old + "\nsling_damping_time = 2.0", 1))
    assert "payload.sling_damping_time" in str(err.value) and "0 <= t <= 1" in str(err.value)
