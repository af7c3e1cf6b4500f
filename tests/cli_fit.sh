#!/usr/bin/env bash
# cli_fit.sh: 'setae fit': a fit to a Q(t) curve made by 'setae run' (estimates, the figure, the
# fitted scene file that 'setae run' reads back with the estimate), a joint fit of two Q(delta)
# curves, and bad input (one line, exit 2, no file) and a failed fit (exit 3, no fitted scene;
# its figure is drawn since issue 21).
# Usage: cli_fit.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
S="$SRC/models/schapery_standard_solid.ini"

"$SETAE" fit --help | grep -q "usage: setae fit" || fail "fit --help"

# the data: the scene's own unloading (p_c = sqrt(b E_inf Gc / chi) = 0.02802495608, eq. 63),
# output rows of distinct times after t_m = 20
"$SETAE" run "$S" --rtol 1e-11 --out "$T/run.csv" >"$T/run.txt" || fail "run"
awk -F, 'NR > 1 && $1 > 20.0001 && $1 > last { print $1 "," $4; last = $1 }
  BEGIN { print "t,Q" }' "$T/run.csv" >"$T/q.csv"
out=$("$SETAE" fit "$S" "$T/q.csv" --vary adhesion.p_c --start 0.08 --plot "$T/fit.png" \
  --out "$T/fitted.ini") || fail "fit exit code: $out"
for k in adhesion.p_c adhesion.p_c.se rms rms_unit weights runs status fitted_scene; do
  echo "$out" | grep -q "^$k = " || fail "summary key $k missing"
done
# issue 21: no chi2_dof without sigma (these were scale weights: it was printed before)
echo "$out" | grep -q "^chi2_dof = " && fail "chi2_dof without sigma"
awk -F' = ' '$1 == "adhesion.p_c" { exit !($2 > 0.0280249 && $2 < 0.0280250) }' <<<"$out" ||
  fail "p_c estimate: $out"
grep -q "^# replaced by the fitted p_c: Gc" "$T/fitted.ini" || fail "Gc not replaced"
"$SETAE" run "$T/fitted.ini" --out "$T/r2.csv" >"$T/r2.txt" || fail "fitted scene does not run"
awk -F' = ' '$1 == "p_c" { exit !($2 > 0.0280249 && $2 < 0.0280250) }' "$T/r2.txt" ||
  fail "fitted scene p_c"
if command -v gnuplot >/dev/null; then
  [ -s "$T/fit.png" ] || fail "no figure"
fi

# Q(delta) at two speeds, fitted together: delta = 0.02 - V (t - 20) on each
sed 's/^V = 0.002$/V = 0.02/' "$S" >"$T/fast.ini"
"$SETAE" run "$T/fast.ini" --rtol 1e-11 --out "$T/runf.csv" >/dev/null || fail "run fast"
for v in slow fast; do
  src=$T/run.csv V=0.002
  [ $v = fast ] && src=$T/runf.csv V=0.02
  awk -F, -v V=$V 'NR > 1 && $1 > 20.0001 && $1 > last { printf "%.15g,%s\n", 0.02 - V * ($1 - 20), $4; last = $1 }
    BEGIN { print "delta,Q" }' "$src" >"$T/d_$v.csv"
done
out=$("$SETAE" fit "$S" "$T/d_slow.csv" "$T/fast.ini" "$T/d_fast.csv" \
  --vary adhesion.p_c,material.tau --start 0.05,1) || fail "joint Q(delta) fit: $out"
echo "$out" | grep -q "^curves = 2$" || fail "curves = 2"
awk -F' = ' '$1 == "material.tau" { exit !($2 > 1.9999 && $2 < 2.0001) }' <<<"$out" ||
  fail "tau estimate: $out"

# bad input: one line, exit 2, no file
bad() { # expected-exit message-pattern args...
  local want=$1 pat=$2
  shift 2
  rm -f "$T/o.ini" "$T/o.png"
  "$SETAE" fit "$@" >"$T/so" 2>"$T/se"
  local rc=$?
  [ $rc -eq "$want" ] || fail "exit $rc, not $want: $*"
  [ "$(wc -l <"$T/se")" -eq 1 ] || fail "not one line: $* -> $(cat "$T/se")"
  grep -q -- "$pat" "$T/se" || fail "message '$pat' not in: $(cat "$T/se")"
  [ ! -e "$T/o.ini" ] && [ ! -e "$T/o.png" ] || fail "file left: $*"
}
bad 2 "sigma" "$S" "$T/q.csv" --vary adhesion.p_c --weights sigma --out "$T/o.ini"
bad 2 "--weights" "$S" "$T/q.csv" --vary adhesion.p_c --weights bogus
bad 2 "--out: expected 2" "$S" "$T/q.csv" "$S" "$T/q.csv" --vary adhesion.p_c --out "$T/o.ini"
bad 2 "expected SCENE DATA.csv" "$S" "$T/q.csv" "$S" --vary adhesion.p_c
bad 2 "material.nu" "$S" "$T/q.csv" --vary material.nu
printf 'delta,Q\n0.5,1\n0.4,2\n' >"$T/far.csv"
bad 2 "not reached" "$S" "$T/far.csv" --vary adhesion.p_c --out "$T/o.ini"
bad 2 "far.csv (on .*schapery_standard_solid.ini): point 1: delta = 0.5 is not reached" \
  "$S" "$T/far.csv" --vary adhesion.p_c --out "$T/o.ini"
bad 2 "far.csv (on .*schapery_standard_solid.ini): point 1: delta = 0.5 is not reached" \
  "$S" "$T/d_slow.csv" "$S" "$T/far.csv" --vary adhesion.p_c
bad 2 "force" "$SRC/models/fibrillar_force_slp.ini" "$T/d_slow.csv" --vary adhesion.dl_max
# (a discrete scene is fitted since issue 20: tests/cli_fit_arrays.sh)
# issue 21: equal t with another Q is a jump, kept; a t that goes back is refused
printf 't,Q\n1,1\n0.5,2\n' >"$T/dup.csv"
bad 2 "dup.csv:3: column t" "$S" "$T/dup.csv" --vary adhesion.p_c
# a start 3x off in the wrong corner runs off to the elastic limit: a failed fit, named
"$SETAE" fit "$S" "$T/q.csv" --vary adhesion.p_c,material.rho,material.tau \
  --start 0.0840749,0.75,0.6667 --out "$T/o.ini" --plot "$T/o.png" >"$T/so" 2>"$T/se"
rc=$?
if [ $rc -eq 0 ]; then
  # this start converged for these data points: then the estimate must be the truth
  awk -F' = ' '$1 == "material.rho" { exit !($2 > 0.2499 && $2 < 0.2501) }' "$T/so" ||
    fail "a wrong answer with exit 0: $(cat "$T/so")"
else
  [ $rc -eq 3 ] || fail "failed fit exit $rc"
  grep -q "ran off" "$T/se" || fail "no 'ran off' message: $(cat "$T/se")"
  [ ! -e "$T/o.ini" ] || fail "fitted scene left by a failed fit"
  # issue 21: the figure of a failed fit is drawn
  if command -v gnuplot >/dev/null; then [ -s "$T/o.png" ] || fail "no figure of a failed fit"; fi
fi

# a fit that runs off (SLP on the fast Schapery experiment): exit 3, the status on one stderr
# line, nothing on stdout, no fitted scene (the figure: issue 21)
C="$SRC/models/curves"
rm -f "$T/o.ini" "$T/o.png"
"$SETAE" fit "$C/slp_fast.ini" "$C/schapery_fast.csv" --vary adhesion.dl_max --start 0.004 \
  --out "$T/o.ini" --plot "$T/o.png" >"$T/so" 2>"$T/se"
rc=$?
[ $rc -eq 3 ] || fail "run-off fit: exit $rc, not 3"
[ ! -s "$T/so" ] || fail "run-off fit printed a result: $(cat "$T/so")"
[ "$(wc -l <"$T/se")" -eq 1 ] && grep -q "adhesion.dl_max ran off" "$T/se" ||
  fail "run-off fit message: $(cat "$T/se")"
[ ! -e "$T/o.ini" ] || fail "fitted scene left by the run-off fit"
# issue 21: its figure is drawn, with the status in the title (and named in the status line)
if command -v gnuplot >/dev/null; then
  [ -s "$T/o.png" ] && grep -q "; figure = .*o.png" "$T/se" || fail "no figure of the run-off fit"
fi

[ $fails -eq 0 ] && echo "cli_fit: all checks passed"
exit $((fails > 0))
