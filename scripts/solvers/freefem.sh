#!/usr/bin/env bash
# freefem.sh GRIDDIR SYSTEM OUT — solves the steady system with FreeFem++ on GRIDDIR/mesh.mesh
# (medit, written by post_process: triangle label = material id, edge label = boundary group id;
# vertices in grid order, which FreeFem keeps) and writes OUT, a solution file in offsetmesh's
# format (solver "freefem"), in place of fem2d. Exit 1 on bad input or a failed solve, 2 on usage.
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: freefem.sh GRIDDIR SYSTEM OUT" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
mesh="$(cd "$1" && pwd)/mesh.mesh"
[ -f "$mesh" ] || { echo "freefem.sh: error: $mesh not found (post_process writes it)" >&2; exit 1; }
command -v FreeFem++ >/dev/null || { echo "freefem.sh: error: FreeFem++ is not installed (Debian package freefem++)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/freefem_system.py" edp "$mesh" "$2" "$tmp/solve.edp" "$tmp/T.txt"
if ! FreeFem++ -nw -ne -v 0 "$tmp/solve.edp" >"$tmp/log" 2>&1 || [ ! -s "$tmp/T.txt" ]; then
  echo "freefem.sh: error: FreeFem++ failed on $2:" >&2
  tail -20 "$tmp/log" >&2
  exit 1
fi
grep -h "freefem solve seconds" "$tmp/log" >&2 || true
python3 "$here/freefem_system.py" solution "$mesh" "$tmp/T.txt" "$3"
