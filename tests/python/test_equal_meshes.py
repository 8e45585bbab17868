"""The module's meshes are the executables' byte for byte: every shared case at boundary
resolution 50, offsetmesh.mesh against data_input, pre_process --system, mesh2d (each region) and
post_process --system run as scripts/adapt runs them (OFFSETMESH_CASES=poly or archive: one half)."""
import json
import os
import subprocess
import warnings

import numpy as np
import pytest

from conftest import TOOL_DIR, cases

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
