#!/usr/bin/env python3
"""Writes data/hyperthermia/problem.json: a schematic transverse CT section of the pelvis at the
level of the acetabulum (anterior = +y, the patient's left = +x, dimensionless length: the body is
about 1.0 wide and 0.7 deep), with the tissues of Sullivan & Zhang (1997), section 5:

  body outline (muscle)  closed cubic B-spline: a flattened anterior wall, the hips widest just
                         anterior of the mid-plane, two gluteal bulges and a shallow midline cleft
                         posteriorly;
  bladder                anterior, midline, rounded with a flattened base (posterior wall);
  two bone sections      the hip bones (acetabulum with the pubic ramus running anteromedially
                         and the ischium posteriorly): a curved bar each side, mirror images;
  tumor                  posterior of the bladder (a cervical/rectal site), slightly lobulated,
                         about 0.17 wide and 0.12 deep: equivalent radius about 0.07, i.e. about
                         1.3 penetration depths sqrt(k/omega) = 0.055;
  antenna-1, antenna-2   two interstitial microwave antennas, discs of radius 0.01 on the tumor's
                         long axis 0.07 apart, each its own region with the tumor's properties,
                         each a disc source of the one unknown strength (1, scaled by fem2d
                         --source-scale).

Every outline is a closed periodic cubic B-spline through hand-placed control points (the curve
passes near, not through them); rerun this script after changing them and check the printed
extents and gaps. Properties: the paper's (omega = 1, Ta = 0 everywhere; T = 0 on the skin)."""
import json
import math
import os

BOUNDARY_RESOLUTION = 100   # h0 = 0.01: ~0.2 penetration depths, 6-7 segments per antenna
PHYSICS_RESOLUTION = 8      # the paper's
ANTENNA_RADIUS = 0.01
TUMOR_CENTER = (0.0, -0.075)
ANTENNA_OFFSET = 0.035      # antennas at TUMOR_CENTER +- (ANTENNA_OFFSET, 0)

# Body outline, right half (x >= 0), anterior midline to posterior midline; mirrored below.
BODY_RIGHT = [
    (0.0, 0.335), (0.12, 0.33), (0.25, 0.30), (0.36, 0.245), (0.45, 0.16), (0.505, 0.06),
    (0.515, -0.04), (0.49, -0.13), (0.43, -0.22), (0.34, -0.29), (0.22, -0.335), (0.10, -0.34),
    (0.035, -0.315), (0.0, -0.30),
]
# Bladder: centre (0, 0.14), about 0.24 wide, 0.15 deep, flattened posterior base.
BLADDER = [
    (0.0, 0.225), (0.07, 0.22), (0.115, 0.19), (0.13, 0.14), (0.115, 0.09), (0.07, 0.065),
    (0.0, 0.06), (-0.07, 0.065), (-0.115, 0.09), (-0.13, 0.14), (-0.115, 0.19), (-0.07, 0.22),
]
# Right hip bone (x > 0): pubic ramus anteromedially, acetabular body, ischium posteriorly.
BONE_RIGHT = [
    (0.20, 0.15), (0.25, 0.16), (0.30, 0.12), (0.355, 0.06), (0.385, -0.01), (0.38, -0.08),
    (0.345, -0.13), (0.30, -0.14), (0.285, -0.09), (0.29, -0.02), (0.26, 0.04), (0.21, 0.09),
    (0.185, 0.125),
]
# Tumor: lobulated ellipse, semi-axes ~0.085 x 0.06 about TUMOR_CENTER (control points).
TUMOR_CONTROL = 16
TUMOR_SEMI_AXES = (0.085, 0.06)
TUMOR_LOBES = (0.03, 3, 0.4)   # relative amplitude, number of lobes, phase (rad)


def round6(p):
    return [round(p[0], 6) + 0.0, round(p[1], 6) + 0.0]


def mirror_closed_half(right):
    """Right half from the anterior to the posterior midline -> full loop, counter-clockwise."""
    left = [(-x, y) for (x, y) in right[1:-1]]
    full = list(reversed(right)) + left  # posterior midline, up the right side, then down the left
    return [round6(p) for p in full]


def tumor_control_points():
    cx, cy = TUMOR_CENTER
    a, b = TUMOR_SEMI_AXES
    amp, lobes, phase = TUMOR_LOBES
    pts = []
    for i in range(TUMOR_CONTROL):
        t = 2 * math.pi * i / TUMOR_CONTROL
        r = 1 + amp * math.sin(lobes * t + phase)
        pts.append(round6((cx + a * r * math.cos(t), cy + b * r * math.sin(t))))
    return pts


def bspline_closed(ctrl, samples_per_span=40):
    """Points on the periodic uniform cubic B-spline (as data_input evaluates it)."""
    n = len(ctrl)
    out = []
    for i in range(n):
        p = [ctrl[(i + j) % n] for j in range(4)]
        for s in range(samples_per_span):
            u = s / samples_per_span
            b = [(1 - u) ** 3 / 6, (3 * u**3 - 6 * u**2 + 4) / 6, (-3 * u**3 + 3 * u**2 + 3 * u + 1) / 6, u**3 / 6]
            out.append((sum(b[j] * p[j][0] for j in range(4)), sum(b[j] * p[j][1] for j in range(4))))
    return out


def extents(pts):
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return min(xs), max(xs), min(ys), max(ys)


def min_distance(a, b):
    return min(math.hypot(p[0] - q[0], p[1] - q[1]) for p in a for q in b)


def area(pts):
    return 0.5 * sum(pts[i][0] * pts[(i + 1) % len(pts)][1] - pts[(i + 1) % len(pts)][0] * pts[i][1]
                     for i in range(len(pts)))


body = mirror_closed_half(BODY_RIGHT)
bone_right = [round6(p) for p in BONE_RIGHT]
bone_left = [round6((-x, y)) for (x, y) in reversed(BONE_RIGHT)]
tumor = tumor_control_points()
antennas = [round6((TUMOR_CENTER[0] - ANTENNA_OFFSET, TUMOR_CENTER[1])),
            round6((TUMOR_CENTER[0] + ANTENNA_OFFSET, TUMOR_CENTER[1]))]

curves = {name: bspline_closed(c) for name, c in
          (("body", body), ("bladder", BLADDER), ("bone-left", bone_left), ("bone-right", bone_right), ("tumor", tumor))}
for name, pts in curves.items():
    x0, x1, y0, y1 = extents(pts)
    print(f"{name:10s} x [{x0:+.3f}, {x1:+.3f}]  y [{y0:+.3f}, {y1:+.3f}]  area {abs(area(pts)):.4f}")
print(f"tumor equivalent radius {math.sqrt(abs(area(curves['tumor'])) / math.pi):.4f}")
for a, b in (("tumor", "bladder"), ("tumor", "bone-right"), ("bladder", "bone-right"), ("bone-right", "body"),
             ("tumor", "body"), ("bladder", "body")):
    print(f"gap {a} - {b}: {min_distance(curves[a], curves[b]):.4f}")
for i, c in enumerate(antennas):
    d = min(math.hypot(p[0] - c[0], p[1] - c[1]) for p in curves["tumor"]) - ANTENNA_RADIUS
    print(f"antenna-{i + 1} at ({c[0]:+.3f}, {c[1]:+.3f}): {d:.4f} from the tumor outline")

materials_tumor = {"c": 0.5, "k": 0.003, "omega": 1.0, "Ta": 0.0}
problem = {
    "format": "offsetmesh-problem",
    "version": 1,
    "title": "Pelvic cross section for hyperthermia: muscle, bladder, two bones, tumor with two antennas "
             "(Sullivan & Zhang 1997, third example)",
    "units": "1",
    "boundary_resolution": BOUNDARY_RESOLUTION,
    "physics_resolution": PHYSICS_RESOLUTION,
    "entities": [
        {"name": "body", "type": "bspline", "degree": 3, "closed": True, "control_points": body, "group": "skin"},
        {"name": "bladder", "type": "bspline", "degree": 3, "closed": True, "control_points": [round6(p) for p in BLADDER]},
        {"name": "bone-left", "type": "bspline", "degree": 3, "closed": True, "control_points": bone_left},
        {"name": "bone-right", "type": "bspline", "degree": 3, "closed": True, "control_points": bone_right},
        {"name": "tumor", "type": "bspline", "degree": 3, "closed": True, "control_points": tumor},
        {"name": "antenna-1", "type": "circle", "center": antennas[0], "radius": ANTENNA_RADIUS},
        {"name": "antenna-2", "type": "circle", "center": antennas[1], "radius": ANTENNA_RADIUS},
    ],
    "regions": [
        {"name": "muscle", "material": "muscle", "loop": "body"},
        {"name": "bladder", "material": "bladder", "loop": "bladder"},
        {"name": "bone-left", "material": "bone", "loop": "bone-left"},
        {"name": "bone-right", "material": "bone", "loop": "bone-right"},
        {"name": "tumor", "material": "tumor", "loop": "tumor"},
        {"name": "antenna-1", "material": "antenna-1", "loop": "antenna-1"},
        {"name": "antenna-2", "material": "antenna-2", "loop": "antenna-2"},
    ],
    "materials": {
        "muscle": {"c": 0.6, "k": 0.003, "omega": 1.0, "Ta": 0.0},
        "bladder": {"c": 1.0, "k": 0.004, "omega": 1.0, "Ta": 0.0},
        "bone": {"c": 0.6, "k": 0.006, "omega": 1.0, "Ta": 0.0},
        "tumor": dict(materials_tumor),
        "antenna-1": dict(materials_tumor),
        "antenna-2": dict(materials_tumor),
    },
    # Only the skin is a boundary: the tissue outlines are interfaces between two materials (group 0
    # on the grid, T and the flux continuous) and take no condition.
    "boundary_conditions": [{"group": "skin", "type": "dirichlet", "T": 0.0}],
    # Disc sources on the antennas' circles: the deposited power pi r^2 S does not depend on how
    # finely the antenna outline is discretised (an area source over the antenna's polygon would).
    "sources": [{"name": f"antenna-{i + 1}", "type": "disc", "center": c, "radius": ANTENNA_RADIUS, "strength": 1.0}
                for i, c in enumerate(antennas)],
    "time": {"mode": "steady"},
}

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "problem.json")
with open(path, "w", encoding="utf-8") as f:
    json.dump(problem, f, indent=1)
    f.write("\n")
print(f"wrote {path}")
