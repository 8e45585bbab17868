#!/usr/bin/env python3
"""How close `scripts/adapt --criterion zz --target-error E` ends to a true relative H1-seminorm
error of E, on the problems of bench/adapt_vs_bamg.py (same problem files, same exact-error rule).

    python3 bench/target_error.py [--bin build/bin] [--work out/target-error] [--problems a,b] [--errors 0.1,0.05]
                                  [--mode zz|hessian|aniso]

--mode: zz (default, --criterion zz), hessian (--criterion hessian) or aniso (--metric anisotropic,
assess's hessian criterion with a metric per node).

Prints per problem and E: the iterations the loop took, the final nodes, the true error, its ratio
to E (the goal: within 0.85-1.15) and ZZ's estimate of it.
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import adapt_vs_bamg as avb  # noqa: E402


MODES = {"zz": ["--criterion", "zz"], "hessian": ["--criterion", "hessian"],
         "aniso": ["--criterion", "hessian", "--metric", "anisotropic"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(avb.ROOT, "build", "bin"))
    ap.add_argument("--work", default=os.path.join(avb.ROOT, "out", "target-error"))
    ap.add_argument("--problems", default=",".join(avb.PROBLEMS))
    ap.add_argument("--errors", default="0.1,0.05")
    ap.add_argument("--max-iterations", type=int, default=6)
    ap.add_argument("--mode", choices=sorted(MODES), default="zz")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    print("| problem | E | iterations | nodes | true error | true / E | ZZ estimate |")
    print("|---|---|---|---|---|---|---|")
    for case, p, with_cut in avb.cases([n for n in args.problems.split(",") if n]):
        tag = case.replace("+", "-")
        path = os.path.join(args.work, tag + ".json")
        json.dump(avb.problem_json(case, p, with_cut), open(path, "w"), indent=1)
        for e in [float(v) for v in args.errors.split(",")]:
            out = os.path.join(args.work, "%s-%s-%g" % (tag, args.mode, e))
            env = dict(os.environ, OFFSETMESH_BIN=args.bin)
            subprocess.run([sys.executable, os.path.join(avb.ROOT, "scripts", "adapt"), path, "-o", out, "-q", "--force",
                            "-j", "1", "--boundary-resolution", "20", *MODES[args.mode], "--target-error", str(e),
                            "--max-iterations", str(args.max_iterations)],
                           env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            its = json.load(open(os.path.join(out, "report.json")))["iterations"]
            last = its[-1]
            print("| %s | %g | %d | %d | %.4f | %.2f | %.4f |" % (case, e, len(its), last["nodes"], last["exact_error"],
                                                               last["exact_error"] / e, last["error_estimate"]), flush=True)


if __name__ == "__main__":
    main()
