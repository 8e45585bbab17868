#!/usr/bin/env bash
# The whole pipeline at about 1M triangles (data/blade by default): every stage once, under /usr/bin/time -v
# and with -v (each stage's own phase timings, file reading and writing included), then a summary:
# wall, CPU (user + sys), peak RSS per stage, the stages' read/write phases and the file sizes.
# Usage: bench/pipeline_1m.sh [RESOLUTION] [WORK] [PROBLEM]  (BIN=build/bin by default; PROBLEM
# data/blade/problem.json, RESOLUTION 1840 gives about 1M triangles on it)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-$root/build/bin}
res=${1:-1840}
w=${2:-$root/out/pipeline-1m}
problem=${3:-$root/data/blade/problem.json}
rm -rf "$w"
mkdir -p "$w"
stage() {  # name, command...
  local name=$1
  shift
  local rc=0
  /usr/bin/time -v "$@" > "$w/$name.out" 2> "$w/$name.log" || rc=$?
  local wall cpu rss
  wall=$(grep "Elapsed (wall" "$w/$name.log" | awk '{print $NF}')
  cpu=$(awk -F: '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$w/$name.log")
  rss=$(awk -F: '/Maximum resident/ {printf "%.0f", $2 / 1024}' "$w/$name.log")
  printf "| %s | %s | %s | %s MB | %s |\n" "$name" "$wall" "$cpu" "$rss" "$rc" >> "$w/summary.md"
}
echo "| stage | wall | CPU s | peak RSS | exit |" > "$w/summary.md"
echo "|---|---|---|---|---|" >> "$w/summary.md"
stage data_input "$bin/data_input" "$problem" -o "$w" --boundary-resolution "$res" -v
stage pre_process "$bin/pre_process" "$w/geometry.json" -o "$w/regions" --system "$w/system.json" -v
for b in "$w"/regions/region-*.boundary.json; do
  k=$(basename "$b" .boundary.json)
  stage "mesh2d-$k" "$bin/mesh2d" "$b" -o "$w/regions/$k.mesh.json" -v
done
stage post_process "$bin/post_process" "$w/regions/index.json" -o "$w" --system "$w/system.json" -v
stage fem2d "$bin/fem2d" "$w/grid.json" "$w/system.json" -o "$w/solution.json" --vtu "$w/solution.vtu" -v
stage assess "$bin/assess" "$w/grid.json" "$w/solution.json" "$w/system.json" -o "$w/assess" -v
cat "$w/summary.md"
echo
echo "## stage -v output (phase timings)"
for f in data_input pre_process mesh2d-region-1 post_process fem2d assess; do
  [ -f "$w/$f.log" ] && grep -v "^\s\|Command being timed\|^\s*$" "$w/$f.log" | grep "^\[" | sed "s/^/    /"
done
echo
echo "## files"
ls -l "$w"/*.json "$w"/*.msh "$w"/*.vtu "$w"/*.mesh "$w"/regions/*.json 2>/dev/null | awk '{printf "    %-60s %8.1f MB\n", $NF, $5 / 1e6}'
