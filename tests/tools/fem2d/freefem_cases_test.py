#!/usr/bin/env python3
"""FreeFem++ (scripts/solvers/freefem.sh) solves what fem2d solves: on the same grid, for every
steady example in data/ (blade, hyperthermia with its disc sources at negative coordinates, the
L-shape with expression Dirichlet values) and for the plate given physics of every kind (Robin,
Neumann and Dirichlet expressions, perfusion, area, disc and point sources, negative coordinates,
a group left without a condition), the temperatures agree to 1e-6 relative in max norm.

    freefem_cases_test.py BIN_DIR SOURCE_DIR SCRATCH_DIR
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import stages  # noqa: E402

TOLERANCE = 1e-6

BIN, SOURCE, SCRATCH = sys.argv[1:4]
S = stages.Stages(BIN, SOURCE)
FREEFEM = os.path.join(SOURCE, "scripts", "solvers", "freefem.sh")


def folder(name):
    return stages.fresh_folder(os.path.join(SCRATCH, name))


def compare(name, grid, system, fem2d_system=None):
    """FreeFem++ on (GRID, SYSTEM) against fem2d on (GRID, FEM2D_SYSTEM or SYSTEM); returns the
    FreeFem++ run (its stderr holds the warnings)."""
    work = os.path.dirname(grid)
    S.run([S.tool("fem2d"), grid, fem2d_system or system, "-o", os.path.join(work, "fem2d.json"), "-q"])
    ff = S.run([FREEFEM, grid, system, "-o", os.path.join(work, "freefem.json"), "--vtu",
                os.path.join(work, "freefem.vtu")])
    doc = stages.load(os.path.join(work, "freefem.json"))
    assert doc["solver"] == "freefem", doc["solver"]
    assert len(doc["steps"][0]["grad"]) == doc["node_count"], "one gradient per node"
    d = stages.relative_difference(doc["steps"][0]["T"], stages.temperatures(os.path.join(work, "fem2d.json")))
    print(f"  {name}: {doc['node_count']} nodes, max |FreeFem++ - fem2d| / max |T| = {d:.2e}")
    assert d < TOLERANCE, f"{name}: FreeFem++ and fem2d differ by {d:.3e} relative (> {TOLERANCE})"
    return ff


def data_case(name):
    def test():
        work = folder(name)
        grid = S.mesh(os.path.join(SOURCE, "data", name, "problem.json"), work)
        compare(name, grid, os.path.join(work, "system.json"))
    return test


def plate_with_physics():
    """data/plate's geometry with physics of every kind; the slot's group has no condition."""
    work = folder("plate")
    problem = stages.plate_with_physics(SOURCE, work)
    problem["sources"].insert(2, {"name": "probe", "type": "disc", "center": [-5.0, 35.0], "radius": 4.0,
                                  "strength": "1 + 0.01*x*y"})
    path = stages.write_problem(problem, work)
    grid = S.mesh(path, os.path.join(work, "w"))
    system_path = os.path.join(work, "w", "system.json")
    with open(system_path) as f:
        system = json.load(f)
    slot = [g["id"] for g in system["groups"] if g["name"] == "slot"]
    assert len(slot) == 1, f"{system_path}: no group 'slot'"
    # fem2d is given the insulated group explicitly (zero flux).
    system["boundary_conditions"].append({"group": slot[0], "group_name": "slot", "type": "neumann", "value": 0.0})
    fem2d_system = os.path.join(work, "w", "system-insulated.json")
    with open(fem2d_system, "w") as f:
        json.dump(system, f)
    ff = compare("plate (physics)", grid, system_path, fem2d_system)
    assert "insulated" in ff.stderr and f"{slot[0]} ('slot')" in ff.stderr, \
        f"no warning naming the group without a condition:\n{ff.stderr}"


def rejects_transient():
    work = folder("transient")
    grid = S.mesh(os.path.join(SOURCE, "data", "blade", "problem.json"), work)
    with open(os.path.join(work, "system.json")) as f:
        system = json.load(f)
    system["time"] = {"mode": "transient", "dt": 0.1, "steps": 2}
    with open(os.path.join(work, "transient.json"), "w") as f:
        json.dump(system, f)
    proc = S.run([FREEFEM, grid, os.path.join(work, "transient.json"), "-o", os.path.join(work, "s.json")], ok=(1,))
    assert "steady problems only" in proc.stderr, proc.stderr
    assert not os.path.exists(os.path.join(work, "s.json")), "a failed solve left a solution file"


def rejects_swapped_material_names():
    """A system file that numbers the materials otherwise than the grid (muscle and antenna-1
    swapped) is refused naming both files, not solved with one tissue's properties on another's."""
    work = folder("swapped")
    grid = S.mesh(os.path.join(SOURCE, "data", "hyperthermia", "problem.json"), work)
    with open(os.path.join(work, "system.json")) as f:
        system = json.load(f)
    names = {m["name"]: m for m in system["materials"]}
    names["muscle"]["name"], names["antenna-1"]["name"] = "antenna-1", "muscle"
    with open(os.path.join(work, "swapped.json"), "w") as f:
        json.dump(system, f)
    proc = S.run([FREEFEM, grid, os.path.join(work, "swapped.json"), "-o", os.path.join(work, "s.json")], ok=(1,))
    assert "disagree on material" in proc.stderr and "grid.json" in proc.stderr and "swapped.json" in proc.stderr, \
        proc.stderr
    assert not os.path.exists(os.path.join(work, "s.json")), "a refused solve left a solution file"


if __name__ == "__main__":
    sys.exit(stages.main([("blade", data_case("blade")), ("hyperthermia", data_case("hyperthermia")),
                          ("lshape", data_case("lshape")), ("plate with physics", plate_with_physics),
                          ("rejects a transient system", rejects_transient),
                          ("rejects a system whose material names disagree with the grid", rejects_swapped_material_names)]))
