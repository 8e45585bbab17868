#!/usr/bin/env python3
"""Comments describe the code as it is: no line of the code in tools/, formats/, libcommon/,
scripts/, workflow/, bench/, tests/, fuzz/ or the CMake files names a date (2026-12-15) or an issue
("issue 6", "the issue's band"), nor the scaffolding of parallel work ("written by another
engineer"). Such history goes to docs/decisions.md (../shared/STYLE.md,
habit 6). Code files are C++ sources, Python, shell, CMake, Makefiles and the Snakefile; the
Markdown pages (bench/README.md and the like) are documents and may keep dated figures.
Usage: no_history_in_code.py [REPO_ROOT]   exit 0 clean, 1 with every offending line listed."""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
FOLDERS = ["tools", "formats", "libcommon", "scripts", "workflow", "bench", "tests", "fuzz"]
TOP_FILES = ["CMakeLists.txt", "Makefile.pipeline"]
CODE_SUFFIXES = (".cpp", ".hpp", ".h", ".c", ".py", ".sh", ".cmake", ".mk", ".smk")
CODE_NAMES = ("CMakeLists.txt", "Makefile", "Makefile.pipeline", "Snakefile")
# A date (2026-12-15, 2026-12), or "issue"/"issues" as a word (not "tissue").
# Or scaffolding of parallel work ("written by another engineer").
HISTORY = re.compile(r"\b20\d\d-[01]\d\b|(?<![A-Za-z])[Ii]ssues?\b|another (engineer|helper)")
# Lines where the words are no history: a JSON schema's draft name.
ALLOWED = re.compile(r"json-schema\.org/draft/20\d\d-\d\d|draft 20\d\d-\d\d")
THIS_FILE = os.path.abspath(__file__)


def is_code(path):
    name = os.path.basename(path)
    if name in CODE_NAMES or name.endswith(CODE_SUFFIXES):
        return True
    if "." in name:
        return False
    try:  # a script without a suffix: scripts/adapt, scripts/build
        with open(path, "rb") as f:
            return f.read(2) == b"#!"
    except OSError:
        return False


def code_files():
    for top in TOP_FILES:
        yield os.path.join(ROOT, top)
    for folder in FOLDERS:
        for dirpath, dirnames, filenames in os.walk(os.path.join(ROOT, folder)):
            dirnames[:] = [d for d in dirnames if not d.startswith(".") and d != "__pycache__"]
            for name in sorted(filenames):
                path = os.path.join(dirpath, name)
                if is_code(path) and os.path.abspath(path) != THIS_FILE:
                    yield path


def main():
    found = []
    checked = 0
    for path in code_files():
        if not os.path.isfile(path):
            print(f"{os.path.relpath(path, ROOT)}: missing (the check must see every file it names)")
            return 1
        checked += 1
        with open(path, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                if HISTORY.search(line) and not ALLOWED.search(line):
                    found.append(f"{os.path.relpath(path, ROOT)}:{number}: {line.strip()[:160]}")
    if checked < 100:
        print(f"only {checked} code files found under {ROOT}: the wrong root?")
        return 1
    if found:
        print("History in the code (a date or an issue named; move the figures to docs/decisions.md"
              " and name its entry by short name):")
        print("\n".join(found))
        return 1
    print(f"{checked} code files, no date or issue named")
    return 0


if __name__ == "__main__":
    sys.exit(main())
