#!/usr/bin/env bash
# cli_units.sh (issue 21): a scene with [units] and [material] file = ...: the CSV headers carry
# the units (t[s], delta[mm], Q[N], p[N/mm^2]; the discrete history and pillar CSVs too), the
# summary (text and JSON) names them, compare's chart labels its axes with them; a scene without
# [units] keeps its bare headers and has no unit key. The modulus of the material file (1.5e6 Pa)
# reaches the scene as 1.5 N/mm^2. Usage: cli_units.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

out=$("$SETAE" run "$SRC/models/fibrillar_pdms_file.ini" --out "$T/a.csv" --pressure-at 10 --pressure-out "$T/p.csv" 2>"$T/err") ||
  fail "run with units: $(cat "$T/err")"
[ "$(head -1 "$T/a.csv")" = "t[s],delta[mm],a[mm],Q[N],phase" ] || fail "CSV header: $(head -1 "$T/a.csv")"
[ "$(head -1 "$T/p.csv")" = "t[s],r[mm],p[N/mm^2]" ] || fail "pressure header: $(head -1 "$T/p.csv")"
echo "$out" | grep -qx "unit_length = mm" || fail "summary: no unit_length"
echo "$out" | grep -qx "unit_stress = N/mm^2" || fail "summary: no unit_stress"
echo "$out" | grep -qx "E_inf = 1.5" || fail "summary: E_inf is not 1.5 (N/mm^2 from 1.5e6 Pa)"
json=$("$SETAE" run "$SRC/models/fibrillar_pdms_file.ini" --out "$T/b.csv" --format json 2>/dev/null)
if command -v jq >/dev/null; then
  [ "$(echo "$json" | jq -r '.unit_length + "," + .unit_force + "," + .unit_time')" = "mm,N,s" ] ||
    fail "JSON units: $json"
else
  echo "$json" | grep -q '"unit_length":"mm"' || fail "JSON units: $json"
fi

# no [units]: the headers and the summary as they always were
out=$("$SETAE" run "$SRC/models/fibrillar_step.ini" --out "$T/c.csv" 2>/dev/null) || fail "run without units"
[ "$(head -1 "$T/c.csv")" = "t,delta,a,Q,phase" ] || fail "bare header: $(head -1 "$T/c.csv")"
echo "$out" | grep -q "^unit_" && fail "summary without [units] has unit keys"

# compare: the CSV headers and the chart's axis labels
"$SETAE" compare "$SRC/models/fibrillar_pdms_file.ini" "$SRC/models/materials/standard_solid.ini" \
  --out-dir "$T/cmp" >/dev/null 2>"$T/err" || fail "compare with units: $(cat "$T/err")"
[ "$(head -1 "$T/cmp/standard_solid.csv")" = "t[s],delta[mm],a[mm],Q[N],phase" ] ||
  fail "compare CSV header: $(head -1 "$T/cmp/standard_solid.csv")"
grep -q "set xlabel 'delta0 \[mm\]'" "$T/cmp/compare.gp" || fail "compare chart: no 'delta0 [mm]' label"
grep -q "set ylabel 'Q \[N\]'" "$T/cmp/compare.gp" || fail "compare chart: no 'Q [N]' label"

# the discrete engine: history and pillar CSVs
{ printf '[units]\nlength = um\nforce = uN\ntime = s\n'; cat "$SRC/models/discrete_flat_layer.ini"; } >"$T/d.ini"
"$SETAE" run "$T/d.ini" --out "$T/d.csv" --pillars-at 5 --pillars-out "$T/pil.csv" >/dev/null 2>"$T/err" ||
  fail "discrete run with units: $(cat "$T/err")"
[ "$(head -1 "$T/d.csv")" = "t[s],delta[um],a[um],Q[uN],n_attached,phase" ] || fail "discrete header: $(head -1 "$T/d.csv")"
[ "$(head -1 "$T/pil.csv")" = "t[s],x[um],y[um],P[uN],delta[um],state,strength" ] ||
  fail "pillar header: $(head -1 "$T/pil.csv")"

# bad units: one line, exit 2, no CSV
printf '[units]\nlength = mm\nforce = N\ntime = s\nstress = Pa\n' >"$T/bad.ini"
sed -n '/^\[material\]/,$p' "$SRC/models/fibrillar_pdms_file.ini" >>"$T/bad.ini"
cp -r "$SRC/models/materials" "$T/materials"
"$SETAE" run "$T/bad.ini" --out "$T/bad.csv" >/dev/null 2>"$T/err"
[ $? -eq 2 ] || fail "inconsistent units: exit status not 2"
[ "$(wc -l <"$T/err")" -eq 1 ] && grep -q "bad.ini:5: \[units\] stress" "$T/err" || fail "inconsistent units: $(cat "$T/err")"
[ -e "$T/bad.csv" ] && fail "inconsistent units: a CSV was written"

# material fit -> [material] file = -> run: the fitted E_inf (Pa) reaches the scene in N/mm^2
mkdir -p "$T/fit"
out=$("$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/fit/dma.ini" 2>"$T/err") ||
  fail "material fit: $(cat "$T/err")"
Ei=$(echo "$out" | sed -n 's/^E_inf = //p')
for k in E_inf_se rho_se tau_window columns; do echo "$out" | grep -q "^$k = " || fail "fit summary: no $k"; done
echo "$out" | grep -q "^warning = E_0 = .* is extrapolated beyond the data" || fail "fit: no E_0 warning: $out"
sed -e 's|^file = .*|file = fit/dma.ini|' "$SRC/models/fibrillar_pdms_file.ini" >"$T/fitted.ini"
out=$("$SETAE" run "$T/fitted.ini" --out "$T/fitted.csv" 2>"$T/err") || fail "run on the fitted material: $(cat "$T/err")"
got=$(echo "$out" | sed -n 's/^E_inf = //p')
awk -v a="$got" -v b="$Ei" 'BEGIN { exit !(a > 0 && (a * 1e6 - b) ^ 2 <= (1e-9 * b) ^ 2) }' ||
  fail "fitted E_inf $Ei Pa reached the scene as $got, want $Ei/1e6 N/mm^2"

# an instrument file: ';', a units row, G' and G'' (--nu), extra columns, decreasing f
{ printf "Temp;f;G';G'';tan_delta\nC;Hz;MPa;MPa;-\n"
  awk 'BEGIN { for (k = 24; k >= 0; k--) { f = 10 ^ (-2 + k / 4); w = 6.283185307179586 * f;
    s = 1e6; l = 0; split("3e7 5e6 1e6", E, " "); split("1e-4 1e-2 1", t, " ");
    for (i = 1; i <= 3; i++) { u = w * t[i]; s += E[i] * u * u / (1 + u * u); l += E[i] * u / (1 + u * u) }
    printf "25;%.6g;%.9g;%.9g;%.6g\n", f, s / 3e6, l / 3e6, l / s } }'; } >"$T/g.csv"
out=$("$SETAE" material fit "$T/g.csv" --out "$T/g.ini" --nu 0.5 2>"$T/err") || fail "G' fit: $(cat "$T/err")"
echo "$out" | grep -qx "ignored_columns = Temp,tan_delta" || fail "G' fit: ignored columns: $out"
echo "$out" | grep -q "^shear_conversion = E = 2(1 + nu) G, nu = 0.5" || fail "G' fit: conversion: $out"
Ei=$(echo "$out" | sed -n 's/^E_inf = //p')
awk -v a="$Ei" 'BEGIN { exit !(a > 0.999e6 && a < 1.001e6) }' || fail "G' fit: E_inf $Ei, want 1e6 (3 G_inf)"
"$SETAE" material fit "$T/g.csv" --out "$T/g2.ini" >/dev/null 2>"$T/err"
[ $? -eq 2 ] && grep -q "g.csv:1: column G': expected --nu" "$T/err" || fail "G' without --nu: $(cat "$T/err")"

[ "$fails" -eq 0 ] && echo "all checks passed"
exit $((fails > 0))
