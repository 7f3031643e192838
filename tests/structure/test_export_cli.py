"""The JSON schema, the VTK export and the ``cranedyn structure`` command line."""

import json

import meshio
import numpy as np
import pytest

from cranedyn.cli import main
from cranedyn.structure import assemble
from cranedyn.structure.export import SCHEMA_KEYS, read_json, to_json_dict, write_json, write_vtk


def test_json_schema_and_round_trip(crane, tmp_path):
    m = crane[0]
    d = to_json_dict(m)
    assert set(SCHEMA_KEYS) <= set(d)
    assert set(d["material"]) == {"E", "G", "rho"}
    assert all(set(s) == {"A", "Iy", "Iz", "J", "Avy", "Avz"} for s in d["sections"].values())
    e0 = d["elements"][0]
    assert set(e0) == {"nodes", "section", "vecxz"} and len(e0["vecxz"]) == 3
    assert d["supports"][0]["fixed"] == [1, 1, 1, 1, 1, 1]
    assert {"node", "mass"} == set(d["point_masses"][0])
    p = write_json(m, tmp_path / "m.json")
    json.loads(p.read_text())  # plain JSON
    m2 = read_json(p)
    K1, M1 = assemble(m)
    K2, M2 = assemble(m2)
    assert abs(K1 - K2).max() < 1e-9 * abs(K1).max() and abs(M1 - M2).max() < 1e-9 * abs(M1).max()
    assert m2.track.locate(40.0) == m.track.locate(40.0)
    assert m2.named_points == m.named_points


def test_vtk_fields(crane, tmp_path):
    m = crane[0]
    u = np.arange(m.ndof, dtype=float) * 1e-6
    vm = np.linspace(0, 1e8, m.n_elements)
    p = write_vtk(m, tmp_path / "m.vtk", u=u, von_mises=vm)
    r = meshio.read(p)
    assert r.points.shape == (m.n_nodes, 3) and r.cells_dict["line"].shape == (m.n_elements, 2)
    assert np.allclose(r.point_data["displacement"], u.reshape(-1, 6)[:, :3])
    assert np.allclose(r.cell_data["von_mises"][0], vm)


def test_cli_info_json(capsys):
    assert main(["structure", "info", "--modes", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["nodes"] > 600 and len(out["modes"]) == 4
    assert out["modes"][0]["f_hz"] > 0 and out["modes"][0]["description"]
    assert 0.1 < out["jib_tip_deflection_m"] < 1.0


def test_cli_export(tmp_path, capsys):
    f = tmp_path / "c.vtk"
    assert main(["structure", "export", "--format", "vtk", str(f)]) == 0
    r = meshio.read(f)
    assert r.point_data["displacement"][:, 2].min() < -0.5  # gravity + 36 kN: the tip drops ~2.8 m
    assert r.cell_data["von_mises"][0].max() > 1e8
    g = tmp_path / "c.json"
    assert main(["structure", "export", "--format", "json", str(g)]) == 0
    assert read_json(g).n_elements > 1000


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["structure", "info", "--modes", "0"], "--modes"),
        (["structure", "info", "--preset", "T9999"], "--preset"),
        (["structure", "export", "--format", "xml", "x"], "--format"),
        (["structure", "export", "--format", "json", "/nonexistent-dir/x.json"], "FILE"),
        (["structure"], "SUBCOMMAND"),
    ],
)
def test_cli_bad_input_exits_2_without_traceback(argv, needle, capsys):
    try:
        rc = main(argv)
    except SystemExit as e:  # argparse's own errors
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2
    assert needle in err and "Traceback" not in err


def test_help_has_examples(capsys):
    for cmd in (["structure"], ["structure", "info"], ["structure", "export"]):
        with pytest.raises(SystemExit) as e:
            main(cmd + ["--help"])
        assert e.value.code == 0
        assert "example: cranedyn structure" in capsys.readouterr().out
