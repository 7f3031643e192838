"""[site] obstacles: the planned payload path checked at validation (the obstacle, the
time and the point named), the built-in pick-and-place lifted over its building, and the
run summary's clearance of the simulated hook path."""

import math

import numpy as np
import pytest

from cranedyn.io.obstacle_summary import obstacle_summary
from cranedyn.motion.obstacles import Box, Cylinder, min_clearance
from cranedyn.scenario import ScenarioError, builtin_scenario, builtin_toml, load_scenario_text
from cranedyn.scenario.build import payload_path

BUILDING = "min = [8.0, 18.0, 0.0], max = [22.0, 32.0, 20.0]"


def _pp(geometry: str = BUILDING, extra: str = "") -> str:
    txt = builtin_toml("pick-and-place").replace(BUILDING, geometry)
    return txt.replace("obstacles = [", extra + "obstacles = [") if extra else txt


def test_builtin_pick_and_place_clears_its_building():
    s = builtin_scenario("pick-and-place")
    assert [o.name for o in s.site.obstacles] == ["building"]
    # the load passes 2 m over the roof at its 22 m travel height; its 0.5 m envelope
    # keeps 1.5 m, more than the 1 m asked
    p = payload_path(s).sample3d(np.linspace(0, 90, 9001))[0]
    over = (p[:, 0] > 8) & (p[:, 0] < 22) & (p[:, 1] > 18) & (p[:, 1] < 32)
    assert over.any() and p[over, 2].min() == pytest.approx(22.0, abs=1e-9)


def test_a_path_through_an_obstacle_is_refused_naming_it_the_time_and_the_point():
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(_pp("min = [8.0, 18.0, 0.0], max = [22.0, 32.0, 25.0]"))
    msg = [m for m in err.value.errors if "planned payload" in m and "rope" not in m]
    assert msg and msg[0].startswith("site.obstacles[0] ('building'): the planned payload")
    m = msg[0]
    assert "at t = " in m and "payload at (x, y, z) = (" in m and "inside it" in m
    assert "allowed: a distance >= 1.5 m (site.payload_radius 0.5 m + site.clearance 1 m)" in m
    # the time and point given are where the path first comes too close
    t = float(m.split("at t = ")[1].split(" s")[0])
    p = payload_path(builtin_scenario("pick-and-place")).sample3d(np.array([t]))[0][0]
    d = Box("b", (8.0, 18.0, 0.0), (22.0, 32.0, 25.0)).distance(p[None])[0]
    assert 1.5 - 0.01 <= d < 1.5  # the samples are at most site.RESOLUTION = 1 cm apart


def test_the_rope_over_the_payload_is_checked_too():
    # another crane's jib 30-60 m up over the path: the load passes under it, its rope not
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(_pp("min = [8.0, 18.0, 30.0], max = [22.0, 32.0, 60.0]"))
    assert len(err.value.errors) == 1
    assert "the rope above the planned payload comes within" in err.value.errors[0]
    assert "(closest: inside it at t = " in err.value.errors[0]
    assert "allowed: a distance >= 1 m (site.clearance)" in err.value.errors[0]


@pytest.mark.parametrize(
    "old, new, key",
    [
        (BUILDING, "min = [8.0, 18.0, 0.0], max = [22.0, 12.0, 20.0]", "site.obstacles.0"),
        ("clearance = 1.0 ", "clearance = -1.0 ", "site.clearance"),
        ('name = "building"', 'name = ""', "site.obstacles.0"),
        (
            f'{{ type = "box", name = "building", {BUILDING} }},',
            '{ type = "cylinder", name = "c", center = [0.0, 50.0], radius = 2.0, '
            "z_min = 5.0, z_max = 1.0 },",
            "site.obstacles.0",
        ),
        (
            f'{{ type = "box", name = "building", {BUILDING} }},',
            f'{{ type = "box", name = "b", {BUILDING} }}, {{ type = "box", name = "b", {BUILDING} }},',
            "site: the obstacle name(s) ['b'] are given twice",
        ),
    ],
)
def test_bad_site_keys_are_named(old, new, key):
    txt = builtin_toml("pick-and-place")
    assert old in txt
    with pytest.raises(ScenarioError) as err:
        load_scenario_text(txt.replace(old, new))
    assert any(m.startswith(key) for m in err.value.errors), err.value.errors


def test_cli_check_exits_2_on_a_path_into_an_obstacle(tmp_path, capsys):
    from cranedyn.cli import main

    f = tmp_path / "pp.toml"
    f.write_text(_pp("min = [8.0, 18.0, 0.0], max = [22.0, 32.0, 21.0]"))
    assert main(["scenarios", "check", str(f)]) == 2
    assert "site.obstacles[0] ('building')" in capsys.readouterr().err


class _Rows:
    """A recorder's ``columns`` over given rows (what obstacle_summary reads)."""

    def __init__(self, t, p, rope=None):
        self.t, self.p = t, p
        self.rope = np.full((len(t), 2, 3), np.nan) if rope is None else rope

    def columns(self, names, chunk=7):
        for i in range(0, len(self.t), chunk):  # in chunks, as the Recorder
            sl = slice(i, i + chunk)
            yield {"time": self.t[sl], "payload_x": self.p[sl, 0],
                   "payload_y": self.p[sl, 1], "payload_z": self.p[sl, 2],
                   "rope_position": self.rope[sl]}  # fmt: skip


def test_summary_clearance_of_the_simulated_hook():
    s = builtin_scenario("pick-and-place")
    path = payload_path(s)
    t = np.arange(0.0, 90.0, 0.05)
    p = path.sample3d(t)[0]
    box = Box("building", (8.0, 18.0, 0.0), (22.0, 32.0, 20.0))
    # the hook 0.3 m below its ideal from t = 40 s: 0.3 m less clearance, found there
    low = p.copy()
    low[t >= 40.0, 2] -= 0.3
    out = obstacle_summary(_Rows(t, low), [box], 0.5, path)
    assert out["obstacle_clearance_planned_min_m"] == pytest.approx(1.5, abs=1e-9)
    assert out["obstacle_clearance_min_m"] == pytest.approx(1.2, abs=1e-9)
    assert out["obstacle_clearance_min_obstacle"] == "building"
    assert 40.0 <= out["obstacle_clearance_min_t_s"] < 50.0
    assert math.isnan(
        obstacle_summary(_Rows(t[:0], p[:0]), [box], 0.5, path)["obstacle_clearance_min_m"]
    )


def test_summary_clearance_of_the_simulated_rope_between_its_nodes():
    # a rope chord from (0, 0, 10) to (10, 0, 0) (the line x + z = 10) past a box whose
    # top corner edge is at x = 6, z = 3: the closest point is mid-chord, at (6.5, 0, 3.5),
    # 1/sqrt(2) from the edge; the nodes themselves are > 5 m away, so a node-only check
    # would miss it. The sampled minimum is above the exact one by at most ROPE_SAMPLE / 2
    # (the distance is 1-Lipschitz along the chord), and never below it.
    from cranedyn.io.obstacle_summary import ROPE_SAMPLE

    box = Box("mast", (4.0, -1.0, -10.0), (6.0, 1.0, 3.0))
    t = np.array([0.0, 1.0, 2.0])
    rope = np.full((3, 4, 3), np.nan)  # NaN-padded as recorded: 2, 3, 2 nodes
    rope[0, :2] = [[0.0, 0.0, 10.0], [0.0, 0.0, 0.0]]  # 4 m from the box
    rope[1, :3] = [[0.0, 0.0, 10.0], [5.0, 0.0, 5.0], [10.0, 0.0, 0.0]]
    rope[2, :2] = [[0.0, 0.0, 10.0], [-5.0, 0.0, 0.0]]
    hook = np.array([[50.0, 0.0, 0.0]] * 3)
    path = payload_path(builtin_scenario("pick-and-place"))
    radius = 0.01
    out = obstacle_summary(_Rows(t, hook, rope), [box], 0.5, path, rope_radius=radius)
    exact = 1.0 / math.sqrt(2.0) - radius
    assert exact <= out["obstacle_clearance_rope_min_m"] <= exact + ROPE_SAMPLE / 2
    assert out["obstacle_clearance_rope_min_t_s"] == 1.0
    assert out["obstacle_clearance_rope_min_obstacle"] == "mast"
    # the hook's own clearance is reported apart (it is 44 m away)
    assert out["obstacle_clearance_min_m"] == pytest.approx(44.0 - 0.5, abs=1e-12)
    assert math.isnan(
        obstacle_summary(_Rows(t[:0], hook[:0], rope[:0]), [box], 0.5, path)[
            "obstacle_clearance_rope_min_m"
        ]
    )


def _rope_clearance_every_sample(obstacles, nodes, rope_radius):
    """The rope clearance with every chord sampled (brute force): for each row its
    finite nodes, each chord at the row's ROPE_SAMPLE spacing, min_clearance of all."""
    from cranedyn.io.obstacle_summary import ROPE_SAMPLE

    best = (math.inf, -1, -1)
    for r, p in enumerate(nodes):
        p = p[np.isfinite(p).all(axis=1)]
        if len(p) < 2:
            continue
        a, b = p[:-1], p[1:]
        m = max(1, math.ceil(float(np.linalg.norm(b - a, axis=1).max()) / ROPE_SAMPLE))
        s = np.linspace(0.0, 1.0, m + 1)[None, :, None]
        q = (a[:, None, :] + s * (b - a)[:, None, :]).reshape(-1, 3)
        d, i, _ = min_clearance(obstacles, q, rope_radius)
        if d < best[0]:
            best = (d, i, r)
    return best


def test_rope_clearance_skips_only_chords_that_cannot_hold_the_minimum():
    # the chords culled by their end nodes' bound: the same minimum, obstacle and row as
    # sampling every chord, bit for bit, over boxes and cylinders, NaN and inf nodes inside
    # a row, exact ties between obstacles (a list twice) and between rows (rows repeated);
    # with a bound, the same below it and never a clearance below it otherwise
    from cranedyn.io.obstacle_summary import rope_clearance

    rng = np.random.default_rng(7)
    for trial in range(200):
        obs = []
        for k in range(int(rng.integers(1, 4))):
            if rng.random() < 0.5:
                lo = rng.uniform(-10.0, 10.0, 3)
                obs.append(Box(f"b{k}", tuple(lo), tuple(lo + rng.uniform(0.5, 8.0, 3))))
            else:
                z0 = float(rng.uniform(-5.0, 5.0))
                obs.append(
                    Cylinder(f"c{k}", tuple(rng.uniform(-10.0, 10.0, 2)),
                             float(rng.uniform(0.3, 4.0)), z0, z0 + float(rng.uniform(1.0, 9.0)))
                )  # fmt: skip
        if trial % 10 == 0:
            obs = obs + obs
        rows, n = int(rng.integers(1, 30)), int(rng.integers(1, 25))
        step = float(rng.choice([0.3, 1.5, 4.0]))
        p = rng.uniform(-15.0, 15.0, (rows, 1, 3)) + np.cumsum(
            rng.normal(0.0, step, (rows, n, 3)), axis=1
        )
        if trial % 7 == 0:
            p[:] = p[0]
        for r in range(rows):
            p[r, int(rng.integers(0, n + 1)) :] = np.nan
            if rng.random() < 0.2:
                p[r, int(rng.integers(0, n))] = rng.choice([np.nan, np.inf])
        radius = float(rng.uniform(0.0, 0.1))
        every = _rope_clearance_every_sample(obs, p, radius)
        assert rope_clearance(obs, p, radius) == every
        if math.isfinite(every[0]):
            for bound in (every[0] + 0.1, every[0] + 1e-12):
                assert rope_clearance(obs, p, radius, bound) == every
            for bound in (every[0], every[0] - 0.1):
                assert rope_clearance(obs, p, radius, bound)[0] >= bound
