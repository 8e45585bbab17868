#!/usr/bin/env python3
"""The Python module's overhead: offsetmesh.mesh (data_input, pre_process, mesh2d, post_process in
one process, numpy views out) against the same stages as executables and against mesh2d alone, on
one problem at a boundary resolution (data/blade at 1840: about 1M triangles).

Usage: PYTHONPATH=build/python python3 bench/python_overhead.py [RESOLUTION] [PROBLEM] [--repeat N] [--work DIR]
Prints one table (best of N wall seconds; the module's per-stage seconds from its report) and the
overheads: module - (the four stages run as executables, post_process without exports or picture),
and module - mesh2d alone, over mesh2d alone. Results: bench/README.md ("Python module").
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import offsetmesh  # noqa: E402


CPU = {}  # name -> best CPU seconds (user + sys)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(argv):
    """Wall seconds of ARGV; its CPU seconds (user + sys) in timed.cpu."""
    c, t = children_cpu(), time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    timed.cpu = children_cpu() - c
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("resolution", nargs="?", type=int, default=1840)
    p.add_argument("problem", nargs="?", default=os.path.join(ROOT, "data", "blade", "problem.json"))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--work", default=os.path.join(ROOT, "out", "bench-python"))
    a = p.parse_args()
    bin_dir = os.environ.get("BIN", os.path.join(ROOT, "build", "bin"))
    tool = lambda n: os.path.join(bin_dir, n)
    w = a.work
    best = {}
    own_runs = []  # per run: the module's wall time outside its four stage calls

    def keep(name, seconds, cpu=None):
        best[name] = min(best.get(name, float("inf")), seconds)
        if cpu is not None:
            CPU[name] = min(CPU.get(name, float("inf")), cpu)

    for _ in range(a.repeat):
        shutil.rmtree(w, ignore_errors=True)
        os.makedirs(w)
        regions = os.path.join(w, "regions")
        system = os.path.join(w, "system.json")
        keep("data_input", timed([tool("data_input"), a.problem, "-o", w, "--boundary-resolution", str(a.resolution), "-q"]), timed.cpu)
        keep("pre_process", timed([tool("pre_process"), os.path.join(w, "geometry.json"), "-o", regions, "--system", system, "-q"]), timed.cpu)
        with open(os.path.join(regions, "index.json")) as f:
            index = json.load(f)
        m = mc = 0
        for r in index["regions"]:
            m += timed([tool("mesh2d"), os.path.join(regions, r["boundary"]), "-o", os.path.join(regions, r["mesh"]), "-q"])
            mc += timed.cpu
        keep("mesh2d", m, mc)
        keep("post_process", timed([tool("post_process"), os.path.join(regions, "index.json"), "-o", w, "--system", system,
                                    "--exports", "none", "--no-picture", "-q"]), timed.cpu)
        c, t = time.process_time(), time.perf_counter()
        r = offsetmesh.mesh(a.problem, boundary_resolution=a.resolution)
        elapsed = time.perf_counter() - t
        keep("module", elapsed, time.process_time() - c)
        for stage, s in r["report"]["seconds"].items():
            keep("module " + stage, s)
        own_runs.append(elapsed - sum(r["report"]["seconds"].values()))
        triangles = len(r["mesh"]["triangles"])
        del r
    chain = best["data_input"] + best["pre_process"] + best["mesh2d"] + best["post_process"]
    print(f"{os.path.relpath(a.problem, ROOT)} at resolution {a.resolution}: {triangles} triangles, "
          f"best of {a.repeat}, wall s")
    print("| what | wall s | CPU s |\n|---|---|---|")
    for k, v in best.items():
        print(f"| {k} | {v:.3f} | {CPU[k]:.3f} |" if k in CPU else f"| {k} | {v:.3f} | |")
    chain_cpu = CPU["data_input"] + CPU["pre_process"] + CPU["mesh2d"] + CPU["post_process"]
    print(f"| executables, four stages | {chain:.3f} | {chain_cpu:.3f} |")
    print(f"CPU: module - mesh2d alone: {CPU['module'] - CPU['mesh2d']:+.3f} s "
          f"({100 * (CPU['module'] - CPU['mesh2d']) / CPU['mesh2d']:+.1f}% of mesh2d alone); module - executables: "
          f"{CPU['module'] - chain_cpu:+.3f} s ({100 * (CPU['module'] - chain_cpu) / CPU['mesh2d']:+.1f}%)")
    print(f"module - executables: {best['module'] - chain:+.3f} s ({100 * (best['module'] - chain) / best['mesh2d']:+.1f}% of mesh2d alone)")
    print(f"module - mesh2d alone: {best['module'] - best['mesh2d']:+.3f} s "
          f"({100 * (best['module'] - best['mesh2d']) / best['mesh2d']:+.1f}% of mesh2d alone)")
    own = min(own_runs)
    print(f"module's own wall time outside the four stage calls (checks, .poly/temp folder, numpy views): {own:.3f} s "
          f"({100 * own / best['mesh2d']:.1f}% of mesh2d alone)")


if __name__ == "__main__":
    main()
