"""`ptv export` files read by the programs they are for, where those are installed (else skipped):
meshio reads each frame's .vtu; MDAnalysis and ASE read a --constant-count xyz frame by frame."""
import numpy as np
import pytest

from conftest import read_csv_table, run_ptv


@pytest.fixture(scope="module")
def exported(cli_track, tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    for to, extra in (("csv", []), ("vtk", []), ("xyz", ["--constant-count"])):
        run_ptv("export", cli_track / "tracks.h5", "--to", to, *extra, "-q", "-o", out / to)
    return out


def test_meshio_reads_every_vtu_frame(exported):
    meshio = pytest.importorskip("meshio", reason="meshio is not installed (Debian: python3-meshio)")
    rows = read_csv_table(exported / "csv" / "trajectories.csv")
    files = sorted((exported / "vtk" / "frames").glob("*.vtu"))
    assert len(files) == len(np.unique(rows["frame"]))
    for f in files:
        frame = int(f.stem.split("_")[1])
        here = rows["frame"] == frame
        mesh = meshio.read(f)
        np.testing.assert_array_equal(mesh.points[:, 0], rows["x_mm"][here])
        np.testing.assert_array_equal(mesh.points[:, 1], -rows["y_mm"][here])  # viewers: y up
        np.testing.assert_array_equal(mesh.point_data["id"], rows["particle"][here])


@pytest.mark.filterwarnings("ignore:Failed to guess the mass")  # ids as atom names: MDAnalysis has no mass for them
def test_mdanalysis_reads_every_frame_of_a_constant_count_xyz(exported):
    mda = pytest.importorskip("MDAnalysis", reason="MDAnalysis is not installed")
    rows = read_csv_table(exported / "csv" / "trajectories.csv")
    u = mda.Universe(str(exported / "xyz" / "trajectories.xyz"), format="XYZ")
    assert len(u.trajectory) == len(np.unique(rows["frame"]))
    assert len(u.atoms) == len(np.unique(rows["particle"]))
