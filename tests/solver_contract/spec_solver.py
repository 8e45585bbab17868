#!/usr/bin/env python3
"""A heat solver written from docs/solver-stage.md and the file specs it names (formats/grid.md,
formats/system.md, formats/solution.md, formats/README.md's binary encoding) alone: Python
standard library, no project code. Steady problems with constant data.

    spec_solver.py GRID SYSTEM -o SOLUTION [--vtu VTU] [-q|-v]

P1 elements, the operator and loads of the page's "discrete problem" (area, disc and point
sources, Dirichlet, Neumann, Robin, perfusion; a group without a condition insulated), Dirichlet
rows eliminated, the rest solved by an envelope Cholesky factorisation in the grid's node order
(the pipeline numbers the nodes by reverse Cuthill-McKee, so the envelope is narrow). --vtu is
accepted and not written (the contract makes it optional).
Exit 0 ok, 1 bad input or failed solve, 2 usage.
"""
import array
import json
import math
import operator
import os
import sys

PROG = "spec_solver"
MARKER = b"\0raw-le\n"
DTYPES = {"f64": ("d", 8), "i32": ("i", 4), "i64": ("q", 8)}
DISC_DEPTH = 7
POINT_TOLERANCE = 1e-12


class Failure(Exception):
    pass


# ---- reading ----------------------------------------------------------------------------------
def load_stage_file(path):
    """A stage file in either encoding, with every raw-le reference replaced by its list."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise Failure(f"{path}: cannot read: {e}")
    at = data.find(b"\0")
    text = data if at < 0 else data[:at]
    try:
        doc = json.loads(text.decode("utf-8"))
    except ValueError as e:
        raise Failure(f"{path}: not JSON: {e}")
    if at < 0:
        return doc
    if data[at:at + len(MARKER)] != MARKER:
        raise Failure(f"{path}: a NUL byte that does not start the raw-le marker")
    block = data[at + len(MARKER):]

    def resolve(value, where):
        if isinstance(value, dict):
            if value.get("encoding") == "raw-le" and "dtype" in value:
                code, size = DTYPES.get(value["dtype"], (None, 0))
                if code is None:
                    raise Failure(f"{path}: {where}: unknown dtype {value['dtype']!r}")
                offset, nbytes, shape = value["offset"], value["bytes"], value["shape"]
                if offset < 0 or offset + nbytes > len(block):
                    raise Failure(f"{path}: {where}: runs past the binary block")
                a = array.array(code)
                a.frombytes(block[offset:offset + nbytes])
                if sys.byteorder != "little":
                    a.byteswap()
                flat = a.tolist()
                if len(shape) == 2:
                    w = shape[1]
                    return [flat[i:i + w] for i in range(0, len(flat), w)]
                return flat
            return {k: resolve(v, f"{where}.{k}" if where else k) for k, v in value.items()}
        if isinstance(value, list):
            return [resolve(v, f"{where}[{i}]") for i, v in enumerate(value)]
        return value

    return resolve(doc, "")


def constant(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise Failure(f"{where}: {value!r}: only constant values are supported by {PROG} (no expressions)")
    if not math.isfinite(value):
        raise Failure(f"{where}: not a finite number")
    return float(value)


def orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])


# ---- the discrete problem -----------------------------------------------------------------------
class Problem:
    def __init__(self, grid_path, system_path):
        grid = load_stage_file(grid_path)
        system = load_stage_file(system_path)
        if grid.get("format") != "offsetmesh-grid":
            raise Failure(f"{grid_path}: not a grid file (format {grid.get('format')!r})")
        if system.get("format") != "offsetmesh-system":
            raise Failure(f"{system_path}: not a system file (format {system.get('format')!r})")
        if (system.get("time") or {}).get("mode") == "transient":
            raise Failure(f"{system_path}: a transient problem; {PROG} solves steady problems only")
        self.grid_path, self.system_path = grid_path, system_path
        self.nodes = [(float(p[0]), float(p[1])) for p in grid["nodes"]]
        self.triangles = [tuple(int(v) for v in t) for t in grid["triangles"]]
        self.material = [int(m) for m in grid["triangle_material"]]
        self.edges = [(int(e[0]), int(e[1]), int(e[2])) for e in grid["boundary_edges"]]
        n = len(self.nodes)
        self.area = []
        for i, t in enumerate(self.triangles):
            if not all(0 <= v < n for v in t):
                raise Failure(f"{grid_path}: triangles[{i}]: node index out of range ({n} nodes)")
            a2 = orient(*(self.nodes[v] for v in t))
            if not a2 > 0:
                raise Failure(f"{grid_path}: triangles[{i}]: not counter-clockwise with positive area")
            self.area.append(a2 / 2)
        self.materials = {}
        for i, m in enumerate(system.get("materials", [])):
            where = f"{system_path}: materials[{i}]"
            k = m.get("k", 1.0)
            if isinstance(k, list):
                kk = [constant(k[0][0], where + ".k"), constant(k[0][1], where + ".k"),
                      constant(k[1][0], where + ".k"), constant(k[1][1], where + ".k")]
            else:
                kv = constant(k, where + ".k")
                kk = [kv, 0.0, 0.0, kv]
            self.materials[int(m["id"])] = {"k": kk, "omega": constant(m.get("omega", 0.0), where + ".omega"),
                                            "Ta": constant(m.get("Ta", 0.0), where + ".Ta"), "name": m.get("name", "")}
        for i, mid in enumerate(self.material):
            if mid not in self.materials:
                raise Failure(f"{system_path}: material {mid} (triangle {i} of {grid_path}) has no properties")
        self.bcs = {int(b["group"]): b for b in system.get("boundary_conditions", [])}
        self.sources = system.get("sources", [])

    def assemble(self):
        """The operator as rows {column: value} and the load vector."""
        n = len(self.nodes)
        rows = [dict() for _ in range(n)]
        f = [0.0] * n

        def add(i, j, v):
            rows[i][j] = rows[i].get(j, 0.0) + v

        for e, t in enumerate(self.triangles):
            m = self.materials[self.material[e]]
            p = [self.nodes[v] for v in t]
            area = self.area[e]
            gx = [p[1][1] - p[2][1], p[2][1] - p[0][1], p[0][1] - p[1][1]]  # 2A grad phi
            gy = [p[2][0] - p[1][0], p[0][0] - p[2][0], p[1][0] - p[0][0]]
            k = m["k"]
            for b in range(3):
                kx = k[0] * gx[b] + k[1] * gy[b]
                ky = k[2] * gx[b] + k[3] * gy[b]
                for a in range(3):
                    add(t[a], t[b], (gx[a] * kx + gy[a] * ky) / (4 * area))
            if m["omega"] != 0:
                for a in range(3):
                    for b in range(3):
                        add(t[a], t[b], m["omega"] * area * (2 if a == b else 1) / 12)
                    f[t[a]] += m["omega"] * m["Ta"] * area / 3
        edges_of = {}
        for a, b, g in self.edges:
            if g >= 1:
                edges_of.setdefault(g, []).append((a, b))
        insulated = sorted(g for g in edges_of if g not in self.bcs)
        if insulated and not QUIET:
            sys.stderr.write(f"{PROG}: warning: {self.system_path}: boundary group(s) {', '.join(map(str, insulated))} "
                             f"have no condition: insulated (zero flux)\n")
        self.dirichlet = {}
        for g in sorted(edges_of, reverse=True):  # the lower group id is written last and wins
            bc = self.bcs.get(g)
            if bc is None:
                continue
            where = f"{self.system_path}: boundary group {g}"
            kind = bc.get("type")
            for a, b in edges_of[g]:
                pa, pb = self.nodes[a], self.nodes[b]
                length = math.hypot(pb[0] - pa[0], pb[1] - pa[1])
                if kind == "dirichlet":
                    value = constant(bc.get("value"), where + ".value")
                    self.dirichlet[a] = self.dirichlet[b] = value
                elif kind == "neumann":
                    q = constant(bc.get("value"), where + ".value")
                    f[a] -= q * length / 2
                    f[b] -= q * length / 2
                elif kind == "robin":
                    h, tamb = constant(bc.get("h"), where + ".h"), constant(bc.get("Tamb"), where + ".Tamb")
                    add(a, a, h * length / 3)
                    add(b, b, h * length / 3)
                    add(a, b, h * length / 6)
                    add(b, a, h * length / 6)
                    f[a] += h * tamb * length / 2
                    f[b] += h * tamb * length / 2
                else:
                    raise Failure(f"{where}: unknown condition type {kind!r}")
        for i, s in enumerate(self.sources):
            self.add_source(s, f"{self.system_path}: sources[{i}]", f)
        return rows, f

    def add_source(self, s, where, f):
        strength = constant(s.get("strength"), where + ".strength")
        kind = s.get("type")
        if kind == "area":
            wanted = None
            if s.get("material"):
                ids = [i for i, m in self.materials.items() if m["name"] == s["material"] or str(i) == s["material"]]
                if not ids:
                    raise Failure(f"{where}: material {s['material']!r} is not a material of the system")
                wanted = ids[0]
            for e, t in enumerate(self.triangles):
                if wanted is None or self.material[e] == wanted:
                    for v in t:
                        f[v] += strength * self.area[e] / 3
        elif kind == "point":
            c = (float(s["center"][0]), float(s["center"][1]))
            for e, t in enumerate(self.triangles):
                pa, pb, pc = (self.nodes[v] for v in t)
                a2 = 2 * self.area[e]
                lam = (orient(c, pb, pc) / a2, orient(pa, c, pc) / a2, orient(pa, pb, c) / a2)
                if min(lam) >= -POINT_TOLERANCE:
                    for v, l in zip(t, lam):
                        f[v] += strength * l
                    return
            raise Failure(f"{where}: the point source at {c} lies outside the grid")
        elif kind == "disc":
            c, r = (float(s["center"][0]), float(s["center"][1])), float(s["radius"])
            for e, t in enumerate(self.triangles):
                p = [self.nodes[v] for v in t]
                if (min(q[0] for q in p) > c[0] + r or max(q[0] for q in p) < c[0] - r or
                        min(q[1] for q in p) > c[1] + r or max(q[1] for q in p) < c[1] - r):
                    continue
                out = [0.0, 0.0, 0.0]
                disc_part(p, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), self.area[e], DISC_DEPTH, c, r,
                          strength, out)
                for v, o in zip(t, out):
                    f[v] += o
        else:
            raise Failure(f"{where}: unknown source type {kind!r}")


def disc_part(p, bary, sub_area, depth, c, r, s, out):
    """The disc source on a sub-triangle (corners BARY in the parent's barycentric coordinates)."""
    corner = [(sum(p[a][0] * b[a] for a in range(3)), sum(p[a][1] * b[a] for a in range(3))) for b in bary]
    inside = [math.hypot(q[0] - c[0], q[1] - c[1]) <= r for q in corner]

    def whole():
        w = s * sub_area / 3
        for b in bary:
            for a in range(3):
                out[a] += w * b[a]

    if all(inside):
        return whole()
    if not any(inside):
        far = True
        for i in range(3):
            a, b = corner[i], corner[(i + 1) % 3]
            ex, ey = b[0] - a[0], b[1] - a[1]
            len2 = ex * ex + ey * ey
            u = min(max(((c[0] - a[0]) * ex + (c[1] - a[1]) * ey) / len2, 0.0), 1.0) if len2 > 0 else 0.0
            far = far and math.hypot(c[0] - a[0] - u * ex, c[1] - a[1] - u * ey) > r
        centre_in = all(orient(corner[i], corner[(i + 1) % 3], c) >= 0 for i in range(3))
        if far and not centre_in:
            return
    if depth == 0:
        g = ((corner[0][0] + corner[1][0] + corner[2][0]) / 3, (corner[0][1] + corner[1][1] + corner[2][1]) / 3)
        if math.hypot(g[0] - c[0], g[1] - c[1]) <= r:
            whole()
        return
    m = [tuple(0.5 * (bary[i][a] + bary[(i + 1) % 3][a]) for a in range(3)) for i in range(3)]
    for part in ((bary[0], m[0], m[2]), (m[0], bary[1], m[1]), (m[2], m[1], bary[2]), (m[0], m[1], m[2])):
        disc_part(p, part, sub_area / 4, depth - 1, c, r, s, out)


# ---- the linear solve -----------------------------------------------------------------------------
def solve(rows, f, dirichlet, n):
    """Eliminates the Dirichlet rows, factors the rest (envelope Cholesky) and returns T."""
    T = [0.0] * n
    for i, v in dirichlet.items():
        T[i] = v
    free = [i for i in range(n) if i not in dirichlet]
    index = {node: k for k, node in enumerate(free)}
    m = len(free)
    # Row k of the lower triangle: columns first[k]..k, stored densely.
    first, L, b = [0] * m, [None] * m, [0.0] * m
    for k, node in enumerate(free):
        rhs = f[node]
        cols = {}
        for j, v in rows[node].items():
            if j in dirichlet:
                rhs -= v * dirichlet[j]
            else:
                cols[index[j]] = v
        b[k] = rhs
        lo = min(c for c in cols if c <= k) if cols else k
        first[k] = lo
        row = [0.0] * (k - lo + 1)
        for c, v in cols.items():
            if c <= k:
                row[c - lo] = v
        L[k] = row
    mul = operator.mul
    for k in range(m):
        lo, row = first[k], L[k]
        for j in range(lo, k + 1):
            lj, rj = first[j], L[j]
            start = max(lo, lj)
            dot = sum(map(mul, row[start - lo:j - lo], rj[start - lj:j - lj]))
            if j < k:
                row[j - lo] = (row[j - lo] - dot) / rj[j - lj]
            else:
                d = row[k - lo] - dot
                if not d > 0:
                    raise Failure(f"the matrix is not positive definite at node {free[k]} (a floating or singular problem: "
                                  f"give one boundary group a Dirichlet or Robin condition)")
                row[k - lo] = math.sqrt(d)
    y = [0.0] * m
    for k in range(m):
        lo, row = first[k], L[k]
        y[k] = (b[k] - sum(map(mul, row[:k - lo], y[lo:k]))) / row[k - lo]
    x = y
    for k in range(m - 1, -1, -1):
        x[k] /= L[k][k - first[k]]
        xk, lo, row = x[k], first[k], L[k]
        for j in range(lo, k):
            x[j] -= row[j - lo] * xk
    for k, node in enumerate(free):
        T[node] = x[k]
    return T


def gradients(problem, T):
    n = len(T)
    gx, gy, w = [0.0] * n, [0.0] * n, [0.0] * n
    for e, t in enumerate(problem.triangles):
        (x0, y0), (x1, y1), (x2, y2) = (problem.nodes[v] for v in t)
        a2 = 2 * problem.area[e]
        ex = ((y1 - y2) * T[t[0]] + (y2 - y0) * T[t[1]] + (y0 - y1) * T[t[2]]) / a2
        ey = ((x2 - x1) * T[t[0]] + (x0 - x2) * T[t[1]] + (x1 - x0) * T[t[2]]) / a2
        for v in t:
            gx[v] += problem.area[e] * ex
            gy[v] += problem.area[e] * ey
            w[v] += problem.area[e]
    return [[gx[i] / w[i], gy[i] / w[i]] if w[i] > 0 else [0.0, 0.0] for i in range(n)]


def write_atomic(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    try:
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as e:
        raise Failure(f"{path}: cannot write: {e}")


QUIET = False


def main(argv):
    global QUIET
    usage = f"usage: {PROG}.py GRID SYSTEM -o SOLUTION [--vtu VTU] [-q|-v]"
    positional, out, i = [], None, 0
    while i < len(argv):
        a = argv[i]
        if a in ("-o", "--output", "--vtu"):
            if i + 1 >= len(argv):
                print(usage, file=sys.stderr)
                return 2
            if a != "--vtu":
                out = argv[i + 1]
            i += 2
            continue
        if a in ("-q", "--quiet"):
            QUIET = True
        elif a in ("-v", "--verbose"):
            pass
        elif a.startswith("-"):
            print(f"{PROG}: unknown option {a}\n{usage}", file=sys.stderr)
            return 2
        else:
            positional.append(a)
        i += 1
    if len(positional) != 2 or not out:
        print(usage, file=sys.stderr)
        return 2
    try:
        problem = Problem(*positional)
        rows, f = problem.assemble()
        T = solve(rows, f, problem.dirichlet, len(problem.nodes))
        doc = {"format": "offsetmesh-solution", "version": 1, "node_count": len(T), "grid": positional[0],
               "solver": PROG, "steps": [{"time": 0.0, "T": T, "grad": gradients(problem, T)}]}
        write_atomic(out, json.dumps(doc))
    except (Failure, KeyError, TypeError, ValueError, IndexError) as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
