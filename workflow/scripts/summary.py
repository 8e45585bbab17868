#!/usr/bin/env python3
"""summary: the batch workflow's table (workflow/Snakefile), one row per problem, from the jobs'
status files (workflow/scripts/run_problem.py).

Writes TSV (tab-separated, a header line) and MD (the same table in Markdown), each atomically.
Columns: problem, input, status (ok / failed), nodes, triangles, min_angle_deg, mean_radius_ratio,
converged, iterations, seconds (scripts/adapt's total_seconds), error (empty when ok).
Exit: 0 written (failed problems are rows, not errors), 1 a status file unreadable, 2 usage.
"""

import argparse
import json
import os
import sys

COLUMNS = ["problem", "input", "status", "nodes", "triangles", "min_angle_deg", "mean_radius_ratio",
           "converged", "iterations", "seconds", "error"]


def row(status):
    r = {"problem": status["id"], "input": status["input"], "status": "ok" if status["ok"] else "failed",
         "error": "" if status["ok"] else status.get("error", "")}
    rep = status.get("report") or {}
    for key in COLUMNS[3:-1]:
        value = rep.get(key, "")
        r[key] = str(value).lower() if isinstance(value, bool) else str(value)
    return r


def clean(text, sep):
    return " ".join(str(text).split()).replace(sep, " ")


def write_atomic(path, text):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv):
    p = argparse.ArgumentParser(prog="summary", description=__doc__.splitlines()[0])
    p.add_argument("--tsv", required=True)
    p.add_argument("--md", required=True)
    p.add_argument("status", nargs="+", help="the problems' status files, in the batch's order")
    args = p.parse_args(argv)
    rows = []
    for path in args.status:
        try:
            with open(path, encoding="utf-8") as f:
                rows.append(row(json.load(f)))
        except (OSError, ValueError, KeyError) as e:
            print(f"summary: {path}: unreadable status file: {e}", file=sys.stderr)
            return 1
    tsv = ["\t".join(COLUMNS)] + ["\t".join(clean(r[c], "\t") for c in COLUMNS) for r in rows]
    md = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    md += ["| " + " | ".join(clean(r[c], "|") for c in COLUMNS) + " |" for r in rows]
    failed = sum(r["status"] != "ok" for r in rows)
    md += ["", f"{len(rows)} problems, {len(rows) - failed} ok, {failed} failed."]
    write_atomic(args.tsv, "\n".join(tsv) + "\n")
    write_atomic(args.md, "\n".join(md) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
