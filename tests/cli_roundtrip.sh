#!/usr/bin/env bash
# cli_roundtrip.sh (issue 21, "outputs that read back in"): 'setae fit' reads 'setae run''s own CSV
# as it is written (every column, units in the header, event rows), and recovers the scene's own
# input from a start that is off; the CSV has no duplicate rows, its last row at full
# detachment is 'detached' and a hold's rows are 'hold'.
# Usage: cli_roundtrip.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
# the value of KEY in the [SECTION] of a scene file (the expected value: the scene's input)
ini() { awk -F' *= *' -v s="[$2]" -v k="$3" '$0 == s { on = 1; next } /^\[/ { on = 0 }
  on && $1 == k { print $2; exit }' "$1"; }
# |got - want| <= tol |want|
close() { awk -v g="$1" -v w="$2" -v t="$3" 'BEGIN { d = g - w; if (d < 0) d = -d;
  a = w < 0 ? -w : w; exit !(g != "" && d <= t * a) }'; }
csv_checks() { # FILE NAME: no line twice in a row, the last row detached, some hold rows
  [ -z "$(uniq -d "$1")" ] || fail "$2: duplicate rows: $(uniq -d "$1" | head -2)"
  [ "$(tail -1 "$1" | awk -F, '{ print $NF }')" = detached ] || fail "$2: last row: $(tail -1 "$1")"
  grep -q ',hold$' "$1" || fail "$2: no hold rows"
}

# the default scene (Winkler, SLP, step-hold-retract): dl_max from 1.5x off
S="$SRC/models/winkler_slp.ini"
want=$(ini "$S" adhesion dl_max)
"$SETAE" run "$S" --out "$T/run.csv" >"$T/run.txt" || fail "run $S"
csv_checks "$T/run.csv" winkler_slp
out=$("$SETAE" fit "$S" "$T/run.csv" --vary adhesion.dl_max --start 0.1 2>&1) ||
  fail "fit on run's own CSV: $out"
got=$(echo "$out" | sed -n 's/^adhesion.dl_max = //p')
close "$got" "$want" 1e-6 || fail "dl_max: got '$got', want $want: $out"
# every row of the CSV is a point (no duplicate to drop: the run wrote none)
echo "$out" | grep -q "^points = $(($(wc -l <"$T/run.csv") - 1))$" || fail "points: $(echo "$out" | grep points)"

# a scene with [units] (headers t[s],delta[mm],a[mm],Q[N]) and a material file: V from 1.5x off
S="$SRC/models/fibrillar_pdms_file.ini"
want=$(ini "$S" protocol V)
"$SETAE" run "$S" --out "$T/pdms.csv" >/dev/null || fail "run $S"
[ "$(head -1 "$T/pdms.csv")" = "t[s],delta[mm],a[mm],Q[N],phase" ] ||
  fail "units header: $(head -1 "$T/pdms.csv")"
csv_checks "$T/pdms.csv" fibrillar_pdms_file
out=$("$SETAE" fit "$S" "$T/pdms.csv" --vary protocol.V --start 0.003 2>&1) ||
  fail "fit on a CSV with units: $out"
got=$(echo "$out" | sed -n 's/^protocol.V = //p')
close "$got" "$want" 1e-6 || fail "V: got '$got', want $want: $out"

# the CSV's columns in another order, with an extra one, read by name: the same estimate
awk -F, 'BEGIN { OFS = "," } { print $5, $4, "x", $1 }' "$T/run.csv" >"$T/reordered.csv"
S="$SRC/models/winkler_slp.ini"
out=$("$SETAE" fit "$S" "$T/reordered.csv" --vary adhesion.dl_max --start 0.1 2>&1) ||
  fail "fit on reordered columns: $out"
got2=$(echo "$out" | sed -n 's/^adhesion.dl_max = //p')
close "$got2" "$(ini "$S" adhesion dl_max)" 1e-6 || fail "reordered dl_max: $got2"

# a unit in the data's header must be the scene's: nothing is converted, so t[ms] against a scene
# in s, or Q[mN] against N, is refused (exit 2) with the column and the [units] key; a header
# unit on a scene that names none is refused too
S="$SRC/models/fibrillar_pdms_file.ini"
sed '1s/^t\[s\]/t[ms]/' "$T/pdms.csv" >"$T/ms.csv"
out=$("$SETAE" fit "$S" "$T/ms.csv" --vary protocol.V --start 0.003 2>&1); rc=$?
[ "$rc" -eq 2 ] && echo "$out" | grep -q "column t\[ms\] is not in the scene's time unit: expected \[s\] (\[units\] time = s" ||
  fail "t[ms] on a scene in s: exit $rc: $out"
sed '1s/Q\[N\]/Q[mN]/' "$T/pdms.csv" >"$T/mN.csv"
out=$("$SETAE" fit "$S" "$T/mN.csv" --vary protocol.V --start 0.003 2>&1); rc=$?
[ "$rc" -eq 2 ] && echo "$out" | grep -q "column Q\[mN\] is not in the scene's force unit: expected \[N\]" ||
  fail "Q[mN] on a scene in N: exit $rc: $out"
S="$SRC/models/winkler_slp.ini"
sed '1s/^t,/t[s],/' "$T/run.csv" >"$T/named.csv"
out=$("$SETAE" fit "$S" "$T/named.csv" --vary adhesion.dl_max --start 0.1 2>&1); rc=$?
[ "$rc" -eq 2 ] && echo "$out" | grep -q "column t\[s\] names a unit and the scene names none" ||
  fail "t[s] on a scene without [units]: exit $rc: $out"

[ "$fails" -eq 0 ] && echo "all checks passed"
exit "$fails"
