#!/usr/bin/python3
"""Where a mesh's radius-ratio deficit lies: sum(1 - 2r/R) split by the triangle's distance from the
boundary (in edges, graph distance of its nearest node) and by whether its nodes have degree 6.

Usage: bench/quality_deficit.py MESH [MESH...]   (a region mesh JSON or grid file, a .msh 2.2, or a
       Triangle .node/.ele prefix), e.g. the meshes compare_meshers.py leaves in OUT/plate-2.5e5/.
Prints, per mesh, the mean 2r/R and a table: class, share of triangles, mean 2r/R, share of the
whole deficit."""
import os
import sys
from collections import deque

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_meshers import read_msh22, read_node_ele, read_stage_json  # noqa: E402


def load(path):
    if path.endswith(".msh"):
        return read_msh22(path)
    if path.endswith(".json"):
        d = read_stage_json(path)
        return np.asarray(d["nodes"], dtype=float), np.asarray(d["triangles"], dtype=np.int64)
    return read_node_ele(path)


def radius_ratio(nodes, tris):
    p0, p1, p2 = nodes[tris[:, 0]], nodes[tris[:, 1]], nodes[tris[:, 2]]
    a, b, c = np.hypot(*(p1 - p2).T), np.hypot(*(p2 - p0).T), np.hypot(*(p0 - p1).T)
    return (b + c - a) * (c + a - b) * (a + b - c) / (a * b * c)


def analyse(path):
    nodes, tris = load(path)
    n = len(nodes)
    rr = radius_ratio(nodes, tris)
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    edges, count = np.unique(e, axis=0, return_counts=True)
    boundary = np.zeros(n, bool)
    boundary[edges[count == 1].ravel()] = True
    degree = np.bincount(edges.ravel(), minlength=n)
    # graph distance from the boundary (BFS over the edges)
    order = np.argsort(edges[:, 0])
    adj = [[] for _ in range(n)]
    for a, b in edges:
        adj[a].append(b)
        adj[b].append(a)
    dist = np.full(n, -1)
    q = deque(np.flatnonzero(boundary).tolist())
    dist[boundary] = 0
    while q:
        v = q.popleft()
        for w in adj[v]:
            if dist[w] < 0:
                dist[w] = dist[v] + 1
                q.append(w)
    tdist = dist[tris].min(axis=1)
    irregular = ((degree[tris] != 6) & ~boundary[tris]).any(axis=1)
    deficit = 1 - rr
    total = deficit.sum()
    print(f"{path}: {len(tris)} triangles, mean 2r/R {rr.mean():.4f}, interior nodes of degree != 6: "
          f"{np.count_nonzero((degree != 6) & ~boundary) / max(1, np.count_nonzero(~boundary)):.1%}")
    print("| triangles | share | mean 2r/R | share of the deficit |")
    print("|---|---|---|---|")
    classes = [("touching the boundary (row 0)", tdist == 0), ("row 1", tdist == 1), ("rows 2-4", (tdist >= 2) & (tdist <= 4)),
               ("rows 5-10", (tdist >= 5) & (tdist <= 10)), ("rows > 10, all nodes degree 6", (tdist > 10) & ~irregular),
               ("rows > 10, a node of degree != 6", (tdist > 10) & irregular)]
    for name, m in classes:
        if m.any():
            print(f"| {name} | {m.mean():.1%} | {rr[m].mean():.4f} | {deficit[m].sum() / total:.1%} |")
    m = (tdist > 0) & irregular
    print(f"| (any row > 0 with a node of degree != 6) | {m.mean():.1%} | {rr[m].mean():.4f} | {deficit[m].sum() / total:.1%} |")


if __name__ == "__main__":
    for p in sys.argv[1:]:
        analyse(p)
