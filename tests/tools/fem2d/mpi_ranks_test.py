#!/usr/bin/env python3
"""fem2d on two MPI ranks (mpirun -np 2, the system's rows split between them, hypre's distributed
BoomerAMG-PCG) writes the one-rank solution to 1e-9 relative in max norm: on the blade (Dirichlet,
Robin) and on the plate with physics of every kind (Robin, Neumann and Dirichlet expressions,
perfusion, area, disc and point sources). Refused on two ranks with exit 2 and no file: a transient
run and --solver direct. A rank killed mid-run (SIGKILL, OFFSETMESH_FEM2D_KILL_RANK) fails the run
with the launcher's message naming the rank, and no solution file is written. scripts/adapt
--solver-ranks 2 runs fem2d under the launcher.

    mpi_ranks_test.py BIN_DIR SOURCE_DIR SCRATCH_DIR MPIEXEC

Open MPI's flags: --oversubscribe (CI has fewer cores than ranks, or shares them), and as root
--allow-run-as-root with OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM)=1. Under the sanitizer build the ranks
run with leak detection off (ASan and UBSan stay on): Open MPI's components are dlclose'd at
MPI_Finalize, so what it never frees has "<unknown module>" stacks that no suppression matches
(the same reason scripts/test-sanitize runs the one-rank hypre tests without it).
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import stages  # noqa: E402

TOLERANCE = 1e-9

BIN, SOURCE, SCRATCH, MPIEXEC = sys.argv[1:5]
S = stages.Stages(BIN, SOURCE)


def mpi_env(extra=None):
    env = dict(os.environ)
    if os.geteuid() == 0:
        env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
        env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    if "ASAN_OPTIONS" in env:
        env["ASAN_OPTIONS"] = env["ASAN_OPTIONS"].replace("detect_leaks=1", "detect_leaks=0")
    env.update(extra or {})
    return env


def on_ranks(n, argv, ok=(0,), extra_env=None):
    launcher = [MPIEXEC, "-n", str(n), "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    return S.run(launcher + [S.tool("fem2d")] + argv, ok=ok, env=mpi_env(extra_env))


def folder(name):
    return stages.fresh_folder(os.path.join(SCRATCH, name))


_blade = []


def blade_mesh():
    """data/blade's first grid (411 nodes), meshed once for the tests that need a grid."""
    if not _blade:
        work = folder("blade")
        _blade.append((S.mesh(os.path.join(SOURCE, "data", "blade", "problem.json"), work),
                       os.path.join(work, "system.json")))
    return _blade[0]


def agree(name, grid, system):
    work = os.path.dirname(grid)
    one, two = os.path.join(work, "one.json"), os.path.join(work, "two.json")
    S.run([S.tool("fem2d"), grid, system, "-o", one, "--solver", "amg", "-q"], env=mpi_env())
    proc = on_ranks(2, [grid, system, "-o", two, "--json", "-v"])
    assert "rank 1 of 2" in proc.stderr, f"no per-rank figures in the log:\n{proc.stderr}"
    summary = json.loads(proc.stdout)  # one summary, from rank 0
    assert summary["solver"] == "hypre-boomeramg-pcg", summary["solver"]
    d = stages.relative_difference(stages.temperatures(two), stages.temperatures(one))
    print(f"  {name}: {summary['nodes']} nodes, max |2 ranks - 1 rank| / max |T| = {d:.2e}")
    assert d < TOLERANCE, f"{name}: 2 ranks and 1 rank differ by {d:.3e} relative (> {TOLERANCE})"
    grads = stages.load(two)["steps"][0]["grad"]
    assert len(grads) == summary["nodes"], "one recovered gradient per node"


def blade():
    agree("blade", *blade_mesh())


def plate_with_physics():
    work = folder("plate")
    problem = stages.plate_with_physics(SOURCE, work)
    problem["boundary_conditions"].append({"group": "slot", "type": "neumann", "q": 0.0})
    grid = S.mesh(stages.write_problem(problem, work), os.path.join(work, "w"))
    agree("plate (physics)", grid, os.path.join(work, "w", "system.json"))


def refusals():
    work = folder("refusals")
    grid, system = blade_mesh()
    out = os.path.join(work, "s.json")
    proc = on_ranks(2, [grid, system, "-o", out, "--dt", "0.1", "--steps", "2"], ok=(2,))
    assert "transient run is solved on one rank" in proc.stderr, proc.stderr
    proc = on_ranks(2, [grid, system, "-o", out, "--solver", "direct"], ok=(2,))
    assert "--solver direct runs on one rank" in proc.stderr, proc.stderr
    assert not os.path.exists(out), "a refused run left a solution file"


def killed_rank():
    work = folder("killed")
    grid, system = blade_mesh()
    out = os.path.join(work, "s.json")
    proc = on_ranks(2, [grid, system, "-o", out], ok=range(1, 256), extra_env={"OFFSETMESH_FEM2D_KILL_RANK": "1"})
    assert "rank 1" in proc.stderr + proc.stdout and "signal 9" in proc.stderr + proc.stdout, \
        f"no message naming the killed rank:\n{proc.stdout}{proc.stderr}"
    left = [n for n in os.listdir(work) if n.startswith("s.json") or n.startswith(".s.json")]
    assert not left, f"a killed run left {left}"


def adapt_solver_ranks():
    """scripts/adapt --solver-ranks 2 runs fem2d under the MPI launcher (found as mpiexec on PATH or
    $MPIEXEC, here the build's) and records the command in the report."""
    work = folder("adapt")
    out = os.path.join(work, "out")
    env = mpi_env({"MPIEXEC": MPIEXEC})
    S.run([sys.executable, os.path.join(SOURCE, "scripts", "adapt"), os.path.join(SOURCE, "data", "blade", "problem.json"),
           "-o", out, "--solver-ranks", "2", "--max-iterations", "1", "-q"], env=env)
    with open(os.path.join(out, "report.json")) as f:
        command = json.load(f)["solver_command"]
    assert command[:3] == [MPIEXEC, "-n", "2"] and "--oversubscribe" in command, command
    assert os.path.isfile(os.path.join(out, "iter-1", "solution.json")), "no solution"
    proc = S.run([sys.executable, os.path.join(SOURCE, "scripts", "adapt"), os.path.join(SOURCE, "data", "blade", "problem.json"),
                  "-o", os.path.join(work, "ff"), "--solver-ranks", "2", "--solver", "freefem"], ok=(2,), env=env)
    assert "--solver-ranks runs fem2d" in proc.stderr, proc.stderr


if __name__ == "__main__":
    sys.exit(stages.main([("Fem2dMpi.BladeTwoRanksEqualOne", blade),
                          ("Fem2dMpi.PlateWithPhysicsTwoRanksEqualOne", plate_with_physics),
                          ("Fem2dMpi.TransientAndDirectRefusedOnTwoRanks", refusals),
                          ("Fem2dMpi.KilledRankWritesNoSolution", killed_rank),
                          ("Fem2dMpi.AdaptSolverRanks", adapt_solver_ranks)]))
