"""triangulate and mesh on small domains: what a user relies on (the hole stays empty, markers and
region attributes carry through, the mesh covers the domain, the GIL is released while meshing)."""
import sys
import threading
import time

import numpy as np
import pytest

import offsetmesh
from offsetmesh import _core


def areas(points, triangles):
    a, b, c = (points[triangles[:, k]] for k in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def test_square_with_hole(square_with_hole):
    r = offsetmesh.triangulate(square_with_hole)
    points, triangles = r["vertices"], r["triangles"]
    assert points.shape[1] == 2 and points.dtype == np.float64
    assert triangles.shape[1] == 3 and triangles.min() >= 0 and triangles.max() < len(points)
    ta = areas(points, triangles)
    assert (ta > 0).all(), "every triangle counter-clockwise"
    assert abs(ta.sum() - (1 - 0.04)) < 1e-12, "the mesh covers the square less the hole"
    centroids = points[triangles].mean(axis=1)
    inside_hole = (abs(centroids[:, 0] - 0.5) < 0.1) & (abs(centroids[:, 1] - 0.5) < 0.1)
    assert not inside_hole.any()
    # Every boundary edge keeps its segment's marker: 2 on the hole, 1 outside.
    seg, markers = r["segments"], r["segment_markers"]
    mid = points[seg].mean(axis=1)
    on_hole = (abs(mid[:, 0] - 0.5) < 0.1 + 1e-9) & (abs(mid[:, 1] - 0.5) < 0.1 + 1e-9)
    assert set(markers[on_hole].tolist()) == {2} and set(markers[~on_hole].tolist()) == {1}
    assert r["report"]["min_angle_deg"] > 25


def test_arrays_equal_the_dict(square_with_hole):
    d = square_with_hole
    a = offsetmesh.triangulate(d["vertices"], d["segments"], holes=d["holes"], segment_markers=d["segment_markers"])
    b = offsetmesh.triangulate(d)
    assert np.array_equal(a["vertices"], b["vertices"]) and np.array_equal(a["triangles"], b["triangles"])


def test_polygon_without_segments_and_resolution():
    square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
    coarse = offsetmesh.triangulate(square, boundary_resolution=10)
    fine = offsetmesh.triangulate(square, boundary_resolution=40)
    assert len(fine["triangles"]) > 4 * len(coarse["triangles"])
    assert abs(areas(fine["vertices"], fine["triangles"]).sum() - 2.0) < 1e-12


def test_regions_give_attributes_and_tags():
    # Two squares side by side sharing an edge; a region seed with attribute in each.
    v = [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1]]
    s = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]]
    r = offsetmesh.triangulate(v, s, regions=[[0.5, 0.5, 7, 0], [1.5, 0.5, 9, 0.0001]])
    attr = r["triangle_attributes"][:, 0]
    centroids = r["vertices"][r["triangles"]].mean(axis=1)
    assert set(attr[centroids[:, 0] < 1].tolist()) == {7.0}
    assert set(attr[centroids[:, 0] > 1].tolist()) == {9.0}
    assert len(set(r["triangle_regions"].tolist())) == 2
    # The area constraint (an edge of about 0.015 against h0 0.04): the right square's triangles are small.
    ta = areas(r["vertices"], r["triangles"])
    assert ta[centroids[:, 0] > 1].mean() < ta[centroids[:, 0] < 1].mean() / 3
    assert 0 in r["segment_markers"], "the interface between the regions is listed (marker 0)"


def test_sizes():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    uniform = offsetmesh.triangulate(square, size=0.05)
    edges = np.linalg.norm(np.diff(uniform["vertices"][uniform["triangles"][:, [0, 1]]], axis=1)[:, 0], axis=1)
    assert 0.03 < np.median(edges) < 0.07
    graded = offsetmesh.triangulate(square, size=lambda x, y: 0.02 + 0.1 * x)
    c = graded["vertices"][graded["triangles"]].mean(axis=1)
    ta = areas(graded["vertices"], graded["triangles"])
    middle_right = (c[:, 0] > 0.6) & (c[:, 0] < 0.8) & (c[:, 1] > 0.35) & (c[:, 1] < 0.65)
    assert ta[c[:, 0] < 0.2].mean() < ta[middle_right].mean() / 4, "finer where h is small"
    expr = offsetmesh.triangulate(square, size="0.02 + 0.1*x")
    assert len(expr["triangles"]) > len(uniform["triangles"]) / 4


def test_size_field_on_a_previous_mesh():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    first = offsetmesh.mesh({"vertices": square}, boundary_resolution=20)
    field = offsetmesh.size_field(lambda x, y: 0.01 + 0.05 * y, first)
    assert field.h.shape == (len(first["mesh"]["points"]),)
    again = offsetmesh.mesh({"vertices": square}, size=field)
    assert len(again["mesh"]["triangles"]) > len(first["mesh"]["triangles"])
    per_triangle = offsetmesh.size_field(np.full(len(first["mesh"]["triangles"]), 0.05), first)
    assert np.allclose(per_triangle.h, 0.05)


def test_views_outlive_the_result():
    r = offsetmesh.triangulate([[0, 0], [1, 0], [1, 1], [0, 1]], boundary_resolution=10)
    points = r["vertices"]
    expected = points.copy()
    assert points.base is not None, "a view of the mesh's memory, not a copy"
    del r
    import gc
    gc.collect()
    assert np.array_equal(points, expected)


def test_gil_released_while_meshing(tmp_path):
    poly = tmp_path / "square.poly"
    poly.write_text("4 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n4 1\n0 0 1 1\n1 1 2 1\n2 2 3 1\n3 3 0 1\n0\n0\n")
    count = [0]
    go, stop = threading.Event(), threading.Event()

    def counter():
        go.wait()
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)  # lets go of the GIL, so the main thread gets it back at once

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)  # the counter runs only where the main thread lets go of the GIL
    t = threading.Thread(target=counter)
    t.start()
    try:
        go.set()
        before = count[0]
        _core.run_mesh(str(poly), str(tmp_path), [], 100, None, False, "staggered", "improve", "", "", True, 2e7)
        during = count[0] - before
    finally:
        stop.set()
        sys.setswitchinterval(old)
        t.join()
    assert during > 0, "the counter thread ran while the stages ran"


def test_mesh_of_a_problem_dict_and_path():
    import json
    import os
    from conftest import SOURCE_DIR
    path = os.path.join(SOURCE_DIR, "data", "plate", "problem.json")
    by_path = offsetmesh.mesh(path, boundary_resolution=20)
    with open(path) as f:
        by_dict = offsetmesh.mesh(json.load(f), boundary_resolution=20)
    assert np.array_equal(by_path["mesh"]["points"], by_dict["mesh"]["points"])
    assert by_path["solution"] is None
    assert by_path["report"]["triangles"] == len(by_path["mesh"]["triangles"])
