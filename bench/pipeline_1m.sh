#!/usr/bin/env bash
# The whole pipeline at about 1M triangles (data/blade by default): every stage once, under /usr/bin/time -v
# and with -v (each stage's own phase timings, file reading and writing included), then a summary:
# wall, CPU (user + sys), peak RSS per stage, the stages' read/write phases, the I/O share and the
# file sizes.
usage() {
  cat <<'EOF'
Usage: bench/pipeline_1m.sh [RESOLUTION] [WORK] [PROBLEM]
  RESOLUTION  data_input --boundary-resolution (default 1840: about 1M triangles on the blade)
  WORK        work folder, emptied first (default out/pipeline-1m)
  PROBLEM     problem file (default data/blade/problem.json)
Environment:
  BIN         folder of the six tools (default build/bin)
  PIN         a CPU list for taskset, e.g. PIN=0 runs every stage on one CPU (default: not pinned)
  POST_PROCESS_OPTIONS  extra post_process options, e.g. "--exports vtu"
Writes WORK/summary.md (the per-stage table), WORK/io-share.md (phases and the I/O share) and prints both.
I/O share: the read and write phases (each stage's -v timings: phases named read..., write...;
post_process's concurrent outputs counted once, by their wall time "outputs on N thread(s)";
assess's "write" holds its two pictures) over all phases of all stages, wall seconds.
EOF
}
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-$root/build/bin}
res=${1:-1840}
w=${2:-$root/out/pipeline-1m}
problem=${3:-$root/data/blade/problem.json}
pin=()
[ -n "${PIN:-}" ] && pin=(taskset -c "$PIN")
read -r -a post_options <<< "${POST_PROCESS_OPTIONS:-}"
rm -rf "$w"
mkdir -p "$w"
stage() {  # name, command...
  local name=$1
  shift
  local rc=0
  /usr/bin/time -v "${pin[@]}" "$@" > "$w/$name.out" 2> "$w/$name.log" || rc=$?
  local wall cpu rss
  wall=$(grep "Elapsed (wall" "$w/$name.log" | awk '{print $NF}')
  cpu=$(awk -F: '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$w/$name.log")
  rss=$(awk -F: '/Maximum resident/ {printf "%.0f", $2 / 1024}' "$w/$name.log")
  local user sys
  user=$(awk -F: '/User time/ {printf "%.2f", $2}' "$w/$name.log")
  sys=$(awk -F: '/System time/ {printf "%.2f", $2}' "$w/$name.log")
  printf "| %s | %s | %s | %s + %s | %s MB | %s |\n" "$name" "$wall" "$cpu" "$user" "$sys" "$rss" "$rc" >> "$w/summary.md"
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" > "$w/load.txt"
echo "| stage | wall | CPU s | user + sys | peak RSS | exit |" > "$w/summary.md"
echo "|---|---|---|---|---|---|" >> "$w/summary.md"
stage data_input "$bin/data_input" "$problem" -o "$w" --boundary-resolution "$res" -v
stage pre_process "$bin/pre_process" "$w/geometry.json" -o "$w/regions" --system "$w/system.json" -v
for b in "$w"/regions/region-*.boundary.json; do
  k=$(basename "$b" .boundary.json)
  stage "mesh2d-$k" "$bin/mesh2d" "$b" -o "$w/regions/$k.mesh.json" -v
done
stage post_process "$bin/post_process" "$w/regions/index.json" -o "$w" --system "$w/system.json" -v "${post_options[@]}"
stage fem2d "$bin/fem2d" "$w/grid.json" "$w/system.json" -o "$w/solution.json" --vtu "$w/solution.vtu" -v
stage assess "$bin/assess" "$w/grid.json" "$w/solution.json" "$w/system.json" -o "$w/assess" -v
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$w/load.txt"
awk -F'|' 'NR > 2 {cpu += $4} END {printf "| **total** | | **%.2f** | | | |\n", cpu}' "$w/summary.md" >> "$w/summary.md"
cat "$w/summary.md"
cat "$w/load.txt"
echo
echo "## stage -v output (phase timings)"
for f in "$w"/data_input.log "$w"/pre_process.log "$w"/mesh2d-*.log "$w"/post_process.log "$w"/fem2d.log "$w"/assess.log; do
  [ -f "$f" ] && grep -v "^\s\|Command being timed\|^\s*$" "$f" | grep "^\[" | sed "s/^/    /"
done
# Phases: "[tool] name: X s" lines, and mesh2d's one line "read X s, size field X s, ...".
# post_process's per-file lines ("write mesh.msh: ...", "draw mesh.png: ...") ran concurrently and
# are inside its "outputs on N thread(s): X s", which alone is counted. fem2d's indented lines and
# its "hypre matrix" and "BoomerAMG setup" are parts of the phases "assemble" and "factor (...)".
awk '
  function add(stage, name, sec) {
    io = (name ~ /^(read|write|outputs on)/)
    all[stage] += sec; total += sec
    if (io) { inout[stage] += sec; total_io += sec }
    if (!(stage in seen)) { seen[stage] = 1; order[++n] = stage }
  }
  match($0, /^\[[a-z0-9_]+\] /) {
    stage = substr($0, 2, RLENGTH - 3); rest = substr($0, RLENGTH + 1)
    if (stage == "mesh2d" && rest ~ /^read [0-9.]+ s, /) {
      k = split(rest, parts, ", ")
      for (i = 1; i <= k; ++i) if (match(parts[i], / [0-9.]+ s$/)) add(stage, substr(parts[i], 1, RSTART - 1), substr(parts[i], RSTART + 1) + 0)
      next
    }
    sub(/ \(CPU [0-9.]+ s\)$/, "", rest)  # fem2d: "phase: X s (CPU Y s)"
    if (rest ~ /^ /) next                    # an indented line is a part of the phase after it
    if (match(rest, /: [0-9.]+ s$/)) {
      name = substr(rest, 1, RSTART - 1); sec = substr(rest, RSTART + 2) + 0
      if (stage == "post_process" && name ~ /^(write|draw) /) next
      if (stage == "fem2d" && name ~ /^(hypre matrix|BoomerAMG setup)$/) next  # inside "factor (...)"
      add(stage, name, sec)
    }
  }
  END {
    print "| stage | read + write phases, s | all phases, s | I/O share |"
    print "|---|---|---|---|"
    for (i = 1; i <= n; ++i) { s = order[i]; printf "| %s | %.3f | %.3f | %.0f%% |\n", s, inout[s], all[s], (all[s] > 0 ? 100 * inout[s] / all[s] : 0) }
    printf "| **pipeline** | **%.3f** | **%.3f** | **%.1f%%** |\n", total_io, total, (total > 0 ? 100 * total_io / total : 0)
  }' "$w"/data_input.log "$w"/pre_process.log "$w"/mesh2d-*.log "$w"/post_process.log "$w"/fem2d.log "$w"/assess.log > "$w/io-share.md"
echo
echo "## I/O share (wall seconds of the stages' -v phases)"
cat "$w/io-share.md"
echo
echo "## files"
ls -l "$w"/*.json "$w"/*.msh "$w"/*.vtu "$w"/*.mesh "$w"/*.node "$w"/*.ele "$w"/regions/*.json "$w"/assess/* 2>/dev/null | awk '{printf "    %-60s %8.1f MB\n", $NF, $5 / 1e6}'
