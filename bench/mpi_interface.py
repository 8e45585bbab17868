#!/usr/bin/python3
"""The interface of fem2d's MPI row split on a grid, for N ranks: fem2d gives rank r the free
unknowns [n r / N, n (r + 1) / N) in the grid's node order (post_process's RCM order); a rank's
halo is the unknowns of other ranks that its rows reference, what one matrix-vector product
receives. Prints, per N, the rows per rank, the largest halo and the halo / rows ratio, for the
contiguous split and, for comparison, for a split of the nodes sorted by x (strips of the domain)
and, when gpmetis (Debian's metis) is on PATH, METIS's k-way partition of the same graph (which
fem2d would have to renumber: hypre's rows of a rank are contiguous).

    bench/mpi_interface.py GRID [SYSTEM] [N ...]   (default N: 2 4 8 16 32 64; needs numpy: Debian python3-numpy)

With SYSTEM, the Dirichlet nodes are left out as fem2d does (they are not unknowns).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "formats"))
import stage_file  # noqa: E402


def main(argv):
    grid = stage_file.load(argv[0])
    rest = argv[1:]
    dirichlet_groups = set()
    if rest and not rest[0].isdigit():
        with open(rest[0]) as f:
            system = json.load(f)
        dirichlet_groups = {bc["group"] for bc in system.get("boundary_conditions", []) if bc["type"] == "dirichlet"}
        rest = rest[1:]
    ranks = [int(a) for a in rest] or [2, 4, 8, 16, 32, 64]
    tri = np.asarray(grid["triangles"]).reshape(-1, 3)
    n_nodes = len(np.asarray(grid["nodes"]).reshape(-1, 2))
    fixed = np.zeros(n_nodes, bool)
    edges = np.asarray(grid["boundary_edges"]).reshape(-1, 3)
    for a, b, g in edges:
        if g in dirichlet_groups:
            fixed[a] = fixed[b] = True
    free_index = np.full(n_nodes, -1, np.int64)
    free_index[~fixed] = np.arange(int((~fixed).sum()))
    n = int((~fixed).sum())
    # The matrix graph: node pairs of a triangle, both free.
    pairs = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    i, j = free_index[pairs[:, 0]], free_index[pairs[:, 1]]
    keep = (i >= 0) & (j >= 0)
    i, j = i[keep], j[keep]
    i, j = np.concatenate([i, j]), np.concatenate([j, i])
    x = np.asarray(grid["nodes"]).reshape(-1, 2)[~fixed, 0]
    orders = {"RCM contiguous (fem2d)": np.arange(n), "x strips": np.argsort(np.argsort(x, kind="stable"))}
    key = np.unique(i * n + j)
    i, j = key // n, key % n  # each edge once per direction, sorted by row
    print(f"{argv[0]}: {n_nodes} nodes, {n} unknowns, {len(i) // 2} matrix edges (off-diagonal pairs)")
    print("| split | N | rows per rank | largest halo | halo / rows |")
    print("|---|---|---|---|---|")
    owners = {}
    for name, position in orders.items():
        for N in ranks:
            owners[(name, N)] = (position * N) // n
    gpmetis = shutil.which("gpmetis")
    if gpmetis:
        with tempfile.TemporaryDirectory() as tmp:
            graph = os.path.join(tmp, "graph")
            starts = np.searchsorted(i, np.arange(n + 1))
            with open(graph, "w") as f:
                f.write(f"{n} {len(i) // 2}\n")
                cols = (j + 1).astype(str)
                for r in range(n):
                    f.write(" ".join(cols[starts[r]:starts[r + 1]]) + "\n")
            for N in ranks:
                subprocess.run([gpmetis, graph, str(N)], check=True, stdout=subprocess.DEVNULL)
                owners[("METIS k-way", N)] = np.loadtxt(f"{graph}.part.{N}", dtype=np.int64)
    for (name, N), owner in owners.items():
        cross = owner[i] != owner[j]
        received = np.unique(owner[i][cross] * n + j[cross])  # (rank, unknown of another rank) pairs
        worst = int(np.bincount(received // n, minlength=N).max())
        print(f"| {name} | {N} | {n // N} | {worst} | {worst / (n / N):.2e} |")

if __name__ == "__main__":
    main(sys.argv[1:])
