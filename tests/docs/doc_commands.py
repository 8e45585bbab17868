#!/usr/bin/env python3
"""Every documented command is a test: runs the shell commands shown in the pages and checks that
each exits as the page says.

Pages:    README.md, docs/*.md, docs/tools/*.md, data/README.md, data/*/README.md.
Blocks:   fenced blocks tagged sh, bash, shell or console (console: the lines after a "$ " prompt);
          indented code blocks (4 spaces, after a blank line, not inside a list); and the
          "Sample runs:" lines inside any other fenced block (the tools' headers on docs/tools/*.md;
          a trailing "   (...)" remark there is dropped). Lines ending in a backslash continue; lines
          starting with '#' are comments. A fenced block tagged python is one command, its whole
          text, run by this interpreter with BUILD_DIR/python first on PYTHONPATH (the module
          offsetmesh, docs/python.md); skipped, saying so, in a build without the module.
Table:    tests/docs/expectations.json lists every page and, per page, its blocks in order with their
          commands exactly as the page shows them. A command is a string (run it, expect exit 0) or
          an object {"cmd", and one of "exit": N (the status the page documents), "skip": why it is
          not run, "syntax": why it is a usage pattern and not a command, "known_failing": why it
          fails today (run; the failure is reported, not counted; a pass fails the test until the
          mark goes)}; a block may have "setup": a shell line run before its commands (what the page
          assumes, e.g. an existing work folder W). A page or block missing from the table, or a
          command that differs from it, fails with the entry to paste (--print-entries PAGE).
Running:  one scratch folder per page: SCRATCH/repo holds links to the repository's top-level
          entries (build -> BUILD_DIR), SCRATCH/shared links ../shared, so out/, work/, W/ are
          local to the scratch folder; build/bin is first on PATH (the tools as installed). The
          commands of a page run in order in SCRATCH/repo with bash (later ones use earlier
          outputs); each command's time and status are printed.
Usage:    doc_commands.py SOURCE_DIR BUILD_DIR --check          (the table against every page; runs nothing)
          doc_commands.py SOURCE_DIR BUILD_DIR --run PAGE [--keep DIR]
          doc_commands.py SOURCE_DIR BUILD_DIR --print-entries PAGE
          doc_commands.py SOURCE_DIR BUILD_DIR --list           (pages, one per line)
Exit:     0 every command as expected, 1 a mismatch or an unexpected exit status, 2 usage.
"""
import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

SHELL_TAGS = {"sh", "bash", "shell", "console"}
PYTHON_TAG = "python"
TABLE = os.path.join("tests", "docs", "expectations.json")
COMMAND_TIMEOUT_S = 600


def pages(source):
    found = ["README.md"] + sorted(glob.glob("docs/*.md", root_dir=source)) + \
        sorted(glob.glob("docs/tools/*.md", root_dir=source)) + \
        (["data/README.md"] if os.path.isfile(os.path.join(source, "data", "README.md")) else []) + \
        sorted(glob.glob("data/*/README.md", root_dir=source))
    return [p.replace(os.sep, "/") for p in found]


def join_continuations(lines):
    out, pending = [], ""
    for line in lines:
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1].rstrip() + " "
            continue
        out.append(pending + line.strip() if pending else line.strip())
        pending = ""
    if pending:
        out.append(pending.strip())
    return out


def commands_of(lines, console=False):
    if console or any(l.lstrip().startswith("$ ") for l in lines):
        lines = [l.lstrip()[2:] for l in lines if l.lstrip().startswith("$ ")]
    return [c for c in join_continuations(lines) if c and not c.startswith("#")]


def extract(text):
    """[{"line": first line number, "kind": ..., "commands": [...]}] in page order."""
    blocks = []
    lines = text.split("\n")
    i, prev_text = 0, ""  # prev_text: the last non-blank line outside a block
    while i < len(lines):
        line = lines[i]
        fence = re.match(r"^\s*(```+|~~~+)\s*([A-Za-z0-9_+-]*)", line)
        if fence:
            marker, tag = fence.group(1), fence.group(2).lower()
            j = i + 1
            while j < len(lines) and not lines[j].strip().startswith(marker[:3]):
                j += 1
            body = lines[i + 1:j]
            if tag in SHELL_TAGS:
                blocks.append({"line": i + 1, "kind": f"```{tag}", "commands": commands_of(body, tag == "console")})
            elif tag == PYTHON_TAG:
                code = "\n".join(body).strip("\n")
                blocks.append({"line": i + 1, "kind": f"```{tag}", "commands": [code] if code.strip() else []})
            else:
                for k, b in enumerate(body):
                    if b.strip() == "Sample runs:":
                        runs = []
                        for r in body[k + 1:]:
                            if not r.startswith("  ") or not r.strip():
                                break
                            runs.append(re.sub(r"\s{2,}\(.*\)\s*$", "", r))
                        blocks.append({"line": i + 2 + k, "kind": "Sample runs", "commands": commands_of(runs)})
            i, prev_text = j + 1, ""
            continue
        if re.match(r"^(    |\t)\S", line) and i > 0 and not lines[i - 1].strip() and prev_text and \
                not re.match(r"^(\s+|[-*+] |\d+[.)] )", prev_text):
            j = i
            while j < len(lines) and (re.match(r"^(    |\t)", lines[j]) or
                                      (not lines[j].strip() and j + 1 < len(lines) and re.match(r"^(    |\t)\S", lines[j + 1]))):
                j += 1
            blocks.append({"line": i + 1, "kind": "indented", "commands": commands_of(lines[i:j])})
            i = j
            continue
        if line.strip():
            prev_text = line
        i += 1
    return [b for b in blocks if b["commands"]]


def entry_cmd(entry):
    return entry if isinstance(entry, str) else entry["cmd"]


def load_table(source):
    with open(os.path.join(source, TABLE)) as f:
        return json.load(f)


def suggest(page, blocks):
    return json.dumps({page: [{"commands": b["commands"]} for b in blocks]}, indent=2)


def check_page(source, table, page):
    """Problems between the page's blocks and the table, as messages."""
    with open(os.path.join(source, page)) as f:
        blocks = extract(f.read())
    if page not in table["pages"]:
        return blocks, [f"{page}: not in {TABLE}; its entry (mark commands that must not run or exit non-zero):\n"
                        + suggest(page, blocks)]
    listed = table["pages"][page]
    problems = []
    for n, b in enumerate(blocks):
        if n >= len(listed):
            problems.append(f"{page}:{b['line']}: block {n + 1} ({b['kind']}) is not in {TABLE}: add\n"
                            + json.dumps({"commands": b["commands"]}, indent=2))
            continue
        want = [entry_cmd(e) for e in listed[n]["commands"]]
        if want != b["commands"]:
            problems.append(f"{page}:{b['line']}: block {n + 1} ({b['kind']}) differs from {TABLE}:\n"
                            f"  page:  {b['commands']}\n  table: {want}\n"
                            "  update the table's entry (keep its marks where they still apply)")
    for n in range(len(blocks), len(listed)):
        problems.append(f"{page}: {TABLE} lists block {n + 1} ({[entry_cmd(e) for e in listed[n]['commands']]}),"
                        " the page has no such block: remove it")
    return blocks, problems


def check_all(source, table):
    problems = []
    present = pages(source)
    for page in present:
        problems += check_page(source, table, page)[1]
    for page in table["pages"]:
        if page not in present:
            problems.append(f"{TABLE} lists {page}, which is not a page any more: remove it")
    return problems


def make_scratch(source, build, keep):
    scratch = keep or tempfile.mkdtemp(prefix="doc-commands-")
    if keep:
        shutil.rmtree(keep, ignore_errors=True)
        os.makedirs(keep)
    repo = os.path.join(scratch, "repo")
    os.makedirs(repo)
    for name in os.listdir(source):
        if name in (".git", "out", "build", "work", "W", "W2"):
            continue
        os.symlink(os.path.join(source, name), os.path.join(repo, name))
    os.symlink(os.path.abspath(build), os.path.join(repo, "build"))
    shared = os.path.join(os.path.dirname(os.path.abspath(source)), "shared")
    if os.path.exists(shared):
        os.symlink(os.path.realpath(shared), os.path.join(scratch, "shared"))
    return scratch, repo


def sanitizer_build(build):
    """Whether BUILD was configured with OFFSETMESH_SANITIZE (its CMakeCache.txt)."""
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            return any(line.startswith("OFFSETMESH_SANITIZE:") and line.strip().split("=", 1)[1].upper() in ("ON", "1", "TRUE", "YES")
                       for line in f)
    except OSError:
        return False


def run_page(source, build, table, page, keep):
    blocks, problems = check_page(source, table, page)
    for p in problems:
        print("MISMATCH " + p)
    if problems:
        return 1
    scratch, repo = make_scratch(source, build, keep)
    env = dict(os.environ)
    env["PATH"] = os.path.join(repo, "build", "bin") + os.pathsep + env.get("PATH", "")
    env.pop("OFFSETMESH_BIN", None)
    env["PYTHONPATH"] = os.pathsep.join([os.path.join(repo, "build", "python")] +
                                        ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    print(f"{page}: {len(blocks)} block(s), scratch {repo}")
    sanitized = sanitizer_build(build)
    failures, known, now_pass = [], [], []
    total = time.monotonic()
    for n, (block, listed) in enumerate(zip(blocks, table["pages"][page])):
        if listed.get("setup"):
            t0 = time.monotonic()
            r = subprocess.run(["bash", "-o", "pipefail", "-c", listed["setup"]], cwd=repo, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=COMMAND_TIMEOUT_S)
            print(f"  setup of block {n + 1}: {listed['setup']}  -> exit {r.returncode} ({time.monotonic() - t0:.1f} s)")
            if r.returncode != 0:
                print(r.stdout[-4000:])
                failures.append(f"{page}:{block['line']}: setup of block {n + 1} failed: {listed['setup']}")
                continue
        for entry in listed["commands"]:
            e = {"cmd": entry} if isinstance(entry, str) else entry
            cmd = e["cmd"]
            if block["kind"] == "```" + PYTHON_TAG and (sanitized or not os.path.isdir(os.path.join(repo, "build", "python", "offsetmesh"))):
                print(f"  SKIP python block of {page}:{block['line']}  (this build has no Python module: "
                      "OFFSETMESH_BUILD_PYTHON off, no pybind11; or the sanitizer build, whose module loads only "
                      "with libasan preloaded: tests/python runs it there)")
                continue
            if "skip" in e or "syntax" in e:
                print(f"  {'SKIP' if 'skip' in e else 'SYNTAX'} {cmd}  ({e.get('skip') or e.get('syntax')})")
                continue
            want = e.get("exit", 0)
            t0 = time.monotonic()
            try:
                argv = [sys.executable, "-c", cmd] if block["kind"] == "```" + PYTHON_TAG else \
                    ["bash", "-o", "pipefail", "-c", cmd]
                r = subprocess.run(argv, cwd=repo, env=env,
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                   timeout=COMMAND_TIMEOUT_S)
                status, output = r.returncode, r.stdout
            except subprocess.TimeoutExpired as x:
                status, output = f"timeout after {COMMAND_TIMEOUT_S} s", (x.output or b"").decode(errors="replace") \
                    if isinstance(x.output, bytes) else (x.output or "")
            took = time.monotonic() - t0
            ok = status == want
            where = f"{page}:{block['line']}"
            if "known_failing" in e:
                if ok:
                    print(f"  NOW PASSES, remove the known_failing mark: {cmd}  (exit {status}, {took:.1f} s)")
                    now_pass.append(f"{where}: {cmd}")
                else:
                    print(f"  KNOWN FAILING {cmd}  (exit {status}, expected {want}, {took:.1f} s): {e['known_failing']}")
                    print("    " + "\n    ".join(output.strip().splitlines()[-3:]))
                    known.append(f"{where}: {cmd}")
                continue
            print(f"  {'ok  ' if ok else 'FAIL'} {cmd}  (exit {status}{'' if ok else f', expected {want}'}, {took:.1f} s)")
            if not ok:
                print("    " + "\n    ".join(output.strip().splitlines()[-20:]))
                failures.append(f"{where}: {cmd}: exit {status}, the page says {want}")
    print(f"{page}: {time.monotonic() - total:.1f} s")
    for k in known:
        print("known failing (not counted): " + k)
    for k in now_pass:
        print("NOW PASSES, remove the known_failing mark in " + TABLE + ": " + k)
    for f in failures:
        print("FAIL " + f)
    if not keep:
        shutil.rmtree(scratch, ignore_errors=True)
    return 1 if failures or now_pass else 0


def main(argv):
    p = argparse.ArgumentParser(description="Runs the commands the pages show and checks their exit status.")
    p.add_argument("source")
    p.add_argument("build")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--check", action="store_true")
    g.add_argument("--run", metavar="PAGE")
    g.add_argument("--print-entries", metavar="PAGE")
    g.add_argument("--list", action="store_true")
    p.add_argument("--keep", metavar="DIR", help="scratch folder to use and keep (emptied first)")
    args = p.parse_args(argv)
    source = os.path.abspath(args.source)
    if args.list:
        print("\n".join(pages(source)))
        return 0
    if args.print_entries:
        with open(os.path.join(source, args.print_entries)) as f:
            print(suggest(args.print_entries, extract(f.read())))
        return 0
    try:
        table = load_table(source)
    except (OSError, ValueError) as e:
        print(f"{TABLE}: cannot read: {e}")
        return 1
    if args.check:
        problems = check_all(source, table)
        for prob in problems:
            print("MISMATCH " + prob)
        for page, listed in table["pages"].items():
            for block in listed:
                for e in block["commands"]:
                    if isinstance(e, dict) and "known_failing" in e:
                        print(f"known failing, marked in {TABLE}: {page}: {e['cmd']}\n  why: {e['known_failing']}")
        print(f"{len(pages(source))} pages, {len(problems)} mismatch(es)")
        return 1 if problems else 0
    if args.run not in pages(source):
        print(f"{args.run}: not one of the pages ({', '.join(pages(source))})")
        return 1
    return run_page(source, args.build, table, args.run, os.path.abspath(args.keep) if args.keep else None)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
