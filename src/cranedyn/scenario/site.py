"""The site's obstacles (``[site]``) and the check of the planned payload path against
them (docs/scenarios.md, "Obstacles").

The planned (ideal) payload path is sampled as the motion checks sample the laws (every
``dt``, at least 2001 and at most 20001 points, plus the laws' breakpoints), and finer
where the path would move more than ``RESOLUTION`` (1 cm) between samples (at most
``MAX_SAMPLES``). At each
sample the payload's envelope, a sphere of ``payload_radius`` about the payload point,
must keep ``clearance`` from every obstacle (distance >= payload_radius + clearance), and
so must the ideal rope, the vertical segment from the payload up to the track height at
its radius (distance >= clearance). The first sample that does not is reported, per
obstacle, naming the obstacle, the time and the point, and the closest approach. A
touch between two samples is missed by at most half their step (5 mm).
"""

from __future__ import annotations

import math

import numpy as np

from ..motion import Path, track_function
from ..motion.obstacles import (
    Box,
    Cylinder,
    Obstacle,
    clearances,
    first_violation,
    path_positions,
)
from .schema import BoxObstacle, Scenario, SiteSection

__all__ = ["MAX_SAMPLES", "RESOLUTION", "check_site", "site_obstacles"]

RESOLUTION = 0.01  # [m] the largest step of the sampled path (a touch missed by <= 5 mm)
MAX_SAMPLES = 400_001  # 400 s of a 10 m/s path at 1 cm; longer paths: coarser samples


def site_obstacles(site: SiteSection | None) -> list[Obstacle]:
    """The geometry (``motion.obstacles``) of the ``[site]`` obstacles (none: [])."""
    if site is None:
        return []
    out: list[Obstacle] = []
    for o in site.obstacles:
        if isinstance(o, BoxObstacle):
            out.append(Box(o.name, o.min, o.max))
        else:
            out.append(Cylinder(o.name, o.center, o.radius, o.z_min, o.z_max))
    return out


def _fmt_point(p: np.ndarray) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in p) + ") m"


def check_site(s: Scenario, path: Path, breakpoints: list[float]) -> list[str]:
    """The problems of the planned payload path ``path`` of ``s`` (its laws'
    ``breakpoints`` [s] sampled exactly) against the ``[site]`` obstacles."""
    site = s.site
    obstacles = site_obstacles(site)
    if site is None or not obstacles:
        return []
    dt, t_end = s.solver.dt, s.scenario.t_end
    t_hi = max(t_end, path.t_end) if math.isfinite(path.t_end) else t_end
    n = int(min(max(math.ceil(t_hi / dt) + 1, 2001), 20001))
    extra = [b for b in breakpoints if math.isfinite(b) and 0 <= b <= t_hi]
    t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    # finer where needed: the path moves at most RESOLUTION between samples
    step = float(np.linalg.norm(np.diff(path_positions(path, t), axis=0), axis=1).max())
    if step > RESOLUTION:
        n = int(min(math.ceil((n - 1) * step / RESOLUTION) + 1, MAX_SAMPLES))
        t = np.unique(np.concatenate([np.linspace(0.0, t_hi, n), np.asarray(extra, float)]))
    p = path_positions(path, t)
    z_top = track_function(s.structure.track_height)(np.hypot(p[:, 0], p[:, 1]))[0]
    need_p = site.payload_radius + site.clearance
    errors: list[str] = []
    for what, c, need, how in (
        ("the planned payload", clearances(obstacles, p, need_p), need_p,
         f"site.payload_radius {site.payload_radius:g} m + site.clearance {site.clearance:g} m"),
        ("the rope above the planned payload", clearances(obstacles, p, site.clearance, z_top),
         site.clearance, "site.clearance"),
    ):  # fmt: skip
        for i in range(len(obstacles)):
            hit = first_violation(c[i : i + 1])
            if hit is None:
                continue
            j, k = hit[1], int(np.argmin(c[i]))
            d, dk = float(c[i, j] + need), float(c[i, k] + need)
            where = "enters it" if d < 0 else f"comes within {d:.4g} m of it"
            worst = "inside it" if dk < 0 else f"{dk:.4g} m from it"
            errors.append(
                f"site.obstacles[{i}] ({obstacles[i].name!r}): {what} {where} at t = "
                f"{t[j]:.6g} s, payload at (x, y, z) = {_fmt_point(p[j])} (closest: "
                f"{worst} at t = {t[k]:.6g} s, {_fmt_point(p[k])}); allowed: a distance "
                f">= {need:g} m ({how})"
            )
    return errors
