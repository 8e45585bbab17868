#!/usr/bin/env python3
"""Writes data/blade/problem.json: a cambered NACA 4-digit section (NACA 9420: 9 % camber at 40 %
chord, 20 % thick, closed trailing edge) as a closed cubic B-spline through cosine-spaced control
points, with two circular coolant holes on the camber line. Formulas: Abbott & von Doenhoff,
"Theory of Wing Sections" (1959), section 6.4; the closed-trailing-edge thickness coefficient
-0.1036 instead of -0.1015."""
import json
import math
import os
import re

M, P, T = 0.09, 0.4, 0.20      # NACA 9420
CONTROL_POINTS_PER_SIDE = 24   # plenty for a smooth spline, far fewer than the boundary nodes


def camber(x):
    if x < P:
        return M / P**2 * (2 * P * x - x * x), 2 * M / P**2 * (P - x)
    return M / (1 - P)**2 * ((1 - 2 * P) + 2 * P * x - x * x), 2 * M / (1 - P)**2 * (P - x)


def half_thickness(x):
    return 5 * T * (0.2969 * math.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)


def surface(x, sign):
    yc, slope = camber(x)
    theta = math.atan(slope)
    yt = half_thickness(x)
    return [round(x - sign * yt * math.sin(theta), 6) + 0.0, round(yc + sign * yt * math.cos(theta), 6) + 0.0]


n = CONTROL_POINTS_PER_SIDE
xs = [0.5 * (1 - math.cos(math.pi * i / n)) for i in range(n + 1)]  # 0 .. 1, dense at both ends
upper = [surface(x, +1) for x in reversed(xs)]       # trailing edge -> leading edge
lower = [surface(x, -1) for x in xs[1:-1]]           # leading edge -> trailing edge, ends shared
control = upper + lower

holes = []
for name, x, r in (("hole_front", 0.25, 0.045), ("hole_rear", 0.55, 0.035)):
    yc, _ = camber(x)
    assert r < 0.6 * half_thickness(x), name
    holes.append({"name": name, "type": "circle", "center": [x, round(yc, 6)], "radius": r, "group": "coolant"})

problem = {
    "format": "offsetmesh-problem",
    "version": 1,
    "title": "Fixed turbine blade section with two coolant holes (Sullivan & Zhang 1997, second example)",
    "units": "chord",
    "boundary_resolution": 45,
    "physics_resolution": 8,
    "entities": [{"name": "blade", "type": "bspline", "degree": 3, "closed": True, "control_points": control,
                  "group": "outer"}] + holes,
    "holes": [h["name"] for h in holes],
    "materials": {"blade": {"k": 1.0, "c": 1.0}},
    "boundary_conditions": [
        {"group": "outer", "type": "dirichlet", "T": 1.0},
        {"group": "coolant", "type": "dirichlet", "T": 0.2},
    ],
    "time": {"mode": "steady"},
}
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "problem.json")
text = json.dumps(problem, indent=1)
# One point per line: [x, y] pairs back on a single line.
text = re.sub(r"\[\s*(-?[0-9.e-]+),\s*(-?[0-9.e-]+)\s*\]", r"[\1, \2]", text)
with open(path, "w") as f:
    f.write(text + "\n")
