#!/usr/bin/env bash
# cli_test.sh: the setae program: help, a good run, bad input. Usage: cli_test.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

"$SETAE" --help | grep -q "usage: setae" || fail "--help"
"$SETAE" run --help | grep -q "usage: setae run" || fail "run --help"
"$SETAE" frobnicate 2>/dev/null; [ $? -eq 2 ] || fail "unknown command exit code"

# a good run: summary keys and the CSV header
out=$("$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/good.csv") || fail "good run exit code"
for k in eps0 eps1 t_inc delta_inc Q_inc t_pulloff Q_pulloff delta_pulloff a_pulloff t_end \
  delta_end steps residual_evals; do
  echo "$out" | grep -q "^$k = " || fail "summary key $k missing"
done
[ "$(head -1 "$T/good.csv")" = "t,delta,a,Q,phase" ] || fail "CSV header"
[ "$(wc -l <"$T/good.csv")" -gt 400 ] || fail "CSV rows"
# law none: values that do not apply are nan, with their keys present
out=$("$SETAE" run "$SRC/models/winkler_none.ini" --out "$T/none.csv") || fail "none run"
echo "$out" | grep -q "^t_inc = nan$" || fail "t_inc = nan for law none"
echo "$out" | grep -q "^Q_pulloff = nan$" || fail "Q_pulloff = nan for law none"

# bad input: exit 2, one line naming file, line and key, and no CSV left behind
bad() { # name, expected substring, file contents
  local name=$1 want=$2
  printf '%s\n' "$3" >"$T/$name.ini"
  "$SETAE" run "$T/$name.ini" --out "$T/$name.csv" 2>"$T/$name.err" >/dev/null
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit code $rc, want 2"
  [ "$(wc -l <"$T/$name.err")" -eq 1 ] || fail "$name: error is not one line: $(cat "$T/$name.err")"
  grep -q -- "$want" "$T/$name.err" || fail "$name: error '$(cat "$T/$name.err")' lacks '$want'"
  [ ! -e "$T/$name.csv" ] && [ ! -e "$T/$name.csv.tmp" ] || fail "$name: output left behind"
}
good=$(cat "$SRC/models/winkler_slp.ini")
bad rho "$T/rho.ini:7: \[material\] rho" "$(echo "$good" | sed 's/^rho = 0.1/rho = 1.5/')"
bad nan "$T/nan.ini:.*V" "$(echo "$good" | sed 's/^V = .*/V = nan/')"
bad unknown_key "$T/unknown_key.ini:.*colour" "$(echo "$good" | sed 's/^R = 5/R = 5\ncolour = red/')"
bad malformed "$T/malformed.ini:.*k_inf" "$(echo "$good" | sed 's/^k_inf = .*/k_inf = 0.01.2/')"
bad missing "$T/missing.ini:.*R" "$(echo "$good" | sed '/^R = 5/d')"
"$SETAE" run "$T/does_not_exist.ini" --out "$T/x.csv" 2>"$T/nofile.err"
[ $? -eq 2 ] && grep -q "does_not_exist.ini" "$T/nofile.err" && [ ! -e "$T/x.csv" ] || fail "missing file"

# command-line numbers: the scene files' grammar (no hex, no inf/nan), and exactly one number
# (no blanks around it); one line naming the option, what was expected and what was got
badarg() { # what, expected substring, arguments...
  local what=$1 want=$2
  shift 2
  rm -f "$T/arg.csv"
  "$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/arg.csv" "$@" >/dev/null 2>"$T/arg.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit code $rc, want 2"
  [ "$(wc -l <"$T/arg.err")" -eq 1 ] || fail "$what: error is not one line: $(cat "$T/arg.err")"
  grep -q -- "$want" "$T/arg.err" || fail "$what: error '$(cat "$T/arg.err")' lacks '$want'"
  [ ! -e "$T/arg.csv" ] || fail "$what: output written"
}
badarg "rtol leading blank" "--rtol: expected one number in \[1e-14, 1e-2\], got ' 1e-8'" --rtol " 1e-8"
badarg "rtol trailing blank" "--rtol: expected .*got '1e-8 '" --rtol "1e-8 "
badarg "rtol hex" "--rtol: expected .*got '0x1p-20'" --rtol 0x1p-20
badarg "rtol inf" "--rtol: expected .*got 'inf'" --rtol inf
badarg "rtol range" "--rtol: expected .*got '0.5'" --rtol 0.5
badarg "rtol missing" "--rtol needs a value" --rtol
badarg "pressure-at blank" "--pressure-at: expected times >= 0 .*time 2 is ' 2'" \
  --pressure-at "1, 2" --pressure-out "$T/p.csv"
badarg "pressure-at leading blank" "--pressure-at: .*time 1 is ' 1'" --pressure-at " 1" --pressure-out "$T/p.csv"
badarg "pressure-at hex" "--pressure-at: .*time 1 is '0x1'" --pressure-at 0x1,2 --pressure-out "$T/p.csv"
badarg "pressure-at empty" "--pressure-at: .*time 2 is ''" --pressure-at 1,,2 --pressure-out "$T/p.csv"
badarg "pressure-at order" "--pressure-at: .*smaller than the time before it" --pressure-at 2,1 \
  --pressure-out "$T/p.csv"
badarg "pressure-points blank" "--pressure-points: expected an integer from 2 to 1000000 (digits only), got ' 5'" \
  --pressure-at 1 --pressure-out "$T/p.csv" --pressure-points " 5"
badarg "pressure-points sign" "--pressure-points: expected .*got '+5'" --pressure-at 1 \
  --pressure-out "$T/p.csv" --pressure-points +5
badarg "pressure-points huge" "--pressure-points: expected .*got '99999999999999999999'" \
  --pressure-at 1 --pressure-out "$T/p.csv" --pressure-points 99999999999999999999
[ ! -e "$T/p.csv" ] || fail "pressure CSV written after a bad argument"
"$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/arg.csv" --rtol 1e-8 --pressure-at 0,1.5e1 \
  --pressure-out "$T/p.csv" --pressure-points 3 >/dev/null || fail "good numbers refused"
[ "$(wc -l <"$T/p.csv")" -eq 7 ] || fail "pressure CSV rows"
rm -f "$T/arg.csv" "$T/p.csv"

# messages and stdout lines that echo input escape control bytes: one message, one line
nl=$'\n'
esc=$'\x1b'
badarg "escaped value" '--rtol: expected .*got .\\x1b\[31m1.' --rtol "${esc}[31m1"
badarg "escaped option" "unknown option '--x\\\\ny'" "--x${nl}y"
badarg "escaped output" "no\\\\ndir/x.csv: cannot write" --out "$T/no${nl}dir/x.csv"
grep -q "$esc" "$T/arg.err" && fail "a raw escape byte in a message"
"$SETAE" run "$T/no${esc}such${nl}file.ini" 2>"$T/esc.err"
[ $? -eq 2 ] && [ "$(wc -l <"$T/esc.err")" -eq 1 ] && ! grep -q "$esc" "$T/esc.err" ||
  fail "scene name with control bytes: $(cat -v "$T/esc.err")"
cp "$SRC/models/winkler_slp.ini" "$T/odd${nl}name.ini"
out=$("$SETAE" run "$T/odd${nl}name.ini" --out "$T/odd${nl}name.csv") || fail "odd name run"
echo "$out" | grep -qF "scene = $T/odd\\nname.ini" || fail "scene = line not escaped"
echo "$out" | grep -q "^name" && fail "a name split a key = value line"
rm -f "$T/odd${nl}name.ini" "$T/odd${nl}name.csv"

# a summary that cannot be written (stdout full) is a failure
if [ -w /dev/full ]; then
  "$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/full.csv" >/dev/full 2>"$T/full.err"
  [ $? -eq 2 ] && grep -q "standard output" "$T/full.err" || fail "stdout full: $(cat "$T/full.err")"
  rm -f "$T/full.csv"
fi

# a scale outside [1e-60, 1e60] (R = 1e300 made Q overflow to -inf, printed with exit 0) is bad
# input: exit 2, one line naming the key, nothing written
printf '%s\n' "$good" | sed 's/^R = 5/R = 1e300/' >"$T/huge.ini"
"$SETAE" run "$T/huge.ini" --out "$T/huge.csv" >"$T/huge.out" 2>"$T/huge.err"
rc=$?
[ $rc -eq 2 ] || fail "R = 1e300: exit $rc, want 2"
[ "$(wc -l <"$T/huge.err")" -eq 1 ] && grep -q "huge.ini:.*\[punch\] R" "$T/huge.err" || fail "R = 1e300: $(cat "$T/huge.err")"
[ ! -e "$T/huge.csv" ] && [ ! -s "$T/huge.out" ] || fail "R = 1e300: output written"
# a scene the solver refuses before integrating (p_c below 1e-6 of k_inf delta) is bad input too
sed 's/^p_c = .*/p_c = 1e-20/' "$SRC/models/schapery_winkler.ini" >"$T/tiny_pc.ini"
"$SETAE" run "$T/tiny_pc.ini" --out "$T/tiny_pc.csv" >/dev/null 2>"$T/tiny_pc.err"
[ $? -eq 2 ] && grep -q "law = none" "$T/tiny_pc.err" && [ ! -e "$T/tiny_pc.csv" ] ||
  fail "tiny p_c: $(cat "$T/tiny_pc.err")"
# an integration that fails (p_c = 1e20: incubation beyond what IDA can follow) is exit 3, with
# IDA's flag name, one line, nothing written
sed 's/^p_c = .*/p_c = 1e20/' "$SRC/models/schapery_winkler.ini" >"$T/huge_pc.ini"
"$SETAE" run "$T/huge_pc.ini" --out "$T/huge_pc.csv" >"$T/huge_pc.out" 2>"$T/huge_pc.err"
rc=$?
[ $rc -eq 3 ] && [ "$(wc -l <"$T/huge_pc.err")" -eq 1 ] && grep -q "IDA_" "$T/huge_pc.err" &&
  [ ! -e "$T/huge_pc.csv" ] && [ ! -s "$T/huge_pc.out" ] || fail "p_c = 1e20: exit $rc: $(cat "$T/huge_pc.err")"

# compare: one row per material, one CSV each; a bad material file stops it before any output
out=$("$SETAE" compare "$SRC/models/schapery_winkler.ini" "$SRC/models/materials/standard_solid.ini" \
  "$SRC/models/materials/pdms_8term.ini" --out-dir "$T/cmp" 2>/dev/null) || fail "compare exit code"
echo "$out" | grep -q "^standard_solid " || fail "compare: standard_solid row"
echo "$out" | grep -q "^pdms_8term " || fail "compare: pdms_8term row"
[ -s "$T/cmp/standard_solid.csv" ] && [ -s "$T/cmp/pdms_8term.csv" ] || fail "compare CSVs"
printf '[material]\nmodel = prony\ng = 1, -2\ntau = 1, 2\n' >"$T/badmat.ini"
"$SETAE" compare "$SRC/models/schapery_winkler.ini" "$T/badmat.ini" --out-dir "$T/cmp2" 2>"$T/badmat.err" >/dev/null
[ $? -eq 2 ] && grep -q "badmat.ini:3: \[material\] g" "$T/badmat.err" && [ ! -e "$T/cmp2" ] ||
  fail "compare with a bad material: $(cat "$T/badmat.err")"

# fit: p_c, rho, tau back from the scene's own unloading curve, started off by 3x / 2x / 3x
M="$SRC/models/schapery_standard_solid.ini"
"$SETAE" fit --help | grep -q "usage: setae fit" || fail "fit --help"
"$SETAE" run "$M" --out "$T/ss.csv" --rtol 1e-10 >/dev/null || fail "fit: the run for the data"
awk -F, 'NR==1{print "t,Q"; next} $1>20 && $4!=0 && $1!=p {print $1","$4; p=$1}' "$T/ss.csv" \
  >"$T/curve.csv"
out=$("$SETAE" fit "$M" "$T/curve.csv" --vary adhesion.p_c,material.rho,material.tau \
  --start 0.084,0.125,6) || fail "fit exit code"
echo "$out" | grep -q "^material.rho = 0.25$" || fail "fit: rho: $out"
echo "$out" | grep -q "^material.tau = 2$" || fail "fit: tau: $out"
echo "$out" | grep -q "^adhesion.p_c = 0.02802495608$" || fail "fit: p_c: $out"
echo "$out" | grep -q "^status = converged" || fail "fit: status: $out"
"$SETAE" fit "$M" "$T/curve.csv" --vary foundation.k_inf 2>"$T/fit.err" >/dev/null
[ $? -eq 2 ] && grep -q "foundation.k_inf" "$T/fit.err" || fail "fit: inapplicable key"
# issue 21: equal t with another Q is a jump (kept); a t that goes back is refused
printf 't,Q\n1,2\n0.5,3\n' >"$T/badcurve.csv"
"$SETAE" fit "$M" "$T/badcurve.csv" --vary material.rho 2>"$T/fit.err" >/dev/null
[ $? -eq 2 ] && grep -q "badcurve.csv:3: column t" "$T/fit.err" || fail "fit: bad data: $(cat "$T/fit.err")"

[ $fails -eq 0 ] && echo "cli: all checks passed"
exit $fails
