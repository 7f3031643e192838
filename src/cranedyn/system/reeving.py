"""Reeving of the hoist rope: n falls between trolley and hook block (docs/hoisting.md).

The rope runs: winch drum (counter-jib) -> root sheave at the jib root -> along the jib
(the in-run) -> the trolley's first sheave -> n falls down and up around the trolley's
and the hook block's sheaves -> the trolley's last sheave -> along the jib (the
out-run) -> dead end at the jib head. The in-run leaves the trolley towards the mast and
the out-run towards the jib head, so trolley travel dx lengthens one by dx and shortens
the other by dx: the rope on the jib keeps its length and the hook keeps its height.

Model (docs/hoisting.md §2):

* the n falls are one ALE-ANCF rope, the *bundle*, with n EA, n EI and n rhoA (and n
  times the damping coefficient): exact while the falls carry equal tension (frictionless
  sheaves, quasi-static friction only in the outputs), stay parallel and the block does
  not tilt. Its material coordinate is the unstretched length of one fall; the winch's
  pay-out rate W' enters it at W'/n;
* the runs (winch line, in-run, out-run) are straight, taut and massless and carry the
  line tension T = N_b / n (N_b: the bundle's tension at the trolley). Their stretch
  T L_runs / EA feeds n falls, so the hook drops by N_b L_runs / (n^2 EA): a series
  compliance c = L_runs / (n^2 EA) [m/N] between the trolley point and the bundle's top
  node, in the trolley constraint r_Q - r_P - c lambda = 0 (``system.crane``);
* the fall tensions with a sheave efficiency eta < 1 follow the geometric series of a
  quasi-static rope (``fall_tensions``); they are outputs, not fed back (the bundle's
  total, the sum of the falls, is what the dynamics sees).

SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..cable.section import CableSection
from .protocols import DriveLaw

# the presets of the T8063 (scenario key hoist.reeving); "single": today's one fall
# hanging from a fixed point on the trolley, no runs (the paper's model)
REEVING_FALLS = {"single": 1, "2-fall": 2, "4-fall": 4}

# T8063 rope path (model values: the crane's sheave positions are not published): the
# root sheave on the jib root at the tower head, the dead end at the jib head (80 m), the
# winch drum on the counter-jib at x = -5 m (TowerCraneParams.winch_x), ~6 m of line
# from the drum up to the root sheave
T8063_ROOT_SHEAVE_X = 1.0  # m (mast_width / 2: the jib root)
T8063_JIB_HEAD_X = 80.0  # m (the jib tip)
T8063_WINCH_LINE = 6.0  # m


@dataclass(frozen=True)
class RopePath:
    """Where the reeved rope runs along the jib (track coordinate x [m], planar).

    root_sheave_x: the sheave at the jib root that turns the line from the winch onto
    the jib; jib_head_x: the dead end; winch_line: the line's length from the drum to the
    root sheave [m]. ``dead_end_at_root`` = True is the path the issue text writes (winch
    -> jib-head sheave -> trolley -> falls -> trolley -> dead end, both runs towards the jib
    head): then trolley travel changes the runs' length by 2 dx and moves the hook
    (kept to show it; ``tests/hoist``)."""

    root_sheave_x: float = T8063_ROOT_SHEAVE_X
    jib_head_x: float = T8063_JIB_HEAD_X
    winch_line: float = T8063_WINCH_LINE
    both_runs_to_head: bool = False

    def __post_init__(self) -> None:
        for name in ("root_sheave_x", "jib_head_x", "winch_line"):
            v = getattr(self, name)
            if not math.isfinite(v):
                raise ValueError(f"hoist.{name} = {v!r}: must be finite [m]")
        if not self.winch_line >= 0.0:
            raise ValueError(f"hoist.winch_line = {self.winch_line!r}: must be >= 0 [m]")
        if not self.jib_head_x > self.root_sheave_x:
            raise ValueError(
                f"hoist.jib_head_x = {self.jib_head_x!r} must be > hoist.root_sheave_x = "
                f"{self.root_sheave_x!r} [m]"
            )

    def run_lengths(self, x_T: float) -> tuple[float, float, float]:
        """(winch line, in-run, out-run) [m] with the trolley at x_T [m]: the in-run from
        the root sheave to the trolley, the out-run from the trolley to the dead end."""
        if self.both_runs_to_head:  # winch line over a jib-head sheave back to the trolley
            return (
                self.winch_line + (self.jib_head_x - self.root_sheave_x),
                (self.jib_head_x - x_T),
                self.jib_head_x - x_T,
            )
        return self.winch_line, x_T - self.root_sheave_x, self.jib_head_x - x_T

    def runs_length(self, x_T: float) -> float:
        """L_runs [m]: all the rope outside the falls, winch drum to trolley to dead end."""
        a, b, c = self.run_lengths(x_T)
        return a + b + c

    def runs_length_rate(self) -> float:
        """dL_runs/dx_T [-]: 0 for the path of this model, -2 for ``both_runs_to_head``."""
        return -2.0 if self.both_runs_to_head else 0.0


@dataclass(frozen=True)
class Reeving:
    """n falls of one rope (``rope``: the single rope's section) on a ``RopePath``.

    efficiency: of one turning sheave, eta in (0, 1] (1: frictionless); it shapes the
    fall and run tensions of the outputs (``fall_tensions``), not the dynamics.
    """

    falls: int
    rope: CableSection
    path: RopePath = RopePath()
    efficiency: float = 1.0

    def __post_init__(self) -> None:
        if self.falls not in (2, 4):
            raise ValueError(f"hoist.reeving: {self.falls} falls; allowed: 2 or 4")
        if not (0.5 <= self.efficiency <= 1.0):
            raise ValueError(
                f"hoist.sheave_efficiency = {self.efficiency!r}: must be in [0.5, 1] [-]"
            )

    # ------------------------------------------------------------------ the bundle
    def bundle_section(self) -> CableSection:
        """The falls as one rope: n EA, n EI, n rhoA, n D (the slack law per fall is the
        same strain law, so slack_strain is unchanged)."""
        n = float(self.falls)
        r = self.rope
        return replace(r, EA=n * r.EA, EI=n * r.EI, rhoA=n * r.rhoA, damping=n * r.damping)

    def compliance(self, x_T: float = 0.0) -> float:
        """c = L_runs / (n^2 EA) [m/N]: the hook's drop per newton of bundle tension from
        the stretch of the runs (constant along the jib for this rope path)."""
        return self.path.runs_length(x_T) / (self.falls**2 * self.rope.EA)

    # ------------------------------------------------------------------ kinematics
    def fall_length(self, payout: float, x_T: float) -> float:
        """Unstretched length of one fall [m] when the winch has paid out ``payout`` [m]
        of rope beyond the drum (counted from the dead end): (W - L_runs(x_T)) / n."""
        return (payout - self.path.runs_length(x_T)) / self.falls

    def payout(self, fall_length: float, x_T: float) -> float:
        """The winch pay-out W = n L_f + L_runs(x_T) [m] of a fall length [m]."""
        return self.falls * fall_length + self.path.runs_length(x_T)

    def fall_length_law(self, payout_law: DriveLaw, trolley_law: DriveLaw) -> DriveLaw:
        """t -> (L_f, L_f', L_f'') [m, m/s, m/s^2] from the winch's pay-out law W(t) and
        the trolley law x_T(t): L_f = (W - L_runs(x_T)) / n (L_runs is affine in x_T)."""
        n = float(self.falls)
        k = self.path.runs_length_rate()

        def law(t: float) -> tuple[float, float, float]:
            W, Wd, Wdd = payout_law(t)
            x, xd, xdd = trolley_law(t)
            return self.fall_length(W, x), (Wd - k * xd) / n, (Wdd - k * xdd) / n

        return law

    def payout_law(self, fall_law: DriveLaw, trolley_law: DriveLaw) -> DriveLaw:
        """The inverse: t -> (W, W', W'') [m, m/s, m/s^2] the winch pays out for a
        fall-length law (what the scenario's hoist law prescribes)."""
        n = float(self.falls)
        k = self.path.runs_length_rate()

        def law(t: float) -> tuple[float, float, float]:
            L, Ld, Ldd = fall_law(t)
            x, xd, xdd = trolley_law(t)
            return self.payout(L, x), n * Ld + k * xd, n * Ldd + k * xdd

        return law

    # ------------------------------------------------------------------ tensions
    def loss_factor(self, fall_rate: float) -> float:
        """a [-]: the tension ratio across one turning sheave, from the dead end towards
        the winch: 1/eta while hoisting (fall_rate < 0: the winch hauls, friction adds to
        its pull), eta while lowering, 1 at rest (static friction is indeterminate)."""
        if self.efficiency == 1.0 or fall_rate == 0.0:
            return 1.0
        return 1.0 / self.efficiency if fall_rate < 0.0 else self.efficiency

    def fall_tensions(self, bundle_tension: float, fall_rate: float = 0.0) -> np.ndarray:
        """Tension in each fall [N], from the dead-end side (fall 1) to the winch side
        (fall n), whose sum is the bundle tension N_b [N].

        Quasi-static rope over turning sheaves of efficiency eta (docs/hoisting.md §3):
        T_k = a^(k-1) T_1, sum_k T_k = N_b, a = ``loss_factor`` (fall_rate = L_f' [m/s]).
        The sheave between fall 1 and the out-run does not turn while the trolley stands
        (that run's material is still), so the out-run carries T_1."""
        a = self.loss_factor(fall_rate)
        w = a ** np.arange(self.falls)
        return bundle_tension * w / w.sum()

    def run_tensions(self, bundle_tension: float, fall_rate: float = 0.0) -> dict[str, float]:
        """Tensions of the straight runs [N]: winch line (drum to root sheave: the winch's
        rope pull), in-run (root sheave to the trolley), out-run (trolley to dead end)."""
        a = self.loss_factor(fall_rate)
        T = self.fall_tensions(bundle_tension, fall_rate)
        t_in = float(T[-1] * a)  # over the trolley's first sheave
        return {"winch_line": t_in * a, "in_run": t_in, "out_run": float(T[0])}

    def jib_loads(self, bundle_tension: float, fall_rate: float = 0.0) -> dict[str, float]:
        """What the runs do to the jib [N], along the jib (+x towards the tip): the pull of
        the in-run on the root sheave (+x, towards the trolley), of the out-run on the jib
        head (-x), the runs' net force on the trolley along the jib (+x: outwards, held by
        the trolley drive), and the jib's largest compression from the runs: T_in between
        root sheave and trolley, T_out between trolley and jib head (equal without
        friction; the difference goes through the trolley)."""
        r = self.run_tensions(bundle_tension, fall_rate)
        return {
            "root_sheave_x": r["in_run"],
            "jib_head_x": -r["out_run"],
            "trolley_x": r["out_run"] - r["in_run"],
            "jib_compression": max(r["in_run"], r["out_run"]),
        }

    # ------------------------------------------------------------------ closed forms
    def hook_stiffness(self, fall_length: float, x_T: float = 0.0) -> float:
        """k = n^2 EA / (n L + L_runs) [N/m]: the hook's vertical stiffness, falls of the
        stretched length L [m] in parallel with the runs in series (docs/hoisting.md §4)."""
        n = self.falls
        return n * n * self.rope.EA / (n * fall_length + self.path.runs_length(x_T))


def reeving_of(
    name: str,
    rope: CableSection,
    efficiency: float = 1.0,
    path: RopePath = RopePath(),
) -> Reeving | None:
    """The preset ``name`` (``REEVING_FALLS``): None for "single" (today's model)."""
    if name not in REEVING_FALLS:
        raise ValueError(f"hoist.reeving = {name!r}; allowed: {', '.join(REEVING_FALLS)}")
    n = REEVING_FALLS[name]
    return None if n == 1 else Reeving(n, rope, path, efficiency)
