#!/usr/bin/env bash
# filippov2024_fit.sh: the worked example of validation/README "A fit to a measured array"
# (issue 20): setae fit on the 361-pillar array of Filippov et al. (2024).
#   1. E_inf, rho, tau fitted to the 15 N hold (cycle 1);
#   2. the pillar strength P_c fitted to the pull-off forces at the preloads 10, 20, 30 N
#      (a summary-curve fit: protocol.delta_max against Q_pulloff);
#   3. the pull-off predicted at the other preloads (5, 7.5, 15, 25, 35 N), each error reported;
#   4. the figure fig/filippov2024_pulloff.png (gnuplot).
# Usage: filippov2024_fit.sh SETAE [OUTDIR]   (run from anywhere; about a minute)
set -eu
SETAE=$1
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${2:-$HERE}
D=$HERE/data/filippov2024
S=$HERE/scenes/filippov2024_s361.ini
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

"$SETAE" fit "$S" "$D/s361_Fn15_cycle1_hold.csv" --vary foundation.E_inf,material.rho,material.tau \
  --start 1,0.7,5 --rtol 1e-8 --out "$T/hold.ini" --plot "$OUT/fig/filippov2024_hold.png" \
  | tee "$T/hold.txt"
# the rows at 10, 20, 30 N fit; the others are predicted (the order of s361_pulloff.csv:
# 5, 7.5, 10, 15, 20, 25, 30, 35 N)
awk '/^#/ { next } { n++ } n == 1 || n == 4 || n == 6 || n == 8 { print }' \
  "$D/s361_pulloff.csv" >"$T/fit.csv"
echo "# P_c fitted to the rows of 10, 20, 30 N" | tee "$T/pc.txt"
"$SETAE" fit "$T/hold.ini" "$T/fit.csv" --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c \
  --start 0.001 --rtol 1e-8 --out "$T/pc.ini" | tee -a "$T/pc.txt"
# every preload at the fitted P_c: a sweep over the measured delta_max
dl=$(awk -F, '/^#/ || /^protocol/ { next } { printf "%s%s", s, $1; s = "," }' "$D/s361_pulloff.csv")
"$SETAE" sweep "$T/pc.ini" --vary "protocol.delta_max=$dl" --rtol 1e-8 --out "$T/map.csv" >/dev/null
awk -F, -v P="5 7.5 10 15 20 25 30 35" -v FIT="10 20 30" '
  BEGIN { np = split(P, p, " "); split(FIT, f, " "); for (i in f) isfit[f[i]] = 1 }
  FNR == 1 && NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; next }
  NR == FNR { model[++m] = $c; next }
  /^#/ || /^protocol/ { next }
  { k++; e = (model[k] - $2) / $2
    printf "%s,%s,%s,%s,%s,%.4g,%s\n", p[k], $1, $2, $3, model[k], 100 * e, (p[k] in isfit) ? "fit" : "predicted" }
  ' "$T/map.csv" "$D/s361_pulloff.csv" >"$T/pred.body"
{ echo "preload_N,delta_max_mm,Q_pulloff_measured_N,sigma_N,Q_pulloff_model_N,error_percent,role"
  cat "$T/pred.body"; } >"$OUT/filippov2024_pulloff.csv"
cat "$OUT/filippov2024_pulloff.csv"
# the retraction at 20 N (cycle 1) against the model's at its delta_max (fitted P_c)
sed 's/^delta_max = .*/delta_max = 0.8973/' "$T/pc.ini" >"$T/r20.ini"
"$SETAE" run "$T/r20.ini" --rtol 1e-8 --out "$T/r20.csv" >/dev/null
if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,560 noenhanced
set output '$OUT/fig/filippov2024_retraction.png'
set datafile separator ','
set grid
set key bottom right
set xlabel 'delta [mm] (approach from first contact; retraction runs to the left)'
set ylabel 'Q [N]'
set yrange [-0.5:12]
set title 'retraction after the 20 N preload: measured (cycle 1) and setae at the fitted P_c'
plot '$D/s361_Fn20_cycle1_delta.csv' using 1:2 with lines lw 2 lc rgb 'black' title 'measured', \
     '$T/r20.csv' every ::1 using (\$1 > 30.8 ? \$2 : 1/0):4 with lines lw 2 lc rgb 'red' title 'setae (retraction)'
GP
fi
if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,560 noenhanced
set output '$OUT/fig/filippov2024_pulloff.png'
set datafile separator ','
set key top right
set grid
set xlabel 'delta_max [mm] (approach from first contact; preloads 5 ... 35 N)'
set ylabel 'pull-off force Q_pulloff [N]'
set title '361-pillar array (Filippov et al. 2024) and setae (discrete, flat plate, pc law)'
plot '$OUT/filippov2024_pulloff.csv' every ::1 using 2:3:4 with yerrorbars pt 7 lc rgb 'black' title 'measured (mean, std of 5 cycles)', \
     '' every ::1 using 2:(strcol(7) eq 'fit' ? \$5 : 1/0) with points pt 5 ps 1.5 lc rgb 'blue' title 'setae, rows fitted (10, 20, 30 N)', \
     '' every ::1 using 2:(strcol(7) eq 'predicted' ? \$5 : 1/0) with points pt 9 ps 1.5 lc rgb 'red' title 'setae, predicted'
GP
fi
