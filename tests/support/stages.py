"""Helpers for the Python tests: run the offsetmesh stages by hand and read their files.

    import stages
    s = stages.Stages(bin_dir, source_dir)
    s.mesh(problem, work)                  # data_input, pre_process, mesh2d per region, post_process
    s.run([s.tool("fem2d"), ...])          # a command; stops the test with its output on failure
    stages.temperatures(path)              # steps[0].T of a solution file (either encoding)
    stages.relative_difference(a, b)       # max |a - b| / max |b|
    stages.fresh_folder(path)              # PATH emptied for one test case

Python 3 standard library only; the stage files are read with formats/stage_file.py.
"""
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
        import json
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
