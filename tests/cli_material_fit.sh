#!/usr/bin/env bash
# cli_material_fit.sh: 'setae material fit': a good fit of the shipped DMA example (summary keys,
# a material file that 'setae compare' reads, the figure where gnuplot is installed), units, and
# bad input (one line "FILE:LINE: column NAME: expected ..., got '...'", exit 2, no output left).
# Usage: cli_material_fit.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

"$SETAE" material --help | grep -q "usage: setae material fit" || fail "material --help"
"$SETAE" --help | grep -q "material fit" || fail "--help lists material fit"

# the shipped example: generated from E_inf = 1 MPa and 5 known terms (see its comment)
out=$("$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/fit.ini" \
  --plot "$T/fit.png") || fail "example fit exit code"
for k in E_inf E_0 terms rms_rel worst_point worst_line worst_column worst_rel material; do
  echo "$out" | grep -q "^$k = " || fail "summary key $k missing"
done
echo "$out" | grep -q "^terms = 5$" || fail "example: 5 terms expected: $out"
awk -F' = ' '$1 == "rms_rel" { exit !($2 < 1e-5) }' <<<"$out" || fail "example: rms_rel"
awk -F' = ' '$1 == "E_inf" { exit !($2 > 0.999e6 && $2 < 1.001e6) }' <<<"$out" || fail "E_inf"
grep -q "^model = prony" "$T/fit.ini" || fail "material file"
if command -v gnuplot >/dev/null; then
  [ -s "$T/fit.png" ] || fail "no figure"
  echo "$out" | grep -q "^figure = " || fail "figure key"
fi
"$SETAE" compare "$SRC/models/winkler_slp.ini" "$T/fit.ini" --out-dir "$T/cmp" >/dev/null 2>&1 ||
  fail "compare does not read the fitted material"

# units: the same data in Pa and rad/s, declared by --units, give the same E_inf
awk -F, 'BEGIN { OFS = "," } /^#/ { next } NR > 0 && $1 ~ /^f/ { print "omega,E_storage,E_loss"; next }
  { printf "%.9g,%.9g,%.9g\n", $1 * 6.283185307179586, $2, $3 }' \
  "$SRC/models/materials/dma_example.csv" >"$T/omega_mpa.csv"
out2=$("$SETAE" material fit "$T/omega_mpa.csv" --out "$T/fit2.ini" --units rad/s,MPa) ||
  fail "units fit"
awk -F' = ' '$1 == "E_inf" { exit !($2 > 0.999e6 && $2 < 1.001e6) }' <<<"$out2" || fail "--units MPa"
# three terms for data made from five: a misfit (issue 21; this check expected exit 0 before,
# though the residuals are systematic: rms_rel 0.35, runs_z -6.4): exit 4, the file written
# and marked
"$SETAE" material fit "$T/omega_mpa.csv" --out "$T/fit3.ini" --units rad/s,GPa --terms 3 \
  >"$T/fit3.out"
[ $? -eq 4 ] || fail "--terms 3: a misfit must exit 4"
grep -q "^status = misfit: systematic residuals" "$T/fit3.out" || fail "--terms 3 status"
grep -q "^# misfit:" "$T/fit3.ini" || fail "--terms 3 file not marked misfit"
grep -c "," "$T/fit3.ini" | grep -q . || fail "terms 3 file"

# a relaxation modulus: the standard solid E(t) = 1 + 9 exp(-t/2) kPa, 41 points over 1e-2..1e2 s
awk 'BEGIN { print "t,E[kPa]"; for (i = 0; i <= 40; i++) { t = 10 ^ (-2 + i / 10);
  printf "%.15g,%.15g\n", t, 1 + 9 * exp(-t / 2) } }' >"$T/relax.csv"
out3=$("$SETAE" material fit "$T/relax.csv" --out "$T/relax.ini" --terms auto) || fail "relaxation fit"
echo "$out3" | grep -q "^terms = 1$" || fail "relaxation: 1 term expected: $out3"
awk -F' = ' '$1 == "E_inf" { exit !($2 > 999.999 && $2 < 1000.001) }' <<<"$out3" || fail "relax E_inf"
awk -F' = ' '$1 == "E_0" { exit !($2 > 9999.99 && $2 < 10000.01) }' <<<"$out3" || fail "relax E_0"
grep -q "^g = 8.99999" "$T/relax.ini" || grep -q "^g = 9.00000" "$T/relax.ini" || fail "relax g"

# a spreadsheet export: byte-order mark and CRLF line ends
printf '\xef\xbb\xbft,E\r\n0.01,10\r\n0.1,9\r\n1,6\r\n10,2\r\n100,1\r\n' >"$T/crlf.csv"
"$SETAE" material fit "$T/crlf.csv" --out "$T/crlf.ini" --terms 1 >/dev/null || fail "BOM/CRLF"

# bad input
bad() { # name, expected substring, file contents, extra arguments...
  local name=$1 want=$2 body=$3
  shift 3
  printf '%s\n' "$body" >"$T/$name.csv"
  "$SETAE" material fit "$T/$name.csv" --out "$T/$name.ini" --plot "$T/$name.png" "$@" \
    2>"$T/$name.err" >/dev/null
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit code $rc, want 2"
  [ "$(wc -l <"$T/$name.err")" -eq 1 ] || fail "$name: error is not one line: $(cat "$T/$name.err")"
  grep -q -- "$want" "$T/$name.err" || fail "$name: error '$(cat "$T/$name.err")' lacks '$want'"
  [ -z "$(ls "$T" | grep "^$name\.\(ini\|png\)")" ] || fail "$name: output left behind"
}
rows=$'t,E\n0.001,10\n0.01,8\n0.1,5\n1,3\n10,2\n100,1.5\n1000,1.2'
bad nonmono "nonmono.csv:4: column t: expected a value greater than the one on line 3" \
  $'t,E\n0.001,10\n0.1,8\n0.01,5\n1,3'
bad duplicate "duplicate.csv:4: column t: expected a value greater.*got '0.1'" \
  $'t,E\n0.001,10\n0.1,8\n0.1,5\n1,3'
bad negative "negative.csv:3: column E_loss: expected a modulus > 0, got '-2'" \
  $'f,E_storage,E_loss\n1,10,1\n2,11,-2\n3,12,1'
bad nan "nan.csv:3: column t: expected a time > 0, got 'NaN' (not a finite number)" $'t,E\n0.001,10\nNaN,8' 
bad nan2 "nan2.csv:3: column E: expected a modulus > 0, got 'nan' (not a finite" $'t,E\n0.001,10\n0.01,nan'
bad few "few.csv:8: column t: expected at least 9 points for 4 terms, got 7" "$rows" --terms 4
bad unknown "unknown.csv:2: column time: expected the header t,E" $'# a comment\ntime,E\n1,2'
bad unknown2 "unknown2.csv:1: column G: expected the header" $'f,G,E_loss\n1,2,3'
bad unit "unit.csv:1: column E: expected the unit \[Pa\], \[kPa\], \[MPa\] or \[GPa\], got 'psi'" \
  $'t,E[psi]\n1,2'
bad unit_conflict "unit_conflict.csv:1: column E: expected the unit MPa (as --units declares), got 'Pa'" \
  $'t,E[Pa]\n1,2' --units MPa
bad missing "missing.csv:3: column E_loss: expected a modulus > 0, got '' (missing)" \
  $'omega,E_storage,E_loss\n1,2,3\n2,3'
bad extra "extra.csv:2: column 3: expected 2 columns, got '4'" $'t,E\n1,2,4'
bad empty "empty.csv:1: column 1: expected the header" ''
# command line
"$SETAE" material fit "$T/x.csv" 2>"$T/noout.err"; [ $? -eq 2 ] && grep -q -- "--out" "$T/noout.err" ||
  fail "--out required"
"$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/t0.ini" --terms 0 \
  2>"$T/t0.err"; [ $? -eq 2 ] && grep -q "expected an integer from 1 to 200 or 'auto', got '0'" \
  "$T/t0.err" && [ ! -e "$T/t0.ini" ] || fail "--terms 0"
"$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/u.ini" --units Hz,psi \
  2>"$T/u.err"; [ $? -eq 2 ] && grep -q "^setae: --units: expected" "$T/u.err" &&
  [ ! -e "$T/u.ini" ] || fail "--units bad"
# the data file itself is never an output
cp "$SRC/models/materials/dma_example.csv" "$T/self.csv"
"$SETAE" material fit "$T/self.csv" --out "$T/self.csv" >/dev/null 2>&1
[ $? -eq 2 ] && cmp -s "$T/self.csv" "$SRC/models/materials/dma_example.csv" || fail "input replaced"

[ $fails -eq 0 ] && echo "all checks passed"
exit $((fails > 0))
