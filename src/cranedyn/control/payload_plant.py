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
trolley (the hung weight at rest).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from ..system.crane import CraneModel
from ..system.payload import PayloadSpec, PayloadSystem, StructuredPayloadSystem
from ..system.payload_loop import crane_share, payload_static_start, run_with_payload
from .loop import ClosedLoop, FlexiblePlant

__all__ = ["PayloadPlant", "payload_closed_loop"]


class PayloadPlant(FlexiblePlant):
    """``FlexiblePlant`` with the bodies of ``setup.payload`` (module docstring)."""

    carries_payload = True

    def __init__(self, setup: Any, *args: Any, **kwargs: Any):
        if setup.payload is None:
            raise ValueError("PayloadPlant: the scenario has no [payload] table")
        super().__init__(setup, *args, **kwargs)

    def reset(self) -> None:
        super().reset()  # the drives at rest, the parts with their laws, the crane's work
        su = self.setup
        crane = CraneModel(self.parts, su.mesh)
        assert su.payload is not None  # __init__ refuses a scenario without one
        self.spec: PayloadSpec = su.payload
        self.full = payload_static_start(crane, self.spec, options=su.options)
        self.system: PayloadSystem = StructuredPayloadSystem(crane, self.spec)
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
            spec=self.spec,
            state=self.full,
            on_output=lambda _ws, _s, w: work.append(w),
        )
        self.system = r.final_system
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
        c = self.system.payload_pose(self.full.q)[0]
        out["payload_x"], out["payload_z"] = float(c[0]), float(c[2])
        if "payload_y" in out:
            out["payload_y"] = float(c[1])
        return out


def payload_closed_loop(scenario: Any, **kwargs: Any) -> ClosedLoop:
    """``ClosedLoop.from_scenario(scenario, **kwargs)`` on the flexible plant with the
    scenario's [payload] bodies (``PayloadPlant``); model 'rigid' still refuses
    [payload] (the rigid pendulum has no bodies)."""
    return ClosedLoop.from_scenario(scenario, plant_type=PayloadPlant, **kwargs)
