"""Wind drag on the hook block and the payload bodies (``PayloadSystem.drag``: the rope's
point law ``cable.drag.hook_drag`` at each of a body's four points with a quarter of its
drag area, the relative velocity of each point): the steady offset under a uniform wind
against the closed form of the double pendulum under horizontal forces, the tangents by
central differences, and the structured step against the sparse path.

Closed form (uniform wind U along y, bodies at rest): the point hook m1 carries
F1 = rho CdA_1 U^2 / 2 (the crane's hook drag, wind.CdA), the payload m2 carries
F2 = rho CdA_2 U^2 / 2 (all four points at the same relative velocity U). The payload's
sling pyramid is rigid while taut and hangs along the resultant on it; the rope along the
resultant on both:

    tan th2 = F2 / (m2 g),    tan th1 = (F1 + F2) / ((m1 + m2) g).
"""

from dataclasses import replace

import numpy as np
import pytest

from cranedyn.cable.drag import RopeAero
from cranedyn.integrate import generalized_alpha
from cranedyn.integrate.dynamics import simulate
from cranedyn.integrate.newton import NewtonOptions
from cranedyn.system import CraneModel, RopeMesh
from cranedyn.system.payload import (
    HookBlock,
    PayloadSpec,
    PayloadSystem,
    RigidBody,
    Sling,
    StructuredPayloadSystem,
)

from . import rig

M1, M2 = 1000.0, 2000.0  # [kg]
U = 20.0  # [m/s]
CDA_HOOK, CDA_PAY = 2.0, 6.0  # [m^2]
SLINGS = tuple(Sling((sx * 0.3, sy * 0.3, 0.3), 3.0, 5e7) for sx in (-1, 1) for sy in (-1, 1))


def _wind(U0: float, shear: float = 0.0):
    """A wind along y, U(z) = U0 + shear (z - 30 m) (a WindSampler: V, dV/dz)."""

    def sample(t, pts):
        pts = np.asarray(pts, float).reshape(-1, 3)
        V = np.zeros_like(pts)
        V[:, 1] = U0 + shear * (pts[:, 2] - 30.0)
        dV = np.zeros_like(pts)
        dV[:, 1] = shear
        return V, dV

    return sample


def _crane(hook_mass, aero):
    c = rig.crane(5.0, hook_mass)
    p = replace(c.parts, aero=aero)
    return CraneModel(p, RopeMesh.initial(5.0, p.rule, 2))


def test_uniform_wind_offsets_hook_and_payload_by_the_closed_form():
    # the rope itself without drag (Cdn = Cdt = 0), the hook with wind.CdA; the static
    # start carries the wind as a load (ramped with gravity). Tolerance 2e-4 of the
    # angle: the rope's bending boundary layer sqrt(EI / T) / L1 = 1.2e-4, its mass
    # 5e-5 of the hook's, the slings' and bars' give (second order in the angle)
    aero = RopeAero(d=0.02, wind=_wind(U), Cdn=0.0, Cdt=0.0, hook_CdA=CDA_HOOK)
    spec = PayloadSpec(RigidBody.box(M2, (0.6, 0.6, 0.6)), SLINGS, payload_CdA=CDA_PAY)
    sys_ = StructuredPayloadSystem(_crane(M1, aero), spec)
    st = sys_.static_start()
    F1 = 0.5 * aero.rho * CDA_HOOK * U * U
    F2 = 0.5 * aero.rho * CDA_PAY * U * U
    th2 = np.arctan(F2 / (M2 * rig.G))
    th1 = np.arctan((F1 + F2) / ((M1 + M2) * rig.G))
    top = np.array([rig.X_T, 0.0, rig.H])
    hook = st.q[sys_.i_node : sys_.i_node + 3]
    pay = sys_.payload_pose(st.q)[0]
    d1, d2 = hook - top, pay - hook
    assert np.arctan2(d1[1], -d1[2]) == pytest.approx(th1, rel=2e-4)
    assert np.arctan2(d2[1], -d2[2]) == pytest.approx(th2, rel=2e-4)
    assert abs(d1[0]) < 1e-6 and abs(d2[0]) < 1e-6  # nothing along the jib
    # the rope pulls the trolley (lambda: its force on it) downwind by the whole drag
    # and down by the hung weight with the rope's (Newton's tolerance, 1e-6)
    W = (M1 + M2 + rig.ROPE.rhoA * 5.0) * rig.G
    np.testing.assert_allclose(st.lam[1:], [F1 + F2, -W], rtol=1e-6)
    assert th2 > 0.05  # 0.08 rad: a visible offset
    # and the state is steady: a second of the run keeps it (the drag on bodies at rest
    # in a steady wind is a constant load; 1e-6 m: Newton's tolerance)
    _, last, _ = simulate(sys_, st, 1.0, 0.05, generalized_alpha(0.8))
    np.testing.assert_allclose(last.q, st.q, atol=1e-6)


def _fd(sys_, x, v):
    f = sys_.forces(0.0, x, v)
    K, C = f.K.toarray(), f.C.toarray()
    Kfd, Cfd = np.empty_like(K), np.empty_like(C)
    # steps: 1e-6 m in x (as test_payload_bodies); 1e-4 m/s in v, since the bodies' rows
    # carry bar forces ~1e5 N whose round-off 1e-11 N over 2e-6 would be ~1e-5 of C,
    # while the drag's third derivative leaves h^2 c / |w| ~ 1e-9 at 1e-4
    hx, hv = 1e-6, 1e-4
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = 1.0
        Kfd[:, j] = (sys_.forces(0.0, x + hx * e, v).F - sys_.forces(0.0, x - hx * e, v).F) / (
            2 * hx
        )
        Cfd[:, j] = (sys_.forces(0.0, x, v + hv * e).F - sys_.forces(0.0, x, v - hv * e).F) / (
            2 * hv
        )
    return K, Kfd, C, Cfd


@pytest.mark.parametrize("with_block", [False, True])
def test_drag_tangents_match_central_differences(with_block):
    # a sheared wind (dV/dz: the z column of K) and moving, turning bodies (each point's
    # own relative velocity): K and C of the whole system against central differences
    # of F; 1e-6 of max |K| and of max |C| (measured ~1e-9 and ~7e-8)
    aero = RopeAero(d=0.02, wind=_wind(15.0, 0.3), hook_CdA=1.0)
    hook = HookBlock(RigidBody.box(800.0, (1.0, 0.8, 0.6))) if with_block else None
    spec = PayloadSpec(
        RigidBody.box(M2, (2.0, 0.6, 0.6)),
        SLINGS,
        hook,
        payload_CdA=CDA_PAY,
        hook_CdA=3.0 if with_block else 0.0,
    )
    sys_ = PayloadSystem(_crane(0.0 if with_block else M1, aero), spec)
    # about the still-air equilibrium (in the sheared wind a long body weathervanes: its
    # free turn about the hook has no static rest)
    x = PayloadSystem(_crane(0.0 if with_block else M1, None), spec).static_start(2).q
    rng = np.random.default_rng(3)
    x = x + 1e-3 * rng.standard_normal(x.size)
    v = 0.5 * rng.standard_normal(x.size)
    K, Kfd, C, Cfd = _fd(sys_, x, v)
    assert np.max(np.abs(C[sys_.n_c :, sys_.n_c :])) > 1.0  # the bodies' drag damps
    assert np.max(np.abs(K - Kfd)) < 1e-6 * np.max(np.abs(K))
    assert np.max(np.abs(C - Cfd)) < 1e-6 * np.max(np.abs(C))


def test_structured_step_with_drag_equals_the_sparse_path():
    # the drag's damping enters the structured Jacobian's bodies' block (gamma' C):
    # with full Newton both paths give the same states (1e-10 m, as without wind)
    aero = RopeAero(d=0.02, wind=_wind(15.0, 0.3), hook_CdA=1.0)
    hook = HookBlock(RigidBody.box(800.0, (1.0, 0.8, 0.6)))
    spec = PayloadSpec(RigidBody.box(M2, (2.0, 0.6, 0.6)), SLINGS, hook, 0.0, 100.0, 1e-4, 6.0, 3.0)
    finals = []
    for cls in (PayloadSystem, StructuredPayloadSystem):
        sys_ = cls(_crane(0.0, aero), spec)
        st = cls(_crane(0.0, None), spec).static_start(load_steps=2)
        s0 = rig.swing_state(
            sys_, st, np.array([0.0, -0.02, 0.01]), [np.zeros(3), np.ones(3) * 0.05]
        )
        _, last, _ = simulate(
            sys_, s0, 0.5, 0.05, generalized_alpha(0.8), NewtonOptions(reuse_jacobian=False)
        )
        finals.append(last)
    np.testing.assert_allclose(finals[1].q, finals[0].q, rtol=0, atol=1e-10)


def test_cranedyn_run_of_a_payload_in_the_wind(tmp_path):
    # [wind] + [payload] through the runner (refused before the bodies had drag): the
    # example with a 2.4 m^2 payload in a steady 12 m/s wind across the jib, the beam
    # along the jib (yaw 0: no weathervaning, so the static start carries the wind).
    # The start hangs downwind; the energy balance with the wind's work holds step by
    # step (each step's bound 1 J + 1 %; measured residual < 0.1 J): asserted < 1 J.
    import json
    import pathlib

    import xarray as xr

    from cranedyn.cli import main

    example = (
        pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
    )
    text = example.read_text().replace("yaw = 0.3 ", "yaw = 0.0 ")
    text = text.replace("sling_EA = 5e7              # N", "sling_EA = 5e7\ndrag_area = 2.4")
    text += "\n[wind]\nspeed = 12.0\ndirection = 90.0\nturbulence = 0.0\n"
    sc = tmp_path / "wind.toml"
    sc.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(sc), "--out", str(out), "--t-end", "0.5", "--quiet", "--no-plots"]) == 0
    s = json.loads((out / "summary.json").read_text())
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        y0 = float(ds["payload_centre_y"].values[0])
        hook_y0 = float(ds["hook_y"].values[0])
    assert y0 > hook_y0 > 0.0  # blown downwind (+y), the payload further than the hook
    assert s["payload_energy_residual_max_J"] < 1.0
