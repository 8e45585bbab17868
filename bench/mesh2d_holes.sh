#!/usr/bin/env bash
# mesh2d's time against the number of holes at a fixed output size: the unit square with K tiny
# hexagonal holes (bench/holes_boundary.py) at boundary spacing H, one whole mesh2d run per K under
# /usr/bin/time; prints a Markdown table (nodes, the share of them on the holes' boundaries, wall,
# CPU, CPU microseconds per output node, and the CPU seconds of mesh2d's own phases from its -v
# "CPU:" line: size field (with the boundary CDT), deploy, triangulate (CDT and quality pass)) and
# the load average before and after.
usage() {
  cat <<'USAGE'
Usage: bench/mesh2d_holes.sh [H] [K...]
  H     boundary spacing, also the hole radius (default 0.0025: about 170k nodes)
  K...  hole counts (default 10 100 1000 10000); H must be at most 1 / (4 ceil(sqrt(K)))
Environment: BIN (default build/bin), WORK (default out/bench-holes), OPTIONS (more mesh2d
options, e.g. OPTIONS='--quality paper': the CDT without the quality pass)
USAGE
}
case "${1:-}" in -h | --help) usage; exit 0 ;; esac
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-$root/build/bin}
w=${WORK:-$root/out/bench-holes}
h=${1:-0.0025}
shift || true
counts=("$@")
[ ${#counts[@]} -eq 0 ] && counts=(10 100 1000 10000)
mkdir -p "$w"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| holes | nodes | on holes | wall s | CPU s | CPU us / node | size field CPU s | deploy CPU s | triangulate CPU s |"
echo "|---|---|---|---|---|---|---|---|---|"
for k in "${counts[@]}"; do
  python3 "$root/bench/holes_boundary.py" "$k" "$h" "$w/holes-$k.boundary.json"
  /usr/bin/time -f "%e %U %S" -o "$w/holes-$k.time" \
    "$bin/mesh2d" "$w/holes-$k.boundary.json" -o "$w/holes-$k.mesh.json" -v ${OPTIONS:-} 2> "$w/holes-$k.log"
  read -r wall user sys < "$w/holes-$k.time"
  nodes=$(sed -n 's/^\[mesh2d\] \([0-9]*\) nodes,.*/\1/p' "$w/holes-$k.log")
  cpu=$(grep '^\[mesh2d\] CPU: ' "$w/holes-$k.log")
  size=$(sed -n 's/.*size field \([0-9.]*\) s.*/\1/p' <<< "$cpu")
  deploy=$(sed -n 's/.*deploy \([0-9.]*\) s.*/\1/p' <<< "$cpu")
  tri=$(sed -n 's/.*triangulate \([0-9.]*\) s.*/\1/p' <<< "$cpu")
  # Six boundary nodes per hole (holes_boundary.py).
  awk -v k="$k" -v n="$nodes" -v wall="$wall" -v u="$user" -v s="$sys" -v z="$size" -v d="$deploy" -v t="$tri" \
    'BEGIN { printf "| %d | %d | %.1f%% | %.2f | %.2f | %.1f | %s | %s | %s |\n", k, n, 600 * k / n, wall, u + s, 1e6 * (u + s) / n, z, d, t }'
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
