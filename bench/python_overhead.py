#!/usr/bin/env python3
"""The Python module's overhead: offsetmesh.mesh (data_input, pre_process, mesh2d, post_process's grid in
one process, the stages' results handed on in memory, numpy views out) against mesh2d alone, on one
problem at a boundary resolution (data/blade at 1840: about 1M triangles).

Usage: /usr/bin/python3 bench/python_overhead.py [RESOLUTION] [PROBLEM] [--repeat N] [--work DIR] [--no-chain]

mesh2d alone: the mesh2d executable on each region's boundary file (made once by data_input and
pre_process --system), writing its default output, the region mesh file; its process start counts.
The module: offsetmesh.mesh(PROBLEM, boundary_resolution=RESOLUTION) in a fresh python3 (the
import not counted), once cold (its first call: the process's memory is new, as the executable's
is) and once warm (a second call in that process). With the chain (default on): the four stages
as executables (post_process --exports none --no-picture), as scripts/adapt's first iteration runs
them. Each repeat runs them in turn; best of N. Wall and CPU (user + sys of the process, all its
threads) seconds; on a loaded machine the CPU figures are the comparable ones.
Results: bench/README.md ("Python module").
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))

# Run in a fresh interpreter: the import first (not timed), then mesh() twice; one JSON line out.
CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, sys.argv[1])
import offsetmesh
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
out = {}
for name in ("cold", "warm"):
    c, t = cpu(), time.perf_counter()
    r = offsetmesh.mesh(sys.argv[2], boundary_resolution=int(sys.argv[3]))
    out[name] = [time.perf_counter() - t, cpu() - c]
    out[name + " stages"] = r["report"]["seconds"]
    out[name + " stages cpu"] = r["report"].get("cpu_seconds", {})
    out["triangles"] = len(r["mesh"]["triangles"])
    del r
print(json.dumps(out))
"""


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(argv, **kwargs):
    """(wall s, CPU s) of running ARGV; its stdout in timed.stdout."""
    c, t = children_cpu(), time.perf_counter()
    p = subprocess.run(argv, check=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, **kwargs)
    timed.stdout = p.stdout
    return time.perf_counter() - t, children_cpu() - c


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("resolution", nargs="?", type=int, default=1840)
    p.add_argument("problem", nargs="?", default=os.path.join(ROOT, "data", "blade", "problem.json"))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--work", default=os.path.join(ROOT, "out", "bench-python"))
    p.add_argument("--no-chain", action="store_true", help="leave out the four executables")
    a = p.parse_args()
    bin_dir = os.environ.get("BIN", os.path.join(ROOT, "build", "bin"))
    python_dir = os.environ.get("OFFSETMESH_PYTHON", os.path.join(ROOT, "build", "python"))
    problem = os.path.abspath(a.problem)
    tool = lambda n: os.path.join(bin_dir, n)
    w = a.work
    runs = {}  # name -> [(wall, cpu)]
    stages = {}  # "module cold data_input" -> [wall]

    def keep(name, wall_cpu):
        runs.setdefault(name, []).append(wall_cpu)

    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    regions = os.path.join(w, "regions")
    system = os.path.join(w, "system.json")
    def front(record):
        r1 = timed([tool("data_input"), problem, "-o", w, "--boundary-resolution", str(a.resolution), "-q"])
        r2 = timed([tool("pre_process"), os.path.join(w, "geometry.json"), "-o", regions, "--system", system, "-q"])
        if record:
            keep("data_input", r1)
            keep("pre_process", r2)
    front(False)
    with open(os.path.join(regions, "index.json")) as f:
        index = json.load(f)
    triangles = 0
    for _ in range(a.repeat):
        wall = cpu = 0
        for r in index["regions"]:
            rw, rc = timed([tool("mesh2d"), os.path.join(regions, r["boundary"]), "-o", os.path.join(regions, r["mesh"]), "-q"])
            wall, cpu = wall + rw, cpu + rc
        keep("mesh2d alone", (wall, cpu))
        timed([sys.executable, "-c", CHILD, python_dir, problem, str(a.resolution)])
        child = json.loads(timed.stdout)
        triangles = child["triangles"]
        for name in ("cold", "warm"):
            keep("module " + name, tuple(child[name]))
            for stage, s in child[name + " stages"].items():
                stages.setdefault(f"module {name}: {stage}", []).append((s, child[name + " stages cpu"].get(stage, float("nan"))))
        if not a.no_chain:
            front(True)
            keep("post_process", timed([tool("post_process"), os.path.join(regions, "index.json"), "-o", w, "--system",
                                        system, "--exports", "none", "--no-picture", "-q"]))
    best = {k: (min(x[0] for x in v), min(x[1] for x in v)) for k, v in runs.items()}
    median = {k: (statistics.median(x[0] for x in v), statistics.median(x[1] for x in v)) for k, v in runs.items()}
    if not a.no_chain:
        chain = ("data_input", "pre_process", "mesh2d alone", "post_process")
        best["four executables"] = tuple(sum(best[s][i] for s in chain) for i in (0, 1))
    load = os.getloadavg()[0]
    print(f"{os.path.relpath(problem, ROOT)} at resolution {a.resolution}: {triangles} triangles; best of {a.repeat} "
          f"(median in brackets); load {load:.1f}")
    print("| what | wall s | CPU s |\n|---|---|---|")
    for k, (wall, cpu) in best.items():
        m = median.get(k)
        extra = (f" ({m[0]:.3f})", f" ({m[1]:.3f})") if m else ("", "")
        print(f"| {k} | {wall:.3f}{extra[0]} | {cpu:.3f}{extra[1]} |")
    for k, v in stages.items():
        print(f"| {k} | {min(x[0] for x in v):.3f} | {min(x[1] for x in v):.3f} |")
    ref = best["mesh2d alone"]
    for name in ("module cold", "module warm"):
        wall, cpu = best[name]
        print(f"{name} - mesh2d alone: wall {wall - ref[0]:+.3f} s ({100 * (wall - ref[0]) / ref[0]:+.1f}%), "
              f"CPU {cpu - ref[1]:+.3f} s ({100 * (cpu - ref[1]) / ref[1]:+.1f}%)")


if __name__ == "__main__":
    main()
