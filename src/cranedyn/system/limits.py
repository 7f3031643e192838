"""Plausibility limits of a crane run: states past which the model no longer describes
a crane that stands (a broken rope, a yielded member, a hook in the ground or in the
sheave). A run that reaches one ends there, with the results so far, instead of
integrating a physically meaningless state to "completed".

Checked after every time step (and at the static start) by ``system.simulation.run``:

* ``rope-overloaded``: the rope's axial strain eps = |r'| - 1 above ``breaking_strain``
  [-], at every node (the ANCF gradients: free) and at the Gauss points of the axial
  rule of every element (``cable.element.axial_strain``; ~0.1 ms per step for 60
  elements).
* ``structure-overloaded``: a member's peak von Mises stress above ``yield_stress`` [Pa]
  (the structure material's fy). Exact member stresses cost ~1 ms per state (the
  ``StressMap`` of the recorder), so they are not computed at every step: the peak
  von Mises stress is a seminorm of the modal increment (each member's stress at a
  point is sqrt(sigma^2 + 3 tau^2) with sigma linear and tau a seminorm of the end
  forces, which are linear in eta), so from an exact evaluation at eta_0,

      max_el vm_el(eta) <= max_el vm_el(eta_0) + sum_i s_i |eta_i - eta_0,i|,
      s_i = max_el vm_el(mode i alone, no self-weight),

  a rigorous bound that costs one dot product of length n_modes. Only when the bound
  reaches the yield stress are the exact stresses computed (and eta_0 moved there).
  So the exceedance is found on the step where it happens, not at a later output.
* ``hook-on-ground``: the hook's z below ``ground_z`` [m] (z = 0 is the ground: the
  T8063 mast foot, and the rigid track's height is measured from it).
* ``hook-at-sheave``: the hook closer to the trolley point (the sheave) than
  ``min_rope_length`` [m] (two-blocking: the hook block hits the trolley).

Every field None disables that check. When several limits are reached on the same
step, all are listed and the status is that of the first in ``STATUSES`` (a structure
failure brings the crane down, so it is reported first).

Warnings (the run goes on): a member stress above the allowable fy / 1.5 but below fy
is listed in the run's summary (``runner``), not checked here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# statuses, in the order of precedence when several are reached at once
STATUSES = ("structure-overloaded", "rope-overloaded", "hook-on-ground", "hook-at-sheave")

GROUND_Z = 0.0  # [m] the ground (T8063 mast foot; the rigid track's height is above it)
MIN_ROPE_LENGTH = 1.0  # [m] half the shortest free rope a scenario may ask for (2 m)


@dataclass(frozen=True)
class PlausibilityLimits:
    """Every field SI; None disables that check."""

    breaking_strain: float | None = None  # rope axial strain [-]
    yield_stress: float | None = None  # member von Mises [Pa]
    ground_z: float | None = None  # hook z below this [m] -> "hook-on-ground"
    min_rope_length: float | None = None  # hook closer to the sheave than this [m] -> "hook-at-sheave"

    @classmethod
    def from_scenario(cls, scenario, structure) -> "PlausibilityLimits":
        """The limits of a scenario's run: the rope's breaking strain, the structure
        material's yield stress (none for the rigid track), the ground at z = 0 and a
        1 m shortest hook-to-sheave distance."""
        model = getattr(structure, "model", None)
        fy = getattr(getattr(model, "material", None), "fy", None) if getattr(structure, "n", 0) else None
        return cls(breaking_strain=float(scenario.rope.breaking_strain),
                   yield_stress=None if fy is None else float(fy),
                   ground_z=GROUND_Z, min_rope_length=MIN_ROPE_LENGTH)

    def as_dict(self) -> dict:
        """The limits in force, for a summary (keys with units)."""
        return {"breaking_strain": self.breaking_strain, "yield_stress_Pa": self.yield_stress,
                "ground_z_m": self.ground_z, "min_rope_length_m": self.min_rope_length}


@dataclass(frozen=True)
class Reached:
    """One limit reached: status, time t [s], value and limit (SI), a line for a human."""

    status: str
    t: float
    value: float
    limit: float
    message: str

    def as_dict(self) -> dict:
        return {"status": self.status, "t_s": self.t, "value": self.value, "limit": self.limit,
                "message": self.message}


class LimitReached(Exception):
    """A plausibility limit was reached at time t [s]; ``reached`` lists every limit
    reached on that step (the first is this one); ``run`` (set by ``simulation.run``)
    holds what was recorded up to and including that state."""

    def __init__(self, reached: list):
        first = reached[0]
        super().__init__(first.message)
        self.reached = list(reached)
        self.status, self.t, self.value, self.limit = first.status, first.t, first.value, first.limit
        self.message = first.message
        self.run = None


class LimitChecker:
    """The per-run state of the checks (the stress bound's reference); see the module doc."""

    def __init__(self, limits: PlausibilityLimits, structure):
        self.limits = limits
        self.exact_stress_evaluations = 0  # how often the bound forced exact stresses
        self._structure = structure
        self._stress = None  # (StressMap, s (n,)) built on first use
        self._eta0 = None  # reference of the bound, and its exact peak [Pa]
        self._peak0 = math.inf
        self._xi = None

    # ---------------------------------------------------------------- checks
    def check(self, model, state) -> list:
        """Every limit reached by ``state`` of ``model`` (a list of Reached, ordered by
        ``STATUSES``; empty if none)."""
        lim, t = self.limits, float(state.t)
        eta, q = model.split(state.q)
        out = []
        if lim.yield_stress is not None and model.n_struct:
            peak = self._peak_stress_if_over(np.asarray(eta, float), lim.yield_stress)
            if peak is not None:
                out.append(Reached("structure-overloaded", t, peak, lim.yield_stress,
                                   f"a structure member is over its yield stress: von Mises "
                                   f"{peak / 1e6:.1f} MPa > {lim.yield_stress / 1e6:.0f} MPa at t = {t:.3f} s"))
        if lim.breaking_strain is not None:
            eps = self.max_rope_strain(model, state)
            if not eps <= lim.breaking_strain:
                out.append(Reached("rope-overloaded", t, eps, lim.breaking_strain,
                                   f"the rope is overloaded: axial strain {eps:.4g} > breaking strain "
                                   f"{lim.breaking_strain:.4g} at t = {t:.3f} s"))
        if lim.ground_z is not None or lim.min_rope_length is not None:
            hook = model.rope.positions(q)[-1]
            if lim.ground_z is not None and not hook[2] >= lim.ground_z:
                out.append(Reached("hook-on-ground", t, float(hook[2]), lim.ground_z,
                                   f"the hook is on the ground: z = {hook[2]:.3f} m < {lim.ground_z:.3f} m "
                                   f"at t = {t:.3f} s"))
            if lim.min_rope_length is not None:
                rP = model.trolley_point(state.t, eta)[0]
                d = float(np.linalg.norm(hook - rP))
                if not d >= lim.min_rope_length:
                    out.append(Reached("hook-at-sheave", t, d, lim.min_rope_length,
                                       f"the hook is at the sheave: {d:.3f} m from the trolley point "
                                       f"< {lim.min_rope_length:.3f} m at t = {t:.3f} s"))
        return out

    def max_rope_strain(self, model, state) -> float:
        """Largest axial strain [-] of the rope over its nodes and the Gauss points of
        every element's axial rule (NaN if the state is not finite)."""
        from ..cable.assembly import gather
        from ..cable.element import axial_strain, gauss_rule

        _, q = model.split(state.q)
        rope = model.rope
        node = float(np.max(np.linalg.norm(rope.gradients(q), axis=1))) - 1.0
        if self._xi is None:
            self._xi = gauss_rule(rope.quadrature.axial)[0]
        l = rope.material_state(state.t)[3]
        gp = float(np.max(axial_strain(gather(q, rope.n_elements), l, self._xi)))
        return max(node, gp) if math.isfinite(node) and math.isfinite(gp) else math.nan

    # ------------------------------------------------------------ stress bound
    def _stress_data(self):
        if self._stress is None:
            from ..io.crane_results import stress_map

            sm = stress_map(self._structure)
            # s_i: peak von Mises of mode i alone over all members, without self-weight
            s = np.max(sm.von_mises_block(np.eye(sm.Phi.shape[1]), self_weight=False), axis=1)
            self._stress = (sm, s)
        return self._stress

    def peak_stress(self, eta: np.ndarray) -> float:
        """Exact peak von Mises stress [Pa] over all members at eta (moves the bound's
        reference there)."""
        sm, _ = self._stress_data()
        vm = sm.von_mises(eta)
        self.exact_stress_evaluations += 1
        peak = float(np.max(vm)) if not np.isnan(vm).any() else math.nan
        self._eta0, self._peak0 = eta.copy(), peak
        return peak

    def _peak_stress_if_over(self, eta: np.ndarray, fy: float) -> float | None:
        """The exact peak stress if it is over fy (or NaN), else None; exact stresses
        only when the bound from the last exact evaluation reaches fy."""
        sm, s = self._stress_data()
        if self._eta0 is not None and math.isfinite(self._peak0):
            bound = self._peak0 + float(s @ np.abs(eta - self._eta0))
            if bound < fy * (1.0 - 1e-9):  # margin: the exact peak's own round-off (~1e-13)
                return None
        peak = self.peak_stress(eta)
        return None if peak <= fy else peak
