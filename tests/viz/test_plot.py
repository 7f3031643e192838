import argparse

import numpy as np
import pytest
from PIL import Image

from cranedyn.cli import build_parser
from cranedyn.viz import FIGURES, STRUCTURE_FIGURES, load_results, plot_results
from cranedyn.viz.snapshots import _nice_floor, peak_tip_index


def _check_image(path, fmt="PNG"):
    assert path.is_file() and path.stat().st_size > 1000, path
    with Image.open(path) as im:
        im.verify()
    with Image.open(path) as im:
        assert im.format == fmt
        assert im.size[0] > 100 and im.size[1] > 100
        if fmt == "PNG":
            a = np.asarray(im.convert("L"))
            assert a.min() < a.max()  # not a blank image


def _cli(argv):
    args = build_parser().parse_args(argv)
    return args.func(args)


@pytest.fixture(scope="module")
def flex_plots(flex_dir):
    notes = []
    return plot_results(flex_dir, animate=True, max_frames=6, notes=notes), notes


def test_flexible_figures(flex_dir, flex_plots):
    paths, notes = flex_plots
    fig = flex_dir / "figures"
    for stem in FIGURES:
        _check_image(fig / f"{stem}.png")
    assert set(paths) >= {fig / f"{s}.png" for s in FIGURES}
    assert notes == []


def test_animation_gif(flex_dir, flex_plots):
    gif = flex_dir / "figures" / "animation.gif"
    assert gif in flex_plots[0]
    with Image.open(gif) as im:
        assert im.format == "GIF"
        assert 2 <= im.n_frames <= 7


def test_rigid_figures(rigid_dir):
    notes = []
    paths = plot_results(rigid_dir, notes=notes)
    fig = rigid_dir / "figures"
    for stem in FIGURES:
        p = fig / f"{stem}.png"
        if stem in STRUCTURE_FIGURES:
            assert not p.exists()
        else:
            _check_image(p)
            assert p in paths
    assert any("rigid" in n for n in notes)


def test_peak_tip_time(flex_dir):
    r = load_results(flex_dir)
    i = peak_tip_index(r)
    dz = r.series("jib_tip_dz")
    assert abs(dz[i]) == np.max(np.abs(dz))
    # the recorded peak stress is the maximum of the field drawn in Fig. 13
    # recorded per block of outputs (a matrix-matrix product: another summation order);
    # member strains are differences of displacements ~1e3 x larger: round-off ~1e-11
    assert r.von_mises(i).max() == pytest.approx(r.series("max_von_mises")[i], rel=1e-10)


def test_nice_scale():
    assert _nice_floor(5.3) == 5 and _nice_floor(4.8) == 2 and _nice_floor(0.13) == 0.1
    assert _nice_floor(0.0) == 1.0


def test_cli_plot(rigid_dir, capsys):
    assert _cli(["plot", str(rigid_dir), "--snapshots", "2"]) == 0
    out = capsys.readouterr()
    assert "snapshots.png" in out.out and "rigid" in out.err


@pytest.mark.parametrize("cmd", [["plot"], ["export", "--vtk"]])
def test_missing_folder(tmp_path, capsys, cmd):
    missing = tmp_path / "nope"
    assert _cli([cmd[0], str(missing), *cmd[1:]]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and str(missing) in err and "Traceback" not in err


def test_folder_without_results(tmp_path, capsys):
    assert _cli(["plot", str(tmp_path)]) == 2
    assert "no results.nc" in capsys.readouterr().err


def test_unreadable_results(tmp_path, capsys):
    (tmp_path / "results.nc").write_text("not a netcdf file")
    assert _cli(["export", str(tmp_path), "--vtk"]) == 2
    err = capsys.readouterr().err
    assert "cannot read" in err and "results.nc" in err


def test_export_needs_format(rigid_dir, capsys):
    assert _cli(["export", str(rigid_dir)]) == 2
    assert "--vtk" in capsys.readouterr().err


def test_main_cli_wired(tmp_path, capsys):
    """``plot`` and ``export`` are sub-commands of ``cranedyn`` itself."""
    from cranedyn import cli

    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert {"plot", "export"} <= set(sub.choices)
    assert cli.main(["plot", str(tmp_path / "nope")]) == 2
    assert "does not exist" in capsys.readouterr().err
