"""`cranedyn run` of a [payload] scenario through the standard runner (docs/payload.md,
"Running"): the bodies stepped by the run loop and recorded in results.nc (with units),
timeseries.csv and summary.json, the payload figure among `cranedyn plot`'s; bad
[payload] input refused with exit 2 naming the field."""

import json
import math
import pathlib

import numpy as np
import pytest
import xarray as xr

from cranedyn.cli import main
from cranedyn.scenario.build import build
from cranedyn.scenario.load import load_any_scenario
from cranedyn.scenario.payload import run_payload_setup

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "payload" / "beam-lift.toml"
T_STOP = 0.5  # s: 10 steps of the example's dt = 0.05 s, outputs every 0.1 s


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("beam") / "out"
    rc = main(
        ["run", str(EXAMPLE), "--out", str(out), "--t-end", str(T_STOP), "--quiet", "--no-plots"]
    )
    return rc, out


def test_cranedyn_run_of_a_payload_scenario_writes_the_standard_files(cli_run):
    rc, out = cli_run
    assert rc == 0
    for name in ("results.nc", "timeseries.csv", "summary.json", "scenario.toml"):
        assert (out / name).is_file(), name
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        units = {k: ds[k].attrs.get("units") for k in ds.data_vars}
        t = ds["time"].values
    expect = {
        "hook_x": "m",
        "hook_z": "m",
        "payload_centre_z": "m",
        "payload_yaw": "rad",
        "payload_pitch": "rad",
        "payload_roll": "rad",
        "hook_pitch": "rad",
        "sling_1_tension": "N",
        "sling_2_tension": "N",
        "energy_payload": "J",
        "energy_system_total": "J",
    }
    assert {k: units.get(k) for k in expect} == expect
    np.testing.assert_allclose(t, np.arange(6) * 0.1, atol=1e-12)
    header = (out / "timeseries.csv").read_text().splitlines()[0]
    assert "sling_2_tension [N]" in header and "payload_pitch [rad]" in header
    # the scenario written with the results keeps the [payload] table (recover, plot)
    assert (
        load_any_scenario(str(out / "scenario.toml")).payload
        == load_any_scenario(str(EXAMPLE)).payload
    )


def test_recorded_bodies_equal_the_payload_systems_own_run(cli_run):
    """The runner's recorded series equal ``run_payload`` of the same setup (the same
    equations, start and steps: the structured payload step): the last row's sling
    tensions are ``sling_tensions`` of that run's final state, the hook and payload
    series those of ``PayloadRun``. Tolerance 1e-9 relative: the two runs do the same
    floating-point operations (measured: equal bitwise); the margin only allows a
    different summation order in the recorder's copies."""
    _, out = cli_run
    setup = build(load_any_scenario(str(EXAMPLE)))
    ref = run_payload_setup(setup, T_STOP)
    final_T = ref.final_system.sling_tensions(ref.final_state.q)
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        T = np.column_stack([ds["sling_1_tension"].values, ds["sling_2_tension"].values])
        hook = np.column_stack([ds[f"hook_{c}"].values for c in "xyz"])
        centre = np.column_stack([ds[f"payload_centre_{c}"].values for c in "xyz"])
        ang = np.column_stack([ds[f"payload_{a}"].values for a in ("yaw", "pitch", "roll")])
    assert ref.final_state.t == pytest.approx(T_STOP, abs=1e-12)
    np.testing.assert_allclose(T[-1], final_T, rtol=1e-9)
    np.testing.assert_allclose(T, ref.sling_tension, rtol=1e-9)
    np.testing.assert_allclose(hook, ref.hook, rtol=0, atol=1e-9)
    np.testing.assert_allclose(centre, ref.payload, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ang, ref.payload_angles, rtol=0, atol=1e-9)
    # statics: the beam hangs level on its two vertical slings, W / 2 each (force and
    # moment balance of the symmetric lift, exact); 1e-9 relative: the static solve's
    # residual (measured 1e-11)
    W = 4000.0 * 9.81
    np.testing.assert_allclose(T[0], [W / 2, W / 2], rtol=1e-9)


def test_payload_summary_keys_match_the_recorded_columns(cli_run):
    _, out = cli_run
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        T = np.column_stack([ds["sling_1_tension"].values, ds["sling_2_tension"].values])
        pitch, roll = ds["payload_pitch"].values, ds["payload_roll"].values
    assert s["peak_sling_tension_N"] == float(T.max())
    assert s["peak_sling_tensions_N"] == [float(v) for v in T.max(axis=0)]
    assert s["min_sling_tension_N"] == float(T.min())
    assert s["final_sling_tensions_N"] == [float(v) for v in T[-1]]
    assert s["peak_payload_pitch_deg"] == pytest.approx(
        math.degrees(np.abs(pitch).max()), rel=1e-12
    )
    assert s["peak_payload_roll_deg"] == pytest.approx(math.degrees(np.abs(roll).max()), rel=1e-12)
    assert "peak_hook_pitch_deg" in s and "payload_yaw_change_deg" in s
    # the run stops (0.5 s) before the trolley's motion ends: no residual sway yet
    assert s["residual_payload_sway_m"] is None
    # the working load limits: the default breaking load EA * 0.02 over the design factor 5;
    # the tensions seen at every step include the outputs' (every other step here)
    assert s["sling_working_load_limits_N"] == [pytest.approx(5e7 * 0.02 / 5)] * 2
    every = np.array(s["peak_sling_tensions_every_step_N"])
    assert np.all(every >= T.max(axis=0))
    assert not [w for w in s["warnings"] if w["kind"] == "sling-above-working-load"]


def test_payload_figure_is_among_the_plots(cli_run):
    from cranedyn.io.results import load_results
    from cranedyn.viz.payload import payload_bodies

    _, out = cli_run
    fig = payload_bodies(load_results(out))
    assert fig is not None
    assert len(fig.axes) == 3 and len(fig.axes[2].lines) == 2  # one line per sling


@pytest.mark.parametrize(
    "old, new, field",
    [
        (
            "length = 2.0\nhook_point = 0",
            "length = -2.0\nhook_point = 0",
            "payload.slings.0.length: Input should be greater than 0 (got -2.0); allowed: 0 < L",
        ),
        ("sling_EA = 5e7", "sling_EA = 0.0", "payload.sling_EA"),
        (
            "length = 2.0\nhook_point = 0",
            "length = 2.0\nhook_point = 0\nworking_load_limit = 2e6",
            "payload.slings[0].working_load_limit: 2e+06 N is above the sling's breaking load",
        ),
    ],
)
def test_bad_payload_input_exits_2_naming_the_field(tmp_path, capsys, old, new, field):
    text = EXAMPLE.read_text()
    assert old in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(old, new, 1))
    rc = main(["run", str(bad), "--out", str(tmp_path / "out"), "--quiet", "--no-plots"])
    assert rc == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err
    assert not (tmp_path / "out" / "results.nc").exists()


def test_a_sling_above_its_working_load_limit_warns_and_the_run_goes_on(tmp_path, capsys):
    # sling 1 carries about half of the 4 t beam (19.6 kN): a 15 kN working load limit is
    # exceeded from the static start on, its 1 MN breaking load never
    text = EXAMPLE.read_text()
    old = "length = 2.0\nhook_point = 0"
    assert old in text
    sc = tmp_path / "wll.toml"
    sc.write_text(text.replace(old, old + "\nworking_load_limit = 1.5e4", 1))
    out = tmp_path / "out"
    rc = main(["run", str(sc), "--out", str(out), "--t-end", "0.2", "--no-plots"])
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    (w,) = [w for w in s["warnings"] if w["kind"] == "sling-above-working-load"]
    assert w["sling"] == 0 and w["t_s"] == 0.0 and w["working_load_limit_N"] == 1.5e4
    assert w["peak_N"] == s["peak_sling_tensions_every_step_N"][0] > 1.5e4
    assert "working load limit 15.000 kN" in capsys.readouterr().out


def test_interrupted_payload_run_keeps_its_results_and_recover_adds_the_payload_keys(tmp_path):
    """should_stop (the Ctrl-C path: signals only set a flag the loop reads between
    steps) ends a payload run "interrupted" after the state it was asked at, with its
    rows written; `cranedyn recover` of the same rows gives the same payload keys."""
    from cranedyn.io.recover import recover
    from cranedyn.runner import run_scenario

    calls: list[int] = []

    def stop():  # asked at the start and after every step: stop after step 4 (t = 0.2 s)
        calls.append(1)
        return "SIGINT" if len(calls) > 4 else None

    out = tmp_path / "out"
    res = run_scenario(
        load_any_scenario(str(EXAMPLE)), out, t_stop=T_STOP, should_stop=stop, handle_signals=False
    )
    assert res.status == "interrupted" and res.exit_code == 130
    s = json.loads((out / "summary.json").read_text())
    assert s["t_end_reached_s"] == pytest.approx(0.2, abs=1e-12)
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        t = ds["time"].values
        T = np.column_stack([ds["sling_1_tension"].values, ds["sling_2_tension"].values])
    assert t[-1] == pytest.approx(0.2, abs=1e-12)  # the stopping state is recorded
    assert s["peak_sling_tension_N"] == float(T.max())
    # a killed run leaves results.nc.part: recover reads the rows back from it
    (out / "results.nc").rename(out / "results.nc.part")
    r = recover(out)
    assert r["status"] == "killed"
    for k in ("peak_sling_tension_N", "final_sling_tensions_N", "peak_payload_pitch_deg"):
        assert r[k] == s[k], k


def _point_hook_at_rest() -> str:
    """beam-lift with the point hook (no hook block: the 1500 kg hook on the rope's
    node, both slings from it) and the trolley at rest."""
    text = EXAMPLE.read_text()
    text = text[: text.index("[payload.hook_block]")] + text[text.index("[[payload.slings]]") :]
    text = text.replace("hook_point = 1", "hook_point = 0")
    trolley = text[text.index("[motion.trolley]") : text.index("[motion.hoist]")]
    return text.replace(trolley, '[motion.trolley]\ntype = "constant"\nvalue = 20.0\n\n')


def test_point_hook_payload_at_rest_stays_in_its_static_equilibrium(tmp_path, capsys):
    """Point hook, nothing moving: the motion ends at t = 0, so every later output counts
    for the residual keys, and the run must hold the static start. References: the
    payload centre does not move (residual sway < 1e-6 m: Newton's tolerance on a state
    at rest); each sling carries T = W / (2 cos a) with sin a = 1.5 m / L, L = 2 m (1 +
    T / EA) the stretched sling (solved here by fixed point); 5e-5 relative: the
    payload's rigidity bars give under the sling forces (at most F / k_bar = 8e-5 m at
    an attachment, the (f/f_r)^2 price of docs/payload.md §1), turning a sling by up to
    4e-5 rad, tan(a) 4e-5 in T (measured 4.5e-8). payload_x is the payload's centre
    (docs/payload.md §5; it was the rope's node, the hook, before issue 14's payload
    point); no hook-block angles are recorded."""
    sc = tmp_path / "point.toml"
    sc.write_text(_point_hook_at_rest())
    out = tmp_path / "out"
    assert main(["run", str(sc), "--out", str(out), "--t-end", "0.3", "--quiet", "--no-plots"]) == 0
    s = json.loads((out / "summary.json").read_text())
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        assert "hook_pitch" not in ds and "peak_hook_pitch_deg" not in s
        np.testing.assert_array_equal(ds["payload_centre_x"].values, ds["payload_x"].values)
        T = np.column_stack([ds["sling_1_tension"].values, ds["sling_2_tension"].values])
    W, EA = 4000.0 * 9.81, 5e7
    T_ref = W / 2
    for _ in range(50):
        T_ref = W / (2 * math.sqrt(1 - (1.5 / (2.0 * (1 + T_ref / EA))) ** 2))
    np.testing.assert_allclose(T, T_ref, rtol=5e-5)
    assert s["residual_payload_sway_m"] < 1e-6
    assert s["residual_payload_pitch_deg"] < 1e-3  # level (symmetric), to the same order
    assert "residual payload sway" in capsys.readouterr().out


def test_payload_energy_residual_keys_are_the_recorded_balance(cli_run):
    # summary.json's payload_energy_residual_* are the recorded energy_residual_system
    # (E - E(0) - the drives' net work of crane and bodies): the last value and the
    # largest magnitude. Each step passed the check (<= 1 J + 1 % of the energy in
    # motion); the balance itself holds far tighter: generalized-alpha's dissipation of
    # the start's bar modes and Newton's tolerance (measured 0.037 J): asserted < 1 J
    _, out = cli_run
    s = json.loads((out / "summary.json").read_text())
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        res = ds["energy_residual_system"].values
        assert ds["energy_residual_system"].attrs.get("units") == "J"
    assert res[0] == 0.0
    assert s["payload_energy_residual_J"] == pytest.approx(res[-1], rel=1e-12, abs=1e-12)
    assert s["payload_energy_residual_max_J"] == pytest.approx(np.max(np.abs(res)), rel=1e-12)
    assert math.isfinite(s["payload_energy_residual_rel"])
    assert s["payload_energy_residual_max_J"] < 1.0


def test_payload_point_and_rmse_are_the_payload_centres_against_the_lowered_path(cli_run):
    # with [payload], payload_x/y/z are the payload's centre of mass, the ideal path is
    # the scenario's (the rope end's: z = track height - rope length) lowered by the
    # rigging's drop, and path_error / the RMSE measure the centre against it; the rope
    # end keeps its own error against the scenario's path (rope_end_path_error). The
    # drop of beam-lift's rigging (block upright, vertical slings), by hand: rope point
    # 0.15 m above the block's centre, hook points 0.15 m below it, slings 2.0 m, the
    # attachments 0.2 m above the beam's centre: 2.5 m. Tolerances: 1e-12 (the same
    # floating-point values, copied), the RMSE 1e-9 relative (its sum over the rows).
    _, out = cli_run
    s = json.loads((out / "summary.json").read_text())
    setup = build(load_any_scenario(str(EXAMPLE)))
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        t = ds["time"].values
        P = np.column_stack([ds[f"payload_{c}"].values for c in "xyz"])
        C = np.column_stack([ds[f"payload_centre_{c}"].values for c in "xyz"])
        ideal = np.column_stack([ds["ideal_x"].values, 0 * t, ds["ideal_z"].values])
        err, rope_err = ds["path_error"].values, ds["rope_end_path_error"].values
        assert ds["rope_end_path_error"].attrs.get("units") == "m"
        hook = np.column_stack([ds[f"hook_{c}"].values for c in "xyz"])
    np.testing.assert_allclose(P, C, rtol=0, atol=1e-12)
    scen = np.array([[*setup.path(ti)[0]] for ti in t])  # the scenario's (x, z)
    np.testing.assert_allclose(ideal[:, 0], scen[:, 0], atol=1e-12)
    np.testing.assert_allclose(ideal[:, 2], scen[:, 1] - 2.5, atol=1e-12)
    np.testing.assert_allclose(err, np.linalg.norm(C - ideal, axis=1), atol=1e-12)
    assert s["rmse_m"] == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-9)
    # the rope end against the scenario's own path (what path_error is in a run without
    # [payload]); at the start the block hangs upright at rest, the rope end at its rope
    # point 0.15 m above its centre, up to the pin's stretch (5.5 t g / (1.5 t (2 pi
    # 100 Hz)^2) = 9e-5 m) and the bars' give of the slender 4 m block loaded at +-1.5 m
    # (the same order times its bending; measured 3.3e-4 m in all): 1e-3 m
    rope_end0 = hook[0] + [0.0, 0.0, 0.15]
    assert rope_err[0] == pytest.approx(
        np.linalg.norm(rope_end0 - [scen[0, 0], 0.0, scen[0, 1]]), abs=1e-3
    )
    assert np.all(rope_err > 0.05)  # the rope's stretch under 5.5 t: ~0.1 m


def test_paraview_export_draws_the_bodies_at_the_recorded_poses(cli_run):
    # `cranedyn export --vtk` of the beam-lift run: every exported time has a
    # bodies_*.vtu whose boxes are centred on the recorded centres of mass (to round-off:
    # the corners are c + R a with sum a = 0), keep the bodies' edges (rigid placement),
    # turn the beam by the recorded yaw (0.3 rad at the start: its long edge along
    # (cos 0.3, sin 0.3, 0)), and whose slings run from the lifting beam's hook points
    # to the payload's attachments at the stretched length L0 (1 + N / EA) of the
    # recorded tension N: the two bodies' orientations rebuilt from the recorded angles
    # put both ends where the run had them. Tolerance of the lengths 5e-4 m: the drawn
    # bodies are the rigid poses (Kabsch fit) of the four points, and the penalty bars
    # give (docs/payload.md §1): at the 4 m lifting beam's hook points the points sit
    # 2.4e-4 m below the rigid pose under the two 19.6 kN slings (measured at the static
    # start), the payload's attachments 3.7e-5 m: 2.7e-4 m on each sling's length.
    import meshio

    from cranedyn.io.vtk import export_vtk, read_pvd

    rc, out = cli_run
    assert rc == 0
    pvd = export_vtk(out)
    entries = read_pvd(pvd)
    bodies = [(t, f) for t, part, f in entries if part == 2]
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        c = np.column_stack([ds[f"payload_centre_{a}"].values for a in "xyz"])
        ch = np.column_stack([ds[f"hook_{a}"].values for a in "xyz"])
        N = np.column_stack([ds[f"sling_{k}_tension"].values for k in (1, 2)])
        assert [t for t, _ in bodies] == pytest.approx(list(ds["time"].values), abs=1e-9)
    assert len(bodies) == 6
    for i, (_, f) in enumerate(bodies):
        m = meshio.read(pvd.parent / f)
        hexes, lines = m.cells_dict["hexahedron"], m.cells_dict["line"]
        assert hexes.shape == (2, 8) and lines.shape == (2, 2)
        block, beam = m.points[hexes[0]], m.points[hexes[1]]
        np.testing.assert_allclose(block.mean(axis=0), ch[i], atol=1e-9)
        np.testing.assert_allclose(beam.mean(axis=0), c[i], atol=1e-9)
        # the VTK order: 0-1-2-3 one face, 4-7 the opposite one; edges of the boxes
        edges = sorted(np.linalg.norm(beam[[1, 3, 4]] - beam[0], axis=1))
        np.testing.assert_allclose(edges, [0.4, 0.4, 6.0], atol=1e-9)
        edges = sorted(np.linalg.norm(block[[1, 3, 4]] - block[0], axis=1))
        np.testing.assert_allclose(edges, [0.3, 0.3, 4.0], atol=1e-9)
        length = np.linalg.norm(m.points[lines[:, 1]] - m.points[lines[:, 0]], axis=1)
        np.testing.assert_allclose(length, 2.0 * (1 + N[i] / 5e7), atol=5e-4)
        np.testing.assert_allclose(m.cell_data_dict["tension"]["line"], N[i])
    m0 = meshio.read(pvd.parent / bodies[0][1])
    beam = m0.points[m0.cells_dict["hexahedron"][1]]
    axis = np.linalg.svd(beam - beam.mean(axis=0))[2][0]  # the box's long axis
    assert abs(abs(axis @ np.array([math.cos(0.3), math.sin(0.3), 0.0])) - 1) < 1e-6


def test_animation_draws_the_bodies(cli_run, tmp_path):
    # the animation's body layer is the x-z projection of the ParaView bodies: per output
    # 12 edges for each of the two boxes (lifting beam, beam) and one line per sling; the
    # payload's edges are centred on its recorded centre (x, z) (the corners are c + R a,
    # sum a = 0, and every corner is on three edges), and the animation is written
    from cranedyn.io.payload_vtk import body_frames
    from cranedyn.io.results import load_results as load
    from cranedyn.viz.animate import animate, body_segments

    rc, out = cli_run
    assert rc == 0
    r = load(out)
    frames = body_frames(r)
    assert frames is not None
    c = np.column_stack([r.series(f"payload_centre_{a}") for a in "xz"])
    for i in (0, len(r.time) - 1):
        seg = body_segments(frames, i)
        assert seg.shape == (12 + 12 + 2, 2, 2)
        np.testing.assert_allclose(seg[12:24].reshape(-1, 2).mean(axis=0), c[i], atol=1e-9)
    paths = animate(r, tmp_path / "fig", max_frames=3)
    assert paths and all(p.stat().st_size > 0 for p in paths)
