#!/usr/bin/env bash
# cli_formulas.sh: 'setae formulas': a Schapery and an SLP run on shipped scenes (one block per
# formula, verdicts, values), the JSON (parsed by jq), a scene with no formula (one line, exit 0,
# no rows), and bad input (the scene's FILE:LINE error or the option's, exit 2, nothing on stdout).
# Usage: cli_formulas.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

"$SETAE" formulas --help | grep -q "usage: setae formulas" || fail "formulas --help"
"$SETAE" --help | grep -q "formulas SCENE" || fail "--help lists formulas"

# Schapery on the Section 2 foundation: every Section 5 row, with a verdict and a reason
out=$("$SETAE" formulas "$SRC/models/schapery_winkler.ini") || fail "schapery exit code"
for eq in 61 69 79 85 E8 86 87 89 89+69 90; do
  echo "$out" | grep -qx "formula = $eq" || fail "schapery: no block for eq. $eq"
done
[ "$(echo "$out" | grep -c '^verdict = ')" = 10 ] || fail "schapery: 10 verdicts expected"
[ "$(echo "$out" | grep -c '^reason = ')" = 10 ] || fail "schapery: 10 reasons expected"
echo "$out" | grep -q '^small_parameters = eps1 5, etaD0 0.7115, mu_inc' ||
  fail "schapery: eq. 69's small parameters"
echo "$out" | grep -q '^small_parameters = none (exact)$' || fail "schapery: eq. 61 is exact"
for k in rho eps1 etaD0 mu_inc mu_end dwell threshold_sqrt_rho; do
  echo "$out" | grep -q "^$k = " || fail "schapery: parameter $k missing"
done
# eq. 61 is exact: it holds, and agrees with the solver to 1e-9
echo "$out" | awk '/^formula = 61$/ { f = 1 } f && /^rel_diff = / { exit !($3 < 1e-9) }' ||
  fail "eq. 61 does not agree with the solver"
echo "$out" | awk '/^formula = 61$/ { f = 1 } f && /^verdict = / { exit !($3 == "holds") }' ||
  fail "eq. 61 verdict"
# eps1 = 5 is not fast unloading: eq. 69 does not apply there
echo "$out" | awk '/^formula = 69$/ { f = 1 } f && /^verdict = / { exit !($0 ~ /does not apply/) }' ||
  fail "eq. 69 at eps1 = 5 should not apply"

# SLP: the exact Section 2 rows, all holding to rounding
out=$("$SETAE" formulas "$SRC/models/winkler_slp.ini") || fail "slp exit code"
[ "$(echo "$out" | grep -c '^verdict = holds$')" = 8 ] || fail "slp: 8 exact rows expected"
echo "$out" | awk '/^rel_diff = / && !($3 < 1e-9) { bad = 1 } END { exit bad }' ||
  fail "slp: an exact row differs from the solver"

# the fibrillar Schapery scene (G_c, b, chi form), in JSON, parsed by jq
if command -v jq >/dev/null; then
  "$SETAE" formulas "$SRC/models/schapery_standard_solid.ini" --format json >"$T/f.json" ||
    fail "json exit code"
  jq -e '.law == "schapery" and (.formulas | length) == 10' "$T/f.json" >/dev/null ||
    fail "json: law and 10 formulas"
  jq -e '[.formulas[] | select(.verdict == "holds" or .verdict == "rough" or
          .verdict == "does not apply")] | length == 10' "$T/f.json" >/dev/null || fail "json verdicts"
  jq -e '.formulas[] | select(.formula == "61") | .rel_diff < 1e-9' "$T/f.json" >/dev/null ||
    fail "json: eq. 61"
  jq -e '.params.rho == 0.25 and .params.eps1 > 0' "$T/f.json" >/dev/null || fail "json params"
  jq -e '.formulas[] | select(.formula == "86") | .small_parameters | keys == ["dwell"]' "$T/f.json" \
    >/dev/null || fail "json: eq. 86 is controlled by the dwell only"
  "$SETAE" formulas "$SRC/models/winkler_none.ini" --format json >"$T/n.json" || fail "json none"
  jq -e '(.formulas | length) == 0 and (.none | test("law none"))' "$T/n.json" >/dev/null ||
    fail "json: no formula"
else
  echo "note: jq not installed, JSON not checked" >&2
fi

# no formula: one line, exit 0, no rows
for s in winkler_none fibrillar_force_creep winkler_table_ramp pc_winkler; do
  out=$("$SETAE" formulas "$SRC/models/$s.ini" 2>"$T/err")
  rc=$?
  [ $rc = 0 ] || fail "$s: exit $rc, expected 0"
  [ "$(echo "$out" | wc -l)" = 1 ] || fail "$s: one line expected, got: $out"
  echo "$out" | grep -q "^no formula applies to " || fail "$s: $out"
  echo "$out" | grep -q "formula = " && fail "$s: rows printed"
done
"$SETAE" formulas "$SRC/models/winkler_none.ini" | grep -q "law none" || fail "law none reason"
"$SETAE" formulas "$SRC/models/fibrillar_force_creep.ini" | grep -q "force control" ||
  fail "force control reason"

# bad input: the scene's FILE:LINE error, exit 2, nothing on stdout
sed 's/^rho = 0.1/rho = 1.5/' "$SRC/models/schapery_winkler.ini" >"$T/bad.ini"
out=$("$SETAE" formulas "$T/bad.ini" 2>"$T/err")
rc=$?
[ $rc = 2 ] || fail "invalid scene: exit $rc, expected 2"
[ -z "$out" ] || fail "invalid scene: stdout not empty"
grep -q "bad.ini:[0-9]*: \[material\] rho" "$T/err" || fail "invalid scene: $(cat "$T/err")"
[ "$(wc -l <"$T/err")" = 1 ] || fail "invalid scene: one line expected"
"$SETAE" formulas "$T/missing.ini" >/dev/null 2>&1
[ $? = 2 ] || fail "missing scene: exit 2 expected"
"$SETAE" formulas "$SRC/models/winkler_slp.ini" --format xml >/dev/null 2>"$T/err"
[ $? = 2 ] || fail "--format xml: exit 2 expected"
grep -q "expected 'text' or 'json'" "$T/err" || fail "--format message"
"$SETAE" formulas "$SRC/models/winkler_slp.ini" --rtol 1 >/dev/null 2>&1
[ $? = 2 ] || fail "--rtol 1: exit 2 expected"
"$SETAE" formulas >/dev/null 2>&1
[ $? = 2 ] || fail "no scene: exit 2 expected"

[ $fails = 0 ] && echo "all checks passed"
exit $((fails > 0))
