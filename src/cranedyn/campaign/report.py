"""``cranedyn campaign report DIR``: what a campaign says about its controllers.

From DIR/cases.parquet (or cases.csv) and DIR/campaign.json, into DIR/report/:

* ``box_<metric>.png``: the metric's distribution per controller (one box per plant);
* ``paired_<metric>.png`` and ``paired.csv``: paired differences -- for every
  (plant, sample, replicate) the metric of each controller minus the baseline's on the
  same conditions and noise -- with their mean and its 95 % confidence interval
  (Student t: mean +- t_{0.975, n-1} s / sqrt(n); n the pairs where both completed);
* ``tornado_<metric>.png`` and ``sensitivity.csv``: per controller and plant, the mean
  metric over the cases in the lowest and the highest third of each factor (the bar
  spans the two), sorted by span, and Spearman's rank correlation of factor and metric;
* ``report.md``: the tables.

Only completed cases count (the others are listed with their status).
"""

from __future__ import annotations

import json
import math
import os
import pathlib
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["DEFAULT_METRICS", "ReportError", "paired_differences", "report", "sensitivity"]

DEFAULT_METRICS = ("residual_sway_deg", "tracking_rmse", "peak_sway_deg")


class ReportError(ValueError):
    """The folder is not a campaign folder, or a metric / baseline is not in it."""


def _load(folder: pathlib.Path) -> tuple[Any, dict]:
    import pandas as pd

    try:
        info = json.loads((folder / "campaign.json").read_text())
    except (OSError, ValueError) as err:
        raise ReportError(
            f"{folder}: no readable campaign.json ({err}); allowed: a folder written by "
            "cranedyn campaign"
        ) from None
    if (folder / "cases.parquet").exists():
        df = pd.read_parquet(folder / "cases.parquet")
    elif (folder / "cases.csv").exists():
        df = pd.read_csv(folder / "cases.csv")
    else:
        raise ReportError(f"{folder}: no cases.parquet or cases.csv (no case has finished)")
    return df, info


def paired_differences(df: Any, metric: str, baseline: str) -> Any:
    """Per plant and controller: n, mean, std, ci_low, ci_high of the paired
    differences metric[controller] - metric[baseline] (pandas DataFrame)."""
    import pandas as pd
    from scipy import stats

    ok = df[df["status"] == "completed"]
    rows = []
    for plant, g in ok.groupby("plant", sort=False):
        wide = g.pivot_table(index=["sample", "replicate"], columns="controller", values=metric)
        if baseline not in wide:
            continue
        for ctrl in wide.columns:
            if ctrl == baseline:
                continue
            d = (wide[ctrl] - wide[baseline]).dropna().to_numpy(float)
            n = len(d)
            mean = float(d.mean()) if n else math.nan
            sd = float(d.std(ddof=1)) if n > 1 else math.nan
            half = float(stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)) if n > 1 else math.nan
            rows.append(
                {
                    "plant": plant,
                    "controller": ctrl,
                    "baseline": baseline,
                    "metric": metric,
                    "n": n,
                    "mean": mean,
                    "std": sd,
                    "ci_low": mean - half,
                    "ci_high": mean + half,
                }
            )
    return pd.DataFrame(rows)


def sensitivity(df: Any, metric: str, factors: Sequence[str]) -> Any:
    """Per plant, controller and numeric factor: the mean metric in the factor's lowest
    and highest third (low, high), their span, and Spearman's rho (pandas DataFrame)."""
    import pandas as pd
    from scipy import stats

    ok = df[df["status"] == "completed"]
    rows = []
    for (plant, ctrl), g in ok.groupby(["plant", "controller"], sort=False):
        y = g[metric].to_numpy(float)
        for f in factors:
            x = pd.to_numeric(g[f], errors="coerce").to_numpy(float)
            good = np.isfinite(x) & np.isfinite(y)
            if good.sum() < 2 or np.ptp(x[good]) == 0:
                continue
            xs, ys = x[good], y[good]
            q1, q2 = np.quantile(xs, [1 / 3, 2 / 3])
            lo, hi = ys[xs <= q1].mean(), ys[xs >= q2].mean()
            rho = float(stats.spearmanr(xs, ys).statistic) if np.ptp(ys) > 0 else math.nan
            rows.append(
                {
                    "plant": plant,
                    "controller": ctrl,
                    "factor": f,
                    "metric": metric,
                    "low_third_mean": float(lo),
                    "high_third_mean": float(hi),
                    "span": float(hi - lo),
                    "spearman_rho": rho,
                }
            )
    return pd.DataFrame(rows)


def report(
    folder: str | os.PathLike[str],
    metrics: Sequence[str] | None = None,
    baseline: str | None = None,
) -> dict:
    """Write DIR/report/ (module docstring); returns {"folder", "markdown", ...: paths}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = pathlib.Path(folder)
    df, info = _load(folder)
    from .tables import metric_unit

    metrics = list(metrics or [m for m in DEFAULT_METRICS if m in df.columns])
    bad = [m for m in metrics if m not in df.columns or df[m].dtype.kind not in "fiu"]
    if bad or not metrics:
        numeric = [c for c in df.columns if df[c].dtype.kind == "f"]
        raise ReportError(
            f"metric(s) {bad or metrics} not in the table; allowed: {', '.join(numeric)}"
        )
    controllers = list(dict.fromkeys(df["controller"]))
    plants = list(dict.fromkeys(df["plant"]))
    baseline = baseline or controllers[0]
    if baseline not in controllers:
        raise ReportError(f"--baseline {baseline!r}: allowed: {', '.join(map(str, controllers))}")
    factors = [
        f["name"] for f in info.get("design", {}).get("factors", []) if f["name"] in df.columns
    ]
    out = folder / "report"
    out.mkdir(exist_ok=True)
    files: dict[str, Any] = {"folder": out}
    ok = df[df["status"] == "completed"]
    md = [
        f"# Campaign {info.get('name', '')}",
        "",
        f"{len(df)} cases with a record, {len(ok)} completed; design {info.get('design', {}).get('type')} "
        f"({info.get('design', {}).get('samples')} samples), seed {info.get('seed')}, code {info.get('code')}.",
        "",
    ]
    paired_all, sens_all = [], []
    for m in metrics:
        unit = metric_unit(m)
        # box plots
        fig, ax = plt.subplots(figsize=(1.6 + 1.3 * len(controllers), 4.2))
        w = 0.8 / max(1, len(plants))
        for j, plant in enumerate(plants):
            data = [
                ok[(ok["controller"] == c) & (ok["plant"] == plant)][m].dropna().to_numpy(float)
                for c in controllers
            ]
            pos = np.arange(len(controllers)) + (j - (len(plants) - 1) / 2) * w
            keep = [i for i, d in enumerate(data) if len(d)]
            if keep:
                bp = ax.boxplot(
                    [data[i] for i in keep],
                    positions=pos[keep],
                    widths=w * 0.9,
                    patch_artist=True,
                    manage_ticks=False,
                )
                for patch in bp["boxes"]:
                    patch.set_facecolor(f"C{j}")
                    patch.set_alpha(0.5)
            ax.plot([], [], "s", color=f"C{j}", alpha=0.5, label=str(plant) or "scenario")
        ax.set_xticks(np.arange(len(controllers)))
        ax.set_xticklabels([str(c) for c in controllers])
        ax.set_ylabel(f"{m} [{unit}]")
        if (ok[m] > 0).all() and ok[m].max() > 50 * max(ok[m].min(), 1e-300):
            ax.set_yscale("log")
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8)
        ax.set_title(f"{m} per controller ({len(ok)} completed cases)")
        fig.tight_layout()
        files[f"box_{m}"] = out / f"box_{m}.png"
        fig.savefig(files[f"box_{m}"], dpi=110)
        plt.close(fig)

        # paired differences
        pdiff = paired_differences(df, m, baseline)
        paired_all.append(pdiff)
        if len(pdiff):
            fig, ax = plt.subplots(figsize=(7, 0.5 + 0.45 * len(pdiff)))
            ys = np.arange(len(pdiff))
            ax.errorbar(
                pdiff["mean"],
                ys,
                xerr=[pdiff["mean"] - pdiff["ci_low"], pdiff["ci_high"] - pdiff["mean"]],
                fmt="o",
                capsize=4,
            )
            ax.axvline(0.0, color="k", lw=0.8)
            ax.set_yticks(ys)
            ax.set_yticklabels([f"{r.controller} ({r.plant}), n={r.n}" for r in pdiff.itertuples()])
            ax.set_xlabel(
                f"{m} minus {baseline}'s on the same conditions [{unit}], mean and 95 % CI"
            )
            ax.grid(alpha=0.3, axis="x")
            fig.tight_layout()
            files[f"paired_{m}"] = out / f"paired_{m}.png"
            fig.savefig(files[f"paired_{m}"], dpi=110)
            plt.close(fig)
            md += [
                f"## {m} [{unit}]: paired differences against {baseline}",
                "",
                "| plant | controller | n | mean | 95 % CI |",
                "|---|---|---|---|---|",
            ]
            md += [
                f"| {r.plant} | {r.controller} | {r.n} | {r.mean:.4g} | [{r.ci_low:.4g}, {r.ci_high:.4g}] |"
                for r in pdiff.itertuples()
            ]
            md.append("")

        # tornado
        sens = sensitivity(df, m, factors)
        sens_all.append(sens)
        if len(sens):
            groups = list(dict.fromkeys(zip(sens["plant"], sens["controller"], strict=True)))
            fig, axes = plt.subplots(
                len(groups),
                1,
                figsize=(7, 0.6 + (0.5 + 0.4 * len(factors)) * len(groups)),
                squeeze=False,
            )
            for ax, (plant, ctrl) in zip(axes[:, 0], groups, strict=True):
                s = sens[(sens["plant"] == plant) & (sens["controller"] == ctrl)]
                s = s.reindex(s["span"].abs().sort_values().index)
                g = ok[(ok["plant"] == plant) & (ok["controller"] == ctrl)][m]
                mid = float(g.mean())
                y = np.arange(len(s))
                lo, hi = s["low_third_mean"].to_numpy(), s["high_third_mean"].to_numpy()
                ax.barh(y, hi - mid, left=mid, color="C3", alpha=0.7, label="highest third")
                ax.barh(y, lo - mid, left=mid, color="C0", alpha=0.7, label="lowest third")
                ax.axvline(mid, color="k", lw=0.8)
                ax.set_yticks(y)
                ax.set_yticklabels(s["factor"])
                ax.set_title(f"{ctrl} ({plant})", fontsize=9)
                ax.grid(alpha=0.3, axis="x")
            axes[0, 0].legend(fontsize=7)
            axes[-1, 0].set_xlabel(f"mean {m} over the factor's lowest / highest third [{unit}]")
            fig.tight_layout()
            files[f"tornado_{m}"] = out / f"tornado_{m}.png"
            fig.savefig(files[f"tornado_{m}"], dpi=110)
            plt.close(fig)
            md += [
                f"## {m} [{unit}]: sensitivity to the factors",
                "",
                "| plant | controller | factor | lowest third | highest third | Spearman rho |",
                "|---|---|---|---|---|---|",
            ]
            md += [
                f"| {r.plant} | {r.controller} | {r.factor} | {r.low_third_mean:.4g} | "
                f"{r.high_third_mean:.4g} | {r.spearman_rho:.3f} |"
                for r in sens.itertuples()
            ]
            md.append("")
    import pandas as pd

    files["paired"] = out / "paired.csv"
    (pd.concat(paired_all) if paired_all else pd.DataFrame()).to_csv(files["paired"], index=False)
    files["sensitivity"] = out / "sensitivity.csv"
    (pd.concat(sens_all) if sens_all else pd.DataFrame()).to_csv(files["sensitivity"], index=False)
    failed = df[df["status"] != "completed"]
    if len(failed):
        md += [
            "## Cases that did not complete",
            "",
            "| case | controller | plant | status | message |",
            "|---|---|---|---|---|",
        ]
        md += [
            f"| {r.case} | {r.controller} | {r.plant} | {r.status} | {str(r.message)[:160]} |"
            for r in failed.itertuples()
        ]
        md.append("")
    files["markdown"] = out / "report.md"
    files["markdown"].write_text("\n".join(md) + "\n")
    return files
