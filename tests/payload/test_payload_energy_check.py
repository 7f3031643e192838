"""The per-step energy check of a payload run (``PayloadEnergyAccounts``: the crane's
account plus the bodies' kinetic, gravity, sling and rigidity strain energy, against the
drives' work) in the run loop (``run_with_payload``) and its recorded residual
(``energy_residual_system``, summary ``payload_energy_residual_*``)."""

from dataclasses import replace

import numpy as np

from cranedyn.integrate import generalized_alpha
from cranedyn.system.observables import Frame
from cranedyn.system.payload import PayloadEnergyAccounts, PayloadSpec, RigidBody, Sling
from cranedyn.system.payload_loop import run_with_payload
from cranedyn.system.payload_observables import PayloadEnergy

from . import rig

M_HOOK = 1000.0  # [kg]
BODY = RigidBody.box(2000.0, (0.6, 0.6, 0.6))
SLINGS = tuple(Sling((sx * 0.3, sy * 0.3, 0.3), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))


def test_free_swing_in_the_run_loop_loses_at_most_the_schemes_dissipation_per_step():
    # test_free_swing_conserves_energy_up_to_the_schemes_dissipation's swing, now through
    # the run loop with its step check and work meter: no drive moves (trolley and rope
    # length constant), so the recorded residual E - E(0) - W is the energy change. It
    # may only fall, by at most E_swing (1 - |lambda(w_max h)|^(2N)) (generalized-alpha's
    # amplification at the faster mode, rig.amplification); a rise is bounded by the
    # Newton tolerance (~0.03 J: tol_q 1e-6 m against forces ~3e4 N).
    spec = PayloadSpec(BODY, SLINGS)
    sys_ = rig.system(5.0, M_HOOK, spec)
    st = sys_.static_start()
    E_rest = sys_.energies(0.0, st.q, st.v)["total"]
    s0 = rig.swing_state(sys_, st, np.array([0.0, -0.02, 0.01]), [np.array([0.03, 0.04, 0.0])])
    E0 = sys_.energies(0.0, s0.q, s0.v)["total"]
    crane = sys_.crane
    obs = PayloadEnergy()
    rows = []

    def on_output(ws, share, work):
        rows.append((share.t, obs(Frame.of(ws, share)), dict(work)))

    h, t_end = 0.05, 3.0
    scheme = generalized_alpha(0.8)
    run_with_payload(
        crane.parts, crane.mesh, t_end, h, scheme, 1, spec=spec, state=s0, on_output=on_output
    )
    res = np.array([r[1][2] for r in rows])
    total = np.array([r[1][1] for r in rows])
    assert res[0] == 0.0
    np.testing.assert_allclose(res, total - E0, atol=1e-9 * abs(E0))  # no drive work
    N = round(t_end / h)
    bound = (E0 - E_rest) * (1 - abs(rig.amplification(scheme, 4.6 * h)[0]) ** (2 * N))
    assert np.all(np.diff(res) < 0.03)
    assert -res[-1] <= bound
    assert -res[-1] > 0.0  # the scheme did dissipate (the check sees the bodies' energy)


def test_a_step_that_gains_energy_is_refused():
    # a "step" whose end state moves the bodies twice as fast as the start (a spurious
    # root: energy from nowhere) exceeds the check's bound; the converged step does not
    spec = PayloadSpec(BODY, SLINGS)
    sys_ = rig.system(5.0, M_HOOK, spec)
    st = sys_.static_start()
    s0 = rig.swing_state(sys_, st, np.array([0.0, -0.02, 0.01]), [np.array([0.03, 0.04, 0.0])])
    acc = PayloadEnergyAccounts()
    v1 = s0.v.copy()
    v1[sys_.n_c :] *= 2.0
    excess, bound = acc(sys_, s0, replace(s0, t=0.05, v=v1))
    # twice the speed: the bodies' kinetic energy four times, a gain of 3 E_kin,b (no
    # drive works: the trolley and the rope stand), above the bound's 1 J + 1 %
    e = sys_.energies(0.0, s0.q, s0.v)["payload_kinetic"]
    assert excess == np.float64(excess) and abs(excess - 3.0 * e) < 1e-9 * e
    assert excess > bound
    same, bound0 = acc(sys_, s0, replace(s0, t=0.05))
    assert abs(same) < 1e-12 and same <= bound0
