#!/usr/bin/env bash
# freefem.sh — FreeFem++ in place of fem2d for steady problems.
#   freefem.sh GRIDDIR SYSTEM OUT
#   freefem.sh W/grid.json SYSTEM -o OUT [--vtu VTU] [-q|-v]      (fem2d's calling convention, used by scripts/adapt)
# Reads GRIDDIR/mesh.mesh (medit, written by post_process: triangle label = material id, edge
# label = boundary group id; vertices in grid order, which FreeFem keeps) and the system file,
# solves with FreeFem++ (weak form and quadrature as fem2d's, see freefem_system.py) and writes OUT,
# a solution file in offsetmesh's format (solver "freefem"), and VTU if asked.
# Exit 0 ok, 1 bad input or a failed solve, 2 usage.
set -euo pipefail
usage() { echo "usage: freefem.sh GRIDDIR SYSTEM OUT | freefem.sh GRID.json SYSTEM -o OUT [--vtu VTU] [-q|-v]" >&2; exit 2; }
positional=() out="" vtu="" verbose=0
while [ $# -gt 0 ]; do
  case "$1" in
    -o|--output) [ $# -ge 2 ] || usage; out=$2; shift 2 ;;
    --vtu) [ $# -ge 2 ] || usage; vtu=$2; shift 2 ;;
    -q|--quiet) shift ;;
    -v|--verbose) verbose=1; shift ;;
    -h|--help) usage ;;
    -*) echo "freefem.sh: unknown option $1" >&2; usage ;;
    *) positional+=("$1"); shift ;;
  esac
done
if [ -z "$out" ] && [ ${#positional[@]} -eq 3 ]; then out=${positional[2]}; unset 'positional[2]'; fi
[ ${#positional[@]} -eq 2 ] && [ -n "$out" ] || usage
griddir=${positional[0]}
[ -d "$griddir" ] || griddir=$(dirname "$griddir")
system=${positional[1]}
here=$(cd "$(dirname "$0")" && pwd)
mesh="$(cd "$griddir" && pwd)/mesh.mesh"
[ -f "$mesh" ] || { echo "freefem.sh: error: $mesh not found (post_process writes it)" >&2; exit 1; }
command -v FreeFem++ >/dev/null || { echo "freefem.sh: error: FreeFem++ is not installed (Debian package freefem++)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$here/freefem_system.py" edp "$mesh" "$system" "$tmp/solve.edp" "$tmp/T.txt"
if ! FreeFem++ -nw -ne -v 0 "$tmp/solve.edp" >"$tmp/log" 2>&1 || [ ! -s "$tmp/T.txt" ]; then
  echo "freefem.sh: error: FreeFem++ failed on $system:" >&2
  tail -20 "$tmp/log" >&2
  exit 1
fi
[ $verbose -eq 1 ] && grep -h "freefem solve seconds" "$tmp/log" >&2
python3 "$here/freefem_system.py" solution "$mesh" "$tmp/T.txt" "$out" ${vtu:+"$vtu"}
