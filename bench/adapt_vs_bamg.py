#!/usr/bin/env python3
"""offsetmesh's adaptive loop against FreeFem++'s adaptmesh (BAMG) on the same problems, same run.

    python3 bench/adapt_vs_bamg.py [--bin build/bin] [--work out/adapt-vs-bamg] [--problems a,b,...]

Problems (steady -div(k grad u) = f, the exact u as Dirichlet data, f to match) from W. F. Mitchell,
"A collection of 2D elliptic problems for testing adaptive grid refinement algorithms", Applied
Mathematics and Computation 220 (2013) 350-364 (NIST):
  wavefront  u = atan(a (r - r0)), r = |(x, y) - (xc, yc)|, a = 50, (xc, yc) = (-0.05, -0.05),
             r0 = 0.7, on (0,1)^2 (Mitchell's wave front; a = 50 between his mild 20 and sharp 1000)
  peak       u = exp(-a ((x - xc)^2 + (y - yc)^2)), a = 1000, (xc, yc) = (0.5, 0.5), on (0,1)^2
  reentrant  u = r^(2/3) sin(2 theta / 3) on the L-shape (-1,1)^2 minus [0,1] x [-1,0] (f = 0;
             Mitchell's reentrant corner with omega = 3 pi / 2)
  line       u = cos(pi y / 2) + max(x - b (y + 1), 0)^c, b = 0.6, c = 2.5, on (-1,1)^2 (Mitchell's
             interior line singularity, his default parameters)
each also as "<name>+iface": the same u with a straight material interface crossing the feature
(y = 0.5 on (0,1)^2, y = 0 on (-1,1)^2, x = 0 for y in [0, 1] on the L-shape) between two materials
of equal k = 1, so u does not change; and
  kjump      u = a(x) atan(50 (y - 0.5)), a(x) = min(x, 0.5) + max(x - 0.5, 0) / 10, on (0,1)^2 with
             k = 1 for x < 0.5 and k = 10 for x > 0.5 (interface x = 0.5; u and the flux continuous).

Modes (--modes): offsetmesh scripts/adapt --criterion gradient (the paper's, physics resolution 10),
--criterion zz --target-nodes N, --criterion hessian --target-nodes N (while scripts/adapt does not
offer hessian, through a tool folder whose assess turns the driver's `--criterion zz` into hessian)
and --metric anisotropic --target-nodes N (where scripts/adapt has --metric; --adapt names another
scripts/adapt); FreeFem adaptmesh iso and aniso (err = E), both from a uniform
start at h0 = extent / 20, for the same number of solve-adapt iterations (4 by default).
Error: the relative H1-seminorm error ||grad(u - u_h)|| / ||grad u||, both sides by the same rule
(degree-5 quadrature, grad u by central differences of step 1e-6 x extent; assess's exact-error
path on offsetmesh's grid). N e^2 is the node count needed at equal error if e ~ N^(-1/2) (the
optimal P1 rate). BAMG iso runs at err = E and E / 4; "nodes / BAMG iso" is a row's node count
over the nodes BAMG iso needs for the row's error, from the line through BAMG iso's two (log N,
log e) points (extrapolated outside them): the figure the goal is stated in (<= 0.7 for the best
isotropic mode).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

UNIT = [(0, 0), (1, 0), (1, 0.5), (1, 1), (0, 1), (0, 0.5)]
SQUARE = [(-1, -1), (1, -1), (1, 0), (1, 1), (-1, 1), (-1, 0)]
LSHAPE = [(-1, -1), (0, -1), (0, 0), (1, 0), (1, 1), (0, 1), (-1, 1)]
UNIT_V = [(0, 0), (0.5, 0), (1, 0), (1, 1), (0.5, 1), (0, 1)]

WF_R = "sqrt((x+0.05)^2+(y+0.05)^2)"
WF_D = "(50*(%s-0.7))" % WF_R
ATAN_Y = "(1+2500*(y-0.5)^2)"
PROBLEMS = {
    "wavefront": dict(outline=UNIT, cut=((0, 0.5), (1, 0.5)), u="atan(%s)" % WF_D,
                      f="-((-2*125000*(%s-0.7)/(1+%s^2)^2)+(50/(1+%s^2))/%s)" % (WF_R, WF_D, WF_D, WF_R)),
    "peak": dict(outline=UNIT, cut=((0, 0.5), (1, 0.5)), u="exp(-1000*((x-0.5)^2+(y-0.5)^2))",
                 f="exp(-1000*((x-0.5)^2+(y-0.5)^2))*(4000-4000000*((x-0.5)^2+(y-0.5)^2))"),
    "reentrant": dict(outline=LSHAPE, cut=((0, 0), (0, 1)),
                      u="(x^2+y^2)^(1/3)*sin(2/3*(atan2(y,x)+2*pi*(y<0)))", f="0"),
    "line": dict(outline=SQUARE, cut=((-1, 0), (1, 0)), u="cos(pi*y/2)+max(x-0.6*(y+1),0)^2.5",
                 f="(pi^2/4)*cos(pi*y/2)-2.5*1.5*1.36*max(x-0.6*(y+1),0)^0.5"),
    "kjump": dict(outline=UNIT_V, cut=((0.5, 0), (0.5, 1)), k=("1", "10"), always_cut=True,
                  u="(min(x,0.5)+max(x-0.5,0)/10)*atan(50*(y-0.5))",
                  f="(1+9*(x>0.5))*(min(x,0.5)+max(x-0.5,0)/10)*250000*(y-0.5)/%s^2" % ATAN_Y),
}


def cases(names):
    for name in names:
        p = PROBLEMS[name]
        if not p.get("always_cut"):
            yield name, p, False
        yield (name if p.get("always_cut") else name + "+iface"), p, True


def split_outline(outline, cut):
    """The two chains of the closed outline between the cut's ends (both outline vertices)."""
    i, j = outline.index(cut[0]), outline.index(cut[1])
    n = len(outline)
    first = [outline[(i + k) % n] for k in range((j - i) % n + 1)]
    second = [outline[(j + k) % n] for k in range((i - j) % n + 1)]
    return first, second


def centroid(chain):
    return (sum(p[0] for p in chain) / len(chain), sum(p[1] for p in chain) / len(chain))


def k_of(problem, point):
    k = problem.get("k", ("1", "1"))
    return float(k[0] if point[0] < problem["cut"][0][0] + 1e-9 and "k" in problem else k[1] if "k" in problem else 1)


def problem_json(name, p, with_cut):
    doc = {"format": "offsetmesh-problem", "version": 1, "title": name, "units": "1", "boundary_resolution": 20,
           "physics_resolution": 10, "boundary_conditions": [{"group": "boundary", "type": "dirichlet", "T": p["u"]}],
           "sources": [] if p["f"] == "0" else [{"type": "area", "strength": p["f"]}], "exact": p["u"],
           "time": {"mode": "steady"}}
    pts = [list(q) for q in p["outline"]]
    if not with_cut:
        doc["entities"] = [{"name": "outline", "type": "polyline", "closed": True, "group": "boundary", "points": pts}]
        doc["materials"] = {"m": {"k": 1.0, "c": 1.0}}
        return doc
    a, b = split_outline(p["outline"], p["cut"])
    doc["entities"] = [{"name": "side-a", "type": "polyline", "group": "boundary", "points": [list(q) for q in a]},
                       {"name": "side-b", "type": "polyline", "group": "boundary", "points": [list(q) for q in b]},
                       {"name": "cut", "type": "polyline", "points": [list(p["cut"][0]), list(p["cut"][1])]}]
    doc["loops"] = [{"name": "a", "entities": ["side-a", "cut"]}, {"name": "b", "entities": ["side-b", "cut"]}]
    doc["materials"] = {"ma": {"k": k_of(p, centroid(a)), "c": 1.0}, "mb": {"k": k_of(p, centroid(b)), "c": 1.0}}
    doc["regions"] = [{"name": "a", "material": "ma", "loop": "a"}, {"name": "b", "material": "mb", "loop": "b"}]
    return doc


ADAPT = os.path.join(ROOT, "scripts", "adapt")


def adapt_help():
    return subprocess.run([sys.executable, ADAPT, "--help"], capture_output=True, text=True).stdout


def adapt_accepts(choice):
    """Whether scripts/adapt's --criterion takes `choice` (hessian is assess's; the driver may lag)."""
    return re.search(r"--criterion \{[^}]*\b%s\b" % choice, adapt_help()) is not None


def hessian_bin(bindir, work, extra, mesh2d_extra=""):
    """A tool folder whose assess turns scripts/adapt's `--criterion zz` into `--criterion hessian`
    (plus `extra` options): the hessian criterion through a driver that does not offer it yet."""
    folder = os.path.join(work, "bin-hessian")
    os.makedirs(folder, exist_ok=True)
    for name in ("data_input", "pre_process", "post_process", "fem2d") + (() if mesh2d_extra else ("mesh2d",)):
        link = os.path.join(folder, name)
        if os.path.lexists(link):
            os.remove(link)
        os.symlink(os.path.abspath(os.path.join(bindir, name)), link)
    wrapper = os.path.join(folder, "assess")
    with open(wrapper, "w") as f:
        f.write("#!/bin/bash\nargs=()\nfor a in \"$@\"; do [ \"$a\" = zz ] && a=hessian; args+=(\"$a\"); done\n"
                "exec %s \"${args[@]}\" %s\n" % (os.path.abspath(os.path.join(bindir, "assess")), extra))
    os.chmod(wrapper, 0o755)
    if mesh2d_extra:
        wrapper = os.path.join(folder, "mesh2d")
        if os.path.lexists(wrapper):
            os.remove(wrapper)
        with open(wrapper, "w") as f:
            f.write("#!/bin/bash\nexec %s \"$@\" %s\n" % (os.path.abspath(os.path.join(bindir, "mesh2d")), mesh2d_extra))
        os.chmod(wrapper, 0o755)
    return folder


def run_offsetmesh(bindir, problem_path, out, options):
    env = dict(os.environ, OFFSETMESH_BIN=bindir)
    cmd = [sys.executable, ADAPT, problem_path, "-o", out, "-q", "--force", "-j", "1",
           "--boundary-resolution", "20"] + options
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    report = json.load(open(os.path.join(out, "report.json")))
    last = report["iterations"][-1]
    seconds = sum(sum(it["seconds"].values()) for it in report["iterations"]) / len(report["iterations"])
    return dict(nodes=last["nodes"], triangles=last["triangles"], error=last["exact_error"], seconds=seconds,
                iterations=len(report["iterations"]))


def ff_expr(expr, X="x", Y="y"):
    s = re.sub(r"\bx\b", "(%s)" % X, expr)
    s = re.sub(r"\by\b", "(%s)" % Y, s)
    s = re.sub(r"(?<![\w.])(\d+)(?![\d.])", r"\1.", s)  # FreeFem's 2/3 is an integer division
    return "(" + s + ")"


def freefem_script(p, with_cut, iso, err, iterations, out):
    outline = p["outline"]
    xs, ys = [q[0] for q in outline], [q[1] for q in outline]
    h0 = max(max(xs) - min(xs), max(ys) - min(ys)) / 20
    lines = ["macro UE(X,Y) %s //" % ff_expr(p["u"], "X", "Y"), "macro FE(X,Y) %s //" % ff_expr(p["f"], "X", "Y")]
    borders = []
    n = len(outline)
    for i in range(n):
        (ax, ay), (bx, by) = outline[i], outline[(i + 1) % n]
        lines.append("border o%d(t=0,1){x=%r+t*(%r);y=%r+t*(%r);label=1;}" % (i, ax, bx - ax, ay, by - ay))
        borders.append("o%d(%d)" % (i, max(1, round(math.hypot(bx - ax, by - ay) / h0))))
    if with_cut:
        (ax, ay), (bx, by) = p["cut"]
        lines.append("border c(t=0,1){x=%r+t*(%r);y=%r+t*(%r);label=2;}" % (ax, bx - ax, ay, by - ay))
        borders.append("c(%d)" % max(1, round(math.hypot(bx - ax, by - ay) / h0)))
    kexpr = "1."
    if "k" in p:
        kexpr = "(%s+(%s-%s)*(x>%r))" % (p["k"][0], p["k"][1], p["k"][0], p["cut"][0][0])
    lines += ["mesh Th=buildmesh(%s);" % "+".join(borders), "fespace Vh(Th,P1);", "Vh uh,vh;", "real st=1e-6*%r;" % (h0 * 20),
              "real tt=0;",
              "for (int i=0;i<%d;i++){" % iterations, " real t0=clock();",
              " if (i>0) { Th=adaptmesh(Th,uh,err=%r,iso=%d,nbvx=1000000); uh=uh; }" % (err, 1 if iso else 0),
              " solve P(uh,vh)=int2d(Th)(%s*(dx(uh)*dx(vh)+dy(uh)*dy(vh)))-int2d(Th)(FE(x,y)*vh)+on(1,uh=UE(x,y));" % kexpr,
              " tt+=clock()-t0;", "}",
              "macro GX() ((UE(x+st,y)-UE(x-st,y))/(2*st)) //", "macro GY() ((UE(x,y+st)-UE(x,y-st))/(2*st)) //",
              "real e2=int2d(Th,qforder=5)((dx(uh)-GX)^2+(dy(uh)-GY)^2);",
              "real g2=int2d(Th,qforder=5)(GX^2+GY^2);",
              "{ofstream f(\"%s\"); f<<Th.nv<<\" \"<<Th.nt<<\" \"<<sqrt(e2/g2)<<\" \"<<tt/%d<<endl;}" % (out, iterations)]
    return "\n".join(lines) + "\n"


def run_freefem(p, with_cut, iso, err, iterations, work, tag):
    edp, res = os.path.join(work, tag + ".edp"), os.path.join(work, tag + ".txt")
    open(edp, "w").write(freefem_script(p, with_cut, iso, err, iterations, res))
    subprocess.run(["FreeFem++", "-nw", "-ne", "-v", "0", edp], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    nv, nt, e, s = open(res).read().split()
    return dict(nodes=int(nv), triangles=int(nt), error=float(e), seconds=float(s), iterations=iterations)


def main():
    global ADAPT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out", "adapt-vs-bamg"))
    ap.add_argument("--problems", default=",".join(PROBLEMS))
    ap.add_argument("--target-nodes", type=int, default=2000, help="offsetmesh zz: node count")
    ap.add_argument("--err", type=float, default=0.01, help="adaptmesh err (iso and aniso)")
    ap.add_argument("--iterations", type=int, default=4, help="solve-adapt iterations, both tools")
    ap.add_argument("--modes", default="paper,zz,hessian,aniso",
                    help="offsetmesh modes to run: paper, zz, hessian, aniso (--metric anisotropic, where scripts/adapt has it)")
    ap.add_argument("--adapt", default=ADAPT, help="the scripts/adapt to run (default this checkout's)")
    ap.add_argument("--mesh2d-extra", default="", help="more mesh2d options for the hessian mode (e.g. --gradation 0.8)")
    ap.add_argument("--assess-extra", default="", help="more assess options for the hessian mode (e.g. --gradation 0.8)")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    names = [n for n in args.problems.split(",") if n]
    modes = [m for m in args.modes.split(",") if m]
    ADAPT = os.path.abspath(args.adapt)
    if "aniso" in modes and "--metric" not in adapt_help():
        print("scripts/adapt has no --metric here: no anisotropic offsetmesh rows", file=sys.stderr)
        modes.remove("aniso")
    for n in names:
        if n not in PROBLEMS:
            ap.error("unknown problem '%s' (known: %s)" % (n, ", ".join(PROBLEMS)))
    start = time.time()
    print("| problem | mode | nodes | triangles | rel. H1 error | N e^2 | nodes / BAMG iso at equal error | s / iteration |")
    print("|---|---|---|---|---|---|---|---|")
    rates = []
    for case, p, with_cut in cases(names):
        tag = case.replace("+", "-")
        path = os.path.join(args.work, tag + ".json")
        json.dump(problem_json(case, p, with_cut), open(path, "w"), indent=1)
        its = ["--max-iterations", str(args.iterations), "--tolerance", "1e-6"]
        rows = [("BAMG iso", run_freefem(p, with_cut, True, args.err, args.iterations, args.work, tag + "-iso")),
                ("BAMG iso err/4", run_freefem(p, with_cut, True, args.err / 4, args.iterations, args.work, tag + "-iso4")),
                ("BAMG aniso", run_freefem(p, with_cut, False, args.err, args.iterations, args.work, tag + "-aniso"))]
        target = ["--target-nodes", str(args.target_nodes)]
        if "paper" in modes:
            rows.append(("offsetmesh paper", run_offsetmesh(args.bin, path, os.path.join(args.work, tag + "-paper"), its)))
        if "zz" in modes:
            rows.append(("offsetmesh zz", run_offsetmesh(args.bin, path, os.path.join(args.work, tag + "-zz"),
                                                         its + ["--criterion", "zz"] + target)))
        if "hessian" in modes:
            if adapt_accepts("hessian") and not args.assess_extra and not args.mesh2d_extra:
                bindir, criterion = args.bin, "hessian"
            else:
                bindir, criterion = hessian_bin(args.bin, args.work, args.assess_extra, args.mesh2d_extra), "zz"
            rows.append(("offsetmesh hessian", run_offsetmesh(bindir, path, os.path.join(args.work, tag + "-hessian"),
                                                              its + ["--criterion", criterion] + target)))
        if "aniso" in modes:
            rows.append(("offsetmesh aniso", run_offsetmesh(args.bin, path, os.path.join(args.work, tag + "-aniso"),
                                                            its + ["--metric", "anisotropic"] + target)))
        (n1, e1), (n2, e2) = [(rows[i][1]["nodes"], rows[i][1]["error"]) for i in (0, 1)]
        # e = C N^-rate through BAMG iso's two points; the nodes it needs for error e: N1 (e1 / e)^(1/rate).
        rate = math.log(e1 / e2) / math.log(n2 / n1) if n1 != n2 and e1 != e2 else 0.5
        for mode, r in rows:
            ne2 = r["nodes"] * r["error"] ** 2
            bamg_nodes = n1 * (e1 / r["error"]) ** (1 / rate)
            print("| %s | %s | %d | %d | %.4f | %.3g | %.2f | %.3f |" % (case, mode, r["nodes"], r["triangles"], r["error"],
                                                                      ne2, r["nodes"] / bamg_nodes, r["seconds"]), flush=True)
        rates.append("%s %.2f" % (case, rate))
    print("\nBAMG iso's rate (e ~ N^-rate between its two runs): " + ", ".join(rates))
    print("total %.0f s" % (time.time() - start), file=sys.stderr)


if __name__ == "__main__":
    main()
