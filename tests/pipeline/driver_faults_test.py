"""scripts/adapt and scripts/hyperthermia under faults and hostile input, as a user meets them:
they own only what they write (an input inside OUTDIR, a user's file of a published name, a failed
run), refuse a second concurrent run, stop their stage on SIGTERM and resume after SIGTERM or
SIGKILL to a clean run's bytes, resume a copied folder, rerun a solve whose initial solution
changed, show every warning even with -q and list it in report.json, survive non-UTF-8 input,
refuse NaN options, plug in any solver by command (and refuse a broken one without touching the
earlier results), never report a blown-up solution as converged, search the steady power whatever
the problem's time block says, and take the paper's method in one word.

Usage: driver_faults_test.py SOURCE_DIR BIN_DIR SCRATCH_DIR [unittest args]
"""
import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

SOURCE, BIN, SCRATCH = (os.path.abspath(a) for a in sys.argv[1:4])
del sys.argv[1:4]
ADAPT = os.path.join(SOURCE, "scripts", "adapt")
HYPERTHERMIA = os.path.join(SOURCE, "scripts", "hyperthermia")
# ../shared/cases beside the repository (OFFSETMESH_SHARED_CASES overrides); a missing case fails.
CASES = os.environ.get("OFFSETMESH_SHARED_CASES", os.path.join(os.path.dirname(SOURCE), "shared", "cases"))
SMALL = os.path.join(CASES, "polygon-archive", "mapbox-building.json")
BLADE = os.path.join(SOURCE, "data", "blade", "problem.json")
HYPER = os.path.join(SOURCE, "data", "hyperthermia", "problem.json")
ENV = dict(os.environ, OFFSETMESH_BIN=BIN)
FEM2D = os.path.join(BIN, "fem2d")


def scratch(name):
    path = os.path.join(SCRATCH, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def run(script, *args, cwd=None):
    p = subprocess.run([sys.executable, script] + [str(a) for a in args], env=ENV, cwd=cwd,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode, p.stderr.decode("utf-8", errors="replace")


def adapt(*args, cwd=None):
    return run(ADAPT, *args, cwd=cwd)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def temperatures(path):
    """The steps of a solution file (its "grid" path names the folder it was solved in)."""
    with open(path, encoding="utf-8") as f:
        return json.load(f)["steps"]


def report(folder):
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        return json.load(f)


def write_solver(folder, name, body):
    """A solver script following docs/solver-stage.md: argv = GRID SYSTEM -o SOLUTION [--vtu VTU]."""
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as f:
        f.write("#!" + sys.executable + "\nimport json, os, subprocess, sys, time\n"
                f"FEM2D = {FEM2D!r}\n"
                "grid, system, solution = sys.argv[1], sys.argv[2], sys.argv[sys.argv.index('-o') + 1]\n" + body)
    os.chmod(path, 0o755)
    return path


FEM2D_PASS = "rc = subprocess.call([FEM2D] + sys.argv[1:])\nif rc: sys.exit(rc)\n"


def lock_is_free(folder):
    fd = os.open(os.path.join(folder, ".offsetmesh-lock"), os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except OSError:
        return False
    finally:
        os.close(fd)


def wait_for(predicate, seconds=60):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:
        return f.read().split()[2] != "Z"


class Ownership(unittest.TestCase):
    def test_input_inside_outdir_is_refused_and_kept(self):
        w = scratch("own-input")
        shutil.copy(SMALL, os.path.join(w, "mesh.json"))
        before = read(os.path.join(w, "mesh.json"))
        status, err = adapt(os.path.join(w, "mesh.json"), "-o", w)
        self.assertEqual(status, 1, err)
        self.assertIn("inside the output folder", err)
        self.assertEqual(read(os.path.join(w, "mesh.json")), before)
        status, err = adapt("mesh.json", "-o", ".", cwd=w)
        self.assertEqual(status, 1, err)
        self.assertEqual(read(os.path.join(w, "mesh.json")), before)
        self.assertEqual(sorted(os.listdir(w)), ["mesh.json"], "nothing may be written into a refused OUTDIR")

    def test_user_files_of_published_names_are_refused_and_kept(self):
        w = scratch("own-foreign")
        with open(os.path.join(w, "mesh.msh"), "w") as f:
            f.write("the user's own mesh\n")
        os.makedirs(os.path.join(w, "iter-2"))
        status, err = adapt(SMALL, "-o", w, "--boundary-resolution", 30)
        self.assertEqual(status, 1, err)
        self.assertIn("not written by a run of adapt", err)
        self.assertEqual(read(os.path.join(w, "mesh.msh")), b"the user's own mesh\n")
        self.assertTrue(os.path.isdir(os.path.join(w, "iter-2")))

    def test_user_files_of_exports_not_asked_for_are_left_alone(self):
        # Only the names this run publishes must be free: a user's mesh.mesh does not block a run
        # that writes no medit export, and is neither touched nor listed; asked for, it is refused.
        w = scratch("own-unasked")
        with open(os.path.join(w, "mesh.mesh"), "w") as f:
            f.write("the user's own medit mesh\n")
        status, err = adapt(SMALL, "-o", w, "--boundary-resolution", 30, "--exports", "msh")
        self.assertEqual(status, 0, err)
        self.assertEqual(read(os.path.join(w, "mesh.mesh")), b"the user's own medit mesh\n")
        self.assertNotIn("mesh.mesh", report(w)["outputs"])
        status, err = adapt(SMALL, "-o", w, "--boundary-resolution", 30, "--exports", "msh,medit")
        self.assertEqual(status, 1, err)
        self.assertIn("mesh.mesh already there and not written by a run of adapt", err)
        self.assertEqual(read(os.path.join(w, "mesh.mesh")), b"the user's own medit mesh\n")

    def test_manifest_lists_what_was_written_and_failed_runs_keep_earlier_results(self):
        w = scratch("own-manifest")
        status, err = adapt(SMALL, "-o", w, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        r = report(w)
        with open(os.path.join(w, ".offsetmesh-manifest.json")) as f:
            manifest = json.load(f)
        for name in r["outputs"]:
            self.assertTrue(os.path.isfile(os.path.join(w, name)), name)
            self.assertIn(name, manifest["entries"])
        self.assertEqual(r["manifest"], ".offsetmesh-manifest.json")
        for entry in os.listdir(w):
            if entry not in (".offsetmesh-manifest.json", ".offsetmesh-lock"):
                self.assertIn(entry, manifest["entries"], f"{entry} written but not in the manifest")
        mesh, rep = read(os.path.join(w, "mesh.msh")), read(os.path.join(w, "report.json"))
        status, err = adapt(os.path.join(w, "..", "no-such.poly"), "-o", w)
        self.assertEqual(status, 1)
        bad = os.path.join(SCRATCH, "own-manifest.bowtie.json")
        with open(bad, "w") as f:
            f.write("[[[0,0],[10,10],[10,0],[0,10]]]\n")
        status, err = adapt(bad, "-o", w)
        self.assertEqual(status, 1, err)
        self.assertIn("data_input", err)
        self.assertEqual(read(os.path.join(w, "mesh.msh")), mesh, "a failed run changed the earlier results")
        self.assertEqual(read(os.path.join(w, "report.json")), rep)

    def test_hyperthermia_keeps_folders_it_did_not_write(self):
        w = scratch("own-hyper")
        os.makedirs(os.path.join(w, "transient"))
        os.makedirs(os.path.join(w, "iter-9"))
        with open(os.path.join(w, "transient", "mine.txt"), "w") as f:
            f.write("mine\n")
        status, err = run(HYPERTHERMIA, HYPER, "-o", w, "--boundary-resolution", 30, "--max-iterations", 1, "-q")
        self.assertEqual(status, 1, err)
        self.assertIn("transient", err)
        self.assertTrue(os.path.isfile(os.path.join(w, "transient", "mine.txt")))
        status, err = run(HYPERTHERMIA, os.path.join(w, "missing.json"), "-o", w)
        self.assertEqual(status, 1)
        self.assertTrue(os.path.isdir(os.path.join(w, "iter-9")))


class Concurrency(unittest.TestCase):
    def test_second_run_is_refused(self):
        w = scratch("lock")
        fd = os.open(os.path.join(w, ".offsetmesh-lock"), os.O_RDWR | os.O_CREAT)
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            status, err = adapt(SMALL, "-o", w, "--boundary-resolution", 30)
        finally:
            os.close(fd)
        self.assertEqual(status, 1, err)
        self.assertIn("in use by another run", err)
        self.assertFalse(os.path.exists(os.path.join(w, "iter-1")))

    def _slow_solver(self, w):
        marker = os.path.join(w, "solver.pid")
        return marker, write_solver(w, "slow_solver.py",
                                    f"open({marker!r}, 'w').write(str(os.getpid()))\ntime.sleep(60)\n" + FEM2D_PASS)

    _clean_done = False  # the clean reference run, once per process (never an earlier build's)

    def _clean(self):
        clean = os.path.join(SCRATCH, "signals-clean")
        if not Concurrency._clean_done:
            scratch("signals-clean")
            Concurrency._clean_done = True
            status, err = adapt(BLADE, "-o", clean, "--max-iterations", 1, "--boundary-resolution", 30)
            self.assertEqual(status, 0, err)
        return clean

    def _check_resumes(self, out):
        clean = self._clean()
        status, err = adapt(BLADE, "-o", out, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        self.assertIn("up to date", err)
        for name in ("mesh.msh", "grid.json"):
            self.assertEqual(read(os.path.join(out, name)), read(os.path.join(clean, name)), name)
        self.assertTrue(temperatures(os.path.join(out, "solution.json")) == temperatures(os.path.join(clean, "solution.json")))
        a, b = report(out), report(clean)
        self.assertEqual([e["nodes"] for e in a["iterations"]], [e["nodes"] for e in b["iterations"]])

    def test_sigterm_mid_stage_stops_the_stage_and_resumes(self):
        w = scratch("sigterm")
        out = os.path.join(w, "out")
        marker, solver = self._slow_solver(w)
        p = subprocess.Popen([sys.executable, ADAPT, BLADE, "-o", out, "--max-iterations", "1", "--boundary-resolution",
                              "30", "--solver", solver], env=ENV, stderr=subprocess.PIPE)
        self.assertTrue(wait_for(lambda: os.path.isfile(marker) and os.path.getsize(marker) > 0))
        pid = int(read(marker))
        p.send_signal(signal.SIGTERM)
        err = p.communicate(timeout=30)[1].decode()
        self.assertEqual(p.returncode, 128 + signal.SIGTERM, err)
        self.assertIn("interrupted", err)
        self.assertTrue(wait_for(lambda: not alive(pid), 10), "the running stage outlived the driver")
        self.assertFalse(os.path.exists(os.path.join(out, "iter-1", ".stamps", "solver.json")))
        self._check_resumes(out)

    def test_sigkill_at_a_stage_boundary_and_mid_stage_resumes(self):
        w = scratch("sigkill")
        out = os.path.join(w, "out")
        p = subprocess.Popen([sys.executable, ADAPT, BLADE, "-o", out, "--max-iterations", "1",
                              "--boundary-resolution", "30"], env=ENV, stderr=subprocess.DEVNULL)
        self.assertTrue(wait_for(lambda: os.path.isfile(os.path.join(out, "iter-1", ".stamps", "data_input.json"))))
        p.kill()
        p.wait()
        self.assertTrue(wait_for(lambda: lock_is_free(out)))
        self._check_resumes(out)
        out2 = os.path.join(w, "out2")
        marker, solver = self._slow_solver(w)
        p = subprocess.Popen([sys.executable, ADAPT, BLADE, "-o", out2, "--max-iterations", "1",
                              "--boundary-resolution", "30", "--solver", solver], env=ENV, stderr=subprocess.DEVNULL)
        self.assertTrue(wait_for(lambda: os.path.isfile(marker) and os.path.getsize(marker) > 0))
        p.kill()
        p.wait()
        # The orphaned stage still holds OUTDIR's lock: a new run is refused until it ends.
        status, err = adapt(BLADE, "-o", out2, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 1, err)
        self.assertIn("in use", err)
        os.kill(int(read(marker)), signal.SIGKILL)
        self.assertTrue(wait_for(lambda: lock_is_free(out2)))
        self._check_resumes(out2)


class Resume(unittest.TestCase):
    def test_copied_folder_and_another_spelling_resume(self):
        w = scratch("resume-copy")
        a = os.path.join(w, "a")
        status, err = adapt(SMALL, "-o", a, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        shutil.copytree(a, os.path.join(w, "b"), symlinks=True)
        status, err = adapt(os.path.relpath(SMALL, w), "-o", "b", "--boundary-resolution", 30, "-v", cwd=w)
        self.assertEqual(status, 0, err)
        for stage in ("data_input", "pre_process", "post_process"):
            self.assertIn(f"{stage}: up to date, skipped", err)
        self.assertEqual(read(os.path.join(a, "mesh.msh")), read(os.path.join(w, "b", "mesh.msh")))

    def test_changed_initial_solution_reruns_the_solve(self):
        w = scratch("resume-initial")
        first = os.path.join(w, "first")
        status, err = adapt(BLADE, "-o", first, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        initial = os.path.join(w, "initial.json")
        shutil.copy(os.path.join(first, "solution.json"), initial)
        with open(BLADE, encoding="utf-8") as f:
            problem = json.load(f)
        problem["time"] = {"mode": "transient", "theta": 1, "dt": 0.01, "steps": 2, "initial_solution": initial}
        path = os.path.join(w, "problem.json")
        with open(path, "w") as f:
            json.dump(problem, f)
        out = os.path.join(w, "out")
        status, err = adapt(path, "-o", out, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        solution = temperatures(os.path.join(out, "solution.json"))
        with open(initial, encoding="utf-8") as f:
            sol = json.load(f)
        sol["steps"][-1]["T"] = [2 * t + 1 for t in sol["steps"][-1]["T"]]
        with open(initial, "w") as f:
            json.dump(sol, f)
        status, err = adapt(path, "-o", out, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        self.assertNotIn("solver (fem2d): up to date", err)
        self.assertFalse(temperatures(os.path.join(out, "solution.json")) == solution, "the stale solve was kept")


class Messages(unittest.TestCase):
    def test_stage_warnings_reach_the_user_under_q_and_report(self):
        w = scratch("warnings")
        solver = write_solver(w, "warn.py", FEM2D_PASS + "print('[mysolver] warning: a test warning', file=sys.stderr)\n")
        status, err = adapt(BLADE, "-o", os.path.join(w, "out"), "--max-iterations", 1, "--boundary-resolution", 30,
                            "--solver", solver, "-q")
        self.assertEqual(status, 0, err)
        self.assertIn("a test warning", err)
        r = report(os.path.join(w, "out"))
        found = [x for x in r["warnings"] if "a test warning" in x["message"]]
        self.assertEqual(len(found), 1, r["warnings"])
        self.assertEqual(found[0]["iteration"], 1)
        self.assertIn("solver", found[0]["stage"])
        # Unconverged at --max-iterations: exit 0, a warning, converged false.
        self.assertFalse(r["converged"])
        self.assertIn("not converged after --max-iterations 1", err)

    def test_a_pre_process_warning_reaches_the_user_under_q(self):
        w = scratch("warning-seed")
        with open(os.path.join(SOURCE, "data", "plate", "problem.json"), encoding="utf-8") as f:
            problem = json.load(f)
        problem["regions"] = [{"name": "outside", "material": "steel", "seed": [500, 500]}]
        problem.setdefault("materials", {"steel": {"k": 1, "c": 1}})
        path = os.path.join(w, "problem.json")
        with open(path, "w") as f:
            json.dump(problem, f)
        status, err = adapt(path, "-o", os.path.join(w, "out"), "--boundary-resolution", 20, "-q")
        self.assertEqual(status, 0, err)
        self.assertIn("lies outside every loop", err)
        self.assertTrue(any(x["stage"] == "pre_process" and "outside every loop" in x["message"]
                            for x in report(os.path.join(w, "out"))["warnings"]))

    def test_non_utf8_input_and_output_give_a_message_not_a_traceback(self):
        w = scratch("latin1")
        with open(SMALL, "rb") as f:
            text = f.read()
        latin = os.path.join(w, "latin1.json")
        with open(latin, "wb") as f:
            f.write(b'{"title": "Temp\xe9rature", ' + text.lstrip()[1:] if text.lstrip().startswith(b"{") else
                    b"[\xe9" + text)
        for script in (ADAPT, HYPERTHERMIA):
            status, err = run(script, latin, "-o", os.path.join(w, os.path.basename(script)))
            self.assertIn(status, (0, 1), err)
            self.assertNotIn("Traceback", err)
        solver = write_solver(w, "bad_bytes.py", "sys.stderr.buffer.write(b'fails: \\xff\\xfe bytes\\n'); sys.exit(1)\n")
        status, err = adapt(BLADE, "-o", os.path.join(w, "out"), "--max-iterations", 1, "--solver", solver)
        self.assertEqual(status, 1, err)
        self.assertNotIn("Traceback", err)
        self.assertIn("fails:", err)

    def test_nan_and_inf_options_are_usage_errors(self):
        w = scratch("nan")
        for value in ("nan", "inf", "-inf", "NaN"):
            status, err = adapt(SMALL, "-o", w, "--tolerance", value)
            self.assertEqual(status, 2, value + err)
            status, err = run(HYPERTHERMIA, HYPER, "-o", w, "--dt", value)
            self.assertEqual(status, 2, value + err)
        self.assertEqual(os.listdir(w), [])


class Solvers(unittest.TestCase):
    def test_any_solver_by_command(self):
        w = scratch("solver-cmd")
        solver = write_solver(w, "passthrough.py", FEM2D_PASS)
        out = os.path.join(w, "out")
        status, err = adapt(BLADE, "-o", out, "--max-iterations", 2, "--boundary-resolution", 30,
                            "--solver", f"{sys.executable} {solver}")
        self.assertEqual(status, 0, err)
        r = report(out)
        self.assertEqual(r["solver"], f"{sys.executable} {solver}")
        self.assertEqual(r["solver_command"], [sys.executable, solver])
        ref = os.path.join(w, "ref")
        status, err = adapt(BLADE, "-o", ref, "--max-iterations", 2, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        self.assertTrue(temperatures(os.path.join(out, "solution.json")) == temperatures(os.path.join(ref, "solution.json")))

        good = {n: read(os.path.join(out, n)) for n in ("mesh.msh", "report.json", "solution.json")}
        bad_solvers = {
            "missing": (os.path.join(w, "no-such-solver"), "no such file"),
            "fails": (write_solver(w, "fails.py", "print('cannot solve: singular', file=sys.stderr); sys.exit(1)\n"),
                      "cannot solve: singular"),
            "other grid": (write_solver(w, "other.py", FEM2D_PASS + "s = json.load(open(solution))\n"
                                        "s['node_count'] -= 1; s['steps'][0]['T'].pop()\n"
                                        "json.dump(s, open(solution, 'w'))\n"), "another grid"),
            "blow-up": (write_solver(w, "blowup.py", FEM2D_PASS + "s = json.load(open(solution))\n"
                                     "s['steps'][0]['T'][3] = 1e132\njson.dump(s, open(solution, 'w'))\n"), "blew up"),
        }
        for what, (cmd, message) in bad_solvers.items():
            status, err = adapt(BLADE, "-o", out, "--max-iterations", 2, "--boundary-resolution", 30, "--solver", cmd)
            self.assertEqual(status, 1, what + err)
            self.assertIn(message, err, what)
            for n, data in good.items():
                self.assertEqual(read(os.path.join(out, n)), data, f"{what}: {n} changed")


    def test_a_solver_writing_in_place_never_changes_the_published_results(self):
        """The final results are hard links to the iteration's files: a failing solver that writes
        its outputs in place (open 'w') must not reach the published ones through the link."""
        w = scratch("solver-in-place")
        out = os.path.join(w, "out")
        status, err = adapt(BLADE, "-o", out, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        self.assertEqual(os.stat(os.path.join(out, "solution.json")).st_ino,
                         os.stat(os.path.join(out, "iter-1", "solution.json")).st_ino, "published by a link")
        good = {n: read(os.path.join(out, n)) for n in ("solution.json", "solution.vtu", "grid.json", "report.json")}
        scribbler = write_solver(w, "scribbles.py", "for p in (solution, sys.argv[sys.argv.index('--vtu') + 1]):\n"
                                 "    open(p, 'w').write('half a solution')\nsys.exit(1)\n")
        status, err = adapt(BLADE, "-o", out, "--max-iterations", 1, "--boundary-resolution", 30, "--solver", scribbler)
        self.assertEqual(status, 1, err)
        for n, data in good.items():
            self.assertEqual(read(os.path.join(out, n)), data, f"{n}: changed by a failing solver")


class Physics(unittest.TestCase):
    def test_an_unstable_explicit_solve_is_an_error_not_converged(self):
        w = scratch("unstable")
        with open(BLADE, encoding="utf-8") as f:
            problem = json.load(f)
        # theta 0 with a step far above the stable one: the field grows by orders of magnitude a step.
        problem["time"] = {"mode": "transient", "theta": 0, "dt": 0.05, "steps": 40}
        path = os.path.join(w, "problem.json")
        with open(path, "w") as f:
            json.dump(problem, f)
        status, err = adapt(path, "-o", os.path.join(w, "out"), "--max-iterations", 2)
        self.assertEqual(status, 1, err)
        self.assertTrue("blew up" in err or "not finite" in err or "unstable" in err, err)
        self.assertFalse(os.path.exists(os.path.join(w, "out", "report.json")))


class Hyperthermia(unittest.TestCase):
    def test_power_search_is_steady_whatever_the_time_block(self):
        w = scratch("hyper-time")
        with open(HYPER, encoding="utf-8") as f:
            problem = json.load(f)
        problem["time"] = {"mode": "transient", "theta": 1, "dt": 0.01, "steps": 3}
        path = os.path.join(w, "problem.json")
        with open(path, "w") as f:
            json.dump(problem, f)
        args = ["--boundary-resolution", 30, "--max-iterations", 1, "--no-transient", "-q"]
        status, err = run(HYPERTHERMIA, HYPER, "-o", os.path.join(w, "steady"), *args)
        self.assertEqual(status, 0, err)
        status, err = run(HYPERTHERMIA, path, "-o", os.path.join(w, "timed"), *args)
        self.assertEqual(status, 0, err)
        a, b = report(os.path.join(w, "steady")), report(os.path.join(w, "timed"))
        self.assertAlmostEqual(a["factor"], b["factor"], delta=1e-9 * a["factor"])
        self.assertTrue(b["feasible"])

    def test_hyperthermia_with_a_solver_command_and_the_paper_method(self):
        w = scratch("hyper-solver")
        solver = write_solver(w, "passthrough.py", FEM2D_PASS)
        args = ["--boundary-resolution", 30, "--max-iterations", 1, "--dt", "0.05", "-q"]
        status, err = run(HYPERTHERMIA, HYPER, "-o", os.path.join(w, "fem2d"), *args)
        self.assertEqual(status, 0, err)
        status, err = run(HYPERTHERMIA, HYPER, "-o", os.path.join(w, "cmd"), "--solver", solver, *args)
        self.assertEqual(status, 0, err)
        a, b = report(os.path.join(w, "fem2d")), report(os.path.join(w, "cmd"))
        self.assertEqual(a["factor"], b["factor"])
        self.assertEqual(a["transient"]["time_to_band"], b["transient"]["time_to_band"])
        self.assertEqual(b["solver_command"], [solver])
        status, err = run(HYPERTHERMIA, HYPER, "-o", os.path.join(w, "paper"), "--method", "paper", *args)
        self.assertEqual(status, 0, err)
        self.assertEqual(report(os.path.join(w, "paper"))["method"], "paper")
        status, err = run(HYPERTHERMIA, HYPER, "-o", os.path.join(w, "x"), "--method", "paper", "--boundary-grading", "on")
        self.assertEqual(status, 2, err)


class Method(unittest.TestCase):
    def test_paper_method_in_one_word(self):
        w = scratch("method")
        status, err = adapt(SMALL, "-o", os.path.join(w, "paper"), "--boundary-resolution", 30, "--method", "paper", "-v")
        self.assertEqual(status, 0, err)
        for flag in ("--placement paper", "--quality paper", "--boundary-grading off", "--gap-spacings 1"):
            self.assertIn(flag, err)
        r = report(os.path.join(w, "paper"))
        self.assertEqual((r["method"], r["boundary"]), ("paper", "fixed"))
        status, err = adapt(SMALL, "-o", os.path.join(w, "default"), "--boundary-resolution", 30)
        self.assertEqual(report(os.path.join(w, "default"))["method"], "default")
        self.assertNotEqual(read(os.path.join(w, "paper", "mesh.msh")), read(os.path.join(w, "default", "mesh.msh")))
        for contradiction in (["--placement", "staggered"], ["--boundary", "adaptive"]):
            status, err = adapt(SMALL, "-o", os.path.join(w, "x"), "--method", "paper", *contradiction)
            self.assertEqual(status, 2, err)
            self.assertIn("contradicts --method paper", err)

    def test_assess_exits_zero_when_not_converged(self):
        w = scratch("assess-exit")
        status, err = adapt(BLADE, "-o", w, "--max-iterations", 1, "--boundary-resolution", 30)
        self.assertEqual(status, 0, err)
        it = os.path.join(w, "iter-1")
        p = subprocess.run([os.path.join(BIN, "assess"), os.path.join(it, "grid.json"), os.path.join(it, "solution.json"),
                            os.path.join(it, "system.json"), "-o", os.path.join(SCRATCH, "assess-exit-by-hand")],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(json.loads(p.stdout.decode().strip().splitlines()[-1])["converged"])


if __name__ == "__main__":
    if not os.path.isfile(SMALL):
        sys.exit(f"{SMALL}: the external test case is missing (../shared/cases beside the repository)")
    os.makedirs(SCRATCH, exist_ok=True)
    unittest.main()
