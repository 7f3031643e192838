"""The figure of a ``[payload]`` run (results with ``sling_1_tension``; docs/payload.md):
the payload's (and the hook block's) yaw, pitch and roll and every sling's tension
against time. None for a run without [payload], so its figures are unchanged.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ..io.results import Results
from .figures import _title

__all__ = ["PAYLOAD_FIGURES", "payload_bodies", "payload_run"]


def payload_run(r: Results) -> bool:
    """True for results with the payload bodies' series."""
    return "sling_1_tension" in r.ds and "payload_pitch" in r.ds


def payload_bodies(r: Results) -> Figure | None:
    """Payload (and hook block) angles [deg] and sling tensions [kN] against time."""
    if not payload_run(r):
        return None
    t = r.time
    fig, ax = plt.subplots(3, 1, figsize=(7.5, 8.0), sharex=True, constrained_layout=True)
    hook = "hook_pitch" in r.ds
    for i, a in enumerate(("pitch", "roll")):
        ax[0].plot(
            t, np.degrees(r.series(f"payload_{a}")), color=f"C{i}", lw=1.4, label=f"payload {a}"
        )
        if hook:
            ax[0].plot(
                t,
                np.degrees(r.series(f"hook_{a}")),
                color=f"C{i}",
                lw=1.0,
                ls="--",
                label=f"hook block {a}",
            )
    ax[0].set_ylabel("angle [deg]")
    yaw0 = float(r.series("payload_yaw")[0]) if t.size else 0.0
    ax[1].plot(t, np.degrees(r.series("payload_yaw") - yaw0), color="C2", lw=1.4, label="payload")
    if hook:
        ax[1].plot(
            t,
            np.degrees(r.series("hook_yaw") - float(r.series("hook_yaw")[0])),
            color="C2",
            lw=1.0,
            ls="--",
            label="hook block",
        )
    ax[1].set_ylabel("yaw - yaw(0) [deg]")
    i = 1
    while f"sling_{i}_tension" in r.ds:
        ax[2].plot(t, r.series(f"sling_{i}_tension") / 1e3, lw=1.3, label=f"sling {i}")
        i += 1
    ax[2].set_ylabel("sling tension [kN]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    _title(fig, r, "payload angles and sling tensions")
    return fig


# stem -> figure function (each None for a run without [payload])
PAYLOAD_FIGURES = {"payload_bodies": payload_bodies}
