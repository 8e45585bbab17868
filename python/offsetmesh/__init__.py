"""offsetmesh from Python: adaptive 2D meshing by normal offsetting (Sullivan & Zhang 1997).

The functions follow the pipeline's stages (docs/python.md):

- triangulate(vertices, segments, holes=, regions=, size=): a Triangle-style boundary meshed, the
  `triangle` wrapper's dict in and out;
- mesh(problem): a problem (dict, path, or Triangle-style dict) meshed, geometry only;
- adapt(problem, **options): the adaptive loop of scripts/adapt (solve, assess, remesh);
- size_field(h, on): a target edge length from a callable h(x, y) or an array on a mesh;
- to_meshio(result): a meshio.Mesh (meshio is optional).

triangulate and mesh run data_input, pre_process, mesh2d and post_process in this process through
the tools' libraries (the GIL released); adapt runs scripts/adapt in a temporary folder. Arrays come
back as numpy views of the mesh's own memory (no copy). Bad input raises ValueError with the tools'
message, naming the entity.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import warnings

import numpy as np

from . import _core, _paths
from ._inputs import is_number, points_array, index_array, positive_number, triangle_style

__all__ = ["triangulate", "mesh", "adapt", "size_field", "SizeField", "to_meshio", "read_grid", "read_solution",
           "__version__"]
__version__ = _core.version


class SizeField:
    """A target edge length h per node of a background triangulation: mesh2d's density
    (formats/density.md). points (n, 2), triangles (m, 3), h (n,) > 0."""

    def __init__(self, points, triangles, h):
        self.points = points_array("size field points", points)
        self.triangles = index_array("size field triangles", triangles, 3, len(self.points))
        h = np.asarray(h, dtype=np.float64)
        if h.shape != (len(self.points),):
            raise ValueError(f"size field h: shape {h.shape}; expected ({len(self.points)},), one value per point")
        bad = ~np.isfinite(h) | (h <= 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"size field h: value {h[i]!r} at point {i}; h must be positive and finite")
        if len(self.triangles) == 0:
            raise ValueError("size field triangles: empty; the background mesh needs triangles")
        self.h = h

    def write(self, path):
        """Writes the density file mesh2d --density and data_input --density read."""
        _core.write_density(os.fspath(path), self.points, self.triangles.astype(np.int32), self.h)

    def __repr__(self):
        return f"SizeField({len(self.points)} points, h {self.h.min():.4g}..{self.h.max():.4g})"


def _mesh_of(result):
    """The mesh dict inside a result of mesh/adapt, or a triangulate result's arrays."""
    if isinstance(result, dict) and "mesh" in result and isinstance(result["mesh"], dict):
        return result["mesh"]
    if isinstance(result, dict) and "points" in result:
        return result
    if isinstance(result, dict) and "vertices" in result and "triangles" in result:
        return {"points": result["vertices"], "triangles": result["triangles"]}
    raise ValueError("expected a result of offsetmesh.mesh, adapt or triangulate (a dict with a mesh)")


def size_field(h, on):
    """A SizeField on the mesh ON (a result of mesh, adapt or triangulate): H a callable h(x, y)
    (called once with the arrays of x and y, else once per point), or an array of h per node (n,) or
    per triangle (m,) (averaged onto the nodes)."""
    m = _mesh_of(on)
    points, triangles = np.asarray(m["points"]), np.asarray(m["triangles"])
    if callable(h):
        x, y = points[:, 0], points[:, 1]
        try:
            values = np.asarray(h(x, y), dtype=np.float64)
            if values.shape != x.shape:
                values = np.broadcast_to(values, x.shape).astype(np.float64)
        except (TypeError, ValueError):
            values = np.array([float(h(float(a), float(b))) for a, b in zip(x, y)])
    else:
        values = np.asarray(h, dtype=np.float64)
        if values.shape == (len(triangles),) and len(triangles) != len(points):
            sums = np.zeros(len(points))
            counts = np.zeros(len(points))
            for k in range(3):
                np.add.at(sums, triangles[:, k], values)
                np.add.at(counts, triangles[:, k], 1)
            values = sums / np.maximum(counts, 1)
        elif values.shape != (len(points),):
            raise ValueError(f"size field: shape {values.shape}; expected one h per node ({len(points)},) "
                             f"or per triangle ({len(triangles)},)")
    return SizeField(points, triangles, values)


def _run(input_path, work, names, *, boundary_resolution=None, physics_resolution=None, convex_hull=False,
         size=None, placement="staggered", quality="improve", boundary_density=True, max_nodes=None, verbose=False):
    expression, density = "", ""
    if isinstance(size, str):
        expression = size
    elif is_number(size):
        expression = repr(positive_number("size", size))
    elif isinstance(size, SizeField):
        density = os.path.join(work, "density.json")
        size.write(density)
    elif size is not None:
        raise ValueError(f"size: {type(size).__name__}; expected a number (h), a muparser expression of x, y, "
                         "a callable h(x, y) or a SizeField")
    if boundary_resolution is not None:
        if isinstance(boundary_resolution, bool) or not isinstance(boundary_resolution, int) or boundary_resolution <= 0:
            raise ValueError(f"boundary_resolution: {boundary_resolution!r}; expected a positive integer")
    _core.set_verbose(bool(verbose))
    try:
        r = _core.run_mesh(os.fspath(input_path), work, names, boundary_resolution, physics_resolution, bool(convex_hull),
                           placement, quality, expression, density, bool(boundary_density),
                           float(max_nodes) if max_nodes is not None else _core.default_max_nodes)
    finally:
        _core.set_verbose(False)
    for w in r["report"]["warnings"]:
        warnings.warn(w, stacklevel=3)
    return r


def _size_pass(run, size, **kwargs):
    """A callable size: its h on the mesh without it, then the mesh with that size field."""
    if callable(size) and not isinstance(size, SizeField):
        first = run(size=None, **kwargs)
        return run(size=size_field(size, first), **kwargs)
    return run(size=size, **kwargs)


def _resolution_for(size, vertices, given):
    """A number size h: the boundary resolution ceil(largest extent / h) unless one is given."""
    if given is not None or not is_number(size):
        return given
    extent = float(np.max(vertices.max(axis=0) - vertices.min(axis=0)))
    return max(1, int(math.ceil(extent / positive_number("size", size) - 1e-9)))


def triangulate(vertices, segments=None, holes=None, regions=None, size=None, *, segment_markers=None,
                boundary_resolution=None, convex_hull=False, placement="staggered", quality="improve",
                max_nodes=None, verbose=False):
    """Meshes a planar straight-line graph given as arrays, as Triangle's `triangle -p` would read it.

    vertices (n, 2); segments (k, 2) vertex indices (None: the closed polygon through the vertices in
    order); holes (h, 2) points inside holes; regions (r, 3 or 4) rows x, y, attribute[, max area];
    size: None (boundary_resolution alone: h0 = largest extent / N, 50 by default), a number h, a
    muparser expression of x and y, a callable h(x, y) or a SizeField. VERTICES may also be a dict
    with Triangle's keys (vertices, segments, segment_markers, holes, regions).

    Returns a dict with Triangle's keys: vertices (n, 2), triangles (m, 3), segments (k, 2) (every
    boundary and interface edge), segment_markers (k,) (the .poly markers; 0 for interfaces),
    triangle_attributes (m, 1) (the region's attribute, when regions give attributes), and
    triangle_regions (m,) (offsetmesh's region ids), mesh (the whole grid, as mesh() returns it) and
    report (counts, quality, seconds per stage, warnings)."""
    if isinstance(vertices, dict):
        if any(v is not None for v in (segments, holes, regions, segment_markers)):
            raise ValueError("triangulate: give either a Triangle-style dict or arrays, not both")
        d = dict(vertices)
    else:
        d = {"vertices": vertices, "segments": segments, "holes": holes, "regions": regions,
             "segment_markers": segment_markers}
    d = {k: v for k, v in d.items() if v is not None}
    text, points = triangle_style(d, "triangulate")
    resolution = _resolution_for(size, points, boundary_resolution)
    with tempfile.TemporaryDirectory(prefix="offsetmesh-") as work:
        poly = os.path.join(work, "input.poly")
        with open(poly, "w") as f:
            f.write(text)
        names = [(poly, "triangulate input"), (work + os.sep, "")]

        def run(size):
            return _run(poly, work, names, boundary_resolution=resolution, convex_hull=convex_hull, size=size,
                        placement=placement, quality=quality, max_nodes=max_nodes, verbose=verbose)
        r = _size_pass(run, size)
    return _triangle_result(r)


def _triangle_result(r):
    groups = dict(r["groups"])
    markers = np.zeros(len(r["edge_group"]), dtype=np.int32)
    for gid, name in groups.items():
        if name.startswith("marker-"):
            markers[r["edge_group"] == gid] = int(name[len("marker-"):])
    out = {"vertices": r["points"], "triangles": r["triangles"], "segments": r["edges"], "segment_markers": markers,
           "triangle_regions": r["triangle_region"]}
    attributes = {mid: float(name[len("attr-"):]) for mid, name in r["materials"] if name.startswith("attr-")}
    if attributes:
        table = np.zeros(max(attributes) + 1)
        for mid, a in attributes.items():
            table[mid] = a
        out["triangle_attributes"] = table[r["triangle_material"]].reshape(-1, 1)
    out["mesh"] = {k: v for k, v in r.items() if k != "report"}
    out["report"] = r["report"]
    return out


def _problem_input(problem, work):
    """(input path, the name messages give it, extent for a number size) of PROBLEM."""
    if isinstance(problem, (str, os.PathLike)):
        path = os.fspath(problem)
        if not os.path.isfile(path):
            raise ValueError(f"{path}: no such problem file")
        return path, path, None
    if isinstance(problem, dict):
        if "vertices" in problem:
            text, points = triangle_style(problem)
            path = os.path.join(work, "input.poly")
            with open(path, "w") as f:
                f.write(text)
            return path, "the Triangle-style dict", points
        path = os.path.join(work, "problem.json")
        try:
            text = json.dumps(problem, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"the problem dict: not JSON ({e})") from None
        with open(path, "w") as f:
            f.write(text)
        return path, "the problem dict", None
    raise ValueError(f"problem: {type(problem).__name__}; expected a dict (formats/problem.md or Triangle-style) or a path")


def mesh(problem, *, boundary_resolution=None, physics_resolution=None, size=None, convex_hull=False,
         placement="staggered", quality="improve", boundary_density=True, max_nodes=None, verbose=False):
    """Meshes PROBLEM once (geometry only: the first iteration of scripts/adapt), in this process.

    PROBLEM: a path (problem JSON, Triangle .poly, contours JSON, IGES, SVG, Gmsh 1D .msh), a problem
    dict (formats/problem.md) or a Triangle-style dict. size as in triangulate; boundary_density:
    a SizeField also bounds the boundary spacing (data_input --density).

    Returns {"mesh": {points (n, 2), triangles (m, 3), triangle_region, triangle_material (m,),
    edges (k, 2), edge_group (k,), regions, materials, groups: [(id, name)]}, "solution": None,
    "report": {...}}."""
    with tempfile.TemporaryDirectory(prefix="offsetmesh-") as work:
        path, name, points = _problem_input(problem, work)
        if is_number(size) and points is None and boundary_resolution is None:
            raise ValueError("size: a number h needs boundary_resolution with this problem (or give a Triangle-style dict)")
        resolution = _resolution_for(size, points, boundary_resolution) if points is not None else boundary_resolution
        names = [(path, name), (work + os.sep, "")]

        def run(size):
            return _run(path, work, names, boundary_resolution=resolution, physics_resolution=physics_resolution,
                        convex_hull=convex_hull, size=size, placement=placement, quality=quality,
                        boundary_density=boundary_density, max_nodes=max_nodes, verbose=verbose)
        r = _size_pass(run, size)
    report = r.pop("report")
    return {"mesh": r, "solution": None, "report": report}


def read_grid(path):
    """A grid file (formats/grid.md) as mesh() returns its mesh."""
    return _core.read_grid(os.fspath(path))


def read_solution(path):
    """A solution file (formats/solution.md): node_count, solver, steps [{time, T (n,), grad (n, 2)}]."""
    return _core.read_solution(os.fspath(path))


def _option_argv(options):
    argv = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            argv.append(flag)
        else:
            argv += [flag, str(value)]
    return argv


def adapt(problem, *, folder=None, **options):
    """The adaptive loop of scripts/adapt on PROBLEM (a path, a problem dict or a Triangle-style
    dict): mesh, solve, assess, remesh until converged. OPTIONS are scripts/adapt's options with
    underscores (boundary_resolution=50, max_iterations=4, tolerance=0.05, method="paper",
    boundary="fixed", ...; docs/tools/adapt.md); True is a flag. FOLDER keeps scripts/adapt's output
    folder (it must not exist yet); by default a temporary folder, removed afterwards.

    Returns {"mesh": the final grid (as mesh() returns it), "solution": the final solution or None
    (geometry only), "report": report.json, "folder": FOLDER or None}. A failing stage raises
    ValueError with the stage's message."""
    script = os.path.join(_paths.script_dir, "adapt")
    if not os.path.isfile(script):
        raise RuntimeError(f"{script}: scripts/adapt not found (offsetmesh installed without its tools?)")
    with tempfile.TemporaryDirectory(prefix="offsetmesh-") as work:
        path, name, _ = _problem_input(problem, work)
        out = os.path.abspath(os.fspath(folder)) if folder is not None else os.path.join(work, "adapt")
        env = dict(os.environ)
        env["OFFSETMESH_BIN"] = _paths.tool_dir
        argv = [sys.executable, script, path, "-o", out] + _option_argv(options)
        p = subprocess.run(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, errors="replace")
        messages = (p.stderr or "").replace(path, name).replace(work + os.sep, "")
        if p.returncode != 0:
            error = ValueError if p.returncode in (1, 2) else RuntimeError
            raise error(messages.strip() or f"scripts/adapt exited {p.returncode}")
        with open(os.path.join(out, "report.json")) as f:
            report = json.load(f)
        for w in report.get("warnings", []):
            warnings.warn(w if isinstance(w, str) else json.dumps(w), stacklevel=2)
        grid = read_grid(os.path.join(out, "grid.json"))
        solution_path = os.path.join(out, "solution.json")
        solution = read_solution(solution_path) if os.path.isfile(solution_path) else None
    return {"mesh": grid, "solution": solution, "report": report, "folder": out if folder is not None else None}


def to_meshio(result):
    """A meshio.Mesh of a result of mesh, adapt or triangulate: the triangles with cell data
    "region" and "material", the boundary edges as "line" cells with cell data "group" (0 on the
    triangles), and the solution's last T as point data "T" when there is one."""
    try:
        import meshio
    except ImportError as e:
        raise ImportError("to_meshio needs meshio (Debian: python3-meshio; pip install meshio)") from e
    if isinstance(result, dict) and "vertices" in result and "mesh" in result:
        m = result["mesh"]
    else:
        m = _mesh_of(result)
    points = np.asarray(m["points"])
    triangles = np.asarray(m["triangles"])
    cells = [("triangle", triangles)]
    cell_data = {"region": [np.asarray(m["triangle_region"])], "material": [np.asarray(m["triangle_material"])],
                 "group": [np.zeros(len(triangles), dtype=np.int32)]}
    if "edges" in m and len(m["edges"]):
        cells.append(("line", np.ascontiguousarray(m["edges"])))
        cell_data["region"].append(np.zeros(len(m["edges"]), dtype=np.int32))
        cell_data["material"].append(np.zeros(len(m["edges"]), dtype=np.int32))
        cell_data["group"].append(np.ascontiguousarray(m["edge_group"]))
    point_data = {}
    solution = result.get("solution") if isinstance(result, dict) else None
    if solution and solution.get("steps"):
        point_data["T"] = np.asarray(solution["steps"][-1]["T"])
    return meshio.Mesh(points, cells, point_data=point_data, cell_data=cell_data)
