"""to_meshio: the mesh through meshio's files and back, unchanged."""
import os

import meshio
import numpy as np

import offsetmesh
from conftest import SOURCE_DIR


def test_round_trip(tmp_path, square_with_hole):
    r = offsetmesh.triangulate(square_with_hole, boundary_resolution=20)
    m = offsetmesh.to_meshio(r)
    assert np.array_equal(m.points, r["vertices"])
    assert np.array_equal(m.cells_dict["triangle"], r["triangles"])
    path = str(tmp_path / "mesh.vtu")
    m.write(path)
    back = meshio.read(path)
    assert np.array_equal(back.points[:, :2], r["vertices"])
    assert np.array_equal(back.cells_dict["triangle"], r["triangles"])
    assert np.array_equal(back.cells_dict["line"], r["segments"])
    assert np.array_equal(back.cell_data_dict["region"]["triangle"], r["triangle_regions"])
    assert np.array_equal(back.cell_data_dict["group"]["line"], r["mesh"]["edge_group"])


def test_mesh_and_adapt_results(tmp_path):
    plate = offsetmesh.mesh(os.path.join(SOURCE_DIR, "data", "plate", "problem.json"), boundary_resolution=20)
    m = offsetmesh.to_meshio(plate)
    assert len(m.cells_dict["triangle"]) == plate["report"]["triangles"]
    assert len(m.cells_dict["line"]) == plate["report"]["boundary_edges"]
