"""Run several controllers on one scenario, on the flexible crane and the rigid
reference, and write a table and overlay plots.

Command line: ``cranedyn compare`` (:mod:`cranedyn.cli.control`, which parses the
arguments and calls :func:`compare`; also ``python -m cranedyn.cli compare``)::

    cranedyn compare paper-straight --out compare-out \\
        [--controllers open-loop,zv,zvd,smoother,pd,lqr] [--models flexible,rigid] \\
        [--period 0.1] [--rigid-structure] [--element-length 3] [--dt 0.05] [--t-end auto]

Writes ``<out>/<model>/<controller>/{summary.json,timeseries.csv}``,
``<out>/comparison.{json,csv,md}`` (every metric of every run, plus flexible - rigid
differences) and the plots ``sway.png``, ``payload.png``, ``trolley_speed.png``,
``residual_sway.png``; on a slewing scenario (``slew-90``, ``pick-and-place``) the
tables add the slewing summary keys (:data:`SLEW_TABLE_KEYS`) and the plots
``sway_tangential.png``.

With ``[payload]`` (issue 14, docs/payload.md) the flexible (and windy) plant is the
crane with its hook block and payload bodies (``payload_plant.PayloadPlant``): the
tracking metrics are the payload centre's against the path lowered by the rigging's
drop, ``peak_sway_deg`` / ``residual_sway_deg`` the hook's, and the tables add the
payload's own sway (:data:`PAYLOAD_TABLE_KEYS`), the plots ``payload_sway.png``. The
rigid reference pendulum has no bodies: the default models are then ``flexible``
only, and asking for ``rigid`` is the loop's refusal (``closed_loop_refusals``). The
controllers still design on the rigid pendulum of rope length L with the whole hung
mass (``LoopInfo``; docs/control.md, "What the controller sees").
"""

from __future__ import annotations

import json
import math
import os
import pathlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from ..io.results import strict_json
from ..scenario import Scenario
from .controllers import LQRSwayDamping, OpenLoop, PDSwayDamping
from .loop import scenario_variant
from .metrics import METRIC_KEYS, compare_summaries
from .payload_plant import closed_loop
from .shapers import InputShaper, Smoother
from .slew_lqg import SlewLQG
from .slew_summary import ideal_payload_3d

__all__ = ["BASELINES", "PAYLOAD_TABLE_KEYS", "compare"]

BASELINES = {
    "open-loop": OpenLoop,
    "zv": lambda: InputShaper("ZV"),
    "zvd": lambda: InputShaper("ZVD"),
    "smoother": Smoother,
    "lowpass": lambda: Smoother("lowpass"),
    "pd": PDSwayDamping,
    "lqr": LQRSwayDamping,
    "lqg": SlewLQG,
}

TABLE_KEYS = (
    "tracking_rmse",
    "peak_sway_deg",
    "residual_sway_deg",
    "settling_time",
    "final_position_error",
    "effort",
    "peak_tip_deflection",
    "peak_stress",
)

# column titles of comparison.md, with the unit of each metric (docs/control.md, Metrics)
TABLE_TITLES = {
    "tracking_rmse": "tracking RMSE [m]",
    "peak_sway_deg": "peak sway [deg]",
    "residual_sway_deg": "residual sway [deg]",
    "settling_time": "settling time [s]",
    "final_position_error": "final position error [m]",
    "effort": "effort [m/s]",
    "peak_tip_deflection": "peak tip deflection [m]",
    "peak_stress": "peak stress [Pa]",
    "rmse_3d_m": "3D RMSE [m]",
    "peak_sway_tangential_deg": "peak tangential sway [deg]",
    "residual_sway_radial_deg": "residual radial sway [deg]",
    "residual_sway_tangential_deg": "residual tangential sway [deg]",
    "peak_payload_sway_deg": "peak payload sway [deg]",
    "residual_payload_sway_deg": "residual payload sway [deg]",
    "residual_payload_sway_tangential_deg": "residual payload sway out of the jib's plane [deg]",
}
# the payload's swing (control/metrics.py), in the tables of a run with [payload]
PAYLOAD_TABLE_KEYS = (
    "peak_payload_sway_deg",
    "residual_payload_sway_deg",
    "residual_payload_sway_tangential_deg",
)
# the slewing summary's keys (control/slew_summary.py), in the tables of a slewing run
SLEW_TABLE_KEYS = (
    "rmse_3d_m",
    "peak_sway_tangential_deg",
    "residual_sway_radial_deg",
    "residual_sway_tangential_deg",
)


# the "windy" plant of compare (issue 16, docs/wind.md): the flexible crane in the wind of
# the built-in paper-straight-wind (15 m/s at the 68 m jib height across the jib, 15 %
# Kaimal turbulence, seed 3, hook CdA 2 m^2), or the ``wind`` given to compare
WINDY = {
    "speed": 15.0,
    "reference_height": 68.0,
    "direction": 90.0,
    "turbulence": 0.15,
    "seed": 3,
    "CdA": 2.0,
}


def compare(
    scenario: Scenario | str | os.PathLike[str],
    controllers: Mapping[str, Callable[[], Callable[..., Any]]] | None = None,
    out_dir: str | os.PathLike[str] = "compare-out",
    models: Sequence[str] | None = None,
    period: float = 0.1,
    overrides: Mapping[str, object] | None = None,
    plots: bool = True,
    t_end: float | str | None = "auto",
    wind: Mapping[str, object] | None = None,
    **loop_kw: Any,
) -> dict:
    """Run each controller (name -> factory returning a fresh controller; default
    :data:`BASELINES`) on each model; returns {model: {name: LoopResult}} and writes the
    files listed in the module docstring. ``t_end``: simulated time [s]; 'auto': the
    motion end plus three sway periods (:meth:`ClosedLoop.settle_t_end`), or the
    scenario's t_end if later; None: the scenario's t_end. ``models``: None is
    ('flexible', 'rigid'), or ('flexible',) for a scenario with [payload] (the rigid
    pendulum has no bodies)."""
    controllers = controllers or BASELINES
    if models is None:
        has_payload = scenario_variant(scenario, overrides).payload is not None
        models = ("flexible",) if has_payload else ("flexible", "rigid")
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results: dict = {}
    for model in models:
        if model == "windy":  # the flexible plant in a wind (WINDY or ``wind``)
            loop = closed_loop(
                scenario, period, "flexible", overrides, wind=wind or WINDY, **loop_kw
            )
        else:
            loop = closed_loop(scenario, period, model, overrides, **loop_kw)
        if t_end == "auto":
            loop.set_t_end(loop.settle_t_end())
        elif t_end is not None:
            loop.set_t_end(float(t_end))
        results[model] = {}
        for name, factory in controllers.items():
            ctrl = factory()
            res = loop.run(ctrl)
            res.name = name
            res.summary["controller"] = name
            if model == "windy":
                res.summary["plant"] = "windy"
            res.write(out / model / name)
            results[model][name] = res
    rows = [res.summary for m in results.values() for res in m.values()]
    diffs = {}
    if "flexible" in results and "rigid" in results:
        for name in results["flexible"]:
            if name in results["rigid"]:
                diffs[name] = compare_summaries(
                    results["rigid"][name].summary, results["flexible"][name].summary
                )
    (out / "comparison.json").write_text(
        json.dumps(
            strict_json({"runs": rows, "flexible_minus_rigid": diffs}), indent=2, allow_nan=False
        )
        + "\n"
    )
    _write_tables(out, rows, diffs)
    if plots:
        _plots(out, results)
    return results


def _fmt(v, nan="nan"):
    if isinstance(v, (int, float, np.floating)):
        v = float(v)
        return nan if not math.isfinite(v) else f"{v:.4g}"
    return str(v)


def _write_tables(out, rows, diffs):
    """comparison.csv (the summary keys as columns, machine-readable: NaN stays 'nan')
    and comparison.md (titles with units; every n/a cell and every failed run points
    to a numbered note under the table saying why)."""
    table_keys = list(TABLE_KEYS)
    if any("residual_sway_tangential_deg" in r for r in rows):
        table_keys += list(SLEW_TABLE_KEYS)
    if any("residual_payload_sway_deg" in r for r in rows):
        table_keys += list(PAYLOAD_TABLE_KEYS)
    head = ["controller", "plant"] + table_keys + ["status"]
    lines = [",".join(head)] + [",".join(_fmt(r.get(k, math.nan)) for k in head) for r in rows]
    (out / "comparison.csv").write_text("\n".join(lines) + "\n")
    notes: list[str] = []

    def ref(text):
        if text not in notes:
            notes.append(text)
        return f"[{notes.index(text) + 1}]"

    def cell(r, k):
        v = r.get(k, math.nan)
        if isinstance(v, (int, float, np.floating)) and not math.isfinite(float(v)):
            why = (r.get("notes") or {}).get(k)
            if not why:
                return "n/a"
            why = why[len("n/a: ") :] if why.startswith("n/a: ") else why
            return "n/a " + ref(f"{TABLE_TITLES.get(k, k)}: {why}")
        return _fmt(v)

    def status(r):
        st = r.get("status", "completed")
        if st == "completed":
            return st
        return f"{st} at t = {_fmt(r.get('t_failed', math.nan))} s " + ref(
            f"{r.get('controller', '')} ({r.get('plant', '')}): {r.get('message', '')}; "
            "the metrics cover the run up to that instant"
        )

    titles = ["controller", "plant"] + [TABLE_TITLES.get(k, k) for k in table_keys] + ["status"]
    md = ["| " + " | ".join(titles) + " |", "|" + "---|" * len(titles)]
    md += [
        "| "
        + " | ".join(
            [str(r.get("controller", "")), str(r.get("plant", ""))]
            + [cell(r, k) for k in table_keys]
            + [status(r)]
        )
        + " |"
        for r in rows
    ]
    if diffs:
        keys = [k for k in TABLE_KEYS if k in METRIC_KEYS]
        md += [
            "",
            "Flexible minus rigid (n/a: the metric is n/a on either plant):",
            "",
            "| controller | " + " | ".join(TABLE_TITLES.get(k, k) for k in keys) + " |",
            "|" + "---|" * (len(keys) + 1),
        ]
        md += [
            "| " + name + " | " + " | ".join(_fmt(d.get(k, math.nan), "n/a") for k in keys) + " |"
            for name, d in diffs.items()
        ]
    if notes:
        md += [""] + [f"[{i + 1}] {text}" for i, text in enumerate(notes)]
    (out / "comparison.md").write_text("\n".join(md) + "\n")


def _plots(out, results):
    import matplotlib  # heavy: only when the plots are asked for (not with --no-plots)

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    styles = {"flexible": "-", "rigid": "--"}
    names = list(next(iter(results.values())))
    colors = {n: f"C{i}" for i, n in enumerate(names)}

    def overlay(fname, key_fn, ylabel):
        fig, ax = plt.subplots(figsize=(9, 4.5))
        for model, runs in results.items():
            for name, res in runs.items():
                ax.plot(
                    res["t"],
                    key_fn(res),
                    styles.get(model, ":"),
                    color=colors[name],
                    lw=1.2,
                    label=f"{name} ({model})",
                )
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(out / fname, dpi=110)
        plt.close(fig)

    overlay("sway.png", lambda r: np.degrees(r["sway_angle"]), "sway angle [deg]")
    if all("sway_tangential" in r.series for runs in results.values() for r in runs.values()):
        overlay(
            "sway_tangential.png",
            lambda r: np.degrees(r["sway_tangential"]),
            "tangential sway [deg]",
        )
    if all("payload_sway_angle" in r.series for runs in results.values() for r in runs.values()):
        overlay(
            "payload_sway.png",
            lambda r: np.degrees(r["payload_sway_angle"]),
            "payload sway (trolley -> payload centre) [deg]",
        )
    overlay("trolley_speed.png", lambda r: r["trolley_speed"], "trolley speed [m/s]")

    def track_err(r):
        if "payload_y" in r.series:  # a slewing plant: the 3D distance (slew_summary)
            p = np.column_stack([r["payload_x"], r["payload_y"], r["payload_z"]])
            return np.linalg.norm(p - ideal_payload_3d(r.info, r["t"]), axis=1)
        p = r.info.path
        t = np.minimum(r["t"], p.t_end) if math.isfinite(p.t_end) else r["t"]
        ideal = p.sample(t)[0]
        return np.hypot(r["payload_x"] - ideal[:, 0], r["payload_z"] - ideal[:, 1])

    overlay("payload.png", track_err, "payload distance from the ideal path [m]")
    # the residual sway per controller; on a slewing plant its radial and tangential
    # components (the planar residual_sway_deg window ignores the slew drive)
    slewing = all(
        "residual_sway_tangential_deg" in r.summary
        for runs in results.values()
        for r in runs.values()
    )
    keys = (
        [("residual_sway_radial_deg", "radial"), ("residual_sway_tangential_deg", "tangential")]
        if slewing
        else [("residual_sway_deg", "")]
    )
    fig, ax = plt.subplots(figsize=(8, 4))
    bars = [(model, key, label) for model in results for key, label in keys]
    w = 0.8 / max(1, len(bars))
    positive = False
    for i, (model, key, label) in enumerate(bars):
        vals = np.array([results[model][n].summary.get(key, math.nan) for n in names], float)
        positive |= bool(np.any(np.isfinite(vals) & (vals > 0)))
        x = np.arange(len(names)) + i * w
        ax.bar(x, np.where(np.isfinite(vals), vals, 0.0), w, label=f"{model} {label}".strip())
        for xi in x[~np.isfinite(vals)]:  # no residual window (e.g. t_end before the motion end)
            ax.text(xi, 0.02, "n/a", transform=ax.get_xaxis_transform(), ha="center", fontsize=7)
    ax.set_xticks(np.arange(len(names)) + 0.5 * w * (len(bars) - 1))
    ax.set_xticklabels(names)
    ax.set_ylabel("residual sway [deg]")
    if positive:  # a log axis needs a positive value; else (all n/a or 0) linear
        ax.set_yscale("log")
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(out / "residual_sway.png", dpi=110)
    plt.close(fig)
