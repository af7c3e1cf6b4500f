#!/usr/bin/env bash
# cli_sweep_mpi.sh: 'setae sweep' built with MPI (-DSETAE_MPI=ON): a 2-rank sweep under mpirun
# writes exactly the bytes of the serial sweep (and of the build without MPI), and the MPI build
# run without mpirun falls back to this machine's threads with a note.
# Usage: cli_sweep_mpi.sh SETAE_MPI SETAE_SERIAL SRCDIR
set -u
MPI_SETAE=$1
SERIAL=$2
SRC=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
args=(--vary protocol.V=0.0005:0.02:5:log --vary protocol.t_hold=1,20,1e-70)
scene=$SRC/models/schapery_standard_solid.ini

"$SERIAL" sweep "$scene" "${args[@]}" --out "$T/serial.csv" >/dev/null 2>&1 || fail "serial sweep"
"$MPI_SETAE" sweep "$scene" "${args[@]}" --out "$T/fallback.csv" >/dev/null 2>"$T/fallback.err" ||
  fail "MPI build without mpirun"
grep -q "note: not started by mpirun; running on this machine's threads" "$T/fallback.err" ||
  fail "no fallback note: $(cat "$T/fallback.err")"
mpirun --oversubscribe --allow-run-as-root -n 2 "$MPI_SETAE" sweep "$scene" "${args[@]}" \
  --out "$T/mpi.csv" >/dev/null 2>"$T/mpi.err" || fail "2-rank sweep: $(cat "$T/mpi.err")"
cmp "$T/serial.csv" "$T/mpi.csv" || fail "2-rank map differs from the serial one"
cmp "$T/serial.csv" "$T/fallback.csv" || fail "fallback map differs from the serial one"
grep -q ",invalid," "$T/mpi.csv" || fail "the failed points are not in the 2-rank map"
# a discrete scene, 3 ranks (two workers taking points dynamically)
d=(--vary adhesion.P_c=0.3,0.5,0.8 --vary foundation.spacing=3,4)
"$SERIAL" sweep "$SRC/models/discrete_flat_layer.ini" "${d[@]}" --out "$T/ds.csv" >/dev/null 2>&1 ||
  fail "serial discrete sweep"
mpirun --oversubscribe --allow-run-as-root -n 3 "$MPI_SETAE" sweep "$SRC/models/discrete_flat_layer.ini" \
  "${d[@]}" --out "$T/dm.csv" >/dev/null 2>&1 || fail "3-rank discrete sweep"
cmp "$T/ds.csv" "$T/dm.csv" || fail "3-rank discrete map differs from the serial one"
# bad input under mpirun: one line from rank 0, nonzero exit, no map
mpirun --oversubscribe --allow-run-as-root -n 2 "$MPI_SETAE" sweep "$scene" --vary protocol.speed=1:2:3 \
  --out "$T/bad.csv" >/dev/null 2>"$T/bad.err" && fail "bad key under mpirun: exit 0"
[ "$(grep -c '^setae sweep:' "$T/bad.err")" -eq 1 ] || fail "bad key under mpirun: $(cat "$T/bad.err")"
[ ! -e "$T/bad.csv" ] || fail "bad key under mpirun: map written"

if [ $fails -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "cli_sweep_mpi: all checks passed"
