"""The structure's wind load in the crane's time loop (docs/wind.md, "Wind on the
structure in the time loop"): its modal force against the projection of the member load
vector, the crane's static response in a steady wind against the full FE model's, and
the energy balance of a windy run (drives + wind)."""

import dataclasses

import numpy as np
import pytest

from cranedyn.integrate import newmark
from cranedyn.scenario.build import build
from cranedyn.scenario.builtin import builtin_toml
from cranedyn.scenario.toml_io import load_scenario_text
from cranedyn.structure import assemble, static_solve, t8063
from cranedyn.structure.wind import StructureWind, member_wind_load
from cranedyn.system import CraneModel, run, static_start
from cranedyn.system.slewing import rotation_z
from cranedyn.wind import MeanProfile, OperatingGust, WindField


def _windy(table: str):
    return load_scenario_text(builtin_toml("paper-straight") + "\n[wind]\n" + table)


@pytest.mark.parametrize("theta", [0.0, 0.9, -2.5])
def test_modal_force_is_the_projection_of_the_member_load(theta):
    # any basis will do (the projection is linear): a random one, 6 columns
    model = t8063()
    Phi = np.random.default_rng(1).standard_normal((model.ndof, 6))
    beta = 0.6
    field = WindField(MeanProfile(18.0, z_ref=68.0), direction=beta)
    sw = StructureWind(model, Phi, field)
    f = member_wind_load(model, field.profile.speed_at, beta - theta)
    ref = Phi.T @ f
    # the same sums in another order: round-off, 1e-12 of the largest term
    scale = np.abs(Phi).max() * np.abs(f).sum()
    np.testing.assert_allclose(sw.modal_force(3.0, theta), ref, rtol=0, atol=1e-12 * scale)
    # the resultant, in the inertial frame: the structure frame's sum turned by theta
    tot = rotation_z(theta) @ f.reshape(-1, 6)[:, :3].sum(axis=0)
    np.testing.assert_allclose(
        sw.resultant(3.0, theta), tot, rtol=1e-12, atol=1e-9 * abs(tot).max()
    )


def test_gust_scales_the_modal_force_with_the_squared_speed():
    # a uniform field (alpha = 0) plus the operating gust dU(t): the load ~ (U + dU)^2
    # with c_f frozen at the mean speed's (module docstring of structure.wind)
    model = t8063()
    Phi = np.random.default_rng(2).standard_normal((model.ndof, 3))
    gust = OperatingGust(6.0, 1.0, 10.5)
    field = WindField(MeanProfile(15.0, z_ref=68.0, alpha=0.0), direction=0.0, gust=gust)
    sw = StructureWind(model, Phi, field)
    f0 = sw.modal_force(0.0)
    t = 1.0 + 0.5 * 10.5  # the gust's peak, +0.74 V_gust
    U = 15.0 + gust.delta(t)
    np.testing.assert_allclose(sw.modal_force(t), f0 * (U / 15.0) ** 2, rtol=1e-13)


# slow (11 s on a quiet machine: the T8063 with 100 modes, the stiffness assembled and factored for the
# wind's static correction, two static starts): make test-all runs it
@pytest.mark.slow
def test_static_response_in_a_steady_wind_equals_the_full_fe_model():
    # a uniform steady wind across the jib (alpha = 0, no turbulence) on the structure
    # only (no drag on the rope and hook: the hook hangs vertically below the trolley in
    # both runs, so the rope's pull on the jib is the same); the crane's static response
    # to the wind is the difference of the static starts with and without it
    U, beta = 20.0, 90.0
    su = build(
        _windy(
            f"speed = {U}\ndirection = {beta}\nreference_height = 68.0\nalpha = 0.0\n"
            "CdA = 0.0\nrope_Cdn = 0.0\nrope_Cdt = 0.0\n"
        )
    )
    assert su.parts.structure_wind is not None
    st = su.parts.structure
    calm = dataclasses.replace(su.parts, structure_wind=None)
    s_w = static_start(CraneModel(su.parts, su.mesh), options=su.options)
    s_0 = static_start(CraneModel(calm, su.mesh), options=su.options)
    d_eta = s_w.q[: st.n] - s_0.q[: st.n]
    sm = st.model
    K, _ = assemble(sm)
    f = member_wind_load(sm, lambda z: np.full_like(z, U), np.deg2rad(beta))
    u = static_solve(sm, f, K=K).u.reshape(-1, 6)
    for name in ("jib_tip", "mast_top"):
        nodes, w = sm.point(name)
        full = np.asarray(w) @ u[np.asarray(nodes), :3]
        reduced = st.point_jacobian(name)[1] @ d_eta
        # the load is in the span of the static correction: the reduced static response
        # is the full one to round-off (6e-11 in test_structure_wind), plus the static
        # solve's Newton tolerance; measured 8.8e-11 (jib tip), 2.4e-10 (mast top) of the
        # largest component; bound 1e-7
        np.testing.assert_allclose(reduced, full, rtol=0, atol=1e-7 * np.abs(full).max())
    assert abs(full[1]) > 0.1  # a real deflection is compared (0.12 m at the mast top)


# slow (14 s on a quiet machine: the T8063, the wind's correction, a turbulence box,
# 100 steps of the 190-coordinate crane): make test-all runs it
@pytest.mark.slow
def test_windy_run_energy_equals_work_of_drives_and_wind():
    # paper-straight in a turbulent wind at 60 deg (drag on rope, hook and structure);
    # trapezoidal Newmark (no numerical dissipation); the wind's work is metered as the
    # drives' (WorkMeter: drive_power's "wind" = rope + hook + f_wind . eta')
    su = build(
        _windy(
            "speed = 15.0\ndirection = 60.0\nreference_height = 68.0\nturbulence = 0.15\n"
            "seed = 3\nCdA = 2.0\n"
        )
    )
    r = run(su.parts, su.mesh, 5.0, 0.05, newmark(), options=su.options, output_every=10)
    E = np.array([m.energies(s.t, s.q, s.v)["total"] for m, s in r.states])
    W = np.array([w["trolley"] + w["hoist"] - w["structure_damping"] + w["wind"] for w in r.work])
    t = np.array([s.t for _, s in r.states])
    jumps = np.array([sum(ev.energy_jump for ev in r.events if ev.t <= tt) for tt in t])
    err = np.abs(E - E[0] - W - jumps).max()
    Wmax = np.abs(W).max()
    # as the flexible slewing balance (tests/slew): the trapezoidal metering of the
    # powers at dt = 0.05 s and the modified Newton's tolerance; measured 4.6e-5 of the
    # largest work (2.4 J of 5.3e4 J); bound 5e-4
    bound = 5e-4 * Wmax
    assert err < bound, (err, Wmax)
    # the structure's share of the wind's work (663 J measured) is well above the bound:
    # leaving it out would fail the balance
    assert abs(r.work[-1]["wind_structure"]) > 10 * bound, r.work[-1]
