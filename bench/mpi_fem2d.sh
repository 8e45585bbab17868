#!/usr/bin/env bash
# fem2d on 1 and on N MPI ranks on one grid: per-phase wall and CPU seconds of each run (fem2d -v),
# the whole process under /usr/bin/time, and the max relative difference of the two solutions.
#   bench/mpi_fem2d.sh GRID SYSTEM [N (default 2)] [WORK (default out/mpi-fem2d)]
# The 1M-node blade grid: data_input data/blade/problem.json --boundary-resolution 2590, then
# pre_process, mesh2d, post_process (tests/support/stages.py Stages.mesh does the four).
# Environment: BIN (default build/bin), MPIEXEC (default mpiexec).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${BIN:-$root/build/bin}
grid=$1 system=$2 n=${3:-2} w=${4:-$root/out/mpi-fem2d}
mpiexec=${MPIEXEC:-mpiexec}
flags=(--oversubscribe)
if [ "$(id -u)" -eq 0 ]; then
  flags+=(--allow-run-as-root)
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mkdir -p "$w"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -f "1 rank: process wall %e s, user %U s, sys %S s, peak RSS %M KB" \
  "$bin/fem2d" "$grid" "$system" -o "$w/one.json" --solver amg -v 2> "$w/one.log"
/usr/bin/time -f "$n ranks: launcher and ranks wall %e s, user %U s, sys %S s, largest rank's peak RSS %M KB" \
  "$mpiexec" -n "$n" "${flags[@]}" "$bin/fem2d" "$grid" "$system" -o "$w/n.json" -v 2> "$w/n.log"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== 1 rank"; grep -E "read:|assemble:|hypre matrix:|BoomerAMG setup:|^\[fem2d\] solve:|CG:|heat balance|write:|process wall" "$w/one.log"
echo "== $n ranks"; grep -E "read:|rank [0-9]+ of|CG:|heat balance|write:|launcher" "$w/n.log"
/usr/bin/python3 - "$w/one.json" "$w/n.json" "$root" <<'PY'
import sys
sys.path[:0] = [sys.argv[3] + "/tests/support", sys.argv[3] + "/formats"]
import stages
a, b = stages.temperatures(sys.argv[1]), stages.temperatures(sys.argv[2])
print(f"max |T_N - T_1| / max |T_1| = {stages.relative_difference(b, a):.2e}")
PY
