"""``cranedyn structure export``: the file is in the format its extension names, and a
bad FILE is a clear error (exit 2), never a traceback.

Regression (issue 11): ``--format vtk x.vtu`` wrote legacy VTK into a .vtu file, which
ParaView's XML reader rejects.
"""

import subprocess
import sys

import meshio
import numpy as np
import pytest

from cranedyn.structure.export import write_vtk


def cranedyn(*args):
    return subprocess.run(
        [sys.executable, "-m", "cranedyn.cli", *args], capture_output=True, text=True, timeout=600
    )


LEGACY = b"# vtk DataFile"  # first bytes of a legacy VTK file (VTK file-format spec)
XML = b"<VTKFile"  # root element of a VTK XML file


def _header(path) -> bytes:
    return path.read_bytes()[:200]


@pytest.mark.parametrize("suffix,magic", [(".vtu", XML), (".vtk", LEGACY)])
def test_cli_writes_the_format_of_the_extension(tmp_path, suffix, magic):
    f = tmp_path / f"crane{suffix}"
    r = cranedyn("structure", "export", "--format", "vtk", str(f), "--load", "none")
    assert r.returncode == 0, r.stderr
    head = _header(f)
    assert magic in head and (LEGACY if magic == XML else XML) not in head
    if suffix == ".vtu":
        assert b'type="UnstructuredGrid"' in head
    m = meshio.read(f)  # meshio picks its reader from the extension: the content must match
    assert m.cells_dict["line"].shape[1] == 2 and len(m.points) > 600


def test_write_vtk_vtu_round_trip(crane, tmp_path):
    m = crane[0]
    u = np.arange(m.ndof, dtype=float) * 1e-6
    vm = np.linspace(0, 1e8, m.n_elements)
    p = write_vtk(m, tmp_path / "m.vtu", u=u, von_mises=vm)
    assert XML in _header(p)
    r = meshio.read(p)
    assert r.points.shape == (m.n_nodes, 3) and r.cells_dict["line"].shape == (m.n_elements, 2)
    # the XML writer stores float64 exactly (binary, zlib): round trip to the last bit
    assert np.array_equal(r.point_data["displacement"], u.reshape(-1, 6)[:, :3])
    assert np.array_equal(r.cell_data["von_mises"][0], vm)


def test_write_vtk_refuses_other_extensions(crane, tmp_path):
    with pytest.raises(ValueError, match=r"\.vtu"):
        write_vtk(crane[0], tmp_path / "m.txt")
    assert not (tmp_path / "m.txt").exists()


@pytest.mark.parametrize(
    "fmt,name,needle",
    [
        ("vtk", "crane.txt", ".vtk"),  # no VTK extension
        ("vtk", "crane", ".vtu"),  # no extension at all
        ("json", "crane.vtu", ".json"),  # a VTK name for the JSON schema
        ("vtk", "DIR", "FILE"),  # a folder
        ("vtk", "FILE/x.vtk", "FILE"),  # under a file: unwritable even for root
        ("json", "missing/x.json", "FILE"),  # folder does not exist
    ],
)
def test_cli_bad_file_is_exit_2(tmp_path, fmt, name, needle):
    (tmp_path / "DIR").mkdir()
    (tmp_path / "FILE").write_text("x")
    target = str(tmp_path / name) if name != "DIR" else str(tmp_path / "DIR")
    r = cranedyn("structure", "export", "--format", fmt, target, "--load", "none")
    assert r.returncode == 2, r.stdout + r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert (tmp_path / "FILE").read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR", "FILE"]
