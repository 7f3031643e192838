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
* sheave friction (``SheaveFriction``, docs/hoisting.md §3): across a sheave over which
  the rope runs at the speed w (from the dead end towards the winch) the tension grows by
  the ratio a(w) = eta^(-tanh(w / w_s)), 1/eta hauling, eta paying out, 1 at rest, smooth
  in w. The segments' tensions are then N_b times ratios rho_j(u, v) of the hoisting
  speed u = -L_f' and the trolley speed v (``tension_ratios``, with their derivatives);
  the bundle still carries their sum over the falls, N_b. The winch path
  (``system/winch_rope.py``) feeds the line pull rho_winch N_b back on the drum.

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
class SheaveFriction:
    """Sheave efficiency eta in [0.5, 1] [-] and the regularisation speed w_s [m/s].

    The tension ratio across one sheave, from the segment on the dead-end side to the one
    on the winch side, with the rope running over it at the speed w [m/s] (positive
    towards the winch, docs/hoisting.md §3):

        a(w) = eta^(-tanh(w / w_s)):   1/eta for w >> w_s (the winch hauls: the pull
        grows by the sheave's loss), eta for w << -w_s (paying out), 1 at w = 0,

    smooth so that the step's tangent exists; |w| > 10 w_s is within 4e-9 of the
    textbook's two-valued law (tanh(10) = 1 - 4.1e-9)."""

    efficiency: float = 1.0
    slip_speed: float = 1e-3

    def __post_init__(self) -> None:
        if not (0.5 <= self.efficiency <= 1.0):
            raise ValueError(
                f"hoist.sheave_efficiency = {self.efficiency!r}: must be in [0.5, 1] [-]"
            )
        if not (math.isfinite(self.slip_speed) and self.slip_speed > 0.0):
            raise ValueError(f"hoist.sheave_slip_speed = {self.slip_speed!r}: must be > 0 [m/s]")

    @property
    def frictionless(self) -> bool:
        return self.efficiency == 1.0

    def log_ratio(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(ln a(w), d ln a / dw [s/m]) for sheave speeds w [m/s]."""
        w = np.asarray(w, float)
        th = np.tanh(w / self.slip_speed)
        k = -math.log(self.efficiency)  # ln(1/eta) >= 0
        return k * th, k * (1.0 - th * th) / self.slip_speed

    def chain(self, speeds: np.ndarray, falls: slice) -> tuple[np.ndarray, np.ndarray]:
        """Tension ratios of a rope's segments j = 0..m over the m sheaves between them
        (sheave k between segments k and k + 1 runs at ``speeds[k]`` [m/s]), normalised so
        that the segments ``falls`` sum to 1: (rho (m + 1,), d rho / d speeds (m + 1, m)
        [s/m]). rho_j = P_j / sum_falls P_i with P_j = prod_{k < j} a(w_k)."""
        w = np.asarray(speeds, float)
        la, dla = self.log_ratio(w)
        lnP = np.concatenate([[0.0], np.cumsum(la)])
        P = np.exp(lnP - lnP[falls].max())  # scaled: no overflow for long chains
        rho = P / P[falls].sum()
        m = w.size
        # d ln P_j / d w_k = [k < j] d ln a / d w (w_k)
        dlnP = np.tril(np.ones((m + 1, m)), -1) * dla[None, :]
        mean = rho[falls] @ dlnP[falls]  # d ln(sum_falls P) / d w_k
        return rho, rho[:, None] * (dlnP - mean[None, :])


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
    # the winch line's pull on the root sheave and on the drum (tower head / counter-jib)
    # in the dynamics, through the constraint (``winch_line_row``); False: not applied
    winch_line_load: bool = False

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

    efficiency: of one turning sheave, eta in [0.5, 1] (1: frictionless); slip_speed
    w_s [m/s]: the friction law's regularisation (``SheaveFriction``). The tensions of the
    falls and runs follow from the bundle's N_b and the rope's speeds over the sheaves
    (``tension_ratios``): the runs' stretch (``compliance_at``), their pull on the jib and
    the line pull at the winch.
    """

    falls: int
    rope: CableSection
    path: RopePath = RopePath()
    efficiency: float = 1.0
    slip_speed: float = 1e-3

    def __post_init__(self) -> None:
        if self.falls not in (2, 4):
            raise ValueError(f"hoist.reeving: {self.falls} falls; allowed: 2 or 4")
        SheaveFriction(self.efficiency, self.slip_speed)  # the checks of its keys
        if self.efficiency != 1.0 and self.path.both_runs_to_head:
            raise ValueError(
                "hoist.sheave_efficiency < 1 is modelled on the standard rope path only "
                "(both_runs_to_head is the issue's demonstration path)"
            )

    @property
    def friction(self) -> SheaveFriction:
        return SheaveFriction(self.efficiency, self.slip_speed)

    # ------------------------------------------------------------------ the bundle
    def bundle_section(self) -> CableSection:
        """The falls as one rope: n EA, n EI, n rhoA, n D (the slack law per fall is the
        same strain law, so slack_strain is unchanged)."""
        n = float(self.falls)
        r = self.rope
        return replace(r, EA=n * r.EA, EI=n * r.EI, rhoA=n * r.rhoA, damping=n * r.damping)

    def compliance(self, x_T: float = 0.0) -> float:
        """c = L_runs / (n^2 EA) [m/N]: the hook's drop per newton of bundle tension from
        the stretch of the runs (constant along the jib for this rope path), frictionless."""
        return self.path.runs_length(x_T) / (self.falls**2 * self.rope.EA)

    def compliance_at(self, x_T: float, u: float = 0.0, v: float = 0.0) -> tuple[float, float]:
        """(c, dc/du) [m/N, m s/(N m)]: the runs' series compliance with the tensions of
        ``tension_ratios``: the runs stretch by sum_runs T_j L_j / EA, which n falls share,
        so c = sum_runs rho_j L_j / (n EA) (docs/hoisting.md §3); the frictionless value
        (``compliance``, to the bit) when eta = 1."""
        if self.efficiency == 1.0:
            return self.compliance(x_T), 0.0
        n = self.falls
        rho, drho_du, _ = self.tension_ratios(u, v)
        L_w, L_in, L_out = self.path.run_lengths(x_T)
        lengths = np.zeros(n + 3)
        lengths[0], lengths[n + 1], lengths[n + 2] = L_out, L_in, L_w
        s = n * self.rope.EA
        return float(rho @ lengths) / s, float(drho_du @ lengths) / s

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
    def sheave_speeds(self, u: float, v: float = 0.0) -> np.ndarray:
        """The rope's speeds over the n + 2 sheaves [m/s], positive towards the winch, with
        the falls shortening at u = -L_f' [m/s] (hoisting) and the trolley running out at
        v = x_T' [m/s]: sheave k (k = 0: the trolley's last sheave, from the out-run into
        fall 1; k = 1..n-1 between falls k and k+1; k = n: the trolley's first sheave,
        into the in-run) passes v + k u (the dead end and the hook block's sheaves follow
        the trolley along the jib); the root sheave passes n u = -W' (docs/hoisting.md §3)."""
        n = self.falls
        w = np.empty(n + 2)
        w[: n + 1] = v + np.arange(n + 1) * u
        w[n + 1] = n * u
        return w

    def _speed_matrix(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.falls
        A = np.concatenate([np.arange(n + 1, dtype=float), [float(n)]])  # d w / d u
        B = np.concatenate([np.ones(n + 1), [0.0]])  # d w / d v
        return A, B

    def tension_ratios(self, u: float, v: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rho, d rho/du, d rho/dv) (n + 3,) [-, s/m, s/m]: each segment's tension over
        the bundle's N_b, segment 0 the out-run (dead end), 1..n the falls (fall 1 at the
        dead-end side), n + 1 the in-run, n + 2 the winch line; the falls' rho sum to 1.
        Frictionless: 1/n each, derivatives 0."""
        n = self.falls
        if self.efficiency == 1.0:
            z = np.zeros(n + 3)
            return np.full(n + 3, 1.0 / n), z, z.copy()
        rho, drho = self.friction.chain(self.sheave_speeds(u, v), slice(1, n + 1))
        A, B = self._speed_matrix()
        return rho, drho @ A, drho @ B

    def loss_factor(self, fall_rate: float) -> float:
        """a [-]: the tension ratio across one sheave between two falls, from the dead
        end towards the winch, at the fall-length rate L_f' [m/s] (``SheaveFriction``):
        1/eta while hoisting fast (L_f' < 0), eta while lowering, 1 at rest."""
        if self.efficiency == 1.0 or fall_rate == 0.0:
            return 1.0
        return float(np.exp(self.friction.log_ratio(np.array(-fall_rate))[0]))

    def segment_tensions(
        self, bundle_tension: float, fall_rate: float = 0.0, trolley_rate: float = 0.0
    ) -> np.ndarray:
        """Tensions [N] of the out-run, the n falls, the in-run and the winch line
        (``tension_ratios`` times N_b) at L_f' = fall_rate, x_T' = trolley_rate [m/s]."""
        return bundle_tension * self.tension_ratios(-fall_rate, trolley_rate)[0]

    def fall_tensions(
        self, bundle_tension: float, fall_rate: float = 0.0, trolley_rate: float = 0.0
    ) -> np.ndarray:
        """Tension in each fall [N], from the dead-end side (fall 1) to the winch side
        (fall n), whose sum is the bundle tension N_b [N].

        Over turning sheaves of efficiency eta (docs/hoisting.md §3): T_k = a^(k-1) T_1
        once the rope runs fast against the slip speed (a = ``loss_factor``), equal at
        rest. fall_rate = L_f', trolley_rate = x_T' [m/s]: the sheave between fall 1 and
        the out-run turns only with the trolley."""
        if self.efficiency == 1.0:
            w = np.ones(self.falls)
            return bundle_tension * w / w.sum()
        return self.segment_tensions(bundle_tension, fall_rate, trolley_rate)[1:-2]

    def run_tensions(
        self, bundle_tension: float, fall_rate: float = 0.0, trolley_rate: float = 0.0
    ) -> dict[str, float]:
        """Tensions of the straight runs [N]: winch line (drum to root sheave: the winch's
        rope pull), in-run (root sheave to the trolley), out-run (trolley to dead end)."""
        if self.efficiency == 1.0:
            t = bundle_tension / self.falls
            return {"winch_line": t, "in_run": t, "out_run": t}
        T = self.segment_tensions(bundle_tension, fall_rate, trolley_rate)
        return {"winch_line": float(T[-1]), "in_run": float(T[-2]), "out_run": float(T[0])}

    def friction_power(
        self, bundle_tension: float, fall_rate: float = 0.0, trolley_rate: float = 0.0
    ) -> float:
        """P_f = sum_k (T_{k+1} - T_k) w_k >= 0 [W]: the power the sheaves dissipate (the
        tension step across each sheave times the rope's speed over it). Equal to
        T_w n u - N_b u - (T_out - T_in) v: the winch's line power less what lifts the
        block and what the runs do on the trolley (docs/hoisting.md §3)."""
        if self.efficiency == 1.0:
            return 0.0
        T = self.segment_tensions(bundle_tension, fall_rate, trolley_rate)
        w = self.sheave_speeds(-fall_rate, trolley_rate)
        return float(np.diff(T) @ w)

    def jib_loads(
        self, bundle_tension: float, fall_rate: float = 0.0, trolley_rate: float = 0.0
    ) -> dict[str, float]:
        """What the runs do to the jib [N], along the jib (+x towards the tip): the pull of
        the in-run on the root sheave (+x, towards the trolley), of the out-run on the jib
        head (-x), the runs' net force on the trolley along the jib (+x: outwards, held by
        the trolley drive), and the jib's largest compression from the runs: T_in between
        root sheave and trolley, T_out between trolley and jib head (equal without
        friction; the difference goes through the trolley)."""
        r = self.run_tensions(bundle_tension, fall_rate, trolley_rate)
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


def winch_drum_point(structure: object) -> tuple[np.ndarray, np.ndarray]:
    """(X_d (3,) [m], J_d (3, n_s)): the winch drum's point on the structure, the mean of
    the nodes that carry the winch's mass (``StructureModel.point_mass_labels`` "winch",
    the T8063's counter-jib frame at ``TowerCraneParams.winch_x``)."""
    sm = getattr(structure, "model", None)
    labels = tuple(getattr(sm, "point_mass_labels", ()))
    nodes = [int(pm[0]) for pm, lab in zip(sm.point_masses, labels) if lab == "winch"] if sm else []
    if not nodes:
        raise ValueError(
            "hoist.winch_line_load: the structure has no winch point (point masses labelled "
            "'winch'); allowed: false for this structure"
        )
    X = np.mean([structure.point_jacobian(k)[0] for k in nodes], axis=0)  # type: ignore[attr-defined]
    J = np.mean([structure.point_jacobian(k)[1] for k in nodes], axis=0)  # type: ignore[attr-defined]
    return X, J


def winch_line_row(path: RopePath, structure: object) -> np.ndarray:
    """e_w . (J_root - J_drum) (n_s,): the winch line (drum -> root sheave, e_w its unit
    vector on the undeformed structure) lengthens by this times eta when the structure
    deforms; that rope comes out of the falls, each shortening by 1/n of it. In the
    trolley constraint (``system.crane._runs_row``) the line's tension T then loads the
    root sheave with -T e_w (towards the drum) and the drum with +T e_w (docs/hoisting.md
    §3): the line's pull on the tower head and the counter-jib."""
    Xr, Jr = structure.track_jacobian(path.root_sheave_x)[:2]  # type: ignore[attr-defined]
    Xd, Jd = winch_drum_point(structure)
    e = (Xr - Xd) / np.linalg.norm(Xr - Xd)
    return np.asarray(e @ (Jr - Jd))


def reeving_of(
    name: str,
    rope: CableSection,
    efficiency: float = 1.0,
    path: RopePath = RopePath(),
    slip_speed: float = 1e-3,
) -> Reeving | None:
    """The preset ``name`` (``REEVING_FALLS``): None for "single" (today's model)."""
    if name not in REEVING_FALLS:
        raise ValueError(f"hoist.reeving = {name!r}; allowed: {', '.join(REEVING_FALLS)}")
    n = REEVING_FALLS[name]
    return None if n == 1 else Reeving(n, rope, path, efficiency, slip_speed)
