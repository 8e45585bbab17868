#!/usr/bin/python3
"""mesh2d beside its peers on the same domains and size fields.

For each domain (data/plate, data/blade, data/hyperthermia: the largest region) and each target
triangle count, the domain's boundary (from data_input + pre_process, as a fine polyline) is
resampled once at the size field h(x, y) and handed, identical, to
  - mesh2d (a boundary file, --size-expr E),
  - Gmsh 2-D, Mesh.Algorithm 6 (Frontal-Delaunay) and 5 (Delaunay), a .geo with the same points and
    lines and a MathEval background field F = E, `gmsh -2 -nt 1`,
  - CGAL 5.5 Mesh_2 (bench/cgal_mesh2_poly, a .poly; uniform fields only: Mesh_2's size criterion
    is an edge-length bound, edge bound 1.386 h as in mesh2d_bench so that the counts are close),
  - Triangle (`triangle -q30 -a`), when a `triangle` executable is on PATH (Debian bookworm has no
    triangle-bin in main: the row is left out otherwise).
Every run is one process under /usr/bin/time -v: wall, CPU (user + sys), peak RSS. The meshes are read
back (mesh2d's region mesh JSON, MSH 2.2, .node/.ele) and measured by the same code: mean radius
ratio 2r/R, minimum angle, share of edges with length / h(midpoint) in [0.71, 1.41]. Rates are
triangles per CPU second of the whole process (file writing included: the peers write their file
too), ratios are against mesh2d's row of the same case.

Usage: bench/compare_meshers.py [--bin build/bin] [--cgal PATH] [--out DIR] [--sizes 1e4,1e5,1e6]
                                [--cases plate,plate-graded,blade,hyperthermia] [--skip gmsh-frontal@1e6 ...]
Writes DIR/results.json and prints a markdown table. Needs python3-numpy.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORNER_TURN_DEG = 25.0      # a polyline vertex turning more than this is kept when resampling
GEOMETRY_RESOLUTION = 400   # data_input --boundary-resolution for the fine polyline of the domain
BAND = (0.71, 1.41)         # edge length / h counted as "within the size field"
CGAL_EDGE_FACTOR = math.sqrt(3.0) / 2 * 1.6  # as in mesh2d_bench: CGAL's counts close to ours


def run_timed(cmd, log_path):
    """Runs cmd under /usr/bin/time -v; returns wall, cpu, peak RSS (bytes) and the return code."""
    start = time.time()
    with open(log_path, "w") as log:
        rc = subprocess.call(["/usr/bin/time", "-v"] + cmd, stdout=log, stderr=subprocess.STDOUT)
    wall = time.time() - start
    text = open(log_path).read()

    def field(name):
        m = re.search(re.escape(name) + r":\s*([0-9.]+)", text)
        return float(m.group(1)) if m else float("nan")
    return {"rc": rc, "wall_s": wall, "cpu_s": field("User time (seconds)") + field("System time (seconds)"),
            "peak_rss_B": field("Maximum resident set size (kbytes)") * 1024.0, "log": log_path}


# ---------------------------------------------------------------- domains

def domain_polyline(problem, work, bin_dir):
    """The largest region's boundary file from data_input + pre_process at a fine resolution."""
    os.makedirs(work, exist_ok=True)
    index_path = os.path.join(work, "regions", "index.json")
    if not os.path.exists(index_path):
        subprocess.check_call([os.path.join(bin_dir, "data_input"), problem, "-o", work, "-q",
                               "--boundary-resolution", str(GEOMETRY_RESOLUTION)])
        subprocess.check_call([os.path.join(bin_dir, "pre_process"), os.path.join(work, "geometry.json"),
                               "-o", os.path.join(work, "regions"), "-q"])
    best = None
    for name in sorted(os.listdir(os.path.join(work, "regions"))):
        if name.endswith(".boundary.json"):
            b = read_stage_json(os.path.join(work, "regions", name))
            if best is None or b["area"] > best["area"]:
                best = b
    return best


def resample_loop(loop, h_of):
    """Resamples a closed loop at spacing h: corners (turn > CORNER_TURN_DEG) and group changes kept."""
    pts = np.asarray(loop["points"], dtype=float)
    groups = loop["groups"]
    n = len(pts)
    keep = []
    for i in range(n):
        a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
        u, v = b - a, c - b
        turn = math.degrees(abs(math.atan2(u[0] * v[1] - u[1] * v[0], u @ v)))
        if turn > CORNER_TURN_DEG or groups[i - 1] != groups[i]:
            keep.append(i)
    if not keep:
        keep = [0]
    out_pts, out_groups = [], []
    for k, start in enumerate(keep):
        end = keep[(k + 1) % len(keep)]
        idx = list(range(start, end + 1)) if end > start else list(range(start, n)) + list(range(0, end + 1))
        chain = pts[[i % n for i in idx]]
        seg = chain[1:] - chain[:-1]
        length = np.hypot(seg[:, 0], seg[:, 1])
        mid = 0.5 * (chain[1:] + chain[:-1])
        u = np.concatenate([[0.0], np.cumsum(length / h_of(mid[:, 0], mid[:, 1]))])
        pieces = max(1, int(round(u[-1])))
        if len(keep) == 1:
            pieces = max(pieces, 3)
        targets = np.linspace(0.0, u[-1], pieces + 1)[:-1]
        xs = np.interp(targets, u, chain[:, 0])
        ys = np.interp(targets, u, chain[:, 1])
        out_pts.extend(zip(xs.tolist(), ys.tolist()))
        out_groups.extend([groups[start]] * pieces)
    return out_pts, out_groups


def integral_inv_h2(loops, h_of):
    """Integral of 1 / h^2 over the region by Green's theorem on the polylines (x-only h: exact antiderivative
    not needed, a fine midpoint rule along x-strips): sum over segments of -F(x_mid) dy with F' = 1/h^2,
    F tabulated numerically. Loops are in the boundary file's orientation (outer clockwise)."""
    xs = np.concatenate([np.asarray(l["points"])[:, 0] for l in loops])
    grid = np.linspace(xs.min(), xs.max(), 20001)
    f = 1.0 / h_of(grid, np.zeros_like(grid)) ** 2
    F = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(grid))])
    total = 0.0
    for l in loops:
        p = np.asarray(l["points"])
        q = np.roll(p, -1, axis=0)
        xm = 0.5 * (p[:, 0] + q[:, 0])
        total += -(np.interp(xm, grid, F) * (q[:, 1] - p[:, 1])).sum()
    return total


def polygon_area(pts):
    p = np.asarray(pts)
    q = np.roll(p, -1, axis=0)
    return 0.5 * (p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]).sum()


def hole_point(pts):
    """A point strictly inside a (counter-clockwise) hole polygon: the inward offset of an edge midpoint,
    shrunk until the even-odd test agrees."""
    p = np.asarray(pts)
    q = np.roll(p, -1, axis=0)
    lengths = np.hypot(*(q - p).T)
    i = int(np.argmax(lengths))
    d = (q[i] - p[i]) / lengths[i]
    normal = np.array([-d[1], d[0]])  # left of a ccw edge: inside
    m = 0.5 * (p[i] + q[i])
    step = lengths[i]
    for _ in range(60):
        c = m + normal * step * 0.25
        if point_in_polygon(c, p):
            return c
        step *= 0.5
    raise RuntimeError("no point inside a hole found")


def point_in_polygon(c, p):
    q = np.roll(p, -1, axis=0)
    crosses = ((p[:, 1] > c[1]) != (q[:, 1] > c[1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = p[:, 0] + (c[1] - p[:, 1]) * (q[:, 0] - p[:, 0]) / (q[:, 1] - p[:, 1])
    return bool(np.count_nonzero(crosses & (xi > c[0])) % 2)


# ---------------------------------------------------------------- writers

def write_boundary(base, loops, h_of, path, expr):
    doc = {k: v for k, v in base.items() if k not in ("loops", "slits", "fixed_nodes", "fixed_ids")}
    doc["loops"], doc["slits"], doc["fixed_nodes"] = [], [], []
    next_id = 0
    hmin = math.inf
    for outer, pts, groups in loops:
        a = np.asarray(pts)
        sp = h_of(a[:, 0], a[:, 1]).tolist()
        hmin = min(hmin, min(sp))
        doc["loops"].append({"outer": outer, "points": [list(p) for p in pts],
                             "point_ids": list(range(next_id, next_id + len(pts))), "spacing": sp, "groups": groups})
        next_id += len(pts)
    doc["h0"] = hmin
    doc.pop("max_size", None)
    doc["area"] = abs(sum(polygon_area(p) for _, p, _ in loops))
    with open(path, "w") as f:
        json.dump(doc, f)


def write_geo(loops, expr, algorithm, path):
    lines = ["// generated by bench/compare_meshers.py", f"Mesh.Algorithm = {algorithm};",
             "Mesh.MeshSizeExtendFromBoundary = 0;", "Mesh.MeshSizeFromPoints = 0;", "Mesh.MeshSizeFromCurvature = 0;",
             "General.NumThreads = 1;"]
    pid = lid = 0
    loop_ids = []
    for k, (_, pts, _) in enumerate(loops):
        first = pid + 1
        for x, y in pts:
            pid += 1
            lines.append(f"Point({pid}) = {{{x!r}, {y!r}, 0}};")
        ids = []
        for i in range(len(pts)):
            lid += 1
            a = first + i
            b = first + (i + 1) % len(pts)
            lines.append(f"Line({lid}) = {{{a}, {b}}};")
            ids.append(lid)
        lines.append(f"Curve Loop({k + 1}) = {{{', '.join(map(str, ids))}}};")
        loop_ids.append(k + 1)
    lines.append(f"Plane Surface(1) = {{{', '.join(map(str, loop_ids))}}};")
    lines.append("Physical Surface(1) = {1};")
    lines.append("Field[1] = MathEval;")
    lines.append(f'Field[1].F = "{expr}";')
    lines.append("Background Field = 1;")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_poly(loops, path):
    nodes, segs, holes = [], [], []
    for outer, pts, _ in loops:
        first = len(nodes)
        nodes.extend(pts)
        for i in range(len(pts)):
            segs.append((first + i, first + (i + 1) % len(pts)))
        if not outer:
            holes.append(hole_point(pts))
    with open(path, "w") as f:
        f.write(f"{len(nodes)} 2 0 0\n")
        for i, (x, y) in enumerate(nodes):
            f.write(f"{i + 1} {x!r} {y!r}\n")
        f.write(f"{len(segs)} 0\n")
        for i, (a, b) in enumerate(segs):
            f.write(f"{i + 1} {a + 1} {b + 1}\n")
        f.write(f"{len(holes)}\n")
        for i, (x, y) in enumerate(holes):
            f.write(f"{i + 1} {x!r} {y!r}\n")


# ---------------------------------------------------------------- readers and quality

def read_stage_json(path):
    """A stage file in either encoding (formats/README.md): JSON text, or JSON text + a NUL
    marker + raw little-endian blocks that the bulk arrays reference."""
    raw = open(path, "rb").read()
    marker = b"\0raw-le\n"
    cut = raw.find(marker)
    if cut < 0:
        return json.loads(raw)
    doc, block = json.loads(raw[:cut]), raw[cut + len(marker):]
    dtypes = {"f64": "<f8", "i32": "<i4", "i64": "<i8", "u8": "u1"}

    def resolve(v):
        if isinstance(v, dict) and v.get("encoding") == "raw-le" and "offset" in v:
            a = np.frombuffer(block, dtype=dtypes[v["dtype"]], count=int(np.prod(v["shape"])), offset=v["offset"])
            return a.reshape(v["shape"])
        if isinstance(v, dict):
            return {k: resolve(x) for k, x in v.items()}
        if isinstance(v, list):
            return [resolve(x) for x in v]
        return v
    return resolve(doc)


def read_region_mesh(path):
    d = read_stage_json(path)
    return np.asarray(d["nodes"], dtype=float), np.asarray(d["triangles"], dtype=np.int64)


def read_msh22(path):
    with open(path) as f:
        text = f.read()
    nodes_block = text.split("$Nodes\n", 1)[1].split("$EndNodes", 1)[0].split("\n", 1)[1]
    nd = np.array(nodes_block.split(), dtype=float).reshape(-1, 4)
    ids = nd[:, 0].astype(np.int64)
    lookup = np.zeros(ids.max() + 1, dtype=np.int64)
    lookup[ids] = np.arange(len(ids))
    tris = []
    for line in text.split("$Elements\n", 1)[1].split("$EndElements", 1)[0].split("\n")[1:]:
        w = line.split()
        if len(w) > 3 and w[1] == "2":
            nt = int(w[2])
            tris.append([int(v) for v in w[3 + nt:6 + nt]])
    return nd[:, 1:3], lookup[np.asarray(tris, dtype=np.int64)]


def read_node_ele(prefix):
    nd = np.loadtxt(prefix + ".node", skiprows=1, comments="#", usecols=(1, 2))
    el = np.loadtxt(prefix + ".ele", skiprows=1, comments="#", usecols=(1, 2, 3), dtype=np.int64)
    return nd, el - 1


def quality(nodes, tris, h_of):
    p0, p1, p2 = nodes[tris[:, 0]], nodes[tris[:, 1]], nodes[tris[:, 2]]
    a = np.hypot(*(p1 - p2).T)
    b = np.hypot(*(p2 - p0).T)
    c = np.hypot(*(p0 - p1).T)
    rr = (b + c - a) * (c + a - b) * (a + b - c) / (a * b * c)
    # smallest angle: opposite the shortest side
    s = np.minimum(np.minimum(a, b), c)
    l1 = np.maximum(np.maximum(a, b), c)
    l2 = a + b + c - s - l1
    cos_min = np.clip((l1 * l1 + l2 * l2 - s * s) / (2 * l1 * l2), -1, 1)
    min_angle = np.degrees(np.arccos(cos_min)).min()
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    e = np.unique(e, axis=0)
    d = nodes[e[:, 1]] - nodes[e[:, 0]]
    m = 0.5 * (nodes[e[:, 1]] + nodes[e[:, 0]])
    ratio = np.hypot(d[:, 0], d[:, 1]) / h_of(m[:, 0], m[:, 1])
    share = np.count_nonzero((ratio >= BAND[0]) & (ratio <= BAND[1])) / len(ratio)
    return {"triangles": int(len(tris)), "nodes": int(len(nodes)), "mean_rr": float(rr.mean()),
            "min_angle": float(min_angle), "edge_share": float(share)}


# ---------------------------------------------------------------- cases

def size_function(kind, loops_fine, target):
    """(python callable, expression text) of h for about `target` triangles."""
    pts = np.concatenate([np.asarray(l["points"]) for l in loops_fine])
    x0, x1 = float(pts[:, 0].min()), float(pts[:, 0].max())
    if kind == "uniform":
        unit = lambda x, y: np.ones_like(x)
        unit_text = "1"
    else:  # 20x graded along x: h = a (1 + 19 (x - x0) / W)
        w = x1 - x0
        unit = lambda x, y: 1.0 + 19.0 * (x - x0) / w
        unit_text = f"(1 + 19 * (x - ({x0!r})) / {w!r})"
    inv = integral_inv_h2(loops_fine, unit)
    a = math.sqrt(inv * 4.0 / (math.sqrt(3.0) * target))
    h_of = lambda x, y: a * unit(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    expr = f"{a!r}" if kind == "uniform" else f"{a!r} * {unit_text}"
    return h_of, expr, a


CASES = {
    "plate": ("data/plate/problem.json", "uniform"),
    "plate-graded": ("data/plate/problem.json", "graded"),
    "blade": ("data/blade/problem.json", "uniform"),
    "hyperthermia": ("data/hyperthermia/problem.json", "uniform"),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.environ.get("OFFSETMESH_BIN", os.path.join(ROOT, "build", "bin")))
    ap.add_argument("--cgal", default=None, help="cgal_mesh2_poly executable (default: BIN/cgal_mesh2_poly)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "compare"))
    ap.add_argument("--sizes", default="1e4,1e5,1e6")
    ap.add_argument("--cases", default="plate,plate-graded,blade,hyperthermia")
    ap.add_argument("--meshers", default="mesh2d,gmsh-frontal,gmsh-delaunay,cgal,triangle")
    ap.add_argument("--skip", nargs="*", default=[], help="MESHER@SIZE pairs not to run, e.g. gmsh-frontal@1e6")
    args = ap.parse_args()
    cgal = args.cgal or os.path.join(args.bin, "cgal_mesh2_poly")
    have_triangle = subprocess.call(["sh", "-c", "command -v triangle >/dev/null"]) == 0
    os.makedirs(args.out, exist_ok=True)
    results = []
    results_path = os.path.join(args.out, "results.json")
    for case in args.cases.split(","):
        problem, kind = CASES[case]
        if not os.path.exists(os.path.join(ROOT, problem)):
            print(f"# {case}: {problem} missing, skipped", file=sys.stderr)
            continue
        base = domain_polyline(os.path.join(ROOT, problem), os.path.join(args.out, "geometry-" + problem.split("/")[1]), args.bin)
        for size_text in args.sizes.split(","):
            target = float(size_text)
            h_of, expr, a = size_function(kind, base["loops"], target)
            d = os.path.join(args.out, f"{case}-{size_text}")
            os.makedirs(d, exist_ok=True)
            loops = []
            for l in base["loops"]:
                pts, groups = resample_loop(l, h_of)
                loops.append((l["outer"], pts, groups))
            write_boundary(base, loops, h_of, os.path.join(d, "boundary.json"), expr)
            write_poly(loops, os.path.join(d, "domain.poly"))
            for mesher in args.meshers.split(","):
                if f"{mesher}@{size_text}" in args.skip:
                    continue
                if mesher == "cgal" and (kind != "uniform" or not os.path.exists(cgal)):
                    continue
                if mesher == "triangle" and (kind != "uniform" or not have_triangle):
                    continue
                log = os.path.join(d, mesher + ".log")
                if mesher == "mesh2d":
                    r = run_timed([os.path.join(args.bin, "mesh2d"), os.path.join(d, "boundary.json"), "-o",
                                   os.path.join(d, "mesh2d.json"), "--size-expr", expr, "-q"], log)
                    read = lambda: read_region_mesh(os.path.join(d, "mesh2d.json"))
                elif mesher.startswith("gmsh"):
                    geo = os.path.join(d, mesher + ".geo")
                    write_geo(loops, expr, 6 if mesher == "gmsh-frontal" else 5, geo)
                    msh = os.path.join(d, mesher + ".msh")
                    r = run_timed(["gmsh", "-2", "-nt", "1", geo, "-format", "msh22", "-o", msh], log)
                    read = lambda: read_msh22(msh)
                elif mesher == "cgal":
                    r = run_timed([cgal, os.path.join(d, "domain.poly"), repr(CGAL_EDGE_FACTOR * a), os.path.join(d, "cgal")], log)
                    read = lambda: read_node_ele(os.path.join(d, "cgal"))
                else:
                    area = math.sqrt(3.0) / 4 * a * a
                    r = run_timed(["triangle", "-q30", f"-a{area!r}", "-Q", os.path.join(d, "domain.poly")], log)
                    read = lambda: read_node_ele(os.path.join(d, "domain.1"))
                row = {"case": case, "target": target, "mesher": mesher, "h": a, **r}
                if r["rc"] == 0:
                    nodes, tris = read()
                    row.update(quality(nodes, tris, h_of))
                    row["tri_per_cpu_s"] = row["triangles"] / max(r["cpu_s"], 1e-3)
                    row["B_per_tri"] = r["peak_rss_B"] / row["triangles"]
                results.append(row)
                print(json.dumps({k: v for k, v in row.items() if k != "log"}), file=sys.stderr, flush=True)
                with open(results_path, "w") as f:
                    json.dump(results, f, indent=1)
    print_table(results)


def print_table(results):
    print("| case | target | mesher | triangles | CPU s | wall s | tri/s (CPU) | vs mesh2d | B/tri | mean 2r/R | min angle | edges in [0.71, 1.41] h |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    ours = {(r["case"], r["target"]): r for r in results if r["mesher"] == "mesh2d" and r["rc"] == 0}
    for r in results:
        if r["rc"] != 0:
            print(f"| {r['case']} | {r['target']:.0e} | {r['mesher']} | failed (exit {r['rc']}, {r['log']}) | | | | | | | | |")
            continue
        o = ours.get((r["case"], r["target"]))
        vs = f"{o['tri_per_cpu_s'] / r['tri_per_cpu_s']:.1f}x slower" if o and r["mesher"] != "mesh2d" else ""
        print(f"| {r['case']} | {r['target']:.0e} | {r['mesher']} | {r['triangles']} | {r['cpu_s']:.2f} | {r['wall_s']:.2f} | "
              f"{r['tri_per_cpu_s'] / 1e3:.0f}k | {vs} | {r['B_per_tri']:.0f} | {r['mean_rr']:.3f} | {r['min_angle']:.1f}° | "
              f"{100 * r['edge_share']:.1f}% |")


if __name__ == "__main__":
    main()
