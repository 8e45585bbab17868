#!/usr/bin/env bash
# fem2d against FreeFem++ on the same problem and mesh: assemble + factor + solve at about 10k,
# 100k and 1M nodes (structured two-material unit square; Dirichlet, Robin, Neumann, area sources).
#   bench/fem2d_vs_freefem.sh BUILD_DIR [CELLS...]     (default cells: 99 315 999)
# One process per size and solver, so peak memory belongs to that run. Prints one JSON line per run:
# fem2d lines from build/bin/fem2d_bench (wall seconds per phase, cpu_s, peak_rss_mb); FreeFem++
# lines with its own clock() over the operator's assembly + factorisation + solve (CPU seconds,
# UMFPACK through sparsesolver), the process wall time and peak memory from /usr/bin/time.
set -euo pipefail
build=${1:?usage: fem2d_vs_freefem.sh BUILD_DIR [CELLS...]}
shift
cells=("$@")
[ ${#cells[@]} -eq 0 ] && cells=(99 315 999)
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for n in "${cells[@]}"; do
  dir="$work/n$n"
  mkdir -p "$dir"
  "$build/bin/fem2d_bench" --cells "$n" --solver direct --write "$dir"
  "$build/bin/fem2d_bench" --cells "$n" --solver amg
  python3 "$here/scripts/solvers/freefem_system.py" edp "$dir/mesh.mesh" "$dir/system.json" "$dir"
  /usr/bin/time -f "%e %M" -o "$dir/time.txt" FreeFem++ -nw -ne -v 0 "$dir/solve.edp" >"$dir/ff.log" 2>&1
  read -r wall rss_kb <"$dir/time.txt"
  solve=$(sed -n 's/.*freefem solve seconds \([0-9.e+-]*\).*/\1/p' "$dir/ff.log")
  tmax=$(tail -n +2 "$dir/T.txt" | sort -g | tail -1)
  echo "{\"nodes\": $(( (n + 1) * (n + 1) )), \"solver\": \"freefem++-umfpack\", \"assemble_factor_solve_cpu_s\": $solve, \"process_wall_s\": $wall, \"peak_rss_mb\": $(( rss_kb / 1024 )), \"T_max\": $tmax}"
done
