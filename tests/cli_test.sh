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

[ $fails -eq 0 ] && echo "cli: all checks passed"
exit $fails
