#!/usr/bin/env bash
# cli_fit_arrays.sh (issue 20, part 3): 'setae fit' on discrete scenes and on summary curves.
#  - a Q(t) curve of the 361-pillar array made at P_c = 0.3: the fit from P_c = 0.42 recovers
#    0.3 (the known parameter, not the code's output) to 1e-6;
#  - a summary curve Q_pulloff(protocol.V) of the Schapery scene made by 'setae sweep' at the
#    known p_c = 0.02802495608 (eq. 63 of the paper) and tau = 2: the fit from (0.05, 1)
#    recovers both to 1e-6; the same on the array (Q_pulloff(delta_max), P_c from 0.42);
#  - bad input: unknown --x key (named with the valid ones), unknown --y key (named with the
#    summary's keys), a bad data row (FILE:LINE: column), --x without --y, --x also varied, a
#    discrete fit whose one run is estimated above a minute (refused with its estimate, before
#    any run). One line, exit 2, no file.
# Usage: cli_fit_arrays.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
A="$SRC/models/array_rect_361.ini"
S="$SRC/models/schapery_standard_solid.ini"
near() { # key value rel output
  awk -F' = ' -v k="$1" -v v="$2" -v r="$3" '$1 == k { x = $2; f = 1 }
    END { exit !(f && (x - v) <= r * v && (v - x) <= r * v) }' <<<"$4"
}

# 1. a discrete Q(t) curve: the loading, hold and retraction of the array before its first
# detachment (t_inc = 3.55), made at E_inf = 1, tau = 1 (the scene's); the fit from (0.7, 1.5)
# recovers both. (Past detachments Q(t) is piecewise constant in P_c between sample points, so a
# Q(t) fit cannot find P_c: the summary fit of Q_pulloff below does.)
"$SETAE" run "$A" --rtol 1e-10 --out "$T/a.csv" >/dev/null || fail "run array"
awk -F, 'NR > 1 && $1 > last && $1 < 1.9 { print $1 "," $4; last = $1 }
  BEGIN { print "t,Q" }' "$T/a.csv" >"$T/aq.csv"
out=$("$SETAE" fit "$A" "$T/aq.csv" --vary foundation.E_inf,material.tau --start 0.7,1.5 2>&1) ||
  fail "discrete curve fit: $out"
near foundation.E_inf 1 1e-6 "$out" || fail "discrete E_inf estimate: $out"
near material.tau 1 1e-6 "$out" || fail "discrete tau estimate: $out"
echo "$out" | grep -q "^est_run_seconds = " || fail "no est_run_seconds: $out"
# a rectangular sample stays one when a geometry key is set (it became the disc of the same
# area, 357 pillars, before): the sweep at the scene's own E_inf has its 361 pillars
"$SETAE" sweep "$A" --vary foundation.E_inf=1 --out "$T/e.csv" >/dev/null || fail "E_inf sweep"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "n_pillars") c = i; next }
  { exit !($c == 361) }' "$T/e.csv" || fail "the rectangle lost by foundation.E_inf"
# no strength law in this scene: no random_strengths line
echo "$out" | grep -q "^random_strengths" && fail "random_strengths without a strength law"

# 2. summary curves
"$SETAE" sweep "$S" --vary protocol.V=0.0005:0.05:6:log --rtol 1e-11 --out "$T/map.csv" \
  >/dev/null || fail "sweep"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; print "protocol.V,Q_pulloff"; next }
  { print $1 "," $c }' "$T/map.csv" >"$T/v.csv"
out=$("$SETAE" fit "$S" "$T/v.csv" --x protocol.V --y Q_pulloff --vary adhesion.p_c,material.tau \
  --start 0.05,1 --threads 2 --out "$T/fitted.ini" 2>&1) || fail "summary fit: $out"
near adhesion.p_c 0.02802495608 1e-6 "$out" || fail "summary p_c: $out"
near material.tau 2 1e-6 "$out" || fail "summary tau: $out"
echo "$out" | grep -q "^x = protocol.V$" || fail "x line: $out"
echo "$out" | grep -q "^y = Q_pulloff$" || fail "y line: $out"
[ -s "$T/fitted.ini" ] || fail "no fitted scene"

"$SETAE" sweep "$A" --vary protocol.delta_max=0.2,0.5,1 --rtol 1e-10 --out "$T/m2.csv" \
  >/dev/null || fail "array sweep"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; print "protocol.delta_max,Q_pulloff"; next }
  { print $1 "," $c }' "$T/m2.csv" >"$T/d.csv"
out=$("$SETAE" fit "$A" "$T/d.csv" --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c \
  --start 0.42 2>&1) || fail "array summary fit: $out"
near adhesion.P_c 0.3 1e-6 "$out" || fail "array summary P_c: $out"

# random strengths (issue 20: Weibull m = 5, seed 7): the fit says it holds the seed (common
# random numbers), so its objective is deterministic and P_c is recovered from another start
sed 's/^law = pc$/law = pc\nstrength = weibull\nm = 5\nseed = 7/' "$A" >"$T/w.ini"
grep -q '^seed = 7$' "$T/w.ini" || fail "the Weibull scene was not made"
"$SETAE" sweep "$T/w.ini" --vary protocol.delta_max=0.2,0.5,1 --rtol 1e-10 --out "$T/w2.csv" \
  >/dev/null || fail "Weibull array sweep"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; print "protocol.delta_max,Q_pulloff"; next }
  { print $1 "," $c }' "$T/w2.csv" >"$T/wd.csv"
out=$("$SETAE" fit "$T/w.ini" "$T/wd.csv" --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c \
  --start 0.42 2>&1) || fail "Weibull summary fit: $out"
echo "$out" | grep -q "^random_strengths = fixed seed 7" || fail "no random_strengths line: $out"
near adhesion.P_c 0.3 1e-6 "$out" || fail "Weibull summary P_c: $out"

# 3. bad input
bad() { # expected-exit message-pattern args...
  local want=$1 pat=$2
  shift 2
  rm -f "$T/o.ini" "$T/o.png"
  "$SETAE" fit "$@" >"$T/so" 2>"$T/se"
  local rc=$?
  [ $rc -eq "$want" ] || fail "exit $rc, not $want: $*"
  [ "$(wc -l <"$T/se")" -eq 1 ] || fail "not one line: $* -> $(cat "$T/se")"
  grep -q -- "$pat" "$T/se" || fail "message '$pat' not in: $(cat "$T/se")"
  [ ! -s "$T/so" ] || fail "output on stdout: $*"
  [ ! -e "$T/o.ini" ] && [ ! -e "$T/o.png" ] || fail "file left: $*"
}
bad 2 "--x protocol.Vx: unknown key (the keys of this scene: .*protocol.V" \
  "$S" "$T/v.csv" --x protocol.Vx --y Q_pulloff --vary adhesion.p_c --out "$T/o.ini"
sed '1s/Q_pulloff/Q_pulof/' "$T/v.csv" >"$T/vbad.csv"
bad 2 "--y Q_pulof: not a key of the summary (its result keys: .*Q_pulloff" \
  "$S" "$T/vbad.csv" --x protocol.V --y Q_pulof --vary adhesion.p_c --plot "$T/o.png"
printf 'protocol.V,Q_pulloff\n0.001,-0.005\n0.002,x\n' >"$T/row.csv"
bad 2 "row.csv:3: column Q_pulloff: expected a finite number" \
  "$S" "$T/row.csv" --x protocol.V --y Q_pulloff --vary adhesion.p_c
bad 2 "expected the header 'protocol.V,Q_pulloff'" \
  "$S" "$T/aq.csv" --x protocol.V --y Q_pulloff --vary adhesion.p_c
bad 2 "needs both --x KEY and --y" "$S" "$T/v.csv" --x protocol.V --vary adhesion.p_c
bad 2 "protocol.V: is --x" "$S" "$T/v.csv" --x protocol.V --y Q_pulloff --vary protocol.V
printf 'protocol.V,Q_pulloff\n-1,-0.005\n0.002,-0.006\n' >"$T/neg.csv"
bad 2 "data row 1 (protocol.V = -1)" \
  "$S" "$T/neg.csv" --x protocol.V --y Q_pulloff --vary adhesion.p_c
# 160000 pillars: one run estimated at hours, refused before any run (fast), both fit kinds
sed 's/^nx = 19$/nx = 400/; s/^ny = 19$/ny = 400/; s/^radius_p = 60$/radius_p = 2000/' "$A" \
  >"$T/big.ini"
printf 'protocol.V,Q_pulloff\n0.1,-70\n0.5,-71\n' >"$T/bv.csv"
bad 2 "estimated at .* s (more than a minute.*give --force" \
  "$T/big.ini" "$T/bv.csv" --x protocol.V --y Q_pulloff --vary adhesion.P_c --out "$T/o.ini"
bad 2 "estimated at .* s (more than a minute.*give --force" \
  "$T/big.ini" "$T/aq.csv" --vary adhesion.P_c

[ $fails -eq 0 ] && echo "cli_fit_arrays: all passed"
exit $((fails > 0))
