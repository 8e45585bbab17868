#!/usr/bin/env python3
"""The doc test's own rules on a made-up repository: which blocks count as commands, that a page or
block missing from the table or a changed command fails the check, that an unexpected exit status
fails a page, that a known failure is reported without failing, and that a known failure which
passes fails until its mark is removed.
Usage: doc_commands_selftest.py"""
import json
import os
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "doc_commands.py")
sys.path.insert(0, HERE)
import doc_commands  # noqa: E402

PAGE = """# A page

```sh
echo one > out.txt   # a comment after the command
# a comment line
cat out.txt \\
  | grep one
```

Text before an indented block:

    false

- a list item

    not a command: a list continuation

```console
$ true
output line
```

```
Sample runs:
  true
  echo two   (a remark the help text adds)
Exit: 0 ok
```

```json
{"not": "a command"}
```
"""

failures = []


def expect(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL " + what)


def run(source, *args):
    r = subprocess.run([sys.executable, TOOL, source, source, *args], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    return r.returncode, r.stdout


def main():
    blocks = doc_commands.extract(PAGE)
    got = [b["commands"] for b in blocks]
    want = [["echo one > out.txt   # a comment after the command", "cat out.txt | grep one"], ["false"], ["true"],
            ["true", "echo two"]]
    expect(got == want, f"extract: {got} != {want}")
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "tests", "docs"))
        os.makedirs(os.path.join(d, "bin"))
        with open(os.path.join(d, "README.md"), "w") as f:
            f.write(PAGE)
        table_path = os.path.join(d, "tests", "docs", "expectations.json")

        def write(table):
            with open(table_path, "w") as f:
                json.dump(table, f)

        write({"pages": {}})
        rc, out = run(d, "--check")
        expect(rc == 1 and "README.md: not in" in out, f"a page missing from the table must fail --check: {rc} {out}")
        good = {"pages": {"README.md": [{"commands": want[0]}, {"commands": [{"cmd": "false", "exit": 1}]},
                                        {"commands": want[2]}, {"commands": want[3]}]}}
        write(good)
        rc, out = run(d, "--check")
        expect(rc == 0, f"the matching table must pass --check: {rc} {out}")
        rc, out = run(d, "--run", "README.md")
        expect(rc == 0, f"every command as expected must pass --run: {rc} {out}")
        short = {"pages": {"README.md": good["pages"]["README.md"][:3]}}
        write(short)
        rc, out = run(d, "--check")
        expect(rc == 1 and "block 4" in out, f"a block without an entry must fail --check: {rc} {out}")
        changed = json.loads(json.dumps(good))
        changed["pages"]["README.md"][2]["commands"] = ["false"]
        write(changed)
        rc, out = run(d, "--check")
        expect(rc == 1 and "differs" in out, f"a changed command must fail --check: {rc} {out}")
        wrong_exit = json.loads(json.dumps(good))
        wrong_exit["pages"]["README.md"][1]["commands"] = ["false"]
        write(wrong_exit)
        rc, out = run(d, "--run", "README.md")
        expect(rc == 1 and "FAIL README.md" in out, f"an unexpected exit status must fail --run: {rc} {out}")
        known = json.loads(json.dumps(good))
        known["pages"]["README.md"][1]["commands"] = [{"cmd": "false", "known_failing": "a reason"}]
        write(known)
        rc, out = run(d, "--run", "README.md")
        expect(rc == 0 and "KNOWN FAILING false" in out and "a reason" in out,
               f"a known failure must be reported, not counted: {rc} {out}")
        passes = json.loads(json.dumps(good))
        passes["pages"]["README.md"][2]["commands"] = [{"cmd": "true", "known_failing": "a reason"}]
        write(passes)
        rc, out = run(d, "--run", "README.md")
        expect(rc == 1 and "NOW PASSES, remove the known_failing mark" in out,
               f"a known failure that passes must fail until the mark goes: {rc} {out}")
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
