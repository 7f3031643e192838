"""Plausibility limits of a crane run: states past which the model no longer describes
a crane that stands (a broken rope, a yielded member, a hook in the ground or in the
sheave). A run that reaches one ends there, with the results so far, instead of
integrating a physically meaningless state to "completed".

Checked after every time step (and at the static start) by ``system.simulation.run``:

* ``rope-overloaded``: the rope's axial strain eps = |r'| - 1 above ``breaking_strain``
  [-], at every node (the ANCF gradients) and at the Gauss points of the axial rule of
  every element (``cable.element.axial_strain``, ~0.1 ms for 60 elements: a tenth of a
  paper-straight step, so not at every step). The cubic Hermite element's gradient is
  r'(xi) = d + b(xi) (r1' - d) + c(xi) (r2' - d) with d = (r2 - r1) / l, b = (1 - xi)(1 - 3 xi),
  c = xi (3 xi - 2) and |b| + |c| <= 1 on [0, 1], so

      |r'(xi)| <= |d| + max(|r1' - d|, |r2' - d|)   everywhere in the element,

  a rigorous bound from the nodes alone (a compiled loop, ~2 us). Only when it reaches
  1 + breaking_strain are the Gauss-point strains computed.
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
* ``sling-overloaded``: with ``[payload]``, a sling's tension above its
  ``breaking_load`` [N] (``payload.Sling``; from the scenario: its own
  ``breaking_load`` or EA times ``payload.sling_breaking_strain``), checked by
  ``payload_loop``'s checker (:func:`sling_overloaded`) on the tensions of the tension-only
  sling law. A sling that fails drops its share onto the others at once, so a run cannot
  go on meaningfully past it.
  Below the breaking load, a sling's ``working_load_limit`` (the breaking load over the
  design factor) is watched at every step by :class:`SlingWatch`: a warning in the run's
  summary, the run goes on.
* ``hook-on-ground``: the hook's z below ``ground_z`` [m] (z = 0 is the ground: the
  T8063 mast foot, and the rigid track's height is measured from it).
* ``payload-on-ground``: with ``[payload]``, the lowest point of the payload body (its
  equimomental box's lowest corner, ``system.payload.PayloadSystem.lowest_heights``)
  below ``ground_z`` (:func:`body_on_ground`; checked by ``payload_loop``'s checker,
  which gives a hook block's lowest point ``hook-on-ground``).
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
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numba import njit

from ..cable.assembly import gather
from ..cable.element import axial_strain, gauss_rule
from ..structure.stress import ModalBasis, StressMap, stress_map
from .protocols import TrackStructure

if TYPE_CHECKING:  # annotations only (no cycle): the checker needs none of them to run
    from ..integrate.dynamics import State
    from ..scenario.schema import Scenario
    from .crane import CraneModel, CraneWorkspace


@runtime_checkable
class ModalStructure(ModalBasis, Protocol):
    """A flexible structure the limits can check (``ReducedStructure``, or a wrapper of
    one such as ``as_built.AsBuilt``): its full model, basis Phi and coordinate count."""

    @property
    def n(self) -> int: ...


# statuses, in the order of precedence when several are reached at once
STATUSES = (
    "structure-overloaded",
    "rope-overloaded",
    "sling-overloaded",
    "hook-on-ground",
    "payload-on-ground",
    "hook-at-sheave",
)

_EMPTY = np.zeros(0)
GROUND_Z = 0.0  # [m] the ground (T8063 mast foot; the rigid track's height is above it)
MIN_ROPE_LENGTH = 1.0  # [m] half the shortest free rope a scenario may ask for (2 m)


@dataclass(frozen=True)
class PlausibilityLimits:
    """Every field SI; None disables that check."""

    breaking_strain: float | None = None  # rope axial strain [-]
    yield_stress: float | None = None  # member von Mises [Pa]
    ground_z: float | None = None  # hook z below this [m] -> "hook-on-ground"
    min_rope_length: float | None = (
        None  # hook closer to the sheave than this [m] -> "hook-at-sheave"
    )

    @classmethod
    def from_scenario(cls, scenario: Scenario, structure: TrackStructure) -> PlausibilityLimits:
        """The limits of a scenario's run: the rope's breaking strain, the structure
        material's yield stress (none for the rigid track), the ground at z = 0 and a
        1 m shortest hook-to-sheave distance."""
        fy = (
            structure.model.material.fy
            if isinstance(structure, ModalStructure) and structure.n
            else None
        )
        return cls(
            breaking_strain=float(scenario.rope.breaking_strain),
            yield_stress=None if fy is None else float(fy),
            ground_z=GROUND_Z,
            min_rope_length=MIN_ROPE_LENGTH,
        )

    def as_dict(self) -> dict[str, float | None]:
        """The limits in force, for a summary (keys with units)."""
        return {
            "breaking_strain": self.breaking_strain,
            "yield_stress_Pa": self.yield_stress,
            "ground_z_m": self.ground_z,
            "min_rope_length_m": self.min_rope_length,
        }


@dataclass(frozen=True)
class Reached:
    """One limit reached: status, time t [s], value and limit (SI), a line for a human."""

    status: str
    t: float
    value: float
    limit: float
    message: str

    def as_dict(self) -> dict[str, str | float]:
        """The limit reached, for a summary (keys with units)."""
        return {
            "status": self.status,
            "t_s": self.t,
            "value": self.value,
            "limit": self.limit,
            "message": self.message,
        }


class LimitReached(Exception):
    """A plausibility limit was reached at time t [s]; ``reached`` lists every limit
    reached on that step (the first is this one); ``run`` (set by ``simulation.run``)
    holds what was recorded up to and including that state."""

    def __init__(self, reached: list[Reached]) -> None:
        first = reached[0]
        super().__init__(first.message)
        self.reached = list(reached)
        self.status, self.t, self.value, self.limit = (
            first.status,
            first.t,
            first.value,
            first.limit,
        )
        self.message = first.message
        self.run = None


class LimitChecker:
    """The per-run state of the checks (the stress bound's reference); see the module doc."""

    def __init__(self, limits: PlausibilityLimits, structure: TrackStructure) -> None:
        self.limits = limits
        self.exact_stress_evaluations = 0  # how often the bound forced exact stresses
        self._structure = structure
        self._stress: tuple[StressMap, np.ndarray] | None = None  # (map, s (n,)), on first use
        self._eta0: np.ndarray | None = None  # reference of the bound, and its exact peak [Pa]
        self._peak0 = math.inf
        self._xi: np.ndarray | None = None

    # ---------------------------------------------------------------- checks
    def check(self, model: CraneModel | CraneWorkspace, state: State) -> list[Reached]:
        """Every limit reached by ``state`` of ``model`` (a list of Reached, ordered by
        ``STATUSES``; empty if none). One compiled screening pass (the two bounds, the
        hook's height and distance to the top node) decides; the exact member stresses
        and Gauss-point strains are computed only when a bound reaches its limit."""
        lim, t = self.limits, float(state.t)
        eta, q = model.split(state.q)
        l = model.material_state(state.t)[3]
        structural = lim.yield_stress is not None and model.n_struct > 0
        if structural:
            _, s = self._stress_data()
            ref = self._eta0 if self._eta0 is not None and math.isfinite(self._peak0) else None
        else:
            s, ref = _EMPTY, None
        # the rope's top node is the trolley point (the constraint, to Newton's
        # tolerance): the hook's distance to the sheave needs no track look-up
        eps_bound, dvm, hook_z, hook_d = _screen(
            q, l, eta if structural else _EMPTY, ref if ref is not None else _EMPTY, s
        )
        out = []
        if lim.yield_stress is not None and structural:
            fy = lim.yield_stress
            peak: float | None = None
            if ref is None or not self._peak0 + dvm < fy * (1.0 - 1e-9):  # margin: round-off
                peak = self.peak_stress(np.asarray(eta, float))
                peak = None if peak <= fy else peak
            if peak is not None:
                out.append(
                    Reached(
                        "structure-overloaded",
                        t,
                        peak,
                        fy,
                        f"a structure member is over its yield stress: von Mises "
                        f"{peak / 1e6:.1f} MPa > {fy / 1e6:.0f} MPa at t = {t:.3f} s",
                    )
                )
        if lim.breaking_strain is not None and not eps_bound < lim.breaking_strain:
            eps = self.max_rope_strain(model, state)
            if not eps <= lim.breaking_strain:
                out.append(
                    Reached(
                        "rope-overloaded",
                        t,
                        eps,
                        lim.breaking_strain,
                        f"the rope is overloaded: axial strain {eps:.4g} > breaking strain "
                        f"{lim.breaking_strain:.4g} at t = {t:.3f} s",
                    )
                )
        if lim.ground_z is not None and not hook_z >= lim.ground_z:
            out.append(
                Reached(
                    "hook-on-ground",
                    t,
                    hook_z,
                    lim.ground_z,
                    f"the hook is on the ground: z = {hook_z:.3f} m < {lim.ground_z:.3f} m "
                    f"at t = {t:.3f} s",
                )
            )
        if lim.min_rope_length is not None and not hook_d >= lim.min_rope_length:
            out.append(
                Reached(
                    "hook-at-sheave",
                    t,
                    hook_d,
                    lim.min_rope_length,
                    f"the hook is at the sheave: {hook_d:.3f} m from the trolley point "
                    f"< {lim.min_rope_length:.3f} m at t = {t:.3f} s",
                )
            )
        return out

    def prepare(self) -> LimitChecker:
        """Do the one-time work now (the stress map and its mode seminorms, ~40 ms for
        the T8063 model, shared by every run on the same structure object)."""
        if self.limits.yield_stress is not None and self._structure.n:
            self._stress_data()
        return self

    def max_rope_strain(self, model: CraneModel | CraneWorkspace, state: State) -> float:
        """Largest axial strain [-] of the rope over its nodes and the Gauss points of
        every element's axial rule (NaN if the state is not finite)."""
        _, q = model.split(state.q)
        rope = model.rope
        node = float(np.max(np.linalg.norm(rope.gradients(q), axis=1))) - 1.0
        if self._xi is None:
            self._xi = gauss_rule(rope.quadrature.axial)[0]
        l = model.material_state(state.t)[3]
        gp = float(np.max(axial_strain(gather(q, rope.n_elements), l, self._xi)))
        return max(node, gp) if math.isfinite(node) and math.isfinite(gp) else math.nan

    # ------------------------------------------------------------ stress bound
    def _stress_data(self) -> tuple[StressMap, np.ndarray]:
        if self._stress is None:
            if not isinstance(self._structure, ModalStructure):
                raise TypeError("member stresses need a flexible structure, not a rigid track")
            sm = stress_map(self._structure)
            # s_i: peak von Mises of mode i alone over all members, without self-weight
            self._stress = (sm, sm.mode_seminorms())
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


def body_on_ground(
    limits: PlausibilityLimits, t: float, z: float, what: str, status: str
) -> Reached | None:
    """The ground limit of a rigid body's lowest point z [m] at time t [s] (``what``
    names it in the message, e.g. "the payload"; ``status``: "payload-on-ground" or
    "hook-on-ground"); None when ``ground_z`` is None or z >= ground_z."""
    g = limits.ground_z
    if g is None or z >= g:
        return None
    return Reached(
        status,
        t,
        z,
        g,
        f"{what} is on the ground: its lowest point z = {z:.3f} m < {g:.3f} m at t = {t:.3f} s",
    )


def sling_overloaded(
    t: float, tensions: np.ndarray, breaking: Sequence[float | None]
) -> list[Reached]:
    """The slings whose tension (n,) [N] at time t [s] is above their breaking load
    [N] (None: that sling is not checked), as ``sling-overloaded`` limits, the most
    loaded relative to its breaking load first (a non-finite tension counts as reached,
    before any finite one)."""
    over = []
    for k, (T, b) in enumerate(zip(tensions, breaking, strict=True)):
        T = float(T)
        if b is None or b >= T:
            continue
        ratio = T / b if math.isfinite(T) else math.inf
        msg = (
            f"sling {k} is overloaded: tension {T / 1e3:.3f} kN > its breaking load "
            f"{b / 1e3:.3f} kN at t = {t:.3f} s"
        )
        over.append((ratio, Reached("sling-overloaded", t, T, float(b), msg)))
    return [r for _, r in sorted(over, key=lambda x: -x[0])]


@dataclass
class SlingWatch:
    """The slings' tensions against their working load limits [N] (``payload.Sling``'s
    ``working_load_limit``, None: not watched), seen at every step the limits are checked:
    a warning, not a stop (the breaking load is the stop, :func:`sling_overloaded`).

    ``peak`` (n,) [N] and ``peak_t`` (n,) [s]: each sling's largest tension over the
    steps seen and when; ``first_above`` [s]: the first time each was above its working
    load limit (None: never). Every step is seen, so a peak between two outputs counts."""

    wll: tuple[float | None, ...]
    peak: np.ndarray = field(init=False)
    peak_t: np.ndarray = field(init=False)
    first_above: list[float | None] = field(init=False)

    def __post_init__(self) -> None:
        n = len(self.wll)
        self.peak = np.full(n, -math.inf)
        self.peak_t = np.full(n, math.nan)
        self.first_above = [None] * n

    @property
    def watching(self) -> bool:
        """Whether any sling has a working load limit."""
        return any(w is not None for w in self.wll)

    def see(self, t: float, tensions: np.ndarray) -> None:
        """Take the tensions (n,) [N] at time t [s]."""
        for k, (T, w) in enumerate(zip(tensions, self.wll, strict=True)):
            T = float(T)
            if not self.peak[k] >= T:  # a NaN is kept: it is the worst
                self.peak[k], self.peak_t[k] = T, t
            if w is not None and self.first_above[k] is None and not w >= T:
                self.first_above[k] = t

    def warnings(self) -> list[dict]:
        """One ``sling-above-working-load`` warning per sling that went above its limit
        (kind, sling, t_s, peak_N, peak_t_s, working_load_limit_N, message)."""
        out = []
        for k, (t0, w) in enumerate(zip(self.first_above, self.wll, strict=True)):
            if t0 is None or w is None:
                continue
            pk, tp = float(self.peak[k]), float(self.peak_t[k])
            out.append(
                {
                    "kind": "sling-above-working-load",
                    "sling": k,
                    "t_s": t0,
                    "peak_N": pk,
                    "peak_t_s": tp,
                    "working_load_limit_N": w,
                    "message": f"sling {k} is above its working load limit {w / 1e3:.3f} kN "
                    f"from t = {t0:.3f} s (peak {pk / 1e3:.3f} kN at t = {tp:.3f} s, "
                    f"{pk / w:.2f} times the limit, below its breaking load): the run went on",
                }
            )
        return out


@njit(cache=True)
def _rope_strain_bound(q, l):
    """An upper bound of the axial strain |r'| - 1 anywhere on the rope (module doc):
    max over the elements of |d| + max(|r1' - d|, |r2' - d|) - 1, d = (r2 - r1) / l,
    for nodal coordinates q (6 per node: r, r') and element lengths l [m]. NaN in, NaN out."""
    ne = l.shape[0]
    best = -np.inf
    for e in range(ne):
        i, j = 6 * e, 6 * (e + 1)
        dn = 0.0
        u1 = 0.0
        u2 = 0.0
        for k in range(3):
            d = (q[j + k] - q[i + k]) / l[e]
            dn += d * d
            u1 += (q[i + 3 + k] - d) ** 2
            u2 += (q[j + 3 + k] - d) ** 2
        b = np.sqrt(dn) + np.sqrt(max(u1, u2)) - 1.0
        if b != b:
            return np.nan
        best = max(best, b)
    return best


@njit(cache=True)
def _screen(q, l, eta, eta0, s):
    """One pass over a state: (rope strain bound [-], bound of the peak member stress's
    change from eta0 [Pa] = s . |eta - eta0| (0 without a reference), hook z [m], hook's
    distance to the rope's top node [m]). q: the rope's coordinates (6 per node)."""
    dvm = 0.0
    for i in range(eta0.shape[0]):
        dvm += s[i] * abs(eta[i] - eta0[i])
    j = q.shape[0] - 6
    d2 = 0.0
    for k in range(3):
        d2 += (q[j + k] - q[k]) ** 2
    return _rope_strain_bound(q, l), dvm, q[j + 2], np.sqrt(d2)
