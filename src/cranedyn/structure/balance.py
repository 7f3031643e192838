"""The crane's balance: the overturning moments on the mast, loaded and unloaded (SI).

M_y [N m] about the horizontal axis through the mast (global y), positive when it
tips the crane towards the jib (+x): M_y = sum_i (z_i f_x,i - x_i f_z,i + m_y,i) over
the consistent gravity load (self-weight and point masses) and the hung load (payload
+ hook block at the trolley radius r: (Q(r) + W_hook) r). Equilibrium puts the same
moment into the mast at every level (the vertical loads above it do not change with
height), and into the foundation: the base reaction moment (test_balance.py).

Balance rule (docs/structure.md, "Ballast"): real tower cranes are ballasted so that
the largest loaded moment and the unloaded one are about equal and opposite,

    M_0 + C x_c = -(M_0 + C x_c + M_Q)   =>   C = -(M_0 + M_Q / 2) / x_c,

with M_0 the moment of everything but the ballast, x_c < 0 the ballast's centroid and
M_Q = max_r (Q(r) + W_hook) r the chart's largest hung-load moment.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..constants import G
from .assembly import assemble, gravity_load
from .crane import TowerCraneParams, build_tower_crane
from .model import StructureModel


def overturning_moment(model: StructureModel, f: np.ndarray) -> float:
    """M_y [N m] of a load vector (ndof,) about the mast axis (module docstring)."""
    F = np.asarray(f, float).reshape(-1, 6)
    X = model.nodes
    return float(np.sum(X[:, 2] * F[:, 0] - X[:, 0] * F[:, 2]) + np.sum(F[:, 4]))


def counterweight_centroid(model: StructureModel) -> float:
    """x [m] of the ballast's centroid (its point masses are equal)."""
    nodes = [
        n
        for (n, _), lab in zip(model.point_masses, model.point_mass_labels)
        if lab == "counterweight"
    ]
    if not nodes:
        raise ValueError("the model has no counterweight point masses")
    return float(np.mean(model.nodes[nodes, 0]))


@dataclass(frozen=True)
class Balance:
    """Moments on the mast [N m] (positive towards the jib) and the balance rule.

    without_ballast M_0; ballast C x_c; unloaded M_0 + C x_c; max_load_moment M_Q and
    its radius [m]; loaded the unloaded one plus M_Q; counterweight C [N] and its
    centroid x_c [m]; balanced_counterweight [N] the rule's C."""

    without_ballast: float
    ballast: float
    unloaded: float
    max_load_moment: float
    max_load_radius: float
    loaded: float
    counterweight: float
    counterweight_x: float
    balanced_counterweight: float

    def as_dict(self) -> dict[str, float]:
        return {
            "moment_without_ballast_Nm": self.without_ballast,
            "moment_of_ballast_Nm": self.ballast,
            "moment_unloaded_Nm": self.unloaded,
            "max_hung_load_moment_Nm": self.max_load_moment,
            "max_hung_load_moment_radius_m": self.max_load_radius,
            "moment_loaded_Nm": self.loaded,
            "counterweight_N": self.counterweight,
            "counterweight_x_m": self.counterweight_x,
            "balanced_counterweight_N": self.balanced_counterweight,
        }


def balance(params: TowerCraneParams, *, g: float = G) -> Balance:
    """The balance of the crane ``params`` with its load chart (module docstring)."""
    bare = build_tower_crane(replace(params, counterweight=0.0))
    _, M = assemble(bare)
    M0 = overturning_moment(bare, gravity_load(bare, g, M=M))
    xc = counterweight_centroid(bare)
    ch = params.load_chart
    r = np.linspace(ch.min_radius, ch.max_radius, 20001)
    mq = (np.asarray(ch.capacity(r)) + ch.hook_weight) * r
    i = int(np.argmax(mq))
    # the ballast's weight acts at x_c: moment -x_c * (-C) ... i.e. C * x_c (x_c < 0)
    Mc = params.counterweight * xc
    return Balance(
        without_ballast=M0,
        ballast=Mc,
        unloaded=M0 + Mc,
        max_load_moment=float(mq[i]),
        max_load_radius=float(r[i]),
        loaded=M0 + Mc + float(mq[i]),
        counterweight=params.counterweight,
        counterweight_x=xc,
        balanced_counterweight=-(M0 + float(mq[i]) / 2) / xc,
    )
