#!/usr/bin/env python3
"""Energy-norm error against the exact solution versus nodes on the L-shape: uniform meshes (boundary
resolution N, geometry only) and the adaptive loop with each assess criterion, boundary adaptive
(the boundary spacing follows the size field: between the polygon's corners the boundary nodes are
re-placed each iteration at the density's h, by equal steps of the integral of 1/h along the edge).

    data/lshape/study.py --bin build/bin -o out/lshape-study            # table on stdout
    data/lshape/study.py --bin build/bin -o out/q --quick                # smaller sizes

Each run lives in OUT/<series>-<parameter>/iter-K; the table gives the last iteration of each run
(its nodes and relative energy error ||grad(u - u_h)|| / ||grad u|| from assess's exact_error) and
the least-squares slope of log(error) against log(nodes) per series."""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PROBLEM = os.path.join(HERE, "problem.json")
COARSE_BOUNDARY_RESOLUTION = 16   # the adaptive runs start from this uniform mesh
MIN_SIZE = 1e-6                   # let the corner refine far below assess's default extent/1000
MAX_ITERATIONS = 8
# Convergence by the node-weighted change: the area-weighted default stops while the corner is
# still refining (the coarse bulk dominates it).
NORM = ["--norm", "nodes"]


def run(argv, ok=(0,)):
    p = subprocess.run(argv, capture_output=True, text=True)
    if p.returncode not in ok:
        sys.exit(f"study: {' '.join(argv)} failed ({p.returncode}):\n{p.stderr}")
    return p.returncode, p.stdout


def tool(args, name):
    return os.path.join(args.bin, name)


def mesh_and_solve(args, w, density=None):
    """mesh2d on the one region, post_process, fem2d: W/grid.json, W/solution.json."""
    regions = os.path.join(w, "regions")
    argv = [tool(args, "mesh2d"), os.path.join(regions, "region-1.boundary.json"), "-o",
            os.path.join(regions, "region-1.mesh.json"), "-q"]
    if density:
        argv += ["--density", density]
    run(argv)
    run([tool(args, "post_process"), os.path.join(regions, "index.json"), "-o", w, "--system",
         os.path.join(w, "system.json"), "-q"])
    run([tool(args, "fem2d"), os.path.join(w, "grid.json"), os.path.join(w, "system.json"), "-o",
         os.path.join(w, "solution.json"), "-q"])


def assess(args, w, extra, previous=None):
    argv = [tool(args, "assess"), os.path.join(w, "grid.json"), os.path.join(w, "solution.json"),
            os.path.join(w, "system.json"), "-o", w, "-q"] + extra
    if previous:
        argv += ["--previous", previous]
    status, out = run(argv, ok=(0, 3))
    return json.loads(out.strip().splitlines()[-1])


def first_iteration(args, w, boundary_resolution):
    os.makedirs(w, exist_ok=True)
    run([tool(args, "data_input"), PROBLEM, "-o", w, "--boundary-resolution", str(boundary_resolution), "-q"])
    run([tool(args, "pre_process"), os.path.join(w, "geometry.json"), "-o", os.path.join(w, "regions"),
         "--system", os.path.join(w, "system.json"), "-q"])


def refit_boundary(prev_w, w):
    """Boundary adaptivity: the previous boundary's corners stay, the points between them follow h."""
    grid = json.load(open(os.path.join(prev_w, "grid.json")))
    density = json.load(open(os.path.join(prev_w, "density.json")))
    h_at = {}
    for p, h in zip(density["nodes"], density["h"]):
        h_at[(round(p[0], 9), round(p[1], 9))] = h
    boundary = json.load(open(os.path.join(prev_w, "regions", "region-1.boundary.json")))
    next_id = 1 + max(i for loop in boundary["loops"] for i in loop["point_ids"])
    for loop in boundary["loops"]:
        pts, ids, groups = loop["points"], loop["point_ids"], loop["groups"]
        n = len(pts)
        hs = [h_at.get((round(p[0], 9), round(p[1], 9))) for p in pts]
        if any(h is None for h in hs):
            sys.exit(f"study: a boundary point of {prev_w} is not a grid node")

        def turn(i):
            a, b, c = pts[i - 1], pts[i], pts[(i + 1) % n]
            cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
            return abs(cr) > 1e-12 * (1 + abs(b[0]) + abs(b[1])) or groups[i - 1] != groups[i]

        corners = [i for i in range(n) if turn(i)]
        new_pts, new_ids, new_h, new_groups = [], [], [], []
        for c_index, c in enumerate(corners):
            d = corners[(c_index + 1) % len(corners)]
            chain = [c]
            i = c
            while i != d:
                i = (i + 1) % n
                chain.append(i)
            # Cumulative arc length and integral of 1/h along the chain (h linear per segment).
            s, q = [0.0], [0.0]
            for a, b in zip(chain, chain[1:]):
                length = math.dist(pts[a], pts[b])
                ha, hb = hs[a], hs[b]
                integral = length / ha if abs(ha - hb) < 1e-14 * ha else length * math.log(hb / ha) / (hb - ha)
                s.append(s[-1] + length)
                q.append(q[-1] + integral)
            m = max(1, round(q[-1]))
            new_pts.append(pts[c]); new_ids.append(ids[c]); new_h.append(hs[c]); new_groups.append(groups[c])
            seg = 0
            for k in range(1, m):
                target = q[-1] * k / m
                while q[seg + 1] < target:
                    seg += 1
                t = (target - q[seg]) / (q[seg + 1] - q[seg])
                a, b = chain[seg], chain[seg + 1]
                p = [pts[a][0] + t * (pts[b][0] - pts[a][0]), pts[a][1] + t * (pts[b][1] - pts[a][1])]
                new_pts.append(p); new_ids.append(next_id); next_id += 1
                new_h.append(hs[a] + t * (hs[b] - hs[a])); new_groups.append(groups[c])
        loop["points"], loop["point_ids"], loop["spacing"], loop["groups"] = new_pts, new_ids, new_h, new_groups
    os.makedirs(os.path.join(w, "regions"), exist_ok=True)
    shutil.copy2(os.path.join(prev_w, "regions", "index.json"), os.path.join(w, "regions", "index.json"))
    shutil.copy2(os.path.join(prev_w, "system.json"), os.path.join(w, "system.json"))
    with open(os.path.join(w, "regions", "region-1.boundary.json"), "w") as f:
        json.dump(boundary, f)


def uniform(args, out, n):
    w = os.path.join(out, f"uniform-{n}", "iter-1")
    first_iteration(args, w, n)
    mesh_and_solve(args, w)
    return assess(args, w, []), 1


def adaptive(args, out, name, extra):
    base = os.path.join(out, name)
    w = os.path.join(base, "iter-1")
    first_iteration(args, w, COARSE_BOUNDARY_RESOLUTION)
    mesh_and_solve(args, w)
    extra = extra + NORM
    line = assess(args, w, extra)
    for k in range(2, MAX_ITERATIONS + 1):
        prev, w = w, os.path.join(base, f"iter-{k}")
        refit_boundary(prev, w)
        mesh_and_solve(args, w, os.path.join(prev, "density.json"))
        line = assess(args, w, extra, os.path.join(prev, "density.json"))
        if line["converged"]:
            return line, k
    return line, MAX_ITERATIONS


def slope(rows):
    xs = [math.log(r[0]) for r in rows]
    ys = [math.log(r[1]) for r in rows]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", default=os.path.join(HERE, "..", "..", "build", "bin"))
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--series", default="uniform,gradient,zz")
    args = p.parse_args()
    shutil.rmtree(args.output, ignore_errors=True)
    series = args.series.split(",")
    table = {}
    if "uniform" in series:
        sizes = [8, 16, 32, 64] if args.quick else [8, 16, 32, 64, 128, 256, 384]
        table["uniform"] = [(f"N={n}",) + uniform(args, args.output, n) for n in sizes]
    if "gradient" in series:
        rs = [4, 8, 16] if args.quick else [4, 8, 16, 32, 64]
        table["gradient"] = [(f"R={r}",) + adaptive(args, args.output, f"gradient-{r}",
                                                    ["--physics-resolution", str(r), "--min-size", str(MIN_SIZE)])
                             for r in rs]
    if "zz" in series:
        ns = [500, 1000, 2000] if args.quick else [500, 1000, 2000, 4000, 8000, 16000]
        table["zz"] = [(f"N*={n}",) + adaptive(args, args.output, f"zz-{n}",
                                               ["--criterion", "zz", "--target-nodes", str(n), "--min-size", str(MIN_SIZE)])
                       for n in ns]
    print("| series | parameter | iterations | nodes | relative energy error | dT p95/mean |")
    print("|---|---|---|---|---|---|")
    for name, rows in table.items():
        for label, line, iterations in rows:
            print(f"| {name} | {label} | {iterations} | {line['nodes']} | {line['exact_error']:.4g} | "
                  f"{line['dT_p95'] / line['dT_mean']:.2f} |")
    for name, rows in table.items():
        pts = [(r[1]["nodes"], r[1]["exact_error"]) for r in rows]
        print(f"{name}: slope of log(error) vs log(nodes) = {slope(pts):.3f}")
    json.dump({k: [{"label": r[0], "iterations": r[2], **r[1]} for r in v] for k, v in table.items()},
              open(os.path.join(args.output, "study.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
