#!/usr/bin/env bash
# cli_sweep.sh: 'setae sweep': a good map and its figure, a point equal to an independent
# 'setae run' of the edited scene, bad input (one line, exit 2, no map file), the 1e7-point
# guard, and SIGINT (a complete map of the points finished, marked partial, or no file).
# Usage: cli_sweep.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
M=$SRC/models

"$SETAE" sweep --help | grep -q "usage: setae sweep" || fail "sweep --help"
"$SETAE" --help | grep -q "sweep SCENE" || fail "sweep in the main usage"

# a 2-D grid with a failed point: one row per point in grid order, the failed one without numbers
out=$("$SETAE" sweep "$M/winkler_slp.ini" --vary protocol.V=0.01,0.04 \
  --vary protocol.t_hold=5,1e-70,10 --out "$T/map.csv" --plot "$T/map.png" --threads 2 2>"$T/map.err")
[ $? -eq 0 ] || fail "good sweep exit code ($(cat "$T/map.err"))"
echo "$out" | grep -q "^points = 6$" || fail "points = 6"
echo "$out" | grep -q "^points_failed = 2$" || fail "points_failed = 2"
grep -q "2 of 6 points failed" "$T/map.err" || fail "the failed points are not announced"
head -1 "$T/map.csv" | grep -q "^protocol.V,protocol.t_hold,status,message,foundation,.*,Q_pulloff,.*t_end" ||
  fail "map header: $(head -1 "$T/map.csv")"
[ "$(wc -l <"$T/map.csv")" -eq 7 ] || fail "map rows"
[ "$(cut -d, -f1,2,3 "$T/map.csv" | tail -6 | tr '\n' ' ')" = \
  "0.01,5,ok 0.01,1e-70,invalid 0.01,10,ok 0.04,5,ok 0.04,1e-70,invalid 0.04,10,ok " ] ||
  fail "grid order / status: $(cut -d, -f1,2,3 "$T/map.csv" | tr '\n' ' ')"
# a failed row: after its message only empty cells (never a number)
grep "^0.04,1e-70,invalid," "$T/map.csv" | sed 's/^0.04,1e-70,invalid,[^,]*//' | grep -q '[^,]' &&
  fail "a failed row has a value"
[ -s "$T/map.png" ] || fail "no heat map"

# a point equals 'setae run' of the scene with the key edited (the summary's 10 digits)
sed 's/^V = 0.02$/V = 0.04/' "$M/winkler_slp.ini" >"$T/edited.ini"
want=$("$SETAE" run "$T/edited.ini" --out "$T/edited.csv" | sed -n 's/^Q_pulloff = //p')
col=$(head -1 "$T/map.csv" | tr ',' '\n' | grep -n '^Q_pulloff$' | cut -d: -f1)
got=$(grep "^0.04,10,ok," "$T/map.csv" | cut -d, -f"$col")
awk -v g="$got" -v w="$want" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(w != "" && d <= 1e-8 * (w < 0 ? -w : w)) }' ||
  fail "Q_pulloff of the point ($got) differs from setae run ($want)"

# a 1-D log sweep and its figure; a Latin hypercube is reproducible with its seed
"$SETAE" sweep "$M/schapery_standard_solid.ini" --vary protocol.V=0.001:0.01:3:log \
  --out "$T/one.csv" --plot "$T/one.png" >/dev/null 2>&1 || fail "1-D sweep"
[ -s "$T/one.png" ] && [ "$(wc -l <"$T/one.csv")" -eq 4 ] || fail "1-D map or figure"
for k in 1 2; do
  "$SETAE" sweep "$M/winkler_slp.ini" --vary protocol.V=0.01:0.04:2 --vary adhesion.dl_max=0.03:0.08:2 \
    --samples 5 --seed 3 --out "$T/lhs$k.csv" --threads "$k" >/dev/null 2>&1 || fail "LHS sweep $k"
done
cmp -s "$T/lhs1.csv" "$T/lhs2.csv" || fail "LHS: the same seed gave different maps"
[ "$(wc -l <"$T/lhs1.csv")" -eq 6 ] || fail "LHS rows"

# bad input: exit 2, one line saying what was expected, no map file
bad() { # what, expected substring, arguments...
  local what=$1 want=$2
  shift 2
  rm -f "$T/bad.csv"
  "$SETAE" sweep "$@" >/dev/null 2>"$T/bad.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit code $rc, want 2"
  [ "$(wc -l <"$T/bad.err")" -eq 1 ] || fail "$what: error is not one line: $(cat "$T/bad.err")"
  grep -q -- "$want" "$T/bad.err" || fail "$what: error '$(cat "$T/bad.err")' lacks '$want'"
  [ ! -e "$T/bad.csv" ] || fail "$what: map written"
  [ "$(ls "$T" | grep -c '^bad.csv')" -eq 0 ] || fail "$what: a temporary file left"
}
S=$M/winkler_slp.ini
bad "unknown key" "protocol.speed=1:2:3: protocol.speed: unknown key" "$S" --vary protocol.speed=1:2:3 --out "$T/bad.csv"
bad "key of another law" "adhesion.p_c.*applies only" "$S" --vary adhesion.p_c=1:2:3 --out "$T/bad.csv"
bad "n < 1" "n: expected an integer >= 1, got '0'" "$S" --vary protocol.V=0.01:0.1:0 --out "$T/bad.csv"
bad "log a >= b" "a log range needs a < b" "$S" --vary protocol.V=0.1:0.01:3:log --out "$T/bad.csv"
bad "log bound <= 0" "a log range needs positive bounds" "$S" --vary protocol.V=0:0.1:3:log --out "$T/bad.csv"
bad "not KEY=SPEC" "expected KEY=SPEC" "$S" --vary protocol.V --out "$T/bad.csv"
bad "bad number" "b: expected a finite number, got '0x1'" "$S" --vary protocol.V=0.01:0x1:3 --out "$T/bad.csv"
bad "over 1e7 points" "10010000 points, more than 10000000; give --force" "$S" \
  --vary protocol.V=0.01:0.1:10000 --vary protocol.t_hold=1:10:1001 --out "$T/bad.csv"
bad "no --out" "--out MAP.csv is required" "$S" --vary protocol.V=0.01,0.02
bad "no --vary" "--vary KEY=SPEC is required" "$S" --out "$T/bad.csv"
bad "unknown option" "unknown option '--colour'" "$S" --vary protocol.V=0.01,0.02 --colour --out "$T/bad.csv"
bad "threads" "--threads: expected an integer" "$S" --vary protocol.V=0.01,0.02 --threads 0 --out "$T/bad.csv"
bad "seed without samples" "--seed applies to --samples" "$S" --vary protocol.V=0.01,0.02 --seed 2 --out "$T/bad.csv"
bad "plot of 3 keys" "--plot draws one or two" "$S" --vary protocol.V=0.01,0.02 --vary protocol.t_hold=1,2 \
  --vary adhesion.dl_max=0.05,0.06 --plot "$T/bad.png" --out "$T/bad.csv"
bad "missing scene" "nothere.ini" "$T/nothere.ini" --vary protocol.V=0.01,0.02 --out "$T/bad.csv"
mkdir "$T/dir.csv"
bad "map is a directory" "dir.csv" "$S" --vary protocol.V=0.01,0.02 --out "$T/dir.csv"

# SIGINT: the points finished are written, in grid order, with the partial marker as last line.
# (A background job of a script starts with SIGINT ignored; setae sweep installs its own handler.)
# 120 points of ~0.1 s (pillars at spacing 2.1) outlast the 2 s between progress lines.
D=$M/discrete_sphere_halfspace.ini
"$SETAE" sweep "$D" --vary protocol.V=0.01:0.05:120 --vary foundation.spacing=2.1 --threads 1 --progress --out "$T/int.csv" \
  >"$T/int.out" 2>"$T/int.err" &
pid=$!
for _ in $(seq 1 300); do
  grep -q "[1-9][0-9]*/120 points done" "$T/int.err" 2>/dev/null && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
rc=$?
[ $rc -eq 130 ] || fail "SIGINT: exit code $rc, want 130 ($(cat "$T/int.err"))"
if [ -e "$T/int.csv" ]; then
  last=$(tail -1 "$T/int.csv")
  k=$(echo "$last" | sed -n 's/^# partial: \([0-9]*\) of 120 points finished (stopped)$/\1/p')
  [ -n "$k" ] && [ "$k" -ge 1 ] && [ "$k" -lt 120 ] || fail "SIGINT: last line '$last'"
  [ "$(wc -l <"$T/int.csv")" -eq $((k + 2)) ] || fail "SIGINT: $k points but $(wc -l <"$T/int.csv") lines"
  [ "$(grep -c ',ok,' "$T/int.csv")" -eq "$k" ] || fail "SIGINT: rows are not whole"
  grep -q "interrupted: .* holds $k of 120 points (marked partial)" "$T/int.err" || fail "SIGINT: no note"
else
  fail "SIGINT after a finished point: no map"
fi
# a second SIGINT ends the program at once: no map and no temporary file (the map is only
# written, through a temporary file renamed into place, after the points)
# (points of ~1 s: 4569 pillars, a patch of radius 80 at spacing 2.1)
sed 's/^radius = 40$/radius = 80/; s/^spacing = 4$/spacing = 2.1/' "$D" >"$T/slow.ini"
"$SETAE" sweep "$T/slow.ini" --vary protocol.V=0.01:0.05:4 --threads 1 --progress --out "$T/none.csv" \
  >/dev/null 2>"$T/none.err" &
pid=$!
for _ in $(seq 1 300); do
  grep -q "0/4 points done" "$T/none.err" 2>/dev/null && break
  sleep 0.02
done
kill -INT "$pid"
sleep 0.05
kill -INT "$pid" 2>/dev/null # (gone already if the first point finished and was written)
wait "$pid"
rc=$?
[ $rc -eq 130 ] || fail "second SIGINT: exit code $rc, want 130"
[ "$(ls "$T" | grep -c '^none.csv')" -eq 0 ] || fail "second SIGINT: a map or a temporary file left"

if [ $fails -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "cli_sweep: all checks passed"
