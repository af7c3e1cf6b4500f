#!/usr/bin/env bash
# cli_sweep_keys.sh: 'setae sweep' over keys of the fibrillar model (issue 21, every numeric scene
# key can be swept): foundation.spacing and punch.R on models/fibrillar_pdms_file.ini, whose
# material comes from a file, and foundation.E_inf there (the swept value overrides the file's).
# Q_m = Q_s Psi(t_m) with Q_s = pi k_inf R delta00^2 and k_inf proportional to E_inf/spacing^2
# (eqs. 23, 86): the ratios are checked against those closed forms.
# Usage: cli_sweep_keys.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
M=$SRC/models

"$SETAE" sweep "$M/fibrillar_pdms_file.ini" --vary foundation.spacing=0.02,0.04 \
  --vary punch.R=2,5 --out "$T/map.csv" >"$T/out" 2>"$T/err" || fail "sweep spacing x R: $(cat "$T/err")"
grep -q "^points_failed = 0$" "$T/out" || fail "failed points: $(cat "$T/out")"
# the columns by name, and Q_m of each point
col() { head -1 "$T/map.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
cs=$(col foundation.spacing); cr=$(col punch.R); cq=$(col Q_m); ca=$(col A_e); cR=$(col R)
[ -n "$cs" ] && [ -n "$cr" ] && [ -n "$cq" ] && [ -n "$ca" ] || fail "map columns: $(head -1 "$T/map.csv")"
awk -F, -v cs="$cs" -v cr="$cr" -v cq="$cq" -v ca="$ca" -v cR="$cR" '
  NR > 1 { q[$cs "," $cr] = $cq; if ($ca != $cs * $cs) bad = bad " A_e " $ca; if ($cR != $cr) bad = bad " R " $cR }
  function near(a, b) { return (a - b) / b < 1e-9 && (b - a) / b < 1e-9 }
  END {
    if (!near(q["0.02,5"] / q["0.02,2"], 2.5)) bad = bad " R ratio " q["0.02,5"] / q["0.02,2"];
    if (!near(q["0.02,5"] / q["0.04,5"], 4)) bad = bad " spacing ratio " q["0.02,5"] / q["0.04,5"];
    if (bad) { print bad; exit 1 }
  }' "$T/map.csv" || fail "Q_m against the closed forms"

"$SETAE" sweep "$M/fibrillar_pdms_file.ini" --vary foundation.E_inf=1.5,3 --out "$T/e.csv" \
  >"$T/out" 2>"$T/err" || fail "sweep E_inf on a material file: $(cat "$T/err")"
ce=$(head -1 "$T/e.csv" | tr ',' '\n' | grep -nx E_inf | cut -d: -f1)
cq=$(head -1 "$T/e.csv" | tr ',' '\n' | grep -nx Q_m | cut -d: -f1)
awk -F, -v ce="$ce" -v cq="$cq" 'NR == 2 { e1 = $ce; q1 = $cq } NR == 3 { e2 = $ce; q2 = $cq }
  END { r = q2 / q1; exit !(e1 == 1.5 && e2 == 3 && r > 2 - 1e-9 && r < 2 + 1e-9) }' "$T/e.csv" ||
  fail "E_inf sweep: $(cut -d, -f1-3 "$T/e.csv" | tr '\n' ' ')"

[ $fails -eq 0 ] && echo "all checks passed"
exit $((fails > 0))
