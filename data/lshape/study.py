#!/usr/bin/env python3
"""Energy-norm error against the exact solution versus nodes on the L-shape: uniform meshes (boundary
resolution N, one solve) and the adaptive loop with each assess criterion, boundary adaptive
(scripts/adapt --boundary adaptive: each iteration re-discretises the polygon's edges with data_input
--density, the spacing at most the previous density's h there). Every run
is one scripts/adapt call with the tools of --bin (OFFSETMESH_BIN).

    data/lshape/study.py --bin build/bin -o out/lshape-study            # table on stdout
    data/lshape/study.py --bin build/bin -o out/q --quick                # smaller sizes

Each run lives in OUT/<series>-<parameter>/ (report.json, iter-K); the table gives the last iteration of each run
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


ADAPT = os.path.join(HERE, "..", "..", "scripts", "adapt")
def adapt(args, name, extra):
    """One scripts/adapt run into OUT/name; returns (the last iteration's entry, iterations)."""
    out = os.path.join(args.output, name)
    env = dict(os.environ, OFFSETMESH_BIN=os.path.abspath(args.bin))
    p = subprocess.run([ADAPT, PROBLEM, "-o", out, "-q"] + extra, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"study: scripts/adapt {name} failed ({p.returncode}):\n{p.stderr}")
    report = json.load(open(os.path.join(out, "report.json")))
    return report["iterations"][-1], len(report["iterations"])


def uniform(args, n):
    # One iteration: mesh at boundary resolution n, solve, assess (for exact_error); no remeshing.
    return adapt(args, f"uniform-{n}", ["--boundary-resolution", str(n), "--max-iterations", "1"])


def adaptive(args, name, extra):
    return adapt(args, name, ["--boundary-resolution", str(COARSE_BOUNDARY_RESOLUTION), "--boundary", "adaptive",
                              "--max-iterations", str(MAX_ITERATIONS), "--min-size", str(MIN_SIZE)] + NORM + extra)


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
        table["uniform"] = [(f"N={n}",) + uniform(args, n) for n in sizes]
    if "gradient" in series:
        rs = [4, 8, 16] if args.quick else [4, 8, 16, 32, 64]
        table["gradient"] = [(f"R={r}",) + adaptive(args, f"gradient-{r}", ["--physics-resolution", str(r)])
                             for r in rs]
    if "zz" in series:
        ns = [500, 1000, 2000] if args.quick else [500, 1000, 2000, 4000, 8000, 16000]
        table["zz"] = [(f"N*={n}",) + adaptive(args, f"zz-{n}", ["--criterion", "zz", "--target-nodes", str(n)])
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
