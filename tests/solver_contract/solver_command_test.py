#!/usr/bin/env python3
"""An outside solver plugs into the drivers by `--solver CMD` alone: scripts/adapt on the blade and
scripts/hyperthermia on the pelvic section, both run with `--solver "python3
tests/solver_contract/spec_solver.py"` (written from docs/solver-stage.md only), name that command
in report.json and solve the first iteration's grid as fem2d does (temperature and gradient to
1e-10 relative). A hyperthermia run whose solver does not exist, exits non-zero or writes a
solution for another grid exits 1 with a message saying so and leaves the earlier outputs as they
were (scripts/adapt's own faults are in tests/pipeline/driver_faults_test.py).

    solver_command_test.py BIN_DIR SOURCE_DIR SCRATCH_DIR [unittest args]
"""
import json
import os
import shutil
import subprocess
import sys
import unittest

BIN, SOURCE, SCRATCH = (os.path.abspath(a) for a in sys.argv[1:4])
del sys.argv[1:4]
sys.path.insert(0, os.path.join(SOURCE, "formats"))
import stage_file  # noqa: E402

TOLERANCE = 1e-10
SPEC = "python3 tests/solver_contract/spec_solver.py"  # as docs/solver-stage.md shows it, from the source root
ADAPT = os.path.join(SOURCE, "scripts", "adapt")
HYPERTHERMIA = os.path.join(SOURCE, "scripts", "hyperthermia")
BLADE = os.path.join(SOURCE, "data", "blade", "problem.json")
HYPER = os.path.join(SOURCE, "data", "hyperthermia", "problem.json")
FEM2D = os.path.join(BIN, "fem2d")
ENV = dict(os.environ, OFFSETMESH_BIN=BIN)
HYPER_ARGS = ["--max-iterations", "2", "--no-transient", "-q"]


def scratch(name):
    path = os.path.join(SCRATCH, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def run(argv):
    p = subprocess.run(argv, cwd=SOURCE, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stderr


def report(folder):
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        return json.load(f)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def relative(a, b):
    assert len(a) == len(b), (len(a), len(b))
    scale = max(abs(v) for v in b)
    return max(abs(x - y) for x, y in zip(a, b)) / scale


class SpecSolverByCommand(unittest.TestCase):
    def assert_names_the_command(self, r):
        self.assertEqual(r["solver"], SPEC)
        self.assertEqual(os.path.basename(r["solver_command"][0]).split(".")[0], "python3", r["solver_command"])
        self.assertEqual(r["solver_command"][1:], ["tests/solver_contract/spec_solver.py"])

    def assert_agrees_with_fem2d(self, what, grid, system, solution):
        """fem2d on GRID + SYSTEM against the spec solver's SOLUTION, written by the driver."""
        ref = solution + ".fem2d.json"
        p = subprocess.run([FEM2D, grid, system, "-o", ref], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("warning", p.stderr, f"{what}: fem2d warns on the driver's files")
        got, want = stage_file.load(solution, as_numpy=False), stage_file.load(ref, as_numpy=False)
        self.assertEqual(got.get("solver"), "spec_solver", f"{what}: {solution} was not written by the spec solver")
        self.assertEqual(got["node_count"], want["node_count"])
        dT = relative(got["steps"][0]["T"], want["steps"][0]["T"])
        flat = lambda g: [c for p in g for c in p]  # noqa: E731
        dg = relative(flat(got["steps"][0]["grad"]), flat(want["steps"][0]["grad"]))
        print(f"\n  {what}: {want['node_count']} nodes, relative difference to fem2d: T {dT:.2e}, grad {dg:.2e}",
              file=sys.stderr)
        self.assertLess(dT, TOLERANCE, what)
        self.assertLess(dg, TOLERANCE, what)

    def test_adapt_on_the_blade(self):
        out = os.path.join(scratch("adapt-blade"), "out")
        status, err = run([sys.executable, ADAPT, BLADE, "-o", out, "--solver", SPEC, "-q"])
        self.assertEqual(status, 0, err)
        r = report(out)
        self.assert_names_the_command(r)
        self.assertTrue(r["converged"], "the blade converges with fem2d; so it must with an equal solver")
        it = os.path.join(out, "iter-1")
        self.assert_agrees_with_fem2d("blade, iteration 1", os.path.join(it, "grid.json"),
                                      os.path.join(it, "system.json"), os.path.join(it, "solution.json"))

    def test_hyperthermia_on_the_section(self):
        out = os.path.join(scratch("hyperthermia"), "out")
        status, err = run([sys.executable, HYPERTHERMIA, HYPER, "-o", out, "--solver", SPEC] + HYPER_ARGS)
        self.assertEqual(status, 0, err)
        r = report(out)
        self.assert_names_the_command(r)
        self.assertTrue(r["feasible"], r)
        self.assertEqual(r["warnings"], [], "the example runs without warnings")
        it = os.path.join(out, "iter-1")
        grid = os.path.join(it, "grid.json")
        # The unit-strength solve (s = 1) and the solve at the factor: the sources are scaled in the
        # system file the solver is given, so fem2d on that same file must give the same field.
        self.assert_agrees_with_fem2d("hyperthermia, iteration 1, s = 1", grid, os.path.join(it, "system-steady.json"),
                                      os.path.join(it, "solution-unit.json"))
        self.assert_agrees_with_fem2d("hyperthermia, iteration 1, s = factor", grid,
                                      os.path.join(it, "system-factor.json"), os.path.join(it, "solution.json"))

    def test_hyperthermia_refuses_a_broken_solver_and_keeps_the_earlier_results(self):
        w = scratch("hyperthermia-faults")
        out = os.path.join(w, "out")
        status, err = run([sys.executable, HYPERTHERMIA, HYPER, "-o", out, "--boundary-resolution", "40", "--solver", SPEC]
                          + HYPER_ARGS)
        self.assertEqual(status, 0, err)
        good = {n: read(os.path.join(out, n)) for n in ("mesh.msh", "report.json", "solution.json")}
        spec = os.path.join(SOURCE, "tests", "solver_contract", "spec_solver.py")
        fails = os.path.join(w, "fails.py")
        with open(fails, "w") as f:
            f.write("import sys\nprint('cannot solve: singular', file=sys.stderr)\nsys.exit(1)\n")
        other = os.path.join(w, "other.py")  # solves, then drops the last node: a solution for another grid
        with open(other, "w") as f:
            f.write("import json, subprocess, sys\n"
                    f"rc = subprocess.call([sys.executable, {spec!r}] + sys.argv[1:])\n"
                    "if rc: sys.exit(rc)\n"
                    "path = sys.argv[sys.argv.index('-o') + 1]\n"
                    "s = json.load(open(path))\n"
                    "s['node_count'] -= 1\n"
                    "for key in ('T', 'grad'): s['steps'][0][key].pop()\n"
                    "json.dump(s, open(path, 'w'))\n")
        for what, cmd, message in (("missing", os.path.join(w, "no-such-solver"), "no such file"),
                                   ("fails", f"python3 {fails}", "cannot solve: singular"),
                                   ("other grid", f"python3 {other}", "another grid")):
            status, err = run([sys.executable, HYPERTHERMIA, HYPER, "-o", out, "--boundary-resolution", "40",
                               "--solver", cmd] + HYPER_ARGS)
            self.assertEqual(status, 1, f"{what}: {err}")
            self.assertIn(message, err, what)
            self.assertNotIn("Traceback", err, what)
            for n, data in good.items():
                self.assertEqual(read(os.path.join(out, n)), data, f"{what}: {n} changed")


if __name__ == "__main__":
    for path in (BLADE, HYPER, FEM2D):
        if not os.path.exists(path):
            sys.exit(f"{path}: missing (scripts/build builds fem2d)")
    os.makedirs(SCRATCH, exist_ok=True)
    unittest.main()
