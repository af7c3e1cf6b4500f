#!/usr/bin/env bash
# filippov2024_cycles.sh: validation/README "Measured cycles (Filippov et al. 2024)" (issue 22,
# part 3): the pull-off per loading cycle of the 361-pillar array against setae's cyclic
# protocol, with the array and strength law of the issue-20 fit as they are (not refitted).
#   1. the 13 exports of Mushrooms/Sample_361/Cycles_RawData/{1Hz,5Hz,10Hz} from the mirror ->
#      filippov2024_cycles.csv (filippov2024_cycles.py: one row per loading cycle);
#   2. the issue-20 fit redone exactly as filippov2024_fit.sh does it (E_inf, rho, tau on the
#      15 N hold; P_c on the pull-off at 10, 20, 30 N), from validation/data/filippov2024;
#   3. per export one cyclic scene (5 cycles, displacement control, the file's mean delta_max,
#      t_hold and t_rest, V = 0.5 mm/s), run with --cycles-out;
#   4. filippov2024_cycles_compare.csv and fig/filippov2024_cycles.png (gnuplot).
# Usage: filippov2024_cycles.sh MIRROR SETAE [OUTDIR]
#   MIRROR: the bare git repository of github.com/lloxxa/DOI-10.3389-fphy.2024.1412352 (or a
#   directory holding it as repo/); SETAE: the setae executable. About 20 s. Progress on stderr.
set -eu
if [ $# -lt 2 ]; then
  echo "usage: $0 MIRROR SETAE [OUTDIR]" >&2
  exit 2
fi
M=$1
SETAE=$2
HERE=$(cd "$(dirname "$0")" && pwd)
OUT=${3:-$HERE}
if ! git --git-dir="$M" rev-parse -q --verify HEAD >/dev/null 2>&1; then
  if git --git-dir="$M/repo" rev-parse -q --verify HEAD >/dev/null 2>&1; then
    M=$M/repo
  else
    echo "$0: $1: not a git repository (the mirror of lloxxa/DOI-10.3389-fphy.2024.1412352)" >&2
    exit 2
  fi
fi
D=$HERE/data/filippov2024
S=$HERE/scenes/filippov2024_s361.ini
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir -p "$OUT/fig" "$T/raw"

echo "1. the exports of Sample_361/Cycles_RawData" >&2
git --git-dir="$M" ls-tree -r --name-only HEAD -- Mushrooms/Sample_361/Cycles_RawData |
  grep -E '/(1|5|10)Hz/[^/]*\.csv$' >"$T/list"
[ -s "$T/list" ] || { echo "$0: $M: no Cycles_RawData/{1,5,10}Hz/*.csv" >&2; exit 2; }
while read -r p; do
  git --git-dir="$M" show "HEAD:$p" >"$T/raw/$(basename "$p")"
done <"$T/list"
python3 "$HERE/filippov2024_cycles.py" "$OUT/filippov2024_cycles.csv" "$T"/raw/*.csv

echo "2. the issue-20 fit (filippov2024_fit.sh, steps 1 and 2)" >&2
"$SETAE" fit "$S" "$D/s361_Fn15_cycle1_hold.csv" --vary foundation.E_inf,material.rho,material.tau \
  --start 1,0.7,5 --rtol 1e-8 --out "$T/hold.ini" >"$T/hold.txt" || rc=$?
# exit 4: the misfit of one Prony term that validation/README reports; anything else fails
if [ "${rc:-0}" -ne 0 ] && [ "${rc:-0}" -ne 4 ]; then
  echo "$0: the hold fit failed (exit $rc)" >&2
  exit 1
fi
awk '/^#/ { next } { n++ } n == 1 || n == 4 || n == 6 || n == 8 { print }' \
  "$D/s361_pulloff.csv" >"$T/fit.csv"
"$SETAE" fit "$T/hold.ini" "$T/fit.csv" --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c \
  --start 0.001 --rtol 1e-8 --out "$T/pc.ini" >"$T/pc.txt"
grep -h '^# .*fitted by setae fit' "$T/pc.ini" | cut -c1-160 >&2

echo "3. one cyclic scene per export" >&2
# per (frequency, osc_s): the means of delta_max, t_hold, t_rest over the file's cycles
awk -F, '/^#/ || /^frequency/ { next }
  { k = $1 "," $2; if (!(k in n)) order[++m] = k; n[k]++; d[k] += $5; h[k] += $8
    if ($9 != "") { r[k] += $9; nr[k]++ } }
  END { for (i = 1; i <= m; i++) { k = order[i]
    printf "%s,%.6g,%.6g,%.6g,%d\n", k, d[k] / n[k], h[k] / n[k], r[k] / nr[k], n[k] } }' \
  "$OUT/filippov2024_cycles.csv" >"$T/protocols.csv"
while IFS=, read -r f os dm th tr nc; do
  tag=${f}Hz_${os}s
  awk -v dm="$dm" -v th="$th" -v tr="$tr" -v nc="$nc" '
    /^\[protocol\]/ { skip = 1; print
      printf "type = cyclic\ncontrol = displacement\ncycles = %d\ndelta_max = %s\nV = 0.5\n", nc, dm
      printf "t_hold = %s\nt_rest = %s\n\n", th, tr; next }
    /^\[/ { skip = 0 }
    /^\[output\]/ { print; print "n = 2"; skip = 1; next }
    !skip' "$T/pc.ini" >"$T/$tag.ini"
  "$SETAE" run "$T/$tag.ini" --rtol 1e-8 --out "$T/$tag.hist.csv" --cycles-out "$T/$tag.cyc.csv" \
    >"$T/$tag.txt"
  rm -f "$T/$tag.cyc.png"
  awk -F, -v f="$f" -v os="$os" 'NR > 1 { printf "%s,%s,%s,%s,%s\n", f, os, $1, $4, $3 }' \
    "$T/$tag.cyc.csv" >>"$T/model.csv"
  echo "   $tag: delta_max $dm mm, t_hold $th s, t_rest $tr s, $nc cycles" >&2
done <"$T/protocols.csv"

echo "4. the comparison" >&2
awk -F, '
  NR == FNR { model[$1 "," $2 "," $3] = $4; qm[$1 "," $2 "," $3] = $5; next }
  /^#/ || /^frequency/ { next }
  { k = $1 "," $2 "," $4
    if (!(k in model)) { print "no model row for " k > "/dev/stderr"; exit 1 }
    printf "%s,%s,%s,%s,%s,%.6g,%.6g,%.4g\n", $1, $2, $4, $7, $11, qm[k], model[k], (model[k] - $11) / $11 }
  ' "$T/model.csv" "$OUT/filippov2024_cycles.csv" >"$T/cmp.body"
{ echo "# Filippov et al., Front. Phys. 12, 1412352 (2024), doi 10.3389/fphy.2024.1412352 (measured,"\
       "validation/filippov2024_cycles.csv) against setae (discrete, cyclic, the issue-20 fit as is)"
  echo "# units: Q [N] (< 0 tension); rel_diff = (model - measured) / measured of Q_pulloff;"\
       "Q_hold_measured, Q_m_model: the force at the end of the hold (just before the retraction)"
  echo "frequency_Hz,osc_s,cycle,Q_hold_measured,Q_pulloff_measured,Q_m_model,Q_pulloff_model,rel_diff"
  cat "$T/cmp.body"; } >"$OUT/filippov2024_cycles_compare.csv"
# per frequency: mean and max |rel_diff|; the drift from cycle 1 to 5 (mean over the exports)
awk -F, '/^#/ || /^frequency/ { next }
  { f = $1; if (!(f in n)) order[++m] = f; n[f]++; a = $8 < 0 ? -$8 : $8; s[f] += a
    if (a > mx[f]) mx[f] = a
    if ($3 == 1) { m1[f] += $5; p1[f] += $7; n1[f]++; h1[f] += $4; q1[f] += $6 }
    if ($3 == 5) { m5[f] += $5; p5[f] += $7; n5[f]++; h5[f] += $4; q5[f] += $6 } }
  END { for (i = 1; i <= m; i++) { f = order[i]
    printf "%s Hz: %d cycles, |rel_diff| mean %.3f max %.3f; cycle 1 -> 5 (mean over %d exports): measured %.4f -> %.4f N (%+.1f %%), model %.6f -> %.6f N (%+.2g %%); Q at the end of the hold: measured %.2f -> %.2f N, model %.2f -> %.2f N\n", \
      f, n[f], s[f] / n[f], mx[f], n1[f], m1[f] / n1[f], m5[f] / n5[f], \
      100 * (m5[f] / n5[f] - m1[f] / n1[f]) / (m1[f] / n1[f]), p1[f] / n1[f], p5[f] / n5[f], \
      100 * (p5[f] / n5[f] - p1[f] / n1[f]) / (p1[f] / n1[f]), \
      h1[f] / n1[f], h5[f] / n5[f], q1[f] / n1[f], q5[f] / n5[f] } }' \
  "$OUT/filippov2024_cycles_compare.csv" | sort -n >&2

if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 1350,480 noenhanced
set output '$OUT/fig/filippov2024_cycles.png'
set datafile separator ','
set multiplot layout 1,3 title '361 pillars, 15 N (Filippov et al. 2024): pull-off per loading cycle, measured and setae (issue-20 fit as is); f = the torsion during the hold'
set grid
set xrange [0.7:5.3]
set yrange [-0.27:0]
set xtics 1
set xlabel 'loading cycle'
set ylabel 'Q_pulloff [N]'
set key top left font ',9'
F = '$OUT/filippov2024_cycles_compare.csv'
do for [fr in "1 5 10"] {
  set title sprintf('%s Hz', fr)
  osl = (fr eq "1") ? "5 10 15 50" : (fr eq "5") ? "1 2 3 5" : "0.5 1 1.5 2 5"
  plot for [i = 1:words(osl)] F every ::1 using (\$1 == real(fr) && \$2 == real(word(osl, i)) ? \$3 : 1/0):5 \
         with linespoints lw 1.5 pt 7 lc i title sprintf('measured, %s s (%g oscillations)', word(osl, i), real(fr) * real(word(osl, i))), \
       for [i = 1:words(osl)] F every ::1 using (\$1 == real(fr) && \$2 == real(word(osl, i)) ? \$3 : 1/0):7 \
         with lines dt 2 lw 2 lc rgb 'black' title (i == 1 ? 'setae (every export)' : '')
}
unset multiplot
GP
  echo "   fig/filippov2024_cycles.png" >&2
fi
