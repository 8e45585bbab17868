#!/usr/bin/env python3
"""The anisotropic mode on a hand-made metric: a band of short edges across the unit square.

Writes OUT/band-A/{problem.json, metric.json}, then runs data_input (--density metric.json
--metric anisotropic), pre_process, mesh2d --metric anisotropic and post_process (mesh.png), and,
for comparison, mesh2d's isotropic default on the same density (its isotropic view, h = the
shortest spacing). The band: spacing across it 0.002 on the line through (0.5, 0.5) at angle A
(degrees, 0: the line x = 0.5), growing linearly to 0.1 at distance 0.25; 0.05 along it. Prints per
mode: nodes, triangles, and mesh2d's quality in the metric (q = 4 sqrt(3) A_M / sum e^T M e and
2r/R after mapping by M^(1/2)). Usage, from the repository root after scripts/build:

  bench/metric_band.py -o out/metric-band [--angle 0 30]
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin")


def band_metric(x, y, angle_deg):
    t = math.radians(angle_deg)
    c, d = math.cos(t), math.sin(t)
    s = abs((x - 0.5) * c + (y - 0.5) * d)
    h_across = 0.002 + (0.1 - 0.002) * min(1.0, s / 0.25)
    l1, l2 = 1 / h_across ** 2, 1 / 0.05 ** 2
    return [l1 * c * c + l2 * d * d, (l1 - l2) * c * d, l1 * d * d + l2 * c * c]


def write_inputs(folder, angle_deg, nx=400, ny=40):
    os.makedirs(folder, exist_ok=True)
    nodes, metric, triangles = [], [], []
    for j in range(ny + 1):
        for i in range(nx + 1):
            x, y = i / nx, j / ny
            nodes.append([x, y])
            metric.append(band_metric(x, y, angle_deg))
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            triangles += [[a, a + 1, a + nx + 2], [a, a + nx + 2, a + nx + 1]]
    with open(os.path.join(folder, "metric.json"), "w") as f:
        json.dump({"format": "offsetmesh-density", "version": 1, "nodes": nodes, "triangles": triangles,
                   "metric": metric}, f)
    problem = {"format": "offsetmesh-problem", "version": 1, "title": "unit square", "units": "1",
               "boundary_resolution": 20, "physics_resolution": 0,
               "entities": [{"name": "outline", "type": "polyline", "closed": True, "group": "boundary",
                             "points": [[0, 0], [1, 0], [1, 1], [0, 1]]}],
               "materials": {"unit": {"k": 1.0}}, "time": {"mode": "steady"}}
    with open(os.path.join(folder, "problem.json"), "w") as f:
        json.dump(problem, f)


def run(argv):
    r = subprocess.run(argv, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("%s failed (%d):\n%s" % (os.path.basename(argv[0]), r.returncode, r.stderr))
    return r.stderr


def mesh_figures(log):
    figures = {}
    m = re.search(r"(\d+) nodes, (\d+) triangles", log)
    if m:
        figures["nodes"], figures["triangles"] = int(m.group(1)), int(m.group(2))
    m = re.search(r"in the metric: .*q mean ([\d.]+) min ([-\d.]+), radius ratio 2r/R mean ([\d.]+) min ([-\d.]+)", log)
    if m:
        figures.update(q_mean=float(m.group(1)), q_min=float(m.group(2)), rr_mean=float(m.group(3)), rr_min=float(m.group(4)))
    return figures


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--angle", type=float, nargs="+", default=[0.0, 30.0])
    args = p.parse_args()
    for angle in args.angle:
        folder = os.path.join(args.output, "band-%g" % angle)
        write_inputs(folder, angle)
        density = os.path.join(folder, "metric.json")
        run([os.path.join(BIN, "data_input"), os.path.join(folder, "problem.json"), "-o", folder,
             "--density", density, "--metric", "anisotropic"])
        run([os.path.join(BIN, "pre_process"), os.path.join(folder, "geometry.json"), "-o", os.path.join(folder, "regions")])
        boundary = os.path.join(folder, "regions", "region-1.boundary.json")
        for mode in ("anisotropic", "isotropic"):
            mesh = os.path.join(folder, "regions", "region-1.mesh.json")
            log = run([os.path.join(BIN, "mesh2d"), boundary, "-o", mesh, "--density", density, "--metric", mode, "-v"])
            if mode == "anisotropic":
                run([os.path.join(BIN, "post_process"), os.path.join(folder, "regions", "index.json"), "-o", folder,
                     "--exports", "none"])
                os.replace(os.path.join(folder, "mesh.png"), os.path.join(folder, "mesh-anisotropic.png"))
            print("angle %g, %s: %s" % (angle, mode, json.dumps(mesh_figures(log))))


if __name__ == "__main__":
    main()
