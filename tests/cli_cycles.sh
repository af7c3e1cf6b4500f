#!/usr/bin/env bash
# cli_cycles.sh: cyclic protocols (issue 22): 'setae run --cycles-out CSV' (one row per cycle, its
# PNG beside it), --steady-state (converged, and exit 3 with KINSOL's flag when --max-cycles is
# too small), and the one-line refusals of bad input (exit 2, nothing written): cycles out of
# range, a phase of zero length, delta_min above delta_max, bad shares, the cycles' options on a
# non-cyclic protocol, type = cyclic on a homogenized scene.
# Usage: cli_cycles.sh SETAE SRCDIR
set -u
SETAE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
SCENE=$SRC/models/discrete_cyclic.ini
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
val() { echo "$out" | sed -n "s/^$1 = //p"; }

# ---- a good run: 20 rows, the history's detachments summed, the PNG
out=$("$SETAE" run "$SCENE" --out "$T/h.csv" --cycles-out "$T/c.csv" 2>"$T/good.err")
rc=$?
[ $rc -eq 0 ] || fail "good run: exit $rc: $(cat "$T/good.err")"
[ "$(head -1 "$T/c.csv")" = "cycle,t_start,Q_m,Q_pulloff,t_pulloff,detach_events,largest_avalanche,detached" ] ||
  fail "header: $(head -1 "$T/c.csv")"
[ "$(($(wc -l <"$T/c.csv") - 1))" = 20 ] || fail "$(($(wc -l <"$T/c.csv") - 1)) rows, want 20"
sum=$(awk -F, 'NR > 1 { s += $6 } END { print s }' "$T/c.csv")
[ "$sum" = "$(val detach_events)" ] || fail "cycles' detach_events sum to $sum, summary $(val detach_events)"
[ "$(val cycles_csv)" = "$T/c.csv" ] || fail "cycles_csv = $(val cycles_csv)"
if command -v gnuplot >/dev/null; then
  [ -s "$T/c.png" ] || fail "no pull-off PNG"
  [ "$(val cycles_plot)" = "$T/c.png" ] || fail "cycles_plot = $(val cycles_plot)"
fi
# --format json: the same keys
out=$("$SETAE" run "$SCENE" --out "$T/h2.csv" --cycles-out "$T/c2.csv" --format json 2>/dev/null)
echo "$out" | grep -q "\"cycles_csv\":\"$T/c2.csv\"" || fail "json lacks cycles_csv"
cmp -s "$T/c.csv" "$T/c2.csv" || fail "the cycles CSV of the json run differs"
rm -f "$T/h2.csv" "$T/c2.csv" "$T/c2.png"
out=$("$SETAE" run "$SCENE" --out "$T/h.csv" --cycles-out "$T/c.csv" 2>"$T/good.err")
# the last cycle's pull-off is the steady state's (20 cycles of a fast contraction)
last=$(awk -F, 'END { printf "%.8g", $4 }' "$T/c.csv")
out=$("$SETAE" run "$SCENE" --steady-state 2>"$T/ss.err")
rc=$?
[ $rc -eq 0 ] || fail "--steady-state: exit $rc: $(cat "$T/ss.err")"
[ "$(val steady_state)" = converged ] || fail "steady_state = $(val steady_state)"
[ "$(printf '%.8g' "$(val Q_pulloff)")" = "$last" ] || fail "steady Q_pulloff $(val Q_pulloff), cycle 20 $last"
awk -v r="$(val residual)" -v t="$(val tol)" 'BEGIN { exit !(r <= t) }' || fail "residual $(val residual) > tol"
# too few cycles: exit 3, KINSOL's flag and the last residual, nothing on stdout
"$SETAE" run "$SCENE" --steady-state --max-cycles 2 >"$T/o" 2>"$T/e"
rc=$?
[ $rc -eq 3 ] || fail "--max-cycles 2: exit $rc, want 3"
grep -q "KIN_MAXITER_REACHED.*last residual" "$T/e" || fail "--max-cycles 2: '$(cat "$T/e")'"
[ -s "$T/o" ] && fail "--max-cycles 2 printed a steady state: $(cat "$T/o")"
ls "$T" | grep -qv -e '^h.csv$' -e '^c.csv$' -e '^c.png$' -e '^good.err$' -e '^ss.err$' -e '^o$' -e '^e$' &&
  fail "stray files: $(ls "$T")"
rm -f "$T"/*

# ---- refusals: exit 2, one line naming file, line and key where it is the scene's, nothing written
refused() { # what, expected substring, scene, arguments...
  local what=$1 want=$2 scene=$3
  shift 3
  "$SETAE" run "$scene" --out "$T/o.csv" "$@" >"$T/r.out" 2>"$T/r.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, want 2 ($(cat "$T/r.err"))"
  [ "$(wc -l <"$T/r.err")" -eq 1 ] || fail "$what: error is not one line: $(cat "$T/r.err")"
  grep -q -- "$want" "$T/r.err" || fail "$what: error '$(cat "$T/r.err")' lacks '$want'"
  [ -e "$T/o.csv" ] && fail "$what: wrote the CSV"
  rm -f "$T/o.csv" "$T/c.csv" "$T/c.png"
}
edit() { # key = value replaced in the [protocol] of the scene into $T/s.ini
  sed -e "s/^$1 = .*/$2/" "$SCENE" >"$T/s.ini"
}
edit cycles "cycles = 0"
refused "cycles 0" "s.ini:[0-9]*: \[protocol\] cycles: expected an integer from 1 to 1000000, got '0'" "$T/s.ini"
edit cycles "cycles = 1000001"
refused "cycles 1e6+1" "cycles: expected an integer from 1 to 1000000" "$T/s.ini"
edit cycles "cycles = 2.5"
refused "cycles 2.5" "cycles: expected an integer" "$T/s.ini"
edit t_hold "t_hold = 0"
refused "t_hold 0" "s.ini:[0-9]*: \[protocol\] t_hold: expected a phase of nonzero length" "$T/s.ini"
edit t_rest "t_rest = 0"
refused "t_rest 0" "t_rest: expected a phase of nonzero length" "$T/s.ini"
edit delta_max "delta_max = 0.8\ndelta_min = 0.9"
refused "delta_min above delta_max" "s.ini:[0-9]*: \[protocol\] delta_min: expected a value below delta_max = 0.8" "$T/s.ini"
edit V "frequency = 2\nshares = 0.3, 0.3, 0.3\ndelta_min = 0.1"
sed -i -e '/^t_hold/d' -e '/^t_rest/d' "$T/s.ini"
refused "3 shares" "shares: expected 4 fractions" "$T/s.ini"
edit V "frequency = 2\nshares = 0.3, 0.3, 0.3, 0.2\ndelta_min = 0.1"
sed -i -e '/^t_hold/d' -e '/^t_rest/d' "$T/s.ini"
refused "shares sum 1.1" "summing to 1" "$T/s.ini"
edit V "frequency = 2\nshares = 0.25, 0.25, 0.25, 0.25"
sed -i -e '/^t_hold/d' -e '/^t_rest/d' "$T/s.ini"
refused "frequency without delta_min" "frequency: expected delta_min too" "$T/s.ini"
edit cycles "points = 0:0, 1:1"
refused "points on a cyclic protocol" "points: key not used by type = cyclic" "$T/s.ini"
sed -e 's/^type = cyclic/type = table\npoints = 0:0, 1:0.5, 2:0/' -e '/^V = /d' -e '/^t_hold/d' \
  -e '/^t_rest/d' -e '/^delta_max/d' "$SCENE" >"$T/s.ini"
refused "cycles on a table" "cycles: key not used by type = table" "$T/s.ini"
sed -e 's/^n = 2/n = 2\nt_stop = 5/' "$SCENE" >"$T/s.ini"
refused "t_stop on a cyclic protocol" "\[output\] t_stop: key not used by type = cyclic" "$T/s.ini"
sed -e 's/^type = cyclic/type = table\npoints = 0:0, 1:0.5, 2:0/' -e '/^V = /d' -e '/^t_hold/d' \
  -e '/^t_rest/d' -e '/^delta_max/d' -e '/^cycles/d' "$SCENE" >"$T/s.ini"
refused "--cycles-out on a table" "--cycles-out needs \[protocol\] type = cyclic" "$T/s.ini" --cycles-out "$T/c.csv"
refused "--steady-state on a table" "--steady-state needs \[protocol\] type = cyclic" "$T/s.ini" --steady-state
refused "--max-cycles alone" "--max-cycles applies to --steady-state only" "$SCENE" --max-cycles 5
refused "--max-cycles 0" "--max-cycles: expected a whole number" "$SCENE" --steady-state --max-cycles 0
refused "--steady-state with --cycles-out" "--steady-state writes no file" "$SCENE" --steady-state --cycles-out "$T/c.csv"
refused "--method ida" "runs on the reduced engine" "$SCENE" --method ida
# the homogenized engine refuses type = cyclic
sed -e 's/^type = discrete/type = fibrillar/' -e '/^backing/d' -e '/^radius = /d' \
  -e 's/^law = pc/law = none/' -e '/^P_c/d' "$SCENE" >"$T/s.ini"
refused "homogenized cyclic" "type = cyclic needs \[foundation\] type = discrete" "$T/s.ini"

[ $fails -eq 0 ] && echo "all checks passed"
exit $((fails > 0))
