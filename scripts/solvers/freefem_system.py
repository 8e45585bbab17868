#!/usr/bin/env python3
"""FreeFem++ in place of fem2d: prepares a FreeFem++ run for an offsetmesh grid and system file,
and turns FreeFem's nodal values into an offsetmesh solution file.

  freefem_system.py edp GRID SYSTEM WORKDIR      write WORKDIR/{mesh.mesh, load.txt, dirichlet.txt,
                                                 solve.edp}; FreeFem++ solve.edp writes WORKDIR/T.txt
  freefem_system.py solution GRID VALUES OUT [VTU]  write the solution file OUT (T + recovered
                                                 gradients) and optionally a VTU file

GRID is a grid file (formats/grid.md, either encoding) or a medit mesh (triangle label = material
id, edge label = boundary group id). The discrete problem is fem2d's, term for term:
  - FreeFem++ assembles the operator: int K grad T . grad v + int omega T v + int_Robin h T v, with
    quadrature exact for these P1 products (h an expression: 3-point Gauss, fem2d's edge rule),
    and T = T_D on the Dirichlet groups (exact row replacement, tgv = -1);
  - the right-hand side is assembled here exactly as tools/fem2d assembles it (sources.cpp,
    boundary_conditions.cpp, assembly.cpp): area sources (degree-5 rule for expressions), disc
    sources by the same recursive subdivision of the triangles the circle cuts (depth 7), point
    sources on the first triangle that holds them, Neumann and Robin h Tamb loads, the perfusion
    load omega Ta; FreeFem++ reads it as a vector;
  - the Dirichlet values are taken at the nodes, a node on two Dirichlet groups taking the lower
    group id's value;
  - a boundary group without a condition is insulated (zero flux), with a warning listing them.
Only steady problems (expressions are taken at t = 0). Python 3 standard library only.
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "formats"))
import expression  # noqa: E402
import stage_file  # noqa: E402

DISC_REFINEMENT_DEPTH = 7          # tools/fem2d/sources.hpp, disc_refinement_depth
POINT_LOCATION_TOLERANCE = 1e-12   # tools/fem2d/sources.cpp, relative to the triangle's area
# Dunavant's 7-point rule (degree 5) and 3-point Gauss on edges (degree 5): tools/fem2d/quadrature.hpp.
_A1, _B1, _W1 = 0.059715871789769820, 0.470142064105115090, 0.132394152788506181
_A2, _B2, _W2 = 0.797426985353087322, 0.101286507323456339, 0.125939180544827153
TRIANGLE_RULE = [(1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225), (_A1, _B1, _B1, _W1), (_B1, _A1, _B1, _W1), (_B1, _B1, _A1, _W1),
                 (_A2, _B2, _B2, _W2), (_B2, _A2, _B2, _W2), (_B2, _B2, _A2, _W2)]
_D = 0.5 * math.sqrt(0.6)
EDGE_RULE = [(0.5 - _D, 5.0 / 18), (0.5, 8.0 / 18), (0.5 + _D, 5.0 / 18)]


def fail(message):
    sys.stderr.write("freefem_system: error: " + message + "\n")
    sys.exit(1)


def warn(message):
    sys.stderr.write("freefem_system: warning: " + message + "\n")


class Mesh:
    """nodes [(x, y)], triangles [(a, b, c)], material [id per triangle], edges [(a, b, group)],
    group_names {id: name}, material_names {id: name}; indices 0-based."""

    def __init__(self, nodes, triangles, material, edges, group_names=None, material_names=None):
        self.nodes, self.triangles, self.material, self.edges = nodes, triangles, material, edges
        self.group_names = group_names or {}
        self.material_names = material_names or {}


def read_grid(path):
    if path.endswith(".mesh"):
        return read_medit(path)
    try:
        g = stage_file.load(path, as_numpy=False)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot read the grid file: {e}")
    if g.get("format") != "offsetmesh-grid":
        fail(f"{path}: not an offsetmesh grid file (format {g.get('format')!r})")
    try:
        nodes = [(float(p[0]), float(p[1])) for p in g["nodes"]]
        triangles = [(int(t[0]), int(t[1]), int(t[2])) for t in g["triangles"]]
        material = [int(m) for m in g["triangle_material"]]
        edges = [(int(e[0]), int(e[1]), int(e[2])) for e in g["boundary_edges"]]
    except (KeyError, TypeError, IndexError, ValueError) as e:
        fail(f"{path}: the grid file lacks nodes, triangles, triangle_material or boundary_edges ({e})")
    return Mesh(nodes, triangles, material, edges, {int(x["id"]): x.get("name", "") for x in g.get("groups", [])},
                {int(x["id"]): x.get("name", "") for x in g.get("materials", [])})


def read_medit(path):
    try:
        with open(path) as f:
            tokens = f.read().split()
    except OSError as e:
        fail(f"{path}: cannot read the medit mesh: {e}")
    nodes, triangles, material, edges = [], [], [], []
    i = 0
    while i < len(tokens):
        word = tokens[i]
        if word == "Vertices":
            n = int(tokens[i + 1]); i += 2
            for _ in range(n):
                nodes.append((float(tokens[i]), float(tokens[i + 1]))); i += 3
        elif word == "Triangles":
            n = int(tokens[i + 1]); i += 2
            for _ in range(n):
                triangles.append((int(tokens[i]) - 1, int(tokens[i + 1]) - 1, int(tokens[i + 2]) - 1))
                material.append(int(tokens[i + 3])); i += 4
        elif word == "Edges":
            n = int(tokens[i + 1]); i += 2
            for _ in range(n):
                edges.append((int(tokens[i]) - 1, int(tokens[i + 1]) - 1, int(tokens[i + 2]))); i += 3
        else:
            i += 1
    if not nodes or not triangles:
        fail(f"{path}: no vertices or triangles in the medit mesh")
    return Mesh(nodes, triangles, material, edges)


def write_medit(path, mesh):
    """The mesh as FreeFem++ readmesh reads it; vertices in grid order (FreeFem's P1 dofs)."""
    out = ["MeshVersionFormatted 2", "Dimension 2", "Vertices", str(len(mesh.nodes))]
    out += [f"{x!r} {y!r} 0" for x, y in mesh.nodes]
    out += ["Triangles", str(len(mesh.triangles))]
    out += [f"{a + 1} {b + 1} {c + 1} {m}" for (a, b, c), m in zip(mesh.triangles, mesh.material)]
    out += ["Edges", str(len(mesh.edges))]
    out += [f"{a + 1} {b + 1} {g}" for a, b, g in mesh.edges]
    out += ["End", ""]
    with open(path, "w") as f:
        f.write("\n".join(out))


def orient2d(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])


def point_segment_distance(p, a, b):
    abx, aby = b[0] - a[0], b[1] - a[1]
    len2 = abx * abx + aby * aby
    t = ((p[0] - a[0]) * abx + (p[1] - a[1]) * aby) / len2 if len2 > 0 else 0.0
    t = min(max(t, 0.0), 1.0)
    return math.hypot(p[0] - (a[0] + abx * t), p[1] - (a[1] + aby * t))


class Source:
    def __init__(self, raw, where, mesh, system_materials):
        self.type = raw.get("type")
        if self.type not in ("area", "disc", "point"):
            fail(f"{where}: unknown source type {self.type!r}")
        self.strength = parse(raw.get("strength"), where + ".strength")
        self.material = None
        if self.type == "area" and raw.get("material"):
            name = raw["material"]
            ids = [m["id"] for m in system_materials if m.get("name") == name or str(m["id"]) == name]
            ids += [i for i, n in mesh.material_names.items() if n == name]
            if not ids:
                fail(f"{where}: material '{name}' is not a material of the system")
            self.material = ids[0]
        if self.type != "area":
            c = raw.get("center")
            if not (isinstance(c, list) and len(c) == 2 and all(isinstance(v, (int, float)) and math.isfinite(v) for v in c)):
                fail(f"{where}: centre is not a finite point")
            self.center = (float(c[0]), float(c[1]))
        if self.type == "disc":
            r = raw.get("radius")
            if not (isinstance(r, (int, float)) and math.isfinite(r) and r > 0):
                fail(f"{where}: disc radius must be > 0")
            self.radius = float(r)


def parse(value, where):
    try:
        return expression.parse(value, where)
    except expression.ExpressionError as e:
        fail(str(e))


def add_subtriangle(s, p, bary, sub_area, out):
    """int over a sub-triangle (barycentric corners BARY in triangle P) of S phi_a, as fem2d."""
    if s.strength.is_constant():
        w = s.strength.eval(0, 0) * sub_area / 3
        for c in range(3):
            for a in range(3):
                out[a] += w * bary[c][a]
        return
    for q0, q1, q2, qw in TRIANGLE_RULE:
        lam = [q0 * bary[0][a] + q1 * bary[1][a] + q2 * bary[2][a] for a in range(3)]
        x = p[0][0] * lam[0] + p[1][0] * lam[1] + p[2][0] * lam[2]
        y = p[0][1] * lam[0] + p[1][1] * lam[1] + p[2][1] * lam[2]
        w = s.strength.eval(x, y) * qw * sub_area
        for a in range(3):
            out[a] += w * lam[a]


def inside_disc(x, s):
    return math.hypot(x[0] - s.center[0], x[1] - s.center[1]) <= s.radius


def integrate_disc(s, p, bary, sub_area, depth, out):
    corner = [(p[0][0] * b[0] + p[1][0] * b[1] + p[2][0] * b[2], p[0][1] * b[0] + p[1][1] * b[1] + p[2][1] * b[2])
              for b in bary]
    inside = sum(1 for c in corner if inside_disc(c, s))
    if inside == 3:
        return add_subtriangle(s, p, bary, sub_area, out)
    dmin = min(point_segment_distance(s.center, corner[c], corner[(c + 1) % 3]) for c in range(3))
    centre_inside = (orient2d(corner[0], corner[1], s.center) >= 0 and orient2d(corner[1], corner[2], s.center) >= 0
                     and orient2d(corner[2], corner[0], s.center) >= 0)
    if inside == 0 and dmin > s.radius and not centre_inside:
        return
    if depth == 0:
        centroid = ((corner[0][0] + corner[1][0] + corner[2][0]) / 3, (corner[0][1] + corner[1][1] + corner[2][1]) / 3)
        if inside_disc(centroid, s):
            add_subtriangle(s, p, bary, sub_area, out)
        return
    mid = [[0.5 * (bary[c][a] + bary[(c + 1) % 3][a]) for a in range(3)] for c in range(3)]
    for part in ((bary[0], mid[0], mid[2]), (mid[0], bary[1], mid[1]), (mid[2], mid[1], bary[2]), (mid[0], mid[1], mid[2])):
        integrate_disc(s, p, part, sub_area / 4, depth - 1, out)


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def add_source(mesh, area, s, name, f):
    if s.type == "point":
        for e, (a, b, c) in enumerate(mesh.triangles):
            pa, pb, pc = mesh.nodes[a], mesh.nodes[b], mesh.nodes[c]
            a2 = 2 * area[e]
            l0, l1, l2 = orient2d(s.center, pb, pc) / a2, orient2d(pa, s.center, pc) / a2, orient2d(pa, pb, s.center) / a2
            if min(l0, l1, l2) < -POINT_LOCATION_TOLERANCE:
                continue
            power = s.strength.eval(*s.center)
            f[a] += power * l0
            f[b] += power * l1
            f[c] += power * l2
            return
        fail(f"point source '{name}' at ({s.center[0]}, {s.center[1]}) lies outside the grid")
    for e, tri in enumerate(mesh.triangles):
        if s.type == "area" and s.material is not None and mesh.material[e] != s.material:
            continue
        p = [mesh.nodes[v] for v in tri]
        out = [0.0, 0.0, 0.0]
        if s.type == "area":
            add_subtriangle(s, p, IDENTITY, area[e], out)
        else:
            cx, cy, r = s.center[0], s.center[1], s.radius
            if (min(q[0] for q in p) > cx + r or max(q[0] for q in p) < cx - r or min(q[1] for q in p) > cy + r
                    or max(q[1] for q in p) < cy - r):
                continue
            integrate_disc(s, p, IDENTITY, area[e], DISC_REFINEMENT_DEPTH, out)
        for a in range(3):
            f[tri[a]] += out[a]


def material_props(m, where):
    k = m.get("k", 1.0)
    if isinstance(k, (int, float)):
        k = [[float(k), 0.0], [0.0, float(k)]]
    try:
        kk = [float(k[0][0]), float(k[0][1]), float(k[1][0]), float(k[1][1])]
    except (TypeError, IndexError, ValueError):
        fail(f"{where}.k: expected a number or a 2x2 tensor")
    omega, ta = float(m.get("omega", 0.0)), float(m.get("Ta", 0.0))
    if not all(math.isfinite(v) for v in kk + [omega, ta]):
        fail(f"{where}: a property is not a finite number")
    return kk, omega, ta


def ff_path(path):
    if '"' in path:
        fail(f"{path}: a path with a double quote cannot be handed to FreeFem++")
    return path


def check_names_agree(mesh, grid_path, system, system_path):
    """The grid and the system join by id; each id must carry the same name in both files
    (formats/README.md, "Names and ids"), or the properties of one material would be solved on
    another's triangles."""
    def table(entries):
        return {int(e["id"]): e.get("name", "") for e in entries if "id" in e}
    pairs = [("material", mesh.material_names, table(system.get("materials", []))),
             ("boundary group", mesh.group_names, table(system.get("groups", [])))]
    bc_names = {int(b["group"]): b["group_name"] for b in system.get("boundary_conditions", [])
                if "group" in b and b.get("group_name")}
    pairs.append(("boundary group", mesh.group_names, bc_names))
    for what, in_grid, in_system in pairs:
        for i, name in sorted(in_grid.items()):
            other = in_system.get(i)
            if name and other and other != name:
                fail(f"{grid_path} and {system_path} disagree on {what} {i}: it is '{name}' in the grid "
                     f"but '{other}' in the system file; make both from the same problem (rerun data_input, "
                     f"pre_process and post_process)")
        by_name = {n: i for i, n in in_system.items() if n}
        for i, name in sorted(in_grid.items()):
            j = by_name.get(name)
            if name and j is not None and j != i:
                fail(f"{grid_path} and {system_path} disagree on {what} '{name}': it is id {i} in the grid "
                     f"but id {j} in the system file; make both from the same problem")


def write_edp(grid_path, system_path, workdir):
    try:
        with open(system_path) as f:
            system = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{system_path}: cannot read the system file: {e}")
    if system.get("format") != "offsetmesh-system":
        fail(f"{system_path}: not an offsetmesh system file")
    if system.get("time", {}).get("mode") == "transient":
        fail(f"{system_path}: transient problem; freefem.sh solves steady problems only (use fem2d)")
    mesh = read_grid(grid_path)
    n = len(mesh.nodes)
    area = []
    for e, (a, b, c) in enumerate(mesh.triangles):
        if not all(0 <= v < n for v in (a, b, c)):
            fail(f"{grid_path}: triangle {e} refers to a node that does not exist ({n} nodes)")
        a2 = orient2d(mesh.nodes[a], mesh.nodes[b], mesh.nodes[c])
        if not a2 > 0:
            fail(f"{grid_path}: triangle {e} is inverted or degenerate")
        area.append(0.5 * a2)

    check_names_agree(mesh, grid_path, system, system_path)

    # 1. Materials by id.
    materials = {}
    for i, m in enumerate(system.get("materials", [])):
        materials[int(m["id"])] = material_props(m, f"{system_path}: materials[{i}] (material {m.get('name', '')!r})")
    for e, mid in enumerate(mesh.material):
        if mid not in materials:
            name = mesh.material_names.get(mid, "")
            fail(f"{system_path}: material {mid}" + (f" ('{name}')" if name else "") +
                 f", used by triangle {e} of {grid_path}, has no properties")
    used = sorted(set(mesh.material))

    # 2. Boundary groups with edges on the grid (group 0: interfaces), in group id order as fem2d.
    bcs = {}
    for i, b in enumerate(system.get("boundary_conditions", [])):
        g = int(b["group"])
        if g in bcs:
            fail(f"{system_path}: boundary group {g} has two boundary conditions")
        bcs[g] = b
    edges_of = {}
    for a, b, g in mesh.edges:
        if not (0 <= a < n and 0 <= b < n and a != b):
            fail(f"{grid_path}: a boundary edge refers to nodes that do not exist")
        if g > 0:
            edges_of.setdefault(g, []).append((a, b))
    insulated = [g for g in sorted(edges_of) if g not in bcs]
    if insulated:
        listed = ", ".join(f"{g}" + (f" ('{mesh.group_names[g]}')" if mesh.group_names.get(g) else "") for g in insulated)
        warn(f"{system_path}: boundary group(s) {listed} of {grid_path} have no boundary condition: insulated (zero flux)")
    groups = [g for g in sorted(edges_of) if g in bcs]

    # 3. The right-hand side, as fem2d assembles it (sources, boundary loads, perfusion load).
    f = [0.0] * n
    for i, raw in enumerate(system.get("sources", [])):
        where = f"{system_path}: sources[{i}]" + (f" ('{raw['name']}')" if raw.get("name") else "")
        add_source(mesh, area, Source(raw, where, mesh, system.get("materials", [])), raw.get("name", ""), f)
    robin_h = {}
    has_dirichlet = anchored = False
    for g in groups:
        b = bcs[g]
        where = f"{system_path}: boundary group {g}"
        kind = b.get("type")
        if kind == "dirichlet":
            has_dirichlet = True
            continue
        if kind == "neumann":
            value = parse(b.get("value"), where + ".value")
            g_of = lambda x, y, v=value: -v.eval(x, y)
            constant = value.is_constant()
        elif kind == "robin":
            h, tamb = parse(b.get("h"), where + ".h"), parse(b.get("Tamb"), where + ".Tamb")
            if h.is_constant() and h.eval(0, 0) < 0:
                fail(f"{where}: Robin coefficient h must be >= 0")
            robin_h[g] = h
            anchored = True
            g_of = lambda x, y, h=h, tamb=tamb: h.eval(x, y) * tamb.eval(x, y)
            constant = h.is_constant() and tamb.is_constant()
        else:
            fail(f"{where}: unknown boundary condition type {kind!r}")
        for a, c in edges_of[g]:
            pa, pc = mesh.nodes[a], mesh.nodes[c]
            length = math.hypot(pc[0] - pa[0], pc[1] - pa[1])
            if constant:
                fa = fc = g_of(0, 0) * length / 2
            else:
                fa = fc = 0.0
                for s, w in EDGE_RULE:
                    v = g_of(pa[0] + (pc[0] - pa[0]) * s, pa[1] + (pc[1] - pa[1]) * s)
                    fa += v * w * length * (1 - s)
                    fc += v * w * length * s
            f[a] += fa
            f[c] += fc
    for e, tri in enumerate(mesh.triangles):
        _, omega, ta = materials[mesh.material[e]]
        if omega != 0:
            share = omega * ta * area[e] / 3
            for v in tri:
                f[v] += share
    anchored |= any(materials[m][1] > 0 for m in used)
    if not has_dirichlet and not anchored:
        fail(f"{system_path}: the steady problem has only Neumann boundaries and no perfusion, so the temperature "
             "is fixed only up to a constant; give one boundary group a Dirichlet or Robin condition")

    # 4. Dirichlet values at the nodes, the lower group id winning; their rows hold the value.
    dirichlet = [g for g in groups if bcs[g].get("type") == "dirichlet"]
    td = [0.0] * n
    owner = [None] * n
    for g in reversed(dirichlet):
        for a, c in edges_of[g]:
            owner[a] = owner[c] = g
    values = {g: parse(bcs[g].get("value"), f"{system_path}: boundary group {g}.value") for g in dirichlet}
    for i in range(n):
        if owner[i] is not None:
            td[i] = values[owner[i]].eval(*mesh.nodes[i])
            f[i] = td[i]

    # 5. The FreeFem++ script.
    write_medit(os.path.join(workdir, "mesh.mesh"), mesh)
    with open(os.path.join(workdir, "load.txt"), "w") as out:
        out.write("\n".join(repr(v) for v in f) + "\n")
    with open(os.path.join(workdir, "dirichlet.txt"), "w") as out:
        out.write("\n".join(repr(v) for v in td) + "\n")

    def per_region(field):
        terms = [f"(region=={mid})*({field(materials[mid])!r})" for mid in used if field(materials[mid]) != 0]
        return " + ".join(terms) if terms else "0."

    w = ff_path(os.path.abspath(workdir))
    lines = [
        "// generated by scripts/solvers/freefem_system.py",
        f'mesh Th = readmesh("{w}/mesh.mesh");',
        "fespace Vh(Th, P1);",
        "Vh T, v, Td;",
        f"if (Vh.ndof != {n}) {{ cout << \"freefem_system: readmesh gave \" << Vh.ndof << \" dofs for {n} nodes\" << endl; exit(1); }}",
        "real[int] F(Vh.ndof);",
        f'{{ ifstream in("{w}/load.txt"); for (int i = 0; i < Vh.ndof; i++) in >> F[i]; }}',
        f'{{ ifstream in("{w}/dirichlet.txt"); for (int i = 0; i < Vh.ndof; i++) in >> Td[][i]; }}',
        f"func kxx = {per_region(lambda m: m[0][0])};",
        f"func kxy = {per_region(lambda m: m[0][1])};",
        f"func kyx = {per_region(lambda m: m[0][2])};",
        f"func kyy = {per_region(lambda m: m[0][3])};",
        f"func om = {per_region(lambda m: m[1])};",
        "varf heat(T, v) =",
        "    int2d(Th, qforder=3)(kxx*dx(T)*dx(v) + kxy*dy(T)*dx(v) + kyx*dx(T)*dy(v) + kyy*dy(T)*dy(v))",
        "  + int2d(Th, qforder=3)(om*T*v)",
    ]
    lines += [f"  + int1d(Th, {g}, qfe=qf3pE)({h.freefem()}*T*v)" for g, h in robin_h.items()]
    if dirichlet:
        lines.append(f"  + on({', '.join(str(g) for g in dirichlet)}, T=Td)")
    lines += [
        ";",
        "real t0 = clock();",
        "matrix A = heat(Vh, Vh, tgv=-1, solver=sparsesolver);",
        "T[] = A^-1 * F;",
        'cout << "freefem solve seconds " << (clock() - t0) << endl;',
        f'{{ ofstream out("{w}/T.txt"); out.precision(17); out << T[].n << endl;',
        "  for (int i = 0; i < T[].n; i++) out << T[][i] << endl; }",
    ]
    with open(os.path.join(workdir, "solve.edp"), "w") as out:
        out.write("\n".join(lines) + "\n")


def atomic_write(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def vtu_text(mesh, T, grad):
    """ParaView file with fem2d's arrays: temperature, gradient (point data), material (cell data)."""
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">',
           f'<UnstructuredGrid>\n<Piece NumberOfPoints="{len(mesh.nodes)}" NumberOfCells="{len(mesh.triangles)}">',
           '<Points>\n<DataArray type="Float64" NumberOfComponents="3" format="ascii">']
    out += [f"{x!r} {y!r} 0" for x, y in mesh.nodes]
    out += ['</DataArray>\n</Points>\n<Cells>\n<DataArray type="Int64" Name="connectivity" format="ascii">']
    out += [f"{a} {b} {c}" for a, b, c in mesh.triangles]
    out += ['</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">']
    out += [str(3 * (k + 1)) for k in range(len(mesh.triangles))]
    out += ['</DataArray>\n<DataArray type="UInt8" Name="types" format="ascii">']
    out += ["5"] * len(mesh.triangles)
    out += ['</DataArray>\n</Cells>\n<PointData Scalars="temperature" Vectors="gradient">',
            '<DataArray type="Float64" Name="temperature" format="ascii">']
    out += [repr(v) for v in T]
    out += ['</DataArray>\n<DataArray type="Float64" Name="gradient" NumberOfComponents="3" format="ascii">']
    out += [f"{g[0]!r} {g[1]!r} 0" for g in grad]
    out += ['</DataArray>\n</PointData>\n<CellData Scalars="material">',
            '<DataArray type="Int32" Name="material" format="ascii">']
    out += [str(m) for m in mesh.material]
    out += ['</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n']
    return "\n".join(out)


def recover_gradients(mesh, T):
    """Area-weighted averages of the element gradients (formats/p1_gradients.cpp)."""
    n = len(T)
    gx, gy, w = [0.0] * n, [0.0] * n, [0.0] * n
    for a, b, c in mesh.triangles:
        (x0, y0), (x1, y1), (x2, y2) = mesh.nodes[a], mesh.nodes[b], mesh.nodes[c]
        area = 0.5 * orient2d(mesh.nodes[a], mesh.nodes[b], mesh.nodes[c])
        ex = 0.5 * ((y1 - y2) * T[a] + (y2 - y0) * T[b] + (y0 - y1) * T[c])
        ey = 0.5 * ((x2 - x1) * T[a] + (x0 - x2) * T[b] + (x1 - x0) * T[c])
        for v in (a, b, c):
            gx[v] += ex
            gy[v] += ey
            w[v] += area
    return [[gx[i] / w[i], gy[i] / w[i]] if w[i] > 0 else [0.0, 0.0] for i in range(n)]


def write_solution(grid_path, values_path, out_path, vtu_path=None):
    mesh = read_grid(grid_path)
    try:
        with open(values_path) as f:
            data = f.read().split()
        n = int(data[0])
        T = [float(v) for v in data[1:1 + n]]
    except (OSError, ValueError, IndexError) as e:
        fail(f"{values_path}: cannot read FreeFem++'s values: {e}")
    if n != len(mesh.nodes) or len(T) != n:
        fail(f"{values_path}: {len(T)} values for {len(mesh.nodes)} nodes of {grid_path}")
    if not all(math.isfinite(v) for v in T):
        fail(f"{values_path}: FreeFem++ gave a temperature that is not finite (a singular system?)")
    grad = recover_gradients(mesh, T)
    doc = {"format": "offsetmesh-solution", "version": 1, "node_count": n, "grid": grid_path, "solver": "freefem",
           "steps": [{"time": 0.0, "T": T, "grad": grad}]}
    atomic_write(out_path, json.dumps(doc))
    if vtu_path:
        atomic_write(vtu_path, vtu_text(mesh, T, grad))


def main(argv):
    if len(argv) == 5 and argv[1] == "edp":
        write_edp(*argv[2:])
    elif len(argv) in (5, 6) and argv[1] == "solution":
        write_solution(*argv[2:])
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)


if __name__ == "__main__":
    main(sys.argv)
