"""The module's meshes are the executables' byte for byte: every shared case at boundary
resolution 50, offsetmesh.mesh against data_input, pre_process --system, mesh2d (each region) and
post_process --system run as scripts/adapt runs them (OFFSETMESH_CASES=poly or archive: one half)."""
import json
import os
import subprocess
import warnings

import numpy as np
import pytest

from conftest import SOURCE_DIR, TOOL_DIR, cases

import offsetmesh

SELECTED = os.environ.get("OFFSETMESH_CASES", "")
CASES = (cases("triangle-poly", ".poly") if SELECTED in ("", "poly") else []) + \
    (cases("polygon-archive", ".json") if SELECTED in ("", "archive") else [])


def run(*argv):
    subprocess.run([os.path.join(TOOL_DIR, argv[0])] + list(argv[1:]), check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def executables_grid(case, work):
    regions = os.path.join(work, "regions")
    system = os.path.join(work, "system.json")
    run("data_input", case, "-o", work, "--boundary-resolution", "50")
    run("pre_process", os.path.join(work, "geometry.json"), "-o", regions, "--system", system)
    with open(os.path.join(regions, "index.json")) as f:
        index = json.load(f)
    for r in index["regions"]:
        run("mesh2d", os.path.join(regions, r["boundary"]), "-o", os.path.join(regions, r["mesh"]))
    run("post_process", os.path.join(regions, "index.json"), "-o", work, "--system", system)
    return offsetmesh.read_grid(os.path.join(work, "grid.json"))


def test_cases_found():
    assert len(CASES) == {"": 35, "poly": 7, "archive": 28}[SELECTED]


@pytest.mark.parametrize("case", CASES, ids=[os.path.basename(c) for c in CASES])
def test_module_mesh_equals_the_executables(case, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a case's stage warnings: the executables print the same
        module = offsetmesh.mesh(case, boundary_resolution=50)["mesh"]
    tools = executables_grid(case, str(tmp_path))
    for key in ("points", "triangles", "triangle_region", "triangle_material", "edges", "edge_group"):
        a, b = np.asarray(module[key]), np.asarray(tools[key])
        assert a.shape == b.shape and a.dtype == b.dtype, f"{key}: {a.shape} {a.dtype} vs the executables' {b.shape} {b.dtype}"
        assert np.ascontiguousarray(a).tobytes() == np.ascontiguousarray(b).tobytes(), f"{key} differs from the executables'"
    for key in ("regions", "materials", "groups"):
        assert module[key] == tools[key]
    assert len(module["triangles"]) > 0


def test_a_size_field_equals_the_executables_density(tmp_path):
    """A SizeField on a previous mesh, as scripts/adapt's boundary-adaptive remesh gives a density:
    data_input --density, mesh2d --density. data/hyperthermia: its interfaces take density nodes too."""
    if SELECTED not in ("", "poly"):
        return
    problem = os.path.join(SOURCE_DIR, "data", "hyperthermia", "problem.json")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        first = offsetmesh.mesh(problem, boundary_resolution=50)
        field = offsetmesh.size_field(lambda x, y: 0.004 + 0.02 * np.abs(x), first)
        module = offsetmesh.mesh(problem, boundary_resolution=50, size=field)["mesh"]
    density = str(tmp_path / "density.json")
    field.write(density)
    work = str(tmp_path / "tools")
    regions = os.path.join(work, "regions")
    system = os.path.join(work, "system.json")
    run("data_input", problem, "-o", work, "--boundary-resolution", "50", "--density", density)
    run("pre_process", os.path.join(work, "geometry.json"), "-o", regions, "--system", system)
    with open(os.path.join(regions, "index.json")) as f:
        index = json.load(f)
    for r in index["regions"]:
        run("mesh2d", os.path.join(regions, r["boundary"]), "-o", os.path.join(regions, r["mesh"]), "--density", density)
    run("post_process", os.path.join(regions, "index.json"), "-o", work, "--system", system)
    tools = offsetmesh.read_grid(os.path.join(work, "grid.json"))
    assert len(module["triangles"]) > len(first["mesh"]["triangles"])
    for key in ("points", "triangles", "triangle_region", "edges", "edge_group"):
        assert np.asarray(module[key]).tobytes() == np.asarray(tools[key]).tobytes(), f"{key} differs from the executables'"
