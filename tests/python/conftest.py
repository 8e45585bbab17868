"""Where the tests find the repository, the tools and ../shared/cases (ctest sets the variables;
run by hand: PYTHONPATH=build/python python3 -m pytest tests/python)."""
import os
import sys

import pytest

SOURCE_DIR = os.environ.get("OFFSETMESH_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY_DIR = os.environ.get("OFFSETMESH_BINARY_DIR") or os.path.join(SOURCE_DIR, "build")
TOOL_DIR = os.path.join(BINARY_DIR, "bin")
CASES_DIR = os.path.join(os.path.dirname(SOURCE_DIR), "shared", "cases")
if os.path.join(BINARY_DIR, "python") not in sys.path:
    sys.path.insert(0, os.path.join(BINARY_DIR, "python"))


def cases(kind, ext):
    folder = os.path.join(CASES_DIR, kind)
    if not os.path.isdir(folder):
        # Fails rather than skips: the equality checks are the point of these tests.
        raise RuntimeError(f"{folder}: not found (../shared/cases beside the repository); these tests fail rather than skip")
    return sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.endswith(ext))


@pytest.fixture
def square_with_hole():
    """Triangle's style: the unit square with a square hole in the middle, markers 1 (outside) and 2 (hole)."""
    return {
        "vertices": [[0, 0], [1, 0], [1, 1], [0, 1], [0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]],
        "segments": [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]],
        "segment_markers": [1, 1, 1, 1, 2, 2, 2, 2],
        "holes": [[0.5, 0.5]],
    }
