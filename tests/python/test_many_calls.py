"""Many calls in one process: no memory growth (every result's memory is freed with it), and
failing calls leak nothing either."""
import gc

import pytest

import offsetmesh

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


def resident_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")


def test_many_calls_keep_memory_flat():
    def call(k):
        r = offsetmesh.triangulate(SQUARE, boundary_resolution=30)
        assert len(r["triangles"]) > 100
        with pytest.raises(ValueError):
            offsetmesh.triangulate([[0, 0], [1, 1], [1, 0], [0, 1]])  # crossing segments
        return len(r["triangles"])

    counts = {call(k) for k in range(20)}
    gc.collect()
    warm = resident_kib()
    counts |= {call(k) for k in range(150)}
    gc.collect()
    grown = resident_kib() - warm
    assert counts == {min(counts)}, "the same mesh every time"
    # One mesh here holds about 2000 triangles (~60 KiB of arrays): 150 leaked results would be ~9 MiB.
    assert grown < 4096, f"resident memory grew by {grown} KiB over 150 calls"
