#!/usr/bin/env python3
"""The solver contract (docs/solver-stage.md) is enough to write a solver: spec_solver.py, written
from the page and the file specs alone (standard library, no project code), reproduces fem2d's
temperatures and gradients to 1e-10 relative on the blade (both iterations of its loop, text and
binary grids) and on the hyperthermia section (disc sources, perfusion, interfaces); make's loop
runs with it as SOLVER; a failed solve leaves the earlier solution as it was; and `grad`, which
the page lists as required, is what the solution reader demands.

    spec_solver_test.py BIN_DIR SOURCE_DIR SCRATCH_DIR
"""
import ast
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import stages  # noqa: E402

TOLERANCE = 1e-10
BIN, SOURCE, SCRATCH = (os.path.abspath(a) for a in sys.argv[1:4])
S = stages.Stages(BIN, SOURCE)
SPEC_SOLVER = os.path.join(SOURCE, "tests", "solver_contract", "spec_solver.py")
BLADE = os.path.join(SOURCE, "data", "blade", "problem.json")


def folder(name):
    return stages.fresh_folder(os.path.join(SCRATCH, name))


def relative(a, b):
    scale = max(abs(v) for v in b)
    return max(abs(x - y) for x, y in zip(a, b)) / scale


def agree(name, grid, system, env=None):
    work = os.path.dirname(grid)
    S.run([S.tool("fem2d"), grid, system, "-o", f"{work}/fem2d.json", "-q"], env=env)
    S.run([sys.executable, SPEC_SOLVER, grid, system, "-o", f"{work}/spec.json", "--vtu", f"{work}/spec.vtu", "-q"])
    ref, got = stages.load(f"{work}/fem2d.json"), stages.load(f"{work}/spec.json")
    assert got["node_count"] == ref["node_count"], (got["node_count"], ref["node_count"])
    dT = relative(got["steps"][0]["T"], ref["steps"][0]["T"])
    flat = lambda g: [c for p in g for c in p]  # noqa: E731
    dg = relative(flat(got["steps"][0]["grad"]), flat(ref["steps"][0]["grad"]))
    print(f"  {name}: {ref['node_count']} nodes, relative difference to fem2d: T {dT:.2e}, grad {dg:.2e}")
    assert dT < TOLERANCE and dg < TOLERANCE, f"{name}: T {dT:.3e}, grad {dg:.3e} (> {TOLERANCE})"


def no_project_imports():
    with open(SPEC_SOLVER) as f:
        tree = ast.parse(f.read())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            names.add((node.module or "").split(".")[0])
    stdlib = getattr(sys, "stdlib_module_names", None) or {"array", "json", "math", "operator", "os", "sys"}
    assert names <= set(stdlib), f"spec_solver.py imports {sorted(names - set(stdlib))}, not the standard library"


def blade_loop():
    work = folder("blade")
    S.run([os.path.join(SOURCE, "scripts", "adapt"), BLADE, "-o", work, "-q"], ok=(0, 3))
    for k in (1, 2):
        agree(f"blade iteration {k}", f"{work}/iter-{k}/grid.json", f"{work}/iter-1/system.json")


def blade_binary_grid():
    work = folder("blade-binary")
    env = dict(os.environ, OFFSETMESH_ENCODING="binary")
    S.run([os.path.join(SOURCE, "scripts", "adapt"), BLADE, "-o", work, "-q", "--max-iterations", "1"], ok=(0, 3), env=env)
    with open(f"{work}/iter-1/grid.json", "rb") as f:
        assert b"\0raw-le\n" in f.read(), "the grid is not in the binary encoding"
    agree("blade, binary grid", f"{work}/iter-1/grid.json", f"{work}/iter-1/system.json", env=env)


def hyperthermia():
    work = folder("hyperthermia")
    grid = S.mesh(os.path.join(SOURCE, "data", "hyperthermia", "problem.json"), work)
    agree("hyperthermia section", grid, f"{work}/system.json")


def make_loop_with_spec_solver():
    work = folder("make")
    make = ["make", "--no-print-directory", "-f", os.path.join(SOURCE, "Makefile.pipeline"), f"BIN={BIN}", "adapt",
            f"PROBLEM={BLADE}"]
    S.run(make + [f"OUT={work}/spec", f"SOLVER={sys.executable} {SPEC_SOLVER}"])
    S.run(make + [f"OUT={work}/fem2d"])
    verdicts = []
    for name in ("spec", "fem2d"):
        with open(f"{work}/{name}/verdict.json") as f:
            verdicts.append(json.load(f))
        assert stages.load(f"{work}/{name}/solution.json")["solver"] == ("spec_solver" if name == "spec" else "fem2d")
    assert verdicts[0]["converged"] and verdicts[0]["final_iteration"] == verdicts[1]["final_iteration"], verdicts


def failed_solve_keeps_the_earlier_solution():
    work = folder("failed")
    grid = S.mesh(BLADE, work)
    S.run([sys.executable, SPEC_SOLVER, grid, f"{work}/system.json", "-o", f"{work}/solution.json"])
    with open(f"{work}/solution.json", "rb") as f:
        before = f.read()
    with open(f"{work}/system.json") as f:
        system = json.load(f)
    system["boundary_conditions"][0]["value"] = "1 + x"  # an expression: beyond this solver
    with open(f"{work}/expression.json", "w") as f:
        json.dump(system, f)
    proc = S.run([sys.executable, SPEC_SOLVER, grid, f"{work}/expression.json", "-o", f"{work}/solution.json"], ok=(1,))
    assert "expressions" in proc.stderr, proc.stderr
    with open(f"{work}/solution.json", "rb") as f:
        assert f.read() == before, "a failed solve changed the earlier solution"
    S.run([sys.executable, SPEC_SOLVER, grid], ok=(2,))


def grad_is_required():
    work = folder("grad")
    grid = S.mesh(BLADE, work)
    S.run([sys.executable, SPEC_SOLVER, grid, f"{work}/system.json", "-o", f"{work}/solution.json"])
    S.run([S.tool("assess"), grid, f"{work}/solution.json", f"{work}/system.json", "-o", f"{work}/a", "-q"], ok=(0, 3))
    doc = stages.load(f"{work}/solution.json")
    del doc["steps"][0]["grad"]
    with open(f"{work}/no-grad.json", "w") as f:
        json.dump(doc, f)
    proc = S.run([S.tool("assess"), grid, f"{work}/no-grad.json", f"{work}/system.json", "-o", f"{work}/b", "-q"], ok=(1,))
    assert "grad" in proc.stderr, proc.stderr
    with open(os.path.join(SOURCE, "docs", "solver-stage.md")) as f:
        page = f.read()
    assert "| `steps[k].grad` |" in page and "**Required keys**" in page, "docs/solver-stage.md does not list grad as required"


if __name__ == "__main__":
    sys.exit(stages.main([
        ("spec_solver.py imports the standard library only", no_project_imports),
        ("blade loop: spec solver = fem2d", blade_loop),
        ("blade, binary grid", blade_binary_grid),
        ("hyperthermia section", hyperthermia),
        ("make adapt SOLVER=spec solver", make_loop_with_spec_solver),
        ("a failed solve keeps the earlier solution", failed_solve_keeps_the_earlier_solution),
        ("grad is required", grad_is_required),
    ]))
