"""Malformed input is a ValueError naming the entity, never a crash: wrong shapes, NaN, indices out
of range, empty input, and the tools' own messages for geometry they refuse."""
import numpy as np
import pytest

import offsetmesh

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


@pytest.mark.parametrize("vertices, segments, message", [
    ([[0, 0, 0], [1, 0, 0], [1, 1, 0]], None, r"vertices: shape \(3, 3\); expected \(n, 2\)"),
    ([0, 1, 2, 3], None, r"vertices: shape \(4,\)"),
    ([], None, r"vertices: shape|vertices: empty"),
    (np.zeros((0, 2)), None, "vertices: empty"),
    ([[0, 0], [1, 0]], None, "vertices: 2 row"),
    ([[0, 0], [1, float("nan")], [1, 1], [0, 1]], None, r"vertices: row 1 .*finite"),
    ([[0, 0], [1, 0], [1, float("inf")], [0, 1]], None, r"vertices: row 2"),
    ([["a", "b"], [1, 0], [1, 1]], None, "vertices: not an array of numbers"),
    (SQUARE, [[0, 1], [1, 2], [2, 3], [3, 4]], r"segments: row 3 is \[3, 4\]; vertex indices run from 0 to 3"),
    (SQUARE, [[0, 1], [1, 2], [2, -1]], r"segments: row 2"),
    (SQUARE, [[0, 1, 2]], r"segments: shape \(1, 3\); expected \(m, 2\)"),
    (SQUARE, [[0, 1.5], [1, 2]], r"segments: row 0 .*integers"),
    (SQUARE, np.zeros((0, 2), dtype=int), "segments: empty"),
])
def test_malformed_arrays(vertices, segments, message):
    with pytest.raises(ValueError, match=message):
        offsetmesh.triangulate(vertices, segments)


def test_other_malformed_inputs():
    with pytest.raises(ValueError, match=r"holes: row 0"):
        offsetmesh.triangulate(SQUARE, holes=[[float("nan"), 0]])
    with pytest.raises(ValueError, match=r"regions: shape"):
        offsetmesh.triangulate(SQUARE, regions=[[0.5, 0.5]])
    with pytest.raises(ValueError, match=r"segment_markers: shape"):
        offsetmesh.triangulate(SQUARE, [[0, 1], [1, 2], [2, 3], [3, 0]], segment_markers=[1, 2])
    with pytest.raises(ValueError, match="size: -1"):
        offsetmesh.triangulate(SQUARE, size=-1)
    with pytest.raises(ValueError, match="boundary_resolution"):
        offsetmesh.triangulate(SQUARE, boundary_resolution=0)
    with pytest.raises(ValueError, match="placement: 'sideways'"):
        offsetmesh.triangulate(SQUARE, placement="sideways")
    with pytest.raises(ValueError, match="unknown key"):
        offsetmesh.triangulate({"vertices": SQUARE, "segmnets": []})
    with pytest.raises(ValueError, match="no such problem file"):
        offsetmesh.mesh("/nonexistent/problem.json")
    with pytest.raises(ValueError, match="expected a dict"):
        offsetmesh.mesh(42)
    with pytest.raises(ValueError, match=r"size field h: value"):
        offsetmesh.SizeField([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], [1, 0, 1])
    with pytest.raises(ValueError, match=r"size field triangles: row 0"):
        offsetmesh.SizeField([[0, 0], [1, 0], [0, 1]], [[0, 1, 3]], [1, 1, 1])


def test_the_tools_messages_come_through():
    # Two segments crossing (a bow tie): pre_process's message, naming the segments, as a ValueError.
    with pytest.raises(ValueError) as e:
        offsetmesh.triangulate([[0, 0], [1, 1], [1, 0], [0, 1]])
    text = str(e.value)
    assert "triangulate input" in text or "segment" in text
    assert "/tmp/" not in text and "offsetmesh-" not in text, "the temporary folder is not in the message"
    # A problem dict the reader refuses: data_input's message names the key.
    with pytest.raises(ValueError, match="the problem dict"):
        offsetmesh.mesh({"format": "offsetmesh-problem", "version": 1, "entities": [{"name": "c", "type": "circle"}]})


def test_a_refused_size_expression():
    with pytest.raises(ValueError):
        offsetmesh.triangulate(SQUARE, size="0.1 + * x")


def test_adapt_errors_are_value_errors():
    with pytest.raises(ValueError, match="max-iterations|max_iterations|invalid"):
        offsetmesh.adapt({"vertices": SQUARE}, max_iterations="many")
