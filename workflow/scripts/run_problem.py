#!/usr/bin/env python3
"""run_problem: one problem of the batch workflow (workflow/Snakefile) through scripts/adapt.

Runs  ADAPT INPUT -o FOLDER OPTIONS...  with its messages in LOG (and the environment variables of
--env set or unset: the workflow passes the solver thread variables Snakemake overrides), then writes STATUS (JSON,
atomically: temp file + rename, so a killed job leaves no status and Snakemake reruns it):
  {"id", "input", "folder", "ok": true,  "exit": 0, "report": {nodes, triangles, ...}}   on success
  {"id", "input", "folder", "ok": false, "exit": 1, "error": "adapt's error message"}    on exit 1
Exit 1 of adapt (bad input or a failed computation) is data: the status records it and this script
exits 0, so the batch goes on and the summary lists the problem with its error. Any other exit
status of adapt (2 usage, a signal, ...) is passed on and the job fails: it is the batch's setup
that is wrong, not the problem.
"""

import argparse
import json
import os
import subprocess
import sys

EXIT_FAILED = 1


def write_atomic(path, data):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def report_summary(folder):
    """The summary's columns from adapt's report.json (formats/report.md): the final iteration."""
    with open(os.path.join(folder, "report.json"), encoding="utf-8") as f:
        report = json.load(f)
    final = report["iterations"][-1]
    return {
        "nodes": final["nodes"],
        "triangles": final["triangles"],
        "min_angle_deg": final["min_angle_deg"],
        "mean_radius_ratio": final["mean_radius_ratio"],
        "converged": report["converged"],
        "iterations": report["final_iteration"],
        "seconds": report["total_seconds"],
        "physics": report["physics"],
        "regions": report.get("regions"),
    }


def error_message(log_path, status):
    """adapt's own error line(s) from the log; else its last line; else the exit status."""
    try:
        with open(log_path, encoding="utf-8", errors="replace") as f:
            lines = [l.strip() for l in f.read().splitlines() if l.strip()]
    except OSError:
        lines = []
    errors = [l for l in lines if "error:" in l]
    if errors:
        text = ""
        for line in errors[-3:]:
            text += (" " if text.endswith(":") else "; " if text else "") + line
        return text
    return lines[-1] if lines else f"scripts/adapt exited with status {status}"


def main(argv):
    p = argparse.ArgumentParser(prog="run_problem", description=__doc__.splitlines()[0])
    p.add_argument("--adapt", required=True)
    p.add_argument("--id", required=True)
    p.add_argument("--input", required=True)
    p.add_argument("--folder", required=True)
    p.add_argument("--status", required=True)
    p.add_argument("--log", required=True)
    p.add_argument("--env", default="{}", metavar="JSON",
                   help='environment variables to set for adapt ({"NAME": "value"}; null: unset)')
    p.add_argument("options", nargs=argparse.REMAINDER, help="-- then scripts/adapt's options")
    args = p.parse_args(argv)
    options = args.options[1:] if args.options[:1] == ["--"] else args.options

    os.makedirs(os.path.dirname(args.log) or ".", exist_ok=True)
    os.makedirs(args.folder, exist_ok=True)
    argv_adapt = [sys.executable, args.adapt, args.input, "-o", args.folder] + options
    env = dict(os.environ)
    for name, value in json.loads(args.env).items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = str(value)
    with open(args.log, "w", encoding="utf-8") as log:
        log.write("$ " + " ".join(argv_adapt) + "\n")
        log.flush()
        status = subprocess.run(argv_adapt, stdout=log, stderr=subprocess.STDOUT, env=env).returncode

    record = {"id": args.id, "input": args.input, "folder": args.folder, "exit": status}
    if status == 0:
        try:
            record.update(ok=True, report=report_summary(args.folder))
        except (OSError, ValueError, KeyError, IndexError) as e:
            record.update(ok=False, exit=EXIT_FAILED, error=f"{args.folder}/report.json: unreadable report: {e}")
    elif status == EXIT_FAILED:
        record.update(ok=False, error=error_message(args.log, status))
    else:
        print(f"run_problem: {args.input} (problem {args.id}): scripts/adapt exited with status {status}; "
              f"see {args.log}", file=sys.stderr)
        return status if 0 < status < 256 else 1
    write_atomic(args.status, record)
    if not record["ok"]:
        print(f"run_problem: {args.input} (problem {args.id}) failed: {record['error']} "
              f"(recorded in {args.status})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
