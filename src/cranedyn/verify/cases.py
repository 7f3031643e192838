"""Verification cases that `cranedyn verify` runs: each compares cranedyn with an
independent reference (closed form, ODE to tight tolerance, finite differences, the
full FE model) and states its tolerance. The test suite checks the same physics in
more depth; these are the headline numbers a sceptical engineer asks for first.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..cable import Cable, CableSection
from ..cable.demo import rope_pendulum
from ..cable.element import elastic_forces
from ..constants import GRAVITY_VECTOR, G
from ..control import ClosedLoop, InputShaper, OpenLoop
from ..integrate import newmark
from ..motion.profiles import Constant, ConstantSpeed
from ..runner import run_scenario
from ..scenario import builtin_scenario
from ..scenario.build import build, reduced_t8063
from ..structure import assemble, static_solve
from ..structure.assembly import nodal_load
from ..structure.material import Q345
from ..structure.model import StructureModel
from ..structure.sections import box
from ..system import CraneModel, CraneParts, RemeshRule, RigidTrack, RopeMesh, run, static_start
from .references import hanging_rope_elongation, variable_length_pendulum
from .rods import extensible_elastica_tip

ROPE_R, ROPE_E, ROPE_RHO = 0.01, 50e9, 7850.0  # the paper's Table 2
M_HOOK = 30440.0 / G  # [kg]


@dataclass(frozen=True)
class Case:
    name: str
    reference: str
    unit: str
    tolerance: float  # on the relative error (or the absolute one when reference is 0)
    quick: bool
    run: Callable[[], tuple[float, float]]  # -> (reference value, cranedyn value)


@dataclass(frozen=True)
class Outcome:
    case: Case
    reference: float
    value: float
    error: float
    seconds: float

    @property
    def passed(self) -> bool:
        return bool(np.isfinite(self.error) and self.error <= self.case.tolerance)


def _rope():
    return CableSection.circular(radius=ROPE_R, E=ROPE_E, rho=ROPE_RHO)


def _tangent_fd():
    rng = np.random.default_rng(0)
    sec = _rope()
    l = rng.uniform(0.5, 2.0, 4)
    t = np.array([0.6, 0.0, -0.8])
    qe = np.stack(
        [
            np.stack(
                [
                    rng.normal(size=3),
                    t + 0.2 * rng.normal(size=3),
                    rng.normal(size=3) + li * t,
                    t + 0.2 * rng.normal(size=3),
                ]
            )
            for li in l
        ]
    )
    _, K, _ = elastic_forces(qe, l, sec.EA, sec.EI)
    Kfd = np.zeros_like(K)
    h = 1e-6
    for i in range(12):
        d2 = np.zeros((4, 12))
        d2[:, i] = h
        d = d2.reshape(4, 4, 3)
        Kfd[:, :, i] = (
            elastic_forces(qe + d, l, sec.EA, sec.EI)[0]
            - elastic_forces(qe - d, l, sec.EA, sec.EI)[0]
        ).reshape(4, 12) / (2 * h)
    return 0.0, float(np.abs(K - Kfd).max() / np.abs(K).max())


def _hanging_rope():
    sec = _rope()
    cab = Cable.straight((0, 0, 0), (0, 0, -60.0), 20, sec)
    cab.fix(0).add_point_mass(-1, M_HOOK).set_gravity(GRAVITY_VECTOR)
    m = cab.build()
    q = m.static_equilibrium()
    return hanging_rope_elongation(60.0, sec.rhoA, M_HOOK, sec.EA, g=G), float(
        -m.positions(q)[-1, 2] - 60.0
    )


def _pendulum():
    d = rope_pendulum(n_elements=10, t_end=35.0, dt=0.02)
    return d.period_reference, d.period


def _elastica():
    sec = CableSection(EA=1e3, EI=1.0, rhoA=1.0)
    cab = Cable.straight((0, 0, 0), (1.0, 0, 0), 16, sec)
    cab.fix(0, position=True, gradient=True).add_point_load(-1, (0.0, 0.0, -3.0))
    m = cab.build()
    q = m.static_equilibrium(load_steps=4)
    return extensible_elastica_tip(3.0, 1.0, 1.0, 1e3)[1], float(-m.positions(q)[-1, 2])


def _track_deflection():
    red = reduced_t8063(100, True, 0.01)
    sm = red.model
    assert sm.track is not None  # the T8063 model has its trolley track
    f = np.zeros(sm.ndof)
    nodes, w, _ = sm.track.point_weights(80.0)
    for n, wk in zip(nodes, w):
        f[6 * n + 2] -= wk * 36e3
    u = static_solve(sm, f, K=assemble(sm)[0]).u
    full = float(w @ u.reshape(-1, 6)[nodes, 2])
    eta = red.static_response(red.modal_force(f))
    return full, float((red.track_jacobian(80.0)[1] @ eta)[2])


def _crane_static():
    sec = _rope()
    p = CraneParts(
        reduced_t8063(100, True, 0.01),
        sec,
        Constant(47.3),
        Constant(60.0),
        M_HOOK,
        rule=RemeshRule(1.0),
    )
    st = static_start(CraneModel(p, RopeMesh.initial(60.0, p.rule, 20)))
    return G * (M_HOOK + sec.rhoA * 60.0), float(np.linalg.norm(st.lam))


def _energy_balance():
    p = CraneParts(
        RigidTrack(68.0),
        _rope(),
        ConstantSpeed(14.0, 1.0, ramp=2.0),
        ConstantSpeed(40.0, -0.5, ramp=1.0),
        M_HOOK,
        rule=RemeshRule(1.0),
    )
    r = run(p, RopeMesh.initial(40.0, p.rule, 40), 10.0, 0.01, newmark(), output_every=1000)
    (m0, s0), (m1, s1) = r.states[0], r.states[-1]
    dE = m1.energies(s1.t, s1.q, s1.v)["total"] - m0.energies(s0.t, s0.q, s0.v)["total"]
    dE -= sum(ev.energy_jump for ev in r.events)
    w = r.work[-1]
    return float(w["trolley"] + w["hoist"] - w["structure_damping"]), float(dE)


def _timoshenko_tip():
    sec = box("b", 0.5, 0.3, 0.01, 0.02)  # stubby: the shear term is ~11 % of the total
    L, P, n = 2.0, 1e5, 4
    X = np.linspace(0.0, L, n + 1)[:, None] * np.array([1.0, 0.0, 0.0])
    el = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    m = StructureModel(
        X,
        el,
        [sec.name] * n,
        np.tile([0.0, 0.0, 1.0], (n, 1)),
        {sec.name: sec},
        supports=[(0, (1, 1, 1, 1, 1, 1))],
    )
    u = static_solve(m, nodal_load(m, n, force=(0.0, 0.0, -P))).u.reshape(-1, 6)[n]
    return P * L**3 / (3 * Q345.E * sec.Iy) + P * L / (Q345.G * sec.Avz), float(-u[2])


def _zv_rigid_pendulum():
    # the built-in move levelled (rope 60 m throughout) on the rigid reference pendulum;
    # ZV tuned to sqrt(g/L): the residual left is the control-period sampling and the
    # pendulum's nonlinearity, below 1e-3 of the open loop's (tests/control/test_shapers.py)
    over = {
        "structure.model": "rigid",
        "rope.element_length": 6.0,
        "solver.dt": 0.05,
        "motion.path.end": [34.0, -60.0],
        "scenario.t_end": 60.0,
    }
    loop = ClosedLoop.from_scenario("paper-straight", 0.1, "rigid", over)
    ol = loop.run(OpenLoop()).summary["residual_sway_deg"]
    zv = loop.run(InputShaper("ZV", frequency=math.sqrt(G / 60.0))).summary["residual_sway_deg"]
    return 0.0, float(zv / ol)


def _paper_sway_vs_pendulum():
    sc = builtin_scenario("paper-straight")
    parts = build(sc).parts
    tl, rl = parts.trolley_law, parts.rope_length
    with tempfile.TemporaryDirectory() as out:
        run_scenario(sc, out, t_stop=20.0)
        with xr.open_dataset(f"{out}/results.nc") as ds:
            t, x, xi = ds["time"].values, ds["payload_x"].values, ds["ideal_x"].values
    sol = variable_length_pendulum(
        t,
        lambda s: rl(s)[0],
        lambda s: rl(s)[1],
        lambda s: rl(s)[2],
        lambda s: tl(s)[2],
        0.0,
        0.0,
        rtol=1e-10,
        atol=1e-12,
    )
    x_rigid = np.array([tl(s)[0] for s in t]) + sol.x_rel
    rms = lambda e: float(np.sqrt(np.mean(e**2)))  # noqa: E731
    return rms(x_rigid - xi), rms(x - xi)


CASES = [
    Case(
        "cable tangent stiffness", "central differences (rel. error)", "-", 1e-6, True, _tangent_fd
    ),
    Case(
        "hanging 60 m rope + hook: elongation",
        "(m g L + rhoA g L^2/2)/EA",
        "m",
        1e-4,
        True,
        _hanging_rope,
    ),
    Case(
        "cantilever P L^2/EI = 3, 16 el.: tip drop",
        "extensible elastica (shooting)",
        "m",
        1e-5,
        True,
        _elastica,
    ),
    Case(
        "60 m rope pendulum period",
        "heavy extensible string (Bessel/shooting)",
        "s",
        5e-3,
        True,
        _pendulum,
    ),
    Case(
        "T8063 track deflection, 36 kN at 80 m",
        "full FE static solution",
        "m",
        1e-6,
        True,
        _track_deflection,
    ),
    Case(
        "T8063 crane statics: rope force at trolley",
        "hook + rope weight",
        "N",
        1e-9,
        True,
        _crane_static,
    ),
    Case(
        "Timoshenko cantilever tip deflection",
        "P L^3/3EI + P L/kGA",
        "m",
        1e-9,
        True,
        _timoshenko_tip,
    ),
    Case(
        "hoisting crane energy change (10 s)",
        "work of trolley + hoist drives",
        "J",
        1e-4,
        False,
        _energy_balance,
    ),
    Case(
        "ZV shaper, rigid pendulum: residual/open loop",
        "0 (linear theory)",
        "-",
        1e-3,
        False,
        _zv_rigid_pendulum,
    ),
    Case(
        "paper-straight sway (x RMS, 20 s)",
        "variable-length pendulum ODE",
        "m",
        3e-2,
        False,
        _paper_sway_vs_pendulum,
    ),
]


def run_cases(quick: bool = False) -> list[Outcome]:
    out = []
    for case in CASES:
        if quick and not case.quick:
            continue
        t0 = time.perf_counter()
        ref, val = case.run()
        err = abs(val - ref) / abs(ref) if ref != 0 else abs(val)
        out.append(Outcome(case, ref, val, err, time.perf_counter() - t0))
    return out
