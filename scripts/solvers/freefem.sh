#!/usr/bin/env bash
# freefem.sh — FreeFem++ in place of fem2d for steady problems (docs/solver-stage.md).
#   freefem.sh GRID SYSTEM -o SOLUTION [--vtu VTU] [-q|-v]
# Reads the grid file (formats/grid.md) and the system file (formats/system.md), solves fem2d's
# discrete problem with FreeFem++ (the operator assembled and solved by FreeFem++, the right-hand
# side assembled as fem2d assembles it: see freefem_system.py) and writes SOLUTION, a solution file
# (formats/solution.md, solver "freefem"), atomically, and VTU if asked.
# Exit 0 ok, 1 bad input or a failed solve, 2 usage.
set -euo pipefail
usage() { echo "usage: freefem.sh GRID SYSTEM -o SOLUTION [--vtu VTU] [-q|-v]" >&2; exit 2; }
positional=() out="" vtu="" verbosity=normal
while [ $# -gt 0 ]; do
  case "$1" in
    -o|--output) [ $# -ge 2 ] || usage; out=$2; shift 2 ;;
    --vtu) [ $# -ge 2 ] || usage; vtu=$2; shift 2 ;;
    -q|--quiet) verbosity=quiet; shift ;;
    -v|--verbose) verbosity=verbose; shift ;;
    -h|--help) usage ;;
    -*) echo "freefem.sh: unknown option $1" >&2; usage ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ ${#positional[@]} -eq 2 ] && [ -n "$out" ] || usage
grid=${positional[0]} system=${positional[1]}
[ -f "$grid" ] || { echo "freefem.sh: error: $grid: no such grid file" >&2; exit 1; }
[ -f "$system" ] || { echo "freefem.sh: error: $system: no such system file" >&2; exit 1; }
command -v FreeFem++ >/dev/null || { echo "freefem.sh: error: FreeFem++ is not installed (Debian package freefem++)" >&2; exit 1; }
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ $verbosity = quiet ]; then
  python3 "$here/freefem_system.py" edp "$grid" "$system" "$tmp" 2>"$tmp/prepare.log" || { cat "$tmp/prepare.log" >&2; exit 1; }
else
  python3 "$here/freefem_system.py" edp "$grid" "$system" "$tmp"
fi
if ! FreeFem++ -nw -ne -v 0 "$tmp/solve.edp" >"$tmp/log" 2>&1 || [ ! -s "$tmp/T.txt" ]; then
  echo "freefem.sh: error: FreeFem++ failed on $grid and $system:" >&2
  tail -20 "$tmp/log" >&2
  exit 1
fi
[ $verbosity = verbose ] && grep -h "freefem solve seconds" "$tmp/log" >&2
python3 "$here/freefem_system.py" solution "$grid" "$tmp/T.txt" "$out" ${vtu:+"$vtu"}
