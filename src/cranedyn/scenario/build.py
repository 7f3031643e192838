"""From a validated Scenario to the coupled crane's parts, mesh and integrator.

The reduced T8063 structure takes seconds to build (the eigen-solve and the static
corrections); it is cached on disk (``io/cache.py``), keyed by its parameters and by
the source of the code that computes it (``structure/``), in ``$CRANEDYN_CACHE``
(default ``~/.cache/cranedyn``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..cable.section import CableSection
from ..constants import G
from ..integrate.newton import NewtonOptions
from ..integrate.scheme import AlphaScheme, generalized_alpha, newmark
from ..io.cache import entry_path
from ..system.as_built import AsBuilt
from ..system.crane import CraneParts
from ..system.limits import PlausibilityLimits
from ..system.rope import RemeshRule, RopeMesh
from ..system.track import RigidTrack
from .schema import Scenario

GRAVITY = G  # [m/s^2], the paper's Tables 1 and 2


def reduced_t8063(
    n_modes: int, static_correction: bool, damping_ratio: float, use_cache: bool = True
):
    """The reduced T8063 structure, from the disk cache when it is there."""
    from ..structure import reduce, t8063
    from ..structure.crane import T8063, params_dict
    from ..structure.modal import ReducedStructure

    model = t8063()
    key = {
        "params": params_dict(T8063),
        "n_modes": n_modes,
        "static_correction": static_correction,
        "damping_ratio": damping_ratio,
        "g": GRAVITY,
    }
    path = entry_path("t8063", key, code=("structure",))
    if use_cache and path.exists():
        try:
            d = np.load(path)
            return ReducedStructure(
                model, d["Phi"], d["omega"], d["zeta"], d["f_gravity"], int(d["n_modes"]), GRAVITY
            )
        except (OSError, KeyError, ValueError):
            pass  # unreadable cache entry: rebuild it
    red = reduce(
        model,
        n_modes=n_modes,
        static_correction=static_correction,
        damping_ratio=damping_ratio,
        g=GRAVITY,
    )
    if use_cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp.npz")
            np.savez(
                tmp,
                Phi=red.Phi,
                omega=red.omega,
                zeta=red.zeta,
                f_gravity=red.f_gravity,
                n_modes=red.n_modes,
            )
            tmp.replace(path)
        except OSError:
            pass  # a read-only home is no reason to fail a run
    return red


def self_weight_track(structure):
    """Height of the rope's top point along the track, x -> (z, dz/dx, d2z/dx2) [m, -, 1/m].

    The crane as erected stands deflected under its own weight (real jibs are built
    with a camber for it); the operator's "trolley height" is that of this state, so
    the ideal rope length L = z_track(x_T) - z_payload uses the track's height under
    self-weight (the hook's own load is not included: its sag is a path error the
    platform is there to show). The track is piecewise linear: d2z/dx2 = 0.
    """
    eta_g = np.asarray(structure.eta_gravity, float)

    def z_track(x):
        X, J, dJ = structure.track_jacobian(float(x))
        dX = structure.track_tangent(float(x))
        return float(X[2] + J[2] @ eta_g), float(dX[2] + dJ[2] @ eta_g), 0.0

    return z_track


@dataclass(frozen=True)
class Setup:
    """What a run needs, built from a scenario."""

    scenario: Scenario
    parts: CraneParts
    mesh: RopeMesh
    scheme: AlphaScheme
    options: NewtonOptions
    track_height: float  # [m] height of the rope's top point at the start (self-weight state)
    path: object  # the ideal payload path (x, z)(t)
    # the run's plausibility limits (rope breaking strain, member yield, ground, sheave)
    limits: PlausibilityLimits = PlausibilityLimits()


def build(scenario: Scenario, use_cache: bool = True) -> Setup:
    st = scenario.structure
    if st.model == "rigid":
        structure = RigidTrack(st.track_height)
    else:
        structure = reduced_t8063(st.n_modes, st.static_correction, st.damping_ratio, use_cache)
        if st.as_built:
            structure = AsBuilt(structure)
    z_track = self_weight_track(structure)
    trolley, rope_length = scenario.motion_laws(z_track)
    r = scenario.rope
    section = CableSection.circular(
        radius=r.radius,
        E=r.E,
        rho=r.rho,
        bending_factor=r.bending_factor,
        damping_time=r.damping_time,
        tension_only=r.tension_only,
        slack_strain=r.slack_strain,
    )
    rule = RemeshRule(r.element_length, r.split_factor, r.merge_factor)
    parts = CraneParts(
        structure=structure,
        section=section,
        trolley_law=trolley,
        rope_length=rope_length,
        hook_mass=scenario.hook.hook_mass + scenario.hook.payload_mass,
        trolley_mass=scenario.trolley.mass,
        gravity=(0.0, 0.0, -GRAVITY),
        rule=rule,
        curvature=r.curvature,
    )
    L0 = rope_length(0.0)[0]
    n0 = max(1, round(L0 / rule.Ls))
    mesh = RopeMesh.initial(L0, rule, n0 if abs(L0 / n0 - rule.Ls) <= 0.5 * rule.Ls else None)
    sv = scenario.solver
    scheme = (
        generalized_alpha(sv.rho_inf)
        if sv.scheme == "generalized-alpha"
        else newmark(sv.beta, sv.gamma)
    )
    options = NewtonOptions(
        tol_r=sv.newton_tol, max_iter=sv.max_iter, reuse_jacobian=sv.newton == "modified"
    )
    z0 = z_track(trolley(0.0)[0])[0]
    return Setup(
        scenario,
        parts,
        mesh,
        scheme,
        options,
        z0,
        scenario.payload_path(z_track),
        limits=PlausibilityLimits.from_scenario(scenario, structure),
    )
