"""The closed loop's flexible plant with the scenario's hook block and payload bodies
(``[payload]``, docs/payload.md §5, "Closed loop"): ``payload_closed_loop(scenario,
...)`` is ``ClosedLoop.from_scenario`` on it.

``PayloadPlant`` is ``loop.FlexiblePlant`` whose crane carries the bodies: the static
start is the payload system's (``system.payload_loop.payload_static_start``), each
``advance`` runs ``system.payload_loop.run_with_payload`` (the structured payload step
with its per-step energy check and remeshing) under the drives' planned laws, and the
state between control instants is the full one (crane + bodies).

Measurements (``truth``): the payload's centre of mass is the payload point
(``payload_x``, ``payload_z``, and ``payload_y`` on a slewing plant), as in the run's
records; the rope's quantities are the crane's own, measured at the trolley as a real
anti-sway system measures them: ``rope_angle`` the rope's angle below the sheave,
``sway_angle``/``sway_rate`` (and the slewing plant's ``sway_tangential``) the chord from
the trolley to the rope's end, the hook; ``tension`` |lambda| the rope's pull on the
trolley (the hung weight at rest). The bodies add (``sensors.PAYLOAD_MEASUREMENTS``):
``hook_x/y/z`` [m] and ``hook_vx/vy/vz`` [m/s] of the hook (the block's centre of mass,
or the rope's bottom node with the point hook: ``PayloadSystem.hook_position``, a linear
map of the coordinates, so of the rates the velocity), ``payload_y`` [m] and
``payload_vx/vy/vz`` [m/s] of the payload's centre of mass (the mean of its four points,
linear too), and ``payload_sway_angle`` / ``payload_sway_tangential`` [rad] with their
rates [rad/s]: the line from the trolley point to the payload's centre, radial and
tangential (``sensors.sway_components`` at the slew angle, 0 on a planar crane), the
double pendulum's lower swing that the hook's ``sway_angle`` does not show.

The plausibility limits of the run (``setup.limits``; docs/outputs.md, docs/payload.md)
are checked after every step, with the bodies' (``payload_loop.PayloadLimitChecker``):
``payload-on-ground``, ``hook-on-ground``, ``sling-overloaded`` as well as the crane's
``rope-overloaded``, ...;
a limit reached raises ``LimitReached`` from ``advance`` with the plant left at the start
of the period, which the loop turns into its ``PlantFailure`` (``reason``
``"plausibility-limit"``; the Gymnasium environment ends the episode as terminated).

``closed_loop(scenario, ...)`` is the one place the entry points (the Gymnasium
environment, ``cranedyn compare``, campaigns, the FMU) build their loop: this plant for a
scenario with [payload] on the flexible model, the default plants otherwise.

What the controller sees: the controllers' models stay the reference rigid pendulum
(``LoopInfo``: the rope length L, the hung mass ``hook_mass`` = hook block + payload +
the rope end's point mass, ``payload_drop`` the rigging's drop below the rope end); the
plant is the double pendulum (rope + hook block, slings + payload) whose first sway
mode is slower than the pendulum of length L and whose second (the payload swinging
under the block) no single-pendulum design sees.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import replace
from typing import Any

from ..scenario import Scenario
from ..system.crane import CraneModel
from ..system.payload import PayloadSpec, PayloadSystem, StructuredPayloadSystem, rigging_drop
from ..system.payload_loop import (
    SlingBreak,
    crane_share,
    payload_static_start,
    run_with_payload,
)
from ..system.payload_observables import lowered_path
from .loop import ClosedLoop, FlexiblePlant, scenario_variant
from .sensors import sway_components

__all__ = ["PayloadPlant", "closed_loop", "payload_closed_loop"]


class PayloadPlant(FlexiblePlant):
    """``FlexiblePlant`` with the bodies of ``setup.payload`` (module docstring)."""

    carries_payload = True

    def __init__(self, setup: Any, *args: Any, **kwargs: Any):
        if setup.payload is None:
            raise ValueError("PayloadPlant: the scenario has no [payload] table")
        super().__init__(setup, *args, **kwargs)
        spec: PayloadSpec = setup.payload
        # what the loop hands the controllers (LoopInfo) and tracks the payload against
        bodies = spec.body.mass + (spec.hook.body.mass if spec.hook is not None else 0.0)
        self.hung_mass = float(setup.parts.hook_mass + bodies)  # [kg]
        self.payload_drop = rigging_drop(spec)  # [m]
        self.ideal_path = lowered_path(setup.path, spec)  # as the run records path_error

    def reset(self) -> None:
        super().reset()  # the drives at rest, the parts with their laws, the crane's work
        su = self.setup
        crane = CraneModel(self.parts, su.mesh)
        assert su.payload is not None  # __init__ refuses a scenario without one
        self.spec: PayloadSpec = su.payload
        self.full = payload_static_start(crane, self.spec, options=su.options)
        self.system: PayloadSystem = StructuredPayloadSystem(crane, self.spec)
        # the slings that broke (payload.sling_break = "drop"; payload_loop.SlingBreak)
        self.sling_breaks: list[SlingBreak] = []
        self.model = self.system.crane
        self.state = crane_share(self.system, self.full)

    def advance(self, t1: float) -> None:
        su = self.setup
        work: list[dict] = []
        r = run_with_payload(
            self.parts,
            self.system.crane.mesh,
            t1,
            self.dt,
            su.scheme,
            output_every=10**9,
            options=su.options,
            max_halvings=su.scenario.solver.max_step_halvings,
            spec=self.system.spec,  # with the slings that broke (sling_break = "drop")
            state=self.full,
            on_output=lambda _ws, _s, w: work.append(w),
            limits=su.limits,
            breaks=self.sling_breaks,
        )
        self.system = r.final_system
        self.spec = self.system.spec
        self.full = replace(r.final_state, t=float(t1))
        self.model = self.system.crane
        self.state = crane_share(self.system, self.full)
        self.t = float(t1)
        self.remesh_events.extend(r.events)
        self.steps += r.stats.steps
        for k in self.work:  # the last output is the final state: the interval's work
            self.work[k] += work[-1].get(k, 0.0)

    def truth(self) -> dict:
        out = super().truth()
        sys_, q, v = self.system, self.full.q, self.full.v
        c = sys_.payload_pose(q)[0]
        body = len(sys_.bodies) - 1
        cv = sys_.points(v, body).mean(axis=0)  # the centroid is linear in the points
        h, hv = sys_.hook_position(q), sys_.hook_position(v)
        out["payload_x"], out["payload_y"], out["payload_z"] = (float(x) for x in c)
        rP, vP, _xT, _xd = self.trolley_point_motion()
        theta, theta_d = (self.slew(self.t)[:2]) if self.slew is not None else (0.0, 0.0)
        d, dv = c - rP, cv - vP
        rad, rad_d, tan, tan_d = sway_components(
            (float(d[0]), float(d[1]), float(d[2])),
            (float(dv[0]), float(dv[1]), float(dv[2])),
            float(theta),
            float(theta_d),
        )
        out.update(
            {f"hook_{a}": float(x) for a, x in zip("xyz", h, strict=True)},
            **{f"hook_v{a}": float(x) for a, x in zip("xyz", hv, strict=True)},
            **{f"payload_v{a}": float(x) for a, x in zip("xyz", cv, strict=True)},
            payload_sway_angle=rad,
            payload_sway_rate=rad_d,
            payload_sway_tangential=tan,
            payload_sway_tangential_rate=tan_d,
        )
        return out


def payload_closed_loop(scenario: Any, **kwargs: Any) -> ClosedLoop:
    """``ClosedLoop.from_scenario(scenario, **kwargs)`` on the flexible plant with the
    scenario's [payload] bodies (``PayloadPlant``); model 'rigid' still refuses
    [payload] (the rigid pendulum has no bodies)."""
    return ClosedLoop.from_scenario(scenario, plant_type=PayloadPlant, **kwargs)


def closed_loop(
    scenario: Scenario | str | os.PathLike[str] = "paper-straight",
    period: float = 0.1,
    model: str = "flexible",
    overrides: Mapping[str, object] | None = None,
    **kwargs: Any,
) -> ClosedLoop:
    """``ClosedLoop.from_scenario(scenario, period, model, overrides, **kwargs)`` on the
    plant the scenario needs: ``PayloadPlant`` for a scenario with [payload] on the
    flexible model, the default plants otherwise (the rigid reference pendulum refuses
    [payload]: it has no bodies). The entry points (environment, compare, campaigns,
    FMU) build their loops here."""
    sc = scenario_variant(scenario, overrides)
    carries = model == "flexible" and sc.payload is not None
    return ClosedLoop.from_scenario(
        sc, period, model, plant_type=PayloadPlant if carries else None, **kwargs
    )
