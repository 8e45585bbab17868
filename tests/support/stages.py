"""Helpers for the Python tests: run the offsetmesh stages by hand and read their files.

    import stages
    s = stages.Stages(bin_dir, source_dir)
    s.mesh(problem, work)                  # data_input, pre_process, mesh2d per region, post_process
    s.run([s.tool("fem2d"), ...])          # a command; stops the test with its output on failure
    stages.temperatures(path)              # steps[0].T of a solution file (either encoding)
    stages.relative_difference(a, b)       # max |a - b| / max |b|
    stages.fresh_folder(path)              # PATH emptied for one test case
    stages.plate_with_physics(source, w)   # data/plate with physics of every kind, in W/problem.json

Python 3 standard library only; the stage files are read with formats/stage_file.py.
"""
import json
import os
import subprocess
import sys


class TestFailure(Exception):
    pass


def fresh_folder(path):
    """PATH emptied (or made) for one test case; returns PATH."""
    import shutil
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


class Stages:
    def __init__(self, bin_dir, source_dir):
        self.bin_dir = os.path.abspath(bin_dir)
        self.source_dir = os.path.abspath(source_dir)
        sys.path.insert(0, os.path.join(self.source_dir, "formats"))

    def tool(self, name):
        path = os.path.join(self.bin_dir, name)
        if not os.access(path, os.X_OK):
            raise TestFailure(f"{path}: not built (scripts/build)")
        return path

    def run(self, argv, ok=(0,), env=None, cwd=None):
        # The drivers (scripts/adapt, make's BIN) must run this build's tools, not whatever
        # build/bin holds: a sanitizer build's results differ in the last bits from a Release one's.
        env = dict(os.environ if env is None else env)
        env.setdefault("OFFSETMESH_BIN", self.bin_dir)
        proc = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                              cwd=cwd or self.source_dir)
        if proc.returncode not in ok:
            raise TestFailure(f"$ {' '.join(argv)}\nexit status {proc.returncode}\n{proc.stdout}{proc.stderr}")
        return proc

    def mesh(self, problem, work, data_input_flags=()):
        """One geometry-driven mesh of PROBLEM in WORK (the pipeline's first iteration, by hand)."""
        self.run([self.tool("data_input"), problem, "-o", work, "-q", *data_input_flags])
        regions = os.path.join(work, "regions")
        self.run([self.tool("pre_process"), os.path.join(work, "geometry.json"), "-o", regions, "--system",
                  os.path.join(work, "system.json"), "-q"])
        with open(os.path.join(regions, "index.json")) as f:
            index = json.load(f)
        for r in index["regions"]:
            self.run([self.tool("mesh2d"), os.path.join(regions, r["boundary"]), "-o", os.path.join(regions, r["mesh"]), "-q"])
        self.run([self.tool("post_process"), os.path.join(regions, "index.json"), "-o", work, "--system",
                  os.path.join(work, "system.json"), "-q"])
        return os.path.join(work, "grid.json")


def plate_with_physics(source_dir, work):
    """data/plate's geometry with physics of every kind (Robin, Neumann and Dirichlet expressions,
    perfusion, area, disc and point sources at negative coordinates), written to WORK/problem.json.
    The slot's group has no condition; returns the problem dict for a caller to extend before it
    writes it again."""
    with open(os.path.join(source_dir, "data", "plate", "problem.json")) as f:
        problem = json.load(f)
    problem["physics_resolution"] = 20
    problem["groups"] = {"outer": ["rim"], "circles": ["hole-a", "hole-b"], "cutouts": ["crescent", "ell"],
                         "slot": ["slot"]}
    problem["materials"] = {"steel": {"k": 2.0, "c": 1.0, "omega": 0.01, "Ta": 5.0}}
    problem["boundary_conditions"] = [
        {"group": "outer", "type": "robin", "h": "0.05 + 0.001*x", "Tamb": "20 - 0.1*y"},
        {"group": "circles", "type": "dirichlet", "T": "100 + 0.5*x - 0.2*y"},
        {"group": "cutouts", "type": "neumann", "q": "0.1*y - 0.5"},
    ]
    problem["sources"] = [
        {"name": "field", "type": "area", "strength": "0.01*(x + 50)"},
        {"name": "heater", "type": "disc", "center": [-10.0, -10.0], "radius": 6.0, "strength": 2.0},
        {"name": "spot", "type": "point", "at": [-40.0, -10.0], "strength": 50.0},
    ]
    write_problem(problem, work)
    return problem


def write_problem(problem, work):
    """Writes PROBLEM to WORK/problem.json; returns the path."""
    path = os.path.join(work, "problem.json")
    with open(path, "w") as f:
        json.dump(problem, f)
    return path


def load(path):
    import stage_file
    return stage_file.load(path, as_numpy=False)


def temperatures(path):
    return load(path)["steps"][0]["T"]


def relative_difference(a, b):
    if len(a) != len(b):
        raise TestFailure(f"{len(a)} values against {len(b)}")
    scale = max(abs(v) for v in b)
    return max(abs(x - y) for x, y in zip(a, b)) / scale


def main(tests):
    """Runs TESTS [(name, function)], prints one line each; exit 0 when all pass."""
    failed = 0
    for name, fn in tests:
        try:
            fn()
            print(f"[ PASS ] {name}", flush=True)
        except (TestFailure, AssertionError) as e:
            failed += 1
            print(f"[ FAIL ] {name}: {e}", flush=True)
    print(f"{len(tests) - failed} of {len(tests)} passed")
    return 1 if failed else 0
