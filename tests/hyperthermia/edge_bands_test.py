#!/usr/bin/env python3
"""The hyperthermia example shows the paper's effect (Sullivan & Zhang 1997, Figs. 15-17): the
first, geometry-only mesh is coarser at the antennas than the physics asks, and the adapted mesh
is finer near the antennas and coarser far from them.

Runs scripts/hyperthermia data/hyperthermia/problem.json (its defaults: boundary resolution 100,
physics resolution 8) for two meshes without the heating run, measures both with scripts/edge-bands
(edges by their midpoint's distance d from the nearest antenna centre, in antenna radii) and checks:
  - iteration 1 near the antennas (1 <= d < 2) is coarser than its own assessment asks there
    (measured 0.0105 against 0.0070);
  - iteration 2 near the antennas is finer than iteration 1 (measured 0.0091 against 0.0105);
  - iteration 2 far away (d >= 8) is coarser than iteration 1, by at least 20% (measured 57%).
Usage: edge_bands_test.py SOURCE_DIR BIN_DIR WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys


def main(source_dir, bin_dir, work_dir):
    problem = os.path.join(source_dir, "data", "hyperthermia", "problem.json")
    if not os.path.isfile(problem):
        print(f"FAIL: {problem} is missing")
        return 1
    out = os.path.join(work_dir, "hyperthermia")
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, OFFSETMESH_BIN=bin_dir)
    run = subprocess.run([os.path.join(source_dir, "scripts", "hyperthermia"), problem, "-o", out,
                          "--max-iterations", "2", "--no-transient", "-q"], env=env)
    if run.returncode != 0:
        print(f"FAIL: scripts/hyperthermia exited {run.returncode}")
        return 1
    bands = subprocess.run([os.path.join(source_dir, "scripts", "edge-bands"), out, "--bands", "1,2,8", "--json"],
                           stdout=subprocess.PIPE, text=True)
    if bands.returncode != 0:
        print(f"FAIL: scripts/edge-bands exited {bands.returncode}")
        return 1
    table = json.loads(bands.stdout)
    rows = {row["iteration"]: row for row in table["iterations"]}
    if sorted(rows) != [1, 2]:
        print(f"FAIL: expected meshes iter-1 and iter-2 in {out}, found {sorted(rows)}")
        return 1
    near, far = 1, 3  # bands [1, 2) and [8, inf) antenna radii: the ring around each disc, the far field
    first, adapted = rows[1], rows[2]
    for row in (first, adapted):
        print(f"iter-{row['iteration']}: {row['nodes']} nodes; mean edge near (1-2 radii) {row['mean'][near]:.5f}"
              f" ({row['count'][near]} edges), far (> 8 radii) {row['mean'][far]:.5f} ({row['count'][far]} edges);"
              f" asked near {row['asked'][near]:.5f}, far {row['asked'][far]:.5f}")
    failures = []
    if not first["mean"][near] > first["asked"][near]:
        failures.append(f"the geometry-only mesh near the antennas ({first['mean'][near]:.5f}) is not coarser than"
                        f" its assessment asks ({first['asked'][near]:.5f}): the example no longer needs adaptation there")
    if not adapted["mean"][near] < first["mean"][near]:
        failures.append(f"the adapted mesh near the antennas ({adapted['mean'][near]:.5f}) is not finer than"
                        f" the geometry-only mesh ({first['mean'][near]:.5f})")
    if not adapted["mean"][far] > 1.2 * first["mean"][far]:
        failures.append(f"the adapted mesh far from the antennas ({adapted['mean'][far]:.5f}) is not at least 20%"
                        f" coarser than the geometry-only mesh ({first['mean'][far]:.5f})")
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
