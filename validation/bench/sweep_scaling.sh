#!/usr/bin/env bash
# sweep_scaling.sh: throughput of 'setae sweep' (issue 12) on the standard-solid Schapery scene
# (models/sweep_schapery.ini, a grid of V and t_hold, rtol 1e-6, the summary only) on 1 and 2
# threads of the plain build and on 1 and 2 MPI ranks of the MPI build, from existing builds (it
# builds nothing): validation/sweep_scaling.csv, validation/fig/sweep_scaling.png.
# Usage: validation/bench/sweep_scaling.sh [BUILD = build] [BUILD_MPI = build-mpi] [N = 100]
#   (a grid of N x N points; each configuration runs 3 times, the fastest counts)
set -euo pipefail
cd "$(dirname "$0")/../.."
B=${1:-build}
BM=${2:-build-mpi}
N=${3:-100}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
scene=models/sweep_schapery.ini
args=(--vary "protocol.V=2e-4:2e-2:$N:log" --vary "protocol.t_hold=0.5:50:$N:log" --rtol 1e-6)
points=$((N * N))
out=validation/sweep_scaling.csv
echo "# sweep_scaling.sh: setae sweep of $scene, $points points, rtol 1e-6; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" >"$out"
echo "mode,workers,points,wall_s,scenes_per_s,us_per_scene,scenes_per_s_per_worker,same_map" >>"$out"
best() { # command... : the fastest wall time of 3 runs, in s
  local b=1e9 t0 t1 d
  for _ in 1 2 3; do
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>"$T/err" || { cat "$T/err" >&2; exit 1; }
    t1=$(date +%s.%N)
    b=$(awk -v a="$t0" -v c="$t1" -v b="$b" 'BEGIN { d = c - a; print (d < b ? d : b) }')
  done
  echo "$b"
}
row() { # mode workers wall map
  local rate us per same=yes
  rate=$(awk -v p="$points" -v w="$3" 'BEGIN { print p / w }')
  us=$(awk -v p="$points" -v w="$3" 'BEGIN { print 1e6 * w / p }')
  per=$(awk -v r="$rate" -v k="$2" 'BEGIN { print r / k }')
  cmp -s "$4" "$T/ref.csv" || same=no
  printf '%s,%d,%d,%.4f,%.0f,%.1f,%.0f,%s\n' "$1" "$2" "$points" "$3" "$rate" "$us" "$per" "$same" >>"$out"
  printf '%-8s %d worker(s): %.3f s, %.0f scenes/s, %.1f us a scene, map %s\n' "$1" "$2" "$3" "$rate" "$us" \
    "$([ $same = yes ] && echo identical || echo DIFFERS)" >&2
}
"$B/setae" sweep "$scene" "${args[@]}" --threads 1 --out "$T/ref.csv" >/dev/null
for th in 1 2; do
  w=$(best "$B/setae" sweep "$scene" "${args[@]}" --threads $th --out "$T/t$th.csv")
  row threads $th "$w" "$T/t$th.csv"
done
if [ -x "$BM/setae" ] && command -v mpirun >/dev/null; then
  for np in 1 2; do
    w=$(best mpirun --oversubscribe --allow-run-as-root -n $np "$BM/setae" sweep "$scene" "${args[@]}" --threads 1 --out "$T/m$np.csv")
    row mpi $np "$w" "$T/m$np.csv"
  done
fi
mkdir -p validation/fig
gnuplot -e "csv='$out'; out='validation/fig/sweep_scaling.png'" validation/bench/sweep_scaling.gp
echo "written: $out validation/fig/sweep_scaling.png" >&2
