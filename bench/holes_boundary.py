#!/usr/bin/env python3
"""Write a mesh2d boundary file: the unit square with K tiny holes on a grid, boundary spacing H.

The square's sides carry points H apart (mesh2d adds no node on a boundary segment).
The holes are regular hexagons of circumradius H (six boundary nodes each), centred on a
ceil(sqrt(K)) x ceil(sqrt(K)) grid of cells (the first K cells, row by row), so the region's
area, and the mesh size at spacing H, hardly depend on K: the benchmark of mesh2d's time against
the number of holes at a fixed output size (bench/README.md).
Usage: bench/holes_boundary.py K H OUT.json
"""
import json
import math
import sys


def main():
    if len(sys.argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    k, h, out = int(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    n = max(1, math.ceil(math.sqrt(k)))
    pitch = 1.0 / n
    if pitch < 4.0 * h:
        sys.stderr.write(f"holes_boundary.py: {k} holes need H <= {pitch / 4:.6g} (got {h})\n")
        return 2
    m = max(1, round(1.0 / h))  # points per side: mesh2d adds no node on a boundary segment
    corners = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)]  # clockwise
    outer = []
    for c in range(4):
        (x0, y0), (x1, y1) = corners[c], corners[(c + 1) % 4]
        outer += [[x0 + (x1 - x0) * i / m, y0 + (y1 - y0) * i / m] for i in range(m)]
    loops = [{"outer": True, "points": outer, "spacing": [h] * len(outer), "groups": [1] * len(outer)}]
    area = 1.0
    hole_area = 1.5 * math.sqrt(3.0) * h * h
    for i in range(k):
        cx, cy = (i % n + 0.5) * pitch, (i // n + 0.5) * pitch
        pts = [[cx + h * math.cos(math.pi * j / 3), cy + h * math.sin(math.pi * j / 3)]
               for j in range(6)]  # counter-clockwise
        loops.append({"outer": False, "points": pts, "spacing": [h] * 6, "groups": [2] * 6})
        area -= hole_area
    doc = {"format": "offsetmesh-boundary", "version": 1, "region_id": 1,
           "region_name": f"square with {k} holes", "material": {"id": 1, "name": "m"},
           "h0": h, "area": area,
           "groups": [{"id": 1, "name": "outer"}, {"id": 2, "name": "holes"}], "loops": loops}
    with open(out, "w", encoding="utf-8") as f:
        json.dump(doc, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
