"""3D payload paths from tables (motion.paths3d.TablePath3D, [motion.path3d] type =
"table"): the crane's coordinates of a Cartesian table, against the chain rule's inverse,
finite differences and the waypoint path they sample."""

import math

import numpy as np
import pytest

from cranedyn.motion import TableError
from cranedyn.motion.paths3d import TablePath3D, _polar_to_xyz, drives_from_path3d
from cranedyn.scenario import (
    ScenarioError,
    builtin_scenario,
    builtin_toml,
    load_scenario,
    load_scenario_text,
    scenario_to_toml,
)
from cranedyn.scenario.build import motion_laws, path3d, slew_law


def _spiral(n=41, turn=(2.6, 3.9)):
    """A smooth path round the mast through theta = pi (the atan2 branch cut)."""
    t = np.linspace(0.0, 40.0, n)
    th = np.interp(t, [0, 40], turn) + 0.05 * np.sin(0.3 * t)
    r = 30.0 + 8.0 * np.sin(0.1 * t)
    return t, r * np.cos(th), r * np.sin(th), 10.0 + 0.2 * t


def test_cylindrical_of_a_cartesian_table_maps_back_exactly():
    # (r, theta, z) and their rates and accelerations from the Cartesian splines; mapped
    # back by _polar_to_xyz (the waypoint path's chain rule) they give the splines' own
    # x, y and derivatives: round-off only (1e-9 of values of ~40 m)
    path = TablePath3D(*_spiral())
    t = np.linspace(-1.0, 41.0, 2001)
    back = _polar_to_xyz(*path.cylindrical(t))
    for u, v in zip(back, path.sample3d(t)):
        assert np.abs(u - v).max() < 1e-9


def test_angle_is_continuous_across_pi_and_its_rates_match_finite_differences():
    path = TablePath3D(*_spiral())
    t = np.linspace(0.5, 39.5, 400)
    h = 1e-4
    th = lambda tt: path.cylindrical(tt)[1][0]  # noqa: E731
    r, (a0, a1, a2), _ = path.cylindrical(t)
    assert a0.max() > math.pi + 0.5 and np.abs(np.diff(a0)).max() < 0.01  # no 2 pi jump
    # central differences: error h^2/6 |theta'''| ~ 1e-10, round-off eps |theta| / h ~ 1e-11
    # (first) and eps |theta| / h^2 ~ 1e-7 (second)
    assert np.abs((th(t + h) - th(t - h)) / (2 * h) - a1).max() < 1e-8
    assert np.abs((th(t + h) - 2 * a0 + th(t - h)) / h**2 - a2).max() < 1e-5
    rr = lambda tt: path.cylindrical(tt)[0][0]  # noqa: E731
    # r ~ 30 m: measured 1.1e-8 (the splines' third derivative), bound 5e-8
    assert np.abs((rr(t + h) - rr(t - h)) / (2 * h) - r[1]).max() < 5e-8


def test_cylindrical_table_is_the_columns_themselves():
    t, x, y, z = _spiral()
    r, th = np.hypot(x, y), np.unwrap(np.arctan2(y, x))
    path = TablePath3D(t, r, th, z, coordinates="cylindrical")
    tr, rope, sl = drives_from_path3d(path, 68.0)
    tt = np.linspace(0, 40, 301)
    assert np.array_equal(tr.sample(tt)[0], path.laws[0].sample(tt)[0])
    assert np.array_equal(sl.sample(tt)[0], path.laws[1].sample(tt)[0])
    # L = z_track - z on a level track; the dt rule sees the rows' spacing
    assert np.allclose(rope.sample(tt)[0], 68.0 - path.laws[2].sample(tt)[0], atol=1e-12)
    assert tr.min_knot_spacing == pytest.approx(1.0)


def test_a_half_turn_between_rows_or_a_row_on_the_mast_is_refused():
    t, x, y, z = _spiral(n=5, turn=(0.0, 2 * math.pi))  # 90 degrees a row
    with pytest.raises(TableError, match=r"turns by .* degrees about the mast between rows"):
        TablePath3D(t, x, y, z)
    x = x.copy()
    y = y.copy()
    x[2] = y[2] = 0.0
    with pytest.raises(TableError, match=r"row 3 .* on the mast axis"):
        TablePath3D(t, x, y, z)


def _table_scenario(tmp_path, rows: str, extra: str = "") -> str:
    txt = builtin_toml("pick-and-place")
    i, j = txt.index("[motion.path3d]"), txt.index("[solver]")
    (tmp_path / "p.csv").write_text(rows)
    f = tmp_path / "s.toml"
    f.write_text(txt[:i] + f'[motion.path3d]\ntype = "table"\ncsv = "p.csv"\n{extra}\n' + txt[j:])
    return f


def test_pick_and_place_sampled_into_a_csv_runs_the_same_path(tmp_path):
    wp = path3d(builtin_scenario("pick-and-place"))
    t = np.arange(0.0, 76.0 + 1e-9, 0.25)
    rows = "# pick-and-place, sampled\nt,x,y,z\n" + "".join(
        ",".join(repr(float(v)) for v in (ti, *p)) + "\n" for ti, p in zip(t, wp.sample3d(t)[0])
    )
    s = load_scenario(_table_scenario(tmp_path, rows))
    tp = path3d(s)
    tt = np.linspace(0.0, 90.0, 4501)
    # the quintic splines through 0.25 s samples of the S-curves (whose jerk jumps):
    # measured 2.1e-5 m and 7.5e-5 rad; bounds 1e-4
    assert np.abs(wp.sample3d(tt)[0] - tp.sample3d(tt)[0]).max() < 1e-4
    assert np.abs(wp.cylindrical(tt)[1][0] - tp.cylindrical(tt)[1][0]).max() < 1e-4
    trolley, _ = motion_laws(s)
    assert np.allclose(trolley.sample(tt)[0], tp.cylindrical(tt)[0][0], atol=1e-12)
    assert slew_law(s).sample(tt)[0] == pytest.approx(tp.cylindrical(tt)[1][0], abs=1e-12)
    # written with the table inlined it reads back as the same path
    s2 = load_scenario_text(scenario_to_toml(s, inline_tables=True))
    assert np.array_equal(path3d(s2).sample3d(tt)[0], tp.sample3d(tt)[0])


@pytest.mark.parametrize(
    "rows, extra, key, part",
    [
        ("t,x,z\n0,20,0,2\n1,20,0,3\n2,20,0,4\n", "", "motion.path3d", "missing column(s) ['y']"),
        ("t,x,y,z\n0,20,0,2\n0,21,0,3\n2,22,0,4\n", "", "motion.path3d", "increase strictly"),
        ("t,x,y,z\n0,20,0,2\n1,20,0,3\n2,20,0,4\n", "r = [1.0]", "motion.path3d", "not columns"),
        ("t,x,y,z\n0,90,0,2\n1,90,0,3\n2,90,0,4\n", "", "motion.path3d", "2.5 m .. 80.0 m"),
    ],
)
def test_bad_tables_name_the_key(tmp_path, rows, extra, key, part):
    with pytest.raises(ScenarioError) as err:
        load_scenario(_table_scenario(tmp_path, rows, extra))
    assert any(m.startswith(key) and part in m for m in err.value.errors), err.value.errors
