#!/usr/bin/env python3
"""Physics resolution 0 is geometry only (formats/problem.md, data/blade/README.md), also for a
problem with boundary conditions: scripts/adapt and make's loop mesh once, solve nothing, publish
no solution (not even an earlier physics run's left in the same folder), and give iteration 1's
mesh of the physics run; an option of the solve-and-assess loop is then reported as having no
effect.

    geometry_only_test.py SOURCE_DIR BIN_DIR SCRATCH_DIR [unittest args]
"""
import json
import os
import shutil
import subprocess
import sys
import unittest

SOURCE, BIN, SCRATCH = (os.path.abspath(a) for a in sys.argv[1:4])
del sys.argv[1:4]
ADAPT = os.path.join(SOURCE, "scripts", "adapt")
MAKEFILE = os.path.join(SOURCE, "Makefile.pipeline")
BLADE = os.path.join(SOURCE, "data", "blade", "problem.json")
ENV = dict(os.environ, OFFSETMESH_BIN=BIN)
SOLVED = ("solution.json", "solution.vtu", "contours.png", "density.png")


def scratch(name):
    path = os.path.join(SCRATCH, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def run(argv):
    p = subprocess.run(argv, cwd=SOURCE, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout + p.stderr


def adapt(*args):
    return run([sys.executable, ADAPT, BLADE] + [str(a) for a in args])


def read(path):
    with open(path, "rb") as f:
        return f.read()


def report(folder):
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        return json.load(f)


class GeometryOnly(unittest.TestCase):
    def assert_geometry_only(self, out):
        for name in SOLVED:
            self.assertFalse(os.path.exists(os.path.join(out, name)), f"{out}/{name}: published by a geometry-only run")
            self.assertFalse(os.path.exists(os.path.join(out, "iter-1", name)), f"{out}/iter-1/{name}: left over")
        self.assertFalse(os.path.exists(os.path.join(out, "iter-2")))

    def test_adapt_with_boundary_conditions(self):
        with open(BLADE, encoding="utf-8") as f:
            self.assertTrue(json.load(f)["boundary_conditions"], "the blade has boundary conditions")
        w = scratch("adapt")
        physics, geometry = os.path.join(w, "physics"), os.path.join(w, "geometry")
        status, out = adapt("-o", physics, "-q")
        self.assertEqual(status, 0, out)
        status, out = adapt("-o", geometry, "--physics-resolution", 0)
        self.assertEqual(status, 0, out)
        self.assertIn("geometry only", out)
        r = report(geometry)
        self.assertEqual((r["physics"], r["converged"], r["final_iteration"]), (False, True, 1))
        self.assertIsNone(r.get("solver"))
        self.assertEqual(r["warnings"], [])
        self.assert_geometry_only(geometry)
        # (an intermediate iteration writes no exports: its grid is the mesh)
        self.assertEqual(read(os.path.join(geometry, "grid.json")), read(os.path.join(physics, "iter-1", "grid.json")))

        # The physics run's folder, rerun geometry only: its solution and later iterations go.
        status, out = adapt("-o", physics, "--physics-resolution", 0, "-q")
        self.assertEqual(status, 0, out)
        self.assertEqual(report(physics)["outputs"], report(geometry)["outputs"])
        self.assert_geometry_only(physics)
        self.assertEqual(read(os.path.join(physics, "mesh.msh")), read(os.path.join(geometry, "mesh.msh")))

        # A loop option has no effect without physics: a warning names it (kept in report.json).
        status, out = adapt("-o", os.path.join(w, "zz"), "--physics-resolution", 0, "--criterion", "zz",
                            "--target-nodes", 2000, "-q")
        self.assertEqual(status, 0, out)
        self.assertIn("--criterion, --target-nodes: no effect", out)
        self.assertEqual(len(report(os.path.join(w, "zz"))["warnings"]), 1)

    def test_make_loop(self):
        w = scratch("make")
        make = ["make", "--no-print-directory", "-f", MAKEFILE, f"BIN={BIN}", "adapt", f"PROBLEM={BLADE}"]
        status, out = run(make + [f"OUT={w}/loop"])
        self.assertEqual(status, 0, out)
        self.assertTrue(os.path.exists(os.path.join(w, "loop", "solution.json")))
        status, out = run(make + [f"OUT={w}/loop", "PHYSICS_RESOLUTION=0"])
        self.assertEqual(status, 0, out)
        with open(os.path.join(w, "loop", "verdict.json"), encoding="utf-8") as f:
            v = json.load(f)
        self.assertEqual((v["physics"], v["converged"], v["final_iteration"]), (False, True, 1))
        self.assert_geometry_only(os.path.join(w, "loop"))
        status, out = adapt("-o", os.path.join(w, "adapt"), "--physics-resolution", 0, "-q")
        self.assertEqual(status, 0, out)
        self.assertEqual(read(os.path.join(w, "loop", "mesh.msh")), read(os.path.join(w, "adapt", "mesh.msh")))


if __name__ == "__main__":
    if not os.path.isfile(os.path.join(BIN, "mesh2d")):
        sys.exit(f"{BIN}/mesh2d: not built (scripts/build)")
    os.makedirs(SCRATCH, exist_ok=True)
    unittest.main()
