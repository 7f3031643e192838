"""The crane's energies and drive powers outside the rope (``CraneWorkspace._energies``,
``drive_power``: one compiled pass, ``crane._frame_terms``)
against independent computations: 0.5 eta'^T M_s eta' from the assembled mass matrix,
eta'^T C_s eta' from the assembled damping matrix, the structure's own omega and f_g,
and the trolley point's velocity with numpy's cross product on a slewing crane."""

import dataclasses

import numpy as np
import pytest

from cranedyn.cable import CableSection
from cranedyn.motion.profiles import Constant, ConstantSpeed
from cranedyn.scenario.build import reduced_t8063
from cranedyn.system import CraneModel, CraneParts, RemeshRule, RopeMesh, static_start

ROPE = CableSection.circular(radius=0.01, E=50e9, rho=7850.0)
M_T = 5000.0  # trolley mass [kg]


def quadratic_slew(t: float) -> tuple[float, float, float]:
    return 0.3 + 0.05 * t + 0.01 * t * t, 0.05 + 0.02 * t, 0.02


@pytest.fixture(scope="module")
def t8063():
    return reduced_t8063(20, True, 0.01)


def crane(structure, trolley, slew_law=None):
    p = CraneParts(
        structure, ROPE, trolley, ConstantSpeed(30.0, 0.5, ramp=2.0),
        3000.0, trolley_mass=M_T, rule=RemeshRule(2.0), slew_law=slew_law,
    )  # fmt: skip
    return CraneModel(p, RopeMesh.initial(30.0, p.rule))


def states(model, t, k, seed):
    s0 = static_start(model)
    rng = np.random.default_rng(seed)
    n = model.ndof
    for _ in range(k):
        yield dataclasses.replace(
            s0,
            t=t,
            q=s0.q + 1e-3 * rng.normal(size=n),
            v=0.1 * rng.normal(size=n),
            qdd=rng.normal(size=n),
            lam=s0.lam + 1e2 * rng.normal(size=3),
        )


def close(a, b, scale):
    assert abs(a - b) <= 1e-12 * scale, (a, b)


def test_structure_and_trolley_energies_equal_the_assembled_matrices(t8063):
    """Trolley at rest (x_T' = 0), no slewing: the structure's and trolley's kinetic
    energy is 0.5 eta'^T M_s eta' (M_s = I + m_T J^T J, ``mass``), the damping loss
    eta'^T C_s eta' (``forces``' C), the potential 0.5 eta^T diag(omega^2) eta - f_g eta."""
    model = crane(t8063, Constant(30.0))
    n = model.n_struct
    om2 = np.asarray(t8063.omega, float) ** 2
    fg = np.asarray(t8063.f_gravity, float)
    for s in states(model, 1.0, 3, 1):
        ws = model.workspace()
        e = ws.energies(s.t, s.q, s.v)
        p = ws.drive_power(s.t, s.q, s.v, s.lam, s.qdd)
        eta, etad = s.q[:n], s.v[:n]
        Ms = ws.mass(s.t).toarray()[:n, :n]
        T_ref = 0.5 * etad @ Ms @ etad
        close(e["structure_kinetic"] + e["trolley_kinetic"], T_ref, T_ref)
        assert e["trolley_kinetic"] > 0.0
        V_ref = 0.5 * eta @ (om2 * eta) - fg @ eta
        close(e["structure_potential"], V_ref, abs(0.5 * eta @ (om2 * eta)) + abs(fg @ eta))
        Cs = ws.forces(s.t, s.q, s.v).C.toarray()[:n, :n]
        D_ref = etad @ Cs @ etad
        close(p["structure_damping"], D_ref, D_ref)
        rP = ws.trolley_point(s.t, eta)[0]
        g = np.asarray(model.parts.gravity, float)
        close(e["trolley_gravity"], -M_T * g @ rP, M_T * 9.81 * np.abs(rP).sum())
        assert p["trolley"] == 0.0  # x_T' = 0: the trolley drive does no work


def test_moving_trolley_on_the_slewing_crane(t8063):
    """Trolley running out on the turning jib: v_P = J eta' + (X_P' + J' eta) x_T'
    + W e_z x r_P (numpy's cross product), T_T = m_T |v_P|^2 / 2; the trolley drive's
    power F . (X_P' + J' eta) x_T' + m_T (r_P'' - g) . (X_P' + J' eta) x_T'; the
    structure's kinetic energy 0.5 eta'^T eta' + ``SlewTerms.kinetic_extra``."""
    model = crane(t8063, ConstantSpeed(14.0, 1.0, ramp=2.0), quadratic_slew)
    n = model.n_struct
    for s in states(model, 1.0, 3, 2):
        ws = model.workspace()
        e = ws.energies(s.t, s.q, s.v)
        p = ws.drive_power(s.t, s.q, s.v, s.lam, s.qdd)
        eta, etad = s.q[:n], s.v[:n]
        rP, J, dJ, dX, (_, xd, _) = ws.trolley_point(s.t, eta)
        assert xd > 0.0
        wd = quadratic_slew(s.t)[1]
        tangent = dX + dJ @ eta
        vP = J @ etad + tangent * xd + np.cross([0.0, 0.0, wd], rP)
        T_T = 0.5 * M_T * vP @ vP
        close(e["trolley_kinetic"], T_T, T_T)
        Ts = 0.5 * etad @ etad + model.slew.kinetic_extra(wd, eta, etad)
        close(e["structure_kinetic"], Ts, abs(Ts) + etad @ etad)
        aP = ws.trolley_acceleration(s.t, s.q, s.v, s.qdd)[1] - np.asarray(model.parts.gravity)
        F = -s.lam
        P_ref = (F @ tangent + M_T * aP @ tangent) * xd
        scale = (np.abs(F).sum() + M_T * np.abs(aP).sum()) * abs(xd)
        close(p["trolley"], P_ref, scale * np.abs(tangent).sum())
        others = sum(v for k, v in e.items() if k != "total")
        close(e["total"], others, sum(abs(v) for k, v in e.items() if k != "total"))
