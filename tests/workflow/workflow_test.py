#!/usr/bin/env python3
"""The batch workflow (workflow/Snakefile) on a small batch: two external cases, the hyperthermia loop
(physics: its meshes depend on the solve) and one broken input.

Holds: every good problem's final mesh files equal scripts/adapt's on the same input byte for byte;
the broken input is a 'failed' row of summary.tsv with its error while the others are 'ok'; a batch
interrupted mid-run (Ctrl-C: SIGINT to Snakemake's process group) and run again does not redo the
problems it had finished (their jobs are not run, their status files and meshes keep their mtimes);
a third run has nothing to do.
Usage: workflow_test.py SOURCE_DIR SCRATCH_DIR   (SCRATCH_DIR is emptied first)
"""

import csv
import os
import shutil
import signal
import subprocess
import sys
import time

MESH_FILES = ["mesh.msh", "mesh.vtu", "mesh.mesh", "mesh.node", "mesh.ele", "mesh.poly", "grid.json",
              "mesh-stats.json", "mesh.png", "solution.vtu"]  # solution.json names its grid path
GOOD = ["triangle-poly/A.poly", "polygon-archive/eberly-10.json"]  # ../shared/cases; and data/hyperthermia (physics)


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def snakemake_cmd(src, scratch, cores):
    return ["snakemake", "--snakefile", os.path.join(src, "workflow", "Snakefile"), "--directory", scratch,
            "--cores", str(cores), "--config", "problems=list.txt", "out=batch"]


def finished_jobs(output):
    """The problem ids whose jobs Snakemake recorded as finished ('Finished job N.' after the job's
    'jobid: N' and 'wildcards: id=...' lines)."""
    ids, current, done = {}, None, set()
    for line in output.splitlines():
        line = line.strip()
        if line.startswith("jobid:"):
            current = line.split(":", 1)[1].strip()
        elif line.startswith("wildcards: id=") and current is not None:
            ids[current] = line.split("id=", 1)[1].strip()
        elif line.startswith("Finished job ") and line[13:].rstrip(".") in ids:
            done.add(ids[line[13:].rstrip(".")])
    return sorted(done)


def jobs_run(output):
    """The problem ids whose jobs this Snakemake run started (its 'wildcards: id=...' lines)."""
    return sorted({line.split("id=", 1)[1].strip() for line in output.splitlines() if "wildcards: id=" in line})


def main():
    src, scratch = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    cases = os.path.join(os.path.dirname(src), "shared", "cases")
    if not os.path.isdir(cases):
        cases = os.path.join(src, "..", "shared", "cases")
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    inputs = [os.path.join(cases, c) for c in GOOD] + [os.path.join(src, "data", "hyperthermia", "problem.json")]
    for p in inputs:
        if not os.path.isfile(p):
            fail(f"{p}: test input missing")
    if shutil.which("snakemake") is None:
        fail("snakemake not found (scripts/install-deps installs Debian's snakemake)")
    broken = os.path.join(scratch, "broken.poly")
    with open(broken, "w") as f:
        f.write("3 2 0 0\n1 0 0\n2 1 zero\n")  # a vertex coordinate that is not a number
    with open(os.path.join(scratch, "list.txt"), "w") as f:
        f.write("# three problems and a broken input\n" + "\n".join(inputs + [broken]) + "\n")
    ids = ["A", "eberly-10", "hyperthermia"]
    status = os.path.join(scratch, "batch", "status")

    # 1. Interrupted mid-batch: one core, so the problems run one after another; Ctrl-C once
    #    Snakemake has recorded the first as finished.
    log1 = os.path.join(scratch, "run1.log")
    with open(log1, "w") as out:
        p = subprocess.Popen(snakemake_cmd(src, scratch, 1), stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True)
        while p.poll() is None:
            with open(log1) as f:
                if finished_jobs(f.read()):
                    break
            time.sleep(0.02)
        if p.poll() is not None:
            fail(f"snakemake ended (status {p.returncode}) before its first problem was done: see {log1}")
        os.killpg(p.pid, signal.SIGINT)
        p.wait()
    with open(log1) as f:
        done = finished_jobs(f.read())
    if len(done) >= 4:
        fail("the whole batch finished before the interrupt: nothing to resume")
    before = {n: os.stat(os.path.join(status, n + ".json")).st_mtime_ns for n in done}
    meshes = {n: os.stat(os.path.join(scratch, "batch", "problems", n, "mesh.msh")).st_mtime_ns
              for n in done if n in ids}

    # 2. Run again: finishes the batch without redoing the finished problems. --rerun-incomplete: a
    #    status file written just as the interrupt came is one Snakemake had not yet recorded.
    r = subprocess.run(snakemake_cmd(src, scratch, 2) + ["--rerun-incomplete"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"the resumed batch failed (status {r.returncode}):\n{r.stderr[-3000:]}")
    rerun = jobs_run(r.stderr + r.stdout)
    again = sorted(set(rerun) & set(done))
    if again:
        fail(f"the resumed batch redid finished problem(s) {again}")
    for n in done:
        if os.stat(os.path.join(status, n + ".json")).st_mtime_ns != before[n]:
            fail(f"{n}: status file rewritten by the resumed batch")
        if n in meshes and os.stat(os.path.join(scratch, "batch", "problems", n, "mesh.msh")).st_mtime_ns != meshes[n]:
            fail(f"{n}: mesh.msh rewritten by the resumed batch")
    print(f"interrupted after {done}; the resumed run ran {rerun}")

    # 3. The summary: the good problems ok, the broken one failed with its error.
    with open(os.path.join(scratch, "batch", "summary.tsv"), newline="") as f:
        rows = {row["problem"]: row for row in csv.DictReader(f, delimiter="\t")}
    if sorted(rows) != sorted(ids + ["broken"]):
        fail(f"summary.tsv rows {sorted(rows)}, expected {sorted(ids + ['broken'])}")
    for n in ids:
        row = rows[n]
        if row["status"] != "ok" or int(row["nodes"]) <= 0 or int(row["triangles"]) <= 0 or row["converged"] != "true":
            fail(f"summary.tsv row for {n}: {row}")
    b = rows["broken"]
    if b["status"] != "failed" or "broken.poly" not in b["error"] or "not a number" not in b["error"]:
        fail(f"summary.tsv row for the broken input: {b}")
    if not os.path.isfile(os.path.join(scratch, "batch", "summary.md")):
        fail("summary.md missing")

    # 4. The meshes equal scripts/adapt's on the same inputs, byte for byte.
    adapt = os.path.join(src, "scripts", "adapt")
    for n, path in zip(ids, inputs):
        ref = os.path.join(scratch, "ref", n)
        a = subprocess.run([sys.executable, adapt, path, "-o", ref, "-q"], capture_output=True, text=True)
        if a.returncode != 0:
            fail(f"scripts/adapt {path} failed: {a.stderr}")
        compared = 0
        for name in MESH_FILES:
            mine, theirs = os.path.join(scratch, "batch", "problems", n, name), os.path.join(ref, name)
            if os.path.isfile(theirs) != os.path.isfile(mine):
                fail(f"{n}/{name}: present in only one of the workflow's and scripts/adapt's outputs")
            if os.path.isfile(theirs):
                with open(mine, "rb") as f1, open(theirs, "rb") as f2:
                    if f1.read() != f2.read():
                        fail(f"{n}/{name}: the workflow's differs from scripts/adapt's")
                compared += 1
        if compared < 3:
            fail(f"{n}: only {compared} mesh files to compare")

    # 5. A third run has nothing to do.
    r = subprocess.run(snakemake_cmd(src, scratch, 2), capture_output=True, text=True)
    if r.returncode != 0 or jobs_run(r.stderr + r.stdout):
        fail(f"the third run (status {r.returncode}) ran jobs {jobs_run(r.stderr + r.stdout)}")
    print("ok")


if __name__ == "__main__":
    main()
