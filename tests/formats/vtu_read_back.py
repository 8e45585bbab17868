#!/usr/bin/env python3
"""Reads two .vtu files (ASCII and appended raw binary of the same data) with meshio and VTK and
prints, as one JSON object, the counts each reader sees and whether the two files give bit-identical
points, cells and arrays. Usage: vtu_read_back.py ASCII.vtu BINARY.vtu"""
import json
import sys

import meshio
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def meshio_arrays(path):
    m = meshio.read(path)
    tris = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    out = {"points": m.points, "triangles": tris.astype(np.int64)}
    for name, a in m.point_data.items():
        out["point:" + name] = np.asarray(a, dtype=float)
    for name, blocks in m.cell_data.items():
        out["cell:" + name] = np.concatenate([np.asarray(b, dtype=float).reshape(len(b), -1) for b in blocks])
    return out


def vtk_arrays(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    out = {"points": vtk_to_numpy(g.GetPoints().GetData()),
           "triangles": vtk_to_numpy(g.GetCells().GetConnectivityArray()).astype(np.int64).reshape(-1, 3),
           "types": np.array([g.GetCellType(i) for i in range(g.GetNumberOfCells())])}
    for data, prefix in ((g.GetPointData(), "point:"), (g.GetCellData(), "cell:")):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetArray(i)
            out[prefix + a.GetName()] = vtk_to_numpy(a).astype(float)
    return out


def summary(a):
    return {k: {"shape": list(v.shape), "min": float(v.min()) if v.size else 0.0, "max": float(v.max()) if v.size else 0.0}
            for k, v in a.items()}


def same(a, b):
    return sorted(a) == sorted(b) and all(a[k].shape == b[k].shape and np.array_equal(a[k], b[k]) for k in a)


def main():
    ascii_path, binary_path = sys.argv[1], sys.argv[2]
    result = {}
    for reader, fn in (("meshio", meshio_arrays), ("vtk", vtk_arrays)):
        a, b = fn(ascii_path), fn(binary_path)
        result[reader] = {"ascii": summary(a), "binary": summary(b), "identical": bool(same(a, b))}
    print(json.dumps(result))


if __name__ == "__main__":
    main()
