#!/usr/bin/env bash
# cli_fit_misfit.sh (issue 21, "results that tell the truth"): 'setae fit' and 'setae material
# fit' on curves they cannot describe: a misfit says so (status = misfit, runs_z, lag1_autocorr,
# exit 4, the figure and the marked fitted file), a sign-flipped curve is named in one line,
# chi2_dof is printed only with sigma (else the residual RMS with its unit), and the figure of
# a failed fit is drawn.
# Usage: cli_fit_misfit.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
C="$SRC/models/curves"
GP=0
command -v gnuplot >/dev/null && GP=1

# the shipped experiment (noise of sigma = 0.005 max|Q|) and its own scene: converged, no
# misfit, chi2_dof with sigma
out=$("$SETAE" fit "$C/schapery_fast.ini" "$C/schapery_fast.csv" --vary adhesion.p_c \
  --start 0.05) || fail "model + noise: exit $?"
for k in chi2_dof runs_z lag1_autocorr lag1_z rms rms_unit; do
  echo "$out" | grep -q "^$k = " || fail "model + noise: key $k missing: $out"
done
echo "$out" | grep -q "^status = converged" || fail "model + noise status: $out"

# the same without the sigma column: scale weights, no chi2_dof, the RMS in the scene's unit
cut -d, -f1,2 "$C/schapery_fast.csv" >"$T/nosigma.csv"
out=$("$SETAE" fit "$C/schapery_fast.ini" "$T/nosigma.csv" --vary adhesion.p_c --start 0.05) ||
  fail "no sigma: exit $?"
echo "$out" | grep -q "^weights = scale$" || fail "no sigma: weights"
echo "$out" | grep -q "^chi2_dof = " && fail "no sigma: chi2_dof printed: $out"
echo "$out" | grep -q "^rms_unit = force (the scene's unit; no \[units\])$" ||
  fail "no sigma: rms_unit: $out"
# with named units the unit itself
{ cat "$C/schapery_fast.ini"; printf '\n[units]\nlength = mm\nforce = N\ntime = s\n'; } >"$T/units.ini"
out=$("$SETAE" fit "$T/units.ini" "$T/nosigma.csv" --vary adhesion.p_c --start 0.05) ||
  fail "units: exit $?"
echo "$out" | grep -q "^rms_unit = N$" || fail "units: rms_unit: $out"

# a different model: the scene with tau = 0.5 on data made with tau = 2 -> misfit, exit 4,
# the key = value lines, the figure and the fitted scene marked MISFIT
sed 's/^tau = 2$/tau = 0.5/' "$C/schapery_fast.ini" >"$T/tau05.ini"
"$SETAE" fit "$T/tau05.ini" "$C/schapery_fast.csv" --vary adhesion.p_c --start 0.05 \
  --plot "$T/mis.png" --out "$T/mis.ini" >"$T/so" 2>"$T/se"
rc=$?
[ $rc -eq 4 ] || fail "misfit: exit $rc, not 4: $(cat "$T/so" "$T/se")"
grep -q "^status = misfit: systematic residuals (runs test z = " "$T/so" || fail "misfit status"
awk -F' = ' '$1 == "runs_z" { exit !($2 < -3) }' "$T/so" || fail "misfit runs_z"
grep -q "^adhesion.p_c = " "$T/so" || fail "misfit: no estimate"
grep -q "^# MISFIT (systematic residuals): fitted by setae fit" "$T/mis.ini" ||
  fail "misfit: fitted scene not marked"
[ $GP -eq 0 ] || [ -s "$T/mis.png" ] || fail "misfit: no figure"
[ -s "$T/se" ] && fail "misfit: stderr: $(cat "$T/se")"

# a smooth bias of 3 % max|Q| on the same data: a misfit of the right model
awk -F, '/^#/ || /^t/ { print; next } { n++; q[n] = $0; t[n] = $1; v[n] = $2; s[n] = $3 }
  END { for (k = 1; k <= n; k++) printf "%s,%.10g,%s\n", t[k], v[k] + 0.03 * 0.035 * sin(3.14159265 * k / n), s[k] }' \
  "$C/schapery_fast.csv" >"$T/bias.csv"
"$SETAE" fit "$C/schapery_fast.ini" "$T/bias.csv" --vary adhesion.p_c --start 0.05 >"$T/so" 2>&1
rc=$?
[ $rc -eq 4 ] && grep -q "^status = misfit" "$T/so" || fail "bias: exit $rc: $(cat "$T/so")"

# the curve with tension positive: named in one line
awk -F, '/^#/ || /^t/ { print; next } { printf "%s,%.10g,%s\n", $1, -$2, $3 }' \
  "$C/schapery_fast.csv" >"$T/flip.csv"
"$SETAE" fit "$C/schapery_fast.ini" "$T/flip.csv" --vary adhesion.p_c --start 0.05 \
  --plot "$T/flip.png" >"$T/so" 2>"$T/se"
rc=$?
[ $rc -eq 3 ] || [ $rc -eq 4 ] || fail "flipped: exit $rc"
[ "$(cat "$T/so" "$T/se" | grep -c "data Q looks sign-flipped: .*setae's convention is Q > 0 in compression")" -eq 1 ] ||
  fail "flipped: not named once: $(cat "$T/so" "$T/se")"
[ $GP -eq 0 ] || [ -s "$T/flip.png" ] || fail "flipped: no figure"
# the right data are not named
"$SETAE" fit "$C/schapery_fast.ini" "$C/schapery_fast.csv" --vary adhesion.p_c --start 0.05 \
  2>&1 | grep -q "sign-flipped" && fail "unflipped data named sign-flipped"

# a fit that fails (runs off): exit 3, no fitted scene, the figure drawn
"$SETAE" fit "$C/slp_fast.ini" "$C/schapery_fast.csv" --vary adhesion.dl_max --start 0.004 \
  --out "$T/off.ini" --plot "$T/off.png" >"$T/so" 2>"$T/se"
rc=$?
[ $rc -eq 3 ] && [ ! -s "$T/so" ] && [ ! -e "$T/off.ini" ] || fail "run-off: exit $rc"
[ $GP -eq 0 ] || [ -s "$T/off.png" ] || fail "run-off: no figure"

# material fit: three terms for data made from five: a misfit, exit 4, file and figure
"$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/m3.ini" --terms 3 \
  --plot "$T/m3.png" >"$T/so" 2>"$T/se"
rc=$?
[ $rc -eq 4 ] || fail "material misfit: exit $rc"
grep -q "^status = misfit" "$T/so" && grep -q "^runs_z = " "$T/so" &&
  grep -q "^lag1_autocorr = " "$T/so" || fail "material misfit summary: $(cat "$T/so")"
grep -q "^# misfit:" "$T/m3.ini" || fail "material misfit: file not marked"
[ $GP -eq 0 ] || [ -s "$T/m3.png" ] || fail "material misfit: no figure"
# auto terms: fitted, exit 0
out=$("$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out "$T/ma.ini") ||
  fail "material auto: exit $?"
echo "$out" | grep -q "^status = fitted" || fail "material auto status: $out"

[ $fails -eq 0 ] && echo "cli_fit_misfit: all checks passed"
exit $((fails > 0))
