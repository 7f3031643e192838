"""Running campaigns: serial and 2-process results bit-identical, resuming skips
finished cases, a failing case is recorded and the others complete, Ctrl-C keeps what
finished; the tables and the report."""

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import cranedyn.campaign.case as case_mod
import cranedyn.campaign.controllers as ctrl_mod
from cranedyn.campaign import Campaign, CampaignInterrupted
from cranedyn.campaign.report import paired_differences, report
from cranedyn.cli import main

from ._files import GRID_WITH_A_BAD_CORNER, QUICK


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The QUICK campaign (8 cases) run serially in this process."""
    out = tmp_path_factory.mktemp("serial")
    return out, Campaign.from_text(QUICK).run(out, serial=True, progress=False)


def test_serial_run_writes_every_case_and_the_tables(serial):
    out, r = serial
    assert r.status == "completed" and r.counts["completed"] == 8
    for k in range(8):
        d = out / "cases" / f"{k:05d}"
        assert (d / "case.json").exists() and (d / "summary.json").exists()
        assert (d / "timeseries.csv").exists()
    df = pd.read_parquet(out / "cases.parquet")
    assert list(df["case"]) == [f"{k:05d}" for k in range(8)]
    for col in (
        "controller",
        "plant",
        "hook.payload_mass",
        "sway_noise",
        "seed_noise",
        "status",
        "tracking_rmse",
        "peak_sway_deg",
        "wall_s",
    ):
        assert col in df.columns, col
    # the row is the case's own summary (metrics as summary.json gives them)
    s = json.loads((out / "cases" / "00003" / "summary.json").read_text())
    assert df.loc[3, "tracking_rmse"] == s["tracking_rmse"]
    assert df.loc[3, "controller"] == "pd-soft" and df.loc[3, "plant"] == "rigid"
    with xr.open_dataset(out / "campaign.nc", engine="h5netcdf") as ds:
        assert ds.sizes["case"] == 8
        assert ds["tracking_rmse"].attrs["units"] == "m"
        assert ds["hook.payload_mass"].attrs["units"] == "kg"
        np.testing.assert_array_equal(ds["peak_sway_deg"].values, df["peak_sway_deg"].values)
    info = json.loads((out / "campaign.json").read_text())
    assert info["status"] == "completed" and info["seed"] == 5
    assert set(info["versions"]) >= {"cranedyn", "numpy", "dask", "distributed"}
    assert info["seeds"]["00000"]["noise"] == df.loc[0, "seed_noise"]
    assert info["failures"] == []


def test_paired_cases_see_the_same_noise(serial):
    # a controller that ignores its sensors (open loop) on the same sample: the same
    # plant gives the same run whatever the noise; the PD uses the noisy trolley
    # position, so its runs differ between samples with different seeds
    out, r = serial
    df = r.table
    ol = df[(df.controller == "open-loop") & (df.plant == "rigid")]
    assert ol["seed_noise"].nunique() == 2
    # the noise the sensors drew is the seeded one: the measured trolley position's
    # deviation from the truth over the run has the campaign's 5 mm standard deviation
    ts = pd.read_csv(out / "cases" / "00001" / "timeseries.csv")
    dev = ts["meas_trolley_position"] - ts["trolley_position"]
    assert 0.0035 < dev.std() < 0.0065  # 31 draws of N(0, 5 mm): std within ~ +-30 %


def _same_cases(r1, r2):
    a, b = r1.table, r2.table
    assert (a["series_digest"] == b["series_digest"]).all()
    assert (a["summary_digest"] == b["summary_digest"]).all()
    metrics = ["tracking_rmse", "peak_sway_deg", "effort", "final_position_error"]
    np.testing.assert_array_equal(a[metrics].to_numpy(), b[metrics].to_numpy())


def test_dask_in_process_workers_give_the_serial_cases(serial, tmp_path):
    """Two in-process Dask workers (threads): the Dask path (plugin, submission, records
    as they finish, in any order) gives every case's series and summary digest (SHA-256
    of the float64 arrays / of every summary value but the wall times) of the serial run."""
    from distributed import Client, LocalCluster

    _, r1 = serial
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        r2 = Campaign.from_text(QUICK).run(tmp_path / "dask", client=client, progress=False)
        assert r2.status == "completed" and len(r2.info["workers"]) == 2
    _same_cases(r1, r2)


@pytest.mark.slow  # spawns two worker processes: 25-60 s on the shared 2-core machine
def test_serial_and_two_worker_processes_give_bit_identical_cases(serial, tmp_path):
    """One real 2-process LocalCluster (what `--workers 2` starts): the cases are spread
    over two processes, each with its own kernels and structure memo, in whatever order
    they finish; every case's digests equal the serial run's."""
    _, r1 = serial
    r2 = Campaign.from_text(QUICK).run(tmp_path / "dask", workers=2, progress=False)
    assert r2.status == "completed"
    assert len(set(r2.table["worker_pid"])) == 2  # both workers ran cases
    assert all(w["setup_s"] is not None for w in r2.info["workers"])
    _same_cases(r1, r2)


def test_resume_skips_finished_cases(tmp_path):
    out = tmp_path / "c"
    c = Campaign.from_text(QUICK.replace('plants = ["flexible", "rigid"]', 'plants = ["rigid"]'))
    r1 = c.run(out, serial=True, progress=False)
    assert r1.counts["run"] == 4
    mtimes = {k: (out / "cases" / f"{k:05d}" / "case.json").stat().st_mtime_ns for k in range(4)}
    (out / "cases" / "00002" / "case.json").unlink()  # as if it never finished
    r2 = Campaign.from_text(c.text).run(out, serial=True, progress=False)
    assert r2.counts["skipped"] == 3 and r2.counts["run"] == 1 and r2.counts["completed"] == 4
    for k in (0, 1, 3):
        assert (out / "cases" / f"{k:05d}" / "case.json").stat().st_mtime_ns == mtimes[k]
    assert r2.table["summary_digest"].tolist() == r1.table["summary_digest"].tolist()
    # another scenario for the same case ids: the keys differ, every case runs again
    r3 = Campaign.from_text(c.text.replace("t_end = 3.0", "t_end = 2.0")).run(
        out, serial=True, progress=False
    )
    assert r3.counts["skipped"] == 0 and r3.counts["run"] == 4
    r4 = Campaign.from_text(c.text).run(out, serial=True, progress=False, resume=False)
    assert r4.counts["run"] == 4


def test_failing_cases_are_recorded_and_the_others_complete(tmp_path, monkeypatch, capsys):
    # a sampled combination the scenario refuses (over the load chart) ...
    f = tmp_path / "corner.toml"
    f.write_text(GRID_WITH_A_BAD_CORNER)
    out = tmp_path / "out"
    rc = main(["campaign", str(f), "--out", str(out), "--serial", "--quiet"])
    assert rc == 1
    printed = capsys.readouterr().out
    assert "3 of 4 cases completed" in printed and "1 failed" in printed
    info = json.loads((out / "campaign.json").read_text())
    (bad,) = info["failures"]
    assert bad["case"] == "00003" and bad["status"] == "refused"
    assert "hook.payload_mass" in bad["message"] and "load chart" in bad["message"]
    df = pd.read_parquet(out / "cases.parquet")
    assert df["status"].tolist() == ["completed"] * 3 + ["refused"]
    assert math.isnan(df.loc[3, "tracking_rmse"]) and np.isfinite(df.loc[:2, "tracking_rmse"]).all()

    # ... and an exception inside a case (here: the controller's constructor)
    real = ctrl_mod.make_controller

    def flaky(type_, params=None):
        if params and params.get("zeta") == 0.3:
            raise RuntimeError("controller exploded")
        return real(type_, params)

    monkeypatch.setattr(ctrl_mod, "make_controller", flaky)
    r = Campaign.from_text(
        QUICK.replace('plants = ["flexible", "rigid"]', 'plants = ["rigid"]')
    ).run(tmp_path / "flaky", serial=True, progress=False)
    st = r.table.set_index("controller")["status"]
    assert (st["pd-soft"] == "error").all() and (st["open-loop"] == "completed").all()
    assert "controller exploded" in r.table[r.table.status == "error"]["message"].iloc[0]
    # errors are not results: resuming runs them again (and they now complete)
    monkeypatch.setattr(ctrl_mod, "make_controller", real)
    r2 = Campaign.from_text(
        r.info and QUICK.replace('plants = ["flexible", "rigid"]', 'plants = ["rigid"]')
    ).run(tmp_path / "flaky", serial=True, progress=False)
    assert r2.counts["skipped"] == 2 and r2.counts["completed"] == 4


def test_ctrl_c_stops_and_keeps_what_finished(tmp_path, monkeypatch):
    real = case_mod.run_case
    calls = []

    def interrupted_at_the_third(case, out):
        calls.append(case["case"])
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(case, out)

    import cranedyn.campaign.execute as ex

    monkeypatch.setattr(ex, "run_case", interrupted_at_the_third)
    c = Campaign.from_text(QUICK.replace('plants = ["flexible", "rigid"]', 'plants = ["rigid"]'))
    out = tmp_path / "c"
    with pytest.raises(CampaignInterrupted) as err:
        c.run(out, serial=True, progress=False)
    r = err.value.result
    assert r.status == "interrupted" and r.counts["completed"] == 2 and r.counts["pending"] == 2
    info = json.loads((out / "campaign.json").read_text())
    assert info["status"] == "interrupted"
    assert len(pd.read_parquet(out / "cases.parquet")) == 2
    assert not (out / "cranedyn.lock").exists()
    monkeypatch.setattr(ex, "run_case", real)
    r2 = Campaign.from_text(c.text).run(out, serial=True, progress=False)
    assert r2.counts["skipped"] == 2 and r2.counts["completed"] == 4


def test_report_writes_the_figures_and_tables(serial):
    out, _ = serial
    files = report(out, metrics=["tracking_rmse"], baseline="open-loop")
    for k in ("box_tracking_rmse", "paired_tracking_rmse", "tornado_tracking_rmse", "markdown"):
        assert files[k].exists() and files[k].stat().st_size > 0
    md = files["markdown"].read_text()
    assert "paired differences against open-loop" in md
    assert main(["campaign", "report", str(out), "--metric", "nope"]) == 2


def test_paired_confidence_interval_is_students_t():
    # four pairs with differences 1, 2, 3, 4: mean 2.5, s = 1.29099, t_{0.975,3} = 3.18245
    rows = []
    for i, d in enumerate([1.0, 2.0, 3.0, 4.0]):
        rows += [
            dict(sample=i, replicate=0, plant="rigid", controller="a", status="completed", m=10.0),
            dict(
                sample=i, replicate=0, plant="rigid", controller="b", status="completed", m=10.0 + d
            ),
        ]
    p = paired_differences(pd.DataFrame(rows), "m", "a")
    (row,) = p.itertuples()
    half = 3.182446305284263 * 1.2909944487358056 / 2.0
    assert row.n == 4 and row.mean == pytest.approx(2.5, rel=1e-12)
    assert row.ci_low == pytest.approx(2.5 - half, rel=1e-9)
    assert row.ci_high == pytest.approx(2.5 + half, rel=1e-9)


def test_scenario_campaign_writes_run_folders(tmp_path):
    """run.kind = 'scenario': each case is `cranedyn run`'s folder (results.nc, ...);
    the digest covers every array of results.nc."""
    text = """\
[campaign]
name = "runs"
[base]
scenario = "paper-straight"
set = { "structure.model" = "rigid", "rope.element_length" = 6.0, "output.every" = 0.5 }
[run]
kind = "scenario"
[design]
type = "monte-carlo"
samples = 2
[[factors]]
key = "hook.payload_mass"
range = [0.0, 3000.0]
"""
    r = Campaign.from_text(text).run(tmp_path / "s", serial=True, progress=False)
    assert r.counts["completed"] == 2
    for k in ("00000", "00001"):
        d = tmp_path / "s" / "cases" / k
        assert {"results.nc", "summary.json", "scenario.toml", "case.json"} <= {
            p.name for p in d.iterdir()
        }
    df = r.table
    assert (df["series_digest"].str.len() == 64).all()
    assert df["series_digest"].nunique() == 2  # different payloads, different runs
    assert np.isfinite(df["rmse_m"]).all()
    s = json.loads((tmp_path / "s" / "cases" / "00001" / "summary.json").read_text())
    assert df.loc[1, "rmse_m"] == s["rmse_m"]
