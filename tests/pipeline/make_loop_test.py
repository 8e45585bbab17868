#!/usr/bin/env python3
"""Makefile.pipeline drives the whole loop: `make adapt` runs OUT/iter-K with assess --previous
and stops on assess's verdict, giving byte-identical meshes to scripts/adapt on the blade (the
adaptive boundary, and the fixed boundary with the paper's placement) and on the seven-region
hyperthermia section under -j2; a changed option reruns the stages it changes and nothing else;
an input inside W's own outputs and two batch inputs mapping to one folder are errors naming
them; `batch solve` solves and adapts.

    make_loop_test.py BIN_DIR SOURCE_DIR SCRATCH_DIR
"""
import filecmp
import glob
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import stages  # noqa: E402
from stages import TestFailure  # noqa: E402

BIN, SOURCE, SCRATCH = (os.path.abspath(a) for a in sys.argv[1:4])
S = stages.Stages(BIN, SOURCE)
BLADE = os.path.join(SOURCE, "data", "blade", "problem.json")
PLATE = os.path.join(SOURCE, "data", "plate", "problem.json")
MAKE = ["make", "--no-print-directory", "-f", os.path.join(SOURCE, "Makefile.pipeline"), f"BIN={BIN}"]


def folder(name):
    return stages.fresh_folder(os.path.join(SCRATCH, name))


def make(*args, ok=(0,)):
    return S.run(MAKE + list(args), ok=ok)


def iterations(out):
    return sorted(int(d.rsplit("-", 1)[1]) for d in glob.glob(os.path.join(out, "iter-*")))


def same_meshes(a, b, what):
    ka, kb = iterations(a), iterations(b)
    assert ka == kb, f"{what}: iterations {ka} against {kb}"
    for k in ka:
        # Every iteration's grid (scripts/adapt writes the exports in the final iteration only).
        pa, pb = os.path.join(a, f"iter-{k}", "grid.json"), os.path.join(b, f"iter-{k}", "grid.json")
        assert filecmp.cmp(pa, pb, shallow=False), f"{what}: {pa} and {pb} differ"
    for name in ("mesh.msh", "grid.json"):
        assert filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False), f"{what}: final {name} differ"
    print(f"  {what}: iterations {ka}, every grid.json and the final mesh.msh byte-identical")


def verdict(out):
    with open(os.path.join(out, "verdict.json")) as f:
        return json.load(f)


def adapt_report(out):
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f)


def blade_loop_matches_adapt():
    work = folder("blade")
    S.run([os.path.join(SOURCE, "scripts", "adapt"), BLADE, "-o", os.path.join(work, "adapt"), "-q"], ok=(0, 3))
    make("adapt", f"PROBLEM={BLADE}", f"OUT={work}/make")
    v, r = verdict(f"{work}/make"), adapt_report(f"{work}/adapt")
    assert v["converged"] is True and r["converged"] is True, f"make {v}, adapt converged {r['converged']}"
    assert v["final_iteration"] == r["final_iteration"] > 1, f"make stopped at {v['final_iteration']}, adapt at {r['final_iteration']}"
    with open(f"{work}/make/iter-{v['final_iteration']}/assess.json") as f:
        assert json.loads(f.read().splitlines()[-1])["converged"] is True, "the last assess.json is not a converged verdict"
    same_meshes(f"{work}/make", f"{work}/adapt", "blade, adaptive boundary")
    # Run again: everything is up to date, nothing reruns.
    before = {p: os.stat(p).st_mtime_ns for p in glob.glob(f"{work}/make/iter-*/**", recursive=True) if os.path.isfile(p)}
    make("adapt", f"PROBLEM={BLADE}", f"OUT={work}/make")
    after = {p: os.stat(p).st_mtime_ns for p in before}
    changed = [p for p in before if before[p] != after[p]]
    assert not changed, f"a second make adapt rewrote {changed[:5]}"


def blade_fixed_boundary_matches_adapt():
    work = folder("blade-fixed")
    S.run([os.path.join(SOURCE, "scripts", "adapt"), BLADE, "-o", f"{work}/adapt", "--boundary", "fixed",
           "--placement", "paper", "-q"], ok=(0, 3))
    make("adapt", f"PROBLEM={BLADE}", f"OUT={work}/make", "BOUNDARY=fixed", "PLACEMENT=paper")
    assert verdict(f"{work}/make")["final_iteration"] == adapt_report(f"{work}/adapt")["final_iteration"]
    same_meshes(f"{work}/make", f"{work}/adapt", "blade, fixed boundary, paper placement")


def hyperthermia_loop_matches_adapt():
    """Seven regions meshed in parallel (make -j2), disc sources: the same meshes as scripts/adapt."""
    work = folder("hyperthermia")
    problem = os.path.join(SOURCE, "data", "hyperthermia", "problem.json")
    S.run([os.path.join(SOURCE, "scripts", "adapt"), problem, "-o", f"{work}/adapt", "-q"], ok=(0, 3))
    make("-j2", "adapt", f"PROBLEM={problem}", f"OUT={work}/make")
    assert verdict(f"{work}/make")["converged"] == adapt_report(f"{work}/adapt")["converged"]
    same_meshes(f"{work}/make", f"{work}/adapt", "hyperthermia, make -j2")


def max_iterations_stops_unconverged():
    work = folder("blade-max")
    proc = make("adapt", f"PROBLEM={BLADE}", f"OUT={work}", "MAX_ITERATIONS=1")
    v = verdict(work)
    assert v["converged"] is False and v["final_iteration"] == 1, v
    assert "not converged after MAX_ITERATIONS=1" in proc.stderr, proc.stderr
    assert os.path.isfile(f"{work}/mesh.msh") and iterations(work) == [1]


def paper_method():
    work = folder("blade-paper")
    make("adapt", f"PROBLEM={BLADE}", f"OUT={work}/make", "METHOD=paper", "MAX_ITERATIONS=2")
    v = verdict(f"{work}/make")
    assert v["method"] == "paper" and v["boundary"] == "fixed", v
    # Iteration 1 is the paper's mesh2d on data_input --gap-spacings 1; iteration 2 meshes its boundary.
    hand = f"{work}/hand"
    S.run([S.tool("data_input"), BLADE, "-o", hand, "--gap-spacings", "1", "-q"])
    assert filecmp.cmp(f"{hand}/geometry.json", f"{work}/make/iter-1/geometry.json", shallow=False), "data_input differs"
    S.run([S.tool("mesh2d"), f"{work}/make/iter-1/regions/region-1.boundary.json", "-o", f"{hand}/region-1.mesh.json",
           "--placement", "paper", "--quality", "paper", "--boundary-grading", "off", "--geometry-weight-first", "0.75",
           "--geometry-weight-later", "0", "-q"])
    assert filecmp.cmp(f"{hand}/region-1.mesh.json", f"{work}/make/iter-1/regions/region-1.mesh.json", shallow=False), \
        "METHOD=paper's iteration-1 mesh is not mesh2d's with the paper's flags"
    if 2 in iterations(f"{work}/make"):
        assert filecmp.cmp(f"{work}/make/iter-1/regions/region-1.boundary.json",
                           f"{work}/make/iter-2/regions/region-1.boundary.json", shallow=False), "the boundary is not fixed"
    proc = make("adapt", f"PROBLEM={BLADE}", f"OUT={work}/x", "METHOD=paper", "PLACEMENT=staggered", ok=(2,))
    assert "contradicts METHOD=paper" in proc.stderr, proc.stderr


def tree_times(path):
    return {p: os.stat(p).st_mtime_ns for p in glob.glob(f"{path}/**", recursive=True)
            if os.path.isfile(p) and "/.make/" not in p}


def rerun(w, args, expect_changed, what):
    before = tree_times(w)
    make(f"PROBLEM={BLADE}", f"W={w}", *args)
    after = tree_times(w)
    changed = {os.path.relpath(p, w) for p in after if before.get(p) != after[p]}
    expected = set(expect_changed)
    missing = {e for e in expected if not any(c == e or c.startswith(e) for c in changed)}
    extra = {c for c in changed if not any(c == e or c.startswith(e) for e in expected)}
    assert not missing and not extra, f"{what}: expected to rewrite {sorted(expected)}, rewrote {sorted(changed)}"
    print(f"  {what}: rewrote {len(changed)} file(s)")


def options_rerun_what_they_change():
    w = folder("stamps") + "/w"
    make(f"PROBLEM={BLADE}", f"W={w}")
    mesh_and_grid = ["regions/region-1.mesh.json", "grid.json", "mesh"]
    rerun(w, [], [], "unchanged")
    rerun(w, ["PLACEMENT=paper"], mesh_and_grid, "PLACEMENT=paper")
    rerun(w, ["PLACEMENT=paper"], [], "PLACEMENT=paper again")
    rerun(w, ["PLACEMENT=paper", "MESH2D_FLAGS=--smooth 1"], mesh_and_grid, "MESH2D_FLAGS")
    rerun(w, ["PLACEMENT=paper", "MESH2D_FLAGS=--smooth 1", "BOUNDARY_RESOLUTION=30"],
          ["geometry.json", "system.json", "regions/"] + mesh_and_grid, "BOUNDARY_RESOLUTION")
    rerun(w, ["BOUNDARY_RESOLUTION=30"], mesh_and_grid, "back to the default mesh2d options")


def own_density_is_an_error():
    w = folder("own") + "/w"
    make(f"PROBLEM={BLADE}", f"W={w}", "solve")
    before = tree_times(w)
    proc = make(f"PROBLEM={BLADE}", f"W={w}", f"DENSITY={w}/density.json", ok=(2,))
    assert "DENSITY=" in proc.stderr and "is an output of W=" in proc.stderr, proc.stderr
    assert tree_times(w) == before, "the refused run changed the folder"


def batch_same_folder_is_an_error():
    out = folder("batch-dup") + "/out"
    proc = make("batch", f"PROBLEMS={PLATE} {SOURCE}/data/plate/plate.igs", f"OUT={out}", ok=(2,))
    assert PLATE in proc.stderr and "plate.igs" in proc.stderr and "same folder" in proc.stderr, proc.stderr
    assert not os.path.exists(out), "the refused batch wrote something"
    proc = make("batch", f"PROBLEMS={BLADE} {SOURCE}/data/no-such-problem.json", f"OUT={out}", ok=(2,))
    assert "no-such-problem.json: no such input file" in proc.stderr, proc.stderr
    assert not os.path.exists(out), "a batch with a missing input ran the others"


def batch_solve_adapts():
    out = folder("batch") + "/out"
    make("-j2", "batch", "solve", f"PROBLEMS={BLADE} {SOURCE}/data/svg/bracket.svg", f"OUT={out}")
    blade, bracket = verdict(f"{out}/blade"), verdict(f"{out}/bracket")
    assert blade["converged"] and blade["physics"] and blade["final_iteration"] > 1, blade
    assert bracket["converged"] and not bracket["physics"] and bracket["final_iteration"] == 1, bracket
    reference = os.path.join(SCRATCH, "blade", "make", "mesh.msh")
    assert filecmp.cmp(f"{out}/blade/mesh.msh", reference, shallow=False), "the batch's blade mesh differs from make adapt's"


if __name__ == "__main__":
    sys.exit(stages.main([
        ("blade: make adapt = scripts/adapt", blade_loop_matches_adapt),
        ("blade: fixed boundary, paper placement = scripts/adapt", blade_fixed_boundary_matches_adapt),
        ("hyperthermia: make -j2 adapt = scripts/adapt", hyperthermia_loop_matches_adapt),
        ("MAX_ITERATIONS stops unconverged", max_iterations_stops_unconverged),
        ("METHOD=paper", paper_method),
        ("options rerun what they change", options_rerun_what_they_change),
        ("DENSITY inside W is an error", own_density_is_an_error),
        ("two batch inputs, one folder: an error", batch_same_folder_is_an_error),
        ("batch solve adapts", batch_solve_adapts),
    ]))
