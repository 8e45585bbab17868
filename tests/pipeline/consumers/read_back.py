#!/usr/bin/python3
"""Reads a pipeline work folder's exports with real consumers and prints one JSON object.

Usage: /usr/bin/python3 read_back.py W SCRATCH
Reads W/mesh.vtu (meshio and VTK), W/solution.vtu (VTK and meshio), W/mesh.msh (meshio), and
round-trips mesh.vtu and mesh.msh through meshio (read, write to SCRATCH, read again; the .msh copy is
written as MSH 2.2: meshio 7.0 cannot read back the MSH 4.1 files it writes itself, KeyError in _read_elements).
Every count and tag set comes from the consumer's own reader; the C++ test compares them with grid.json.
"""
import json
import sys

import meshio
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def tri_block(mesh):
    blocks = [i for i, c in enumerate(mesh.cells) if c.type == "triangle"]
    return blocks


def meshio_summary(mesh):
    tris = tri_block(mesh)
    out = {"points": int(len(mesh.points)),
           "triangles": int(sum(len(mesh.cells[i].data) for i in tris)),
           "lines": int(sum(len(c.data) for c in mesh.cells if c.type == "line")),
           "cell_data": {}}
    for name, arrays in mesh.cell_data.items():
        values = set()
        for i in tris:
            values.update(int(v) for v in arrays[i].reshape(-1))
        out["cell_data"][name] = sorted(values)
    out["point_data"] = sorted(mesh.point_data.keys())
    return out


def vtk_read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    out = {"points": g.GetNumberOfPoints(), "cells": g.GetNumberOfCells(),
           "triangles": sum(1 for i in range(g.GetNumberOfCells()) if g.GetCellType(i) == vtk.VTK_TRIANGLE),
           "cell_arrays": {}, "point_arrays": {}}
    cd, pd = g.GetCellData(), g.GetPointData()
    for i in range(cd.GetNumberOfArrays()):
        a = cd.GetArray(i)
        out["cell_arrays"][a.GetName()] = sorted(set(int(v) for v in vtk_to_numpy(a).reshape(-1)))
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        v = vtk_to_numpy(a)
        out["point_arrays"][a.GetName()] = {"tuples": int(a.GetNumberOfTuples()),
                                            "min": float(v.min()), "max": float(v.max())}
    return out


def round_trip(path, scratch, suffix, **kw):
    first = meshio.read(path)
    copy = scratch + "/roundtrip" + suffix
    meshio.write(copy, first, **kw)
    second = meshio.read(copy)
    same_points = bool(len(first.points) == len(second.points) and abs(first.points - second.points).max() < 1e-12)
    same_cells = all(a.type == b.type and (a.data == b.data).all() for a, b in zip(first.cells, second.cells)) \
        and len(first.cells) == len(second.cells)
    same_tags = True
    for name, arrays in first.cell_data.items():
        if name not in second.cell_data:
            same_tags = False
            continue
        for a, b in zip(arrays, second.cell_data[name]):
            same_tags = same_tags and (a.reshape(-1) == b.reshape(-1)).all()
    return {"before": meshio_summary(first), "after": meshio_summary(second), "same_points": same_points,
            "same_cells": bool(same_cells), "same_tags": bool(same_tags)}


def main():
    w, scratch = sys.argv[1], sys.argv[2]
    result = {
        "meshio_version": meshio.__version__,
        "vtk_version": vtk.vtkVersion.GetVTKVersion(),
        "meshio_vtu": meshio_summary(meshio.read(w + "/mesh.vtu")),
        "vtk_vtu": vtk_read(w + "/mesh.vtu"),
        "vtk_solution": vtk_read(w + "/solution.vtu"),
        "meshio_solution": meshio_summary(meshio.read(w + "/solution.vtu")),
        "meshio_msh": meshio_summary(meshio.read(w + "/mesh.msh")),
        "roundtrip_vtu": round_trip(w + "/mesh.vtu", scratch, ".vtu"),
        "roundtrip_msh": round_trip(w + "/mesh.msh", scratch, ".msh", file_format="gmsh22", binary=False),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
