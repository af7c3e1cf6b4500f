#!/usr/bin/env bash
# bench.sh: build and run the work-precision benchmark; writes validation/work-precision.csv and
# the charts validation/fig/wp_<scene>.png, then the stability grid (validation/stability.csv,
# validation/fig/stability.png) and the cost scaling (validation/scaling.csv).
# Usage: validation/bench/bench.sh [BUILD_DIR] [REPEATS]; PLOT_ONLY=1 redraws from the CSVs.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
REPS=${2:-5}
if [ -z "${PLOT_ONLY:-}" ]; then
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" --target setae_bench setae_stability setae_scaling -j"$(nproc)" >/dev/null
  echo "machine: $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores" >&2
  "$BUILD/validation/bench/setae_bench" . validation/work-precision.csv "$REPS"
  "$BUILD/validation/bench/setae_stability" . validation/stability.csv
  "$BUILD/validation/bench/setae_scaling" . validation/scaling.csv
fi
mkdir -p validation/fig
term="pngcairo size 900,650 noenhanced font ',11'"
gnuplot -e "set terminal pngcairo" >/dev/null 2>&1 || term="png size 900,650"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The CSV's status column may hold a quoted message with commas: blank it out before splitting.
unquote() { awk '{ gsub(/"[^"]*"/, "\"\""); print }' "$1"; }
unquote validation/work-precision.csv > "$tmp/wp.csv"

# ---- work-precision: one chart per scene ----
# Every method has its own colour, dash type and point type; ida_nomerge (often on top of ida)
# has open markers drawn larger, so that both stay visible where they coincide. Errors below
# 1e-16 (exact results) are drawn in a band at the bottom, failed runs in a band at the top at
# their CPU time, and a method that failed every run it was given says so in the failed band.
for scene in $(awk -F, 'NR > 1 && $2 != "reference_selfconv" {print $1}' "$tmp/wp.csv" | sort -u); do
  plot="" labels="" nl=0 missing="" anyfail=0
  for spec in "ida|7|1.3|1|#1f77b4|ida (setae default)" \
              "ida_nomerge|6|2.2|2|#ff7f0e|ida, no Prony merging" \
              "ida_moments|9|1.5|4|#2ca02c|ida, internal variables (moment states)" \
              "explicit|5|1.3|3|#d62728|explicit (GSL rk8pd)" \
              "volterra|13|1.6|5|#9467bd|volterra (product trapezoidal, O(N^2))"; do
    IFS='|' read -r m pt ps dt col title <<< "$spec"
    awk -F, -v s="$scene" -v m="$m" 'NR > 1 && $1 == s && $2 == m && $12 == "ok" && $4 != "nan" {
      e = $5; if ($7 > e) e = $7; if (e < 1e-16) e = 3e-17; print $8, e }' \
      "$tmp/wp.csv" > "$tmp/ok_${m}.dat"
    awk -F, -v s="$scene" -v m="$m" 'NR > 1 && $1 == s && $2 == m && $12 != "ok" { print $8, 1e3, $3 }' \
      "$tmp/wp.csv" > "$tmp/fail_${m}.dat"
    if [ -s "$tmp/ok_${m}.dat" ]; then
      plot="${plot:+$plot, }'$tmp/ok_${m}.dat' using 1:2 with linespoints lw 2 dt $dt pt $pt ps $ps lc rgb '$col' title '$title'"
    fi
    if [ -s "$tmp/fail_${m}.dat" ]; then
      anyfail=1
      ftitle="$m: failed"
      [ -s "$tmp/ok_${m}.dat" ] || ftitle="$title: failed"
      plot="${plot:+$plot, }'$tmp/fail_${m}.dat' using 1:2 with points pt 2 ps 2.5 lw 2 lc rgb '$col' title '$ftitle'"
      if [ ! -s "$tmp/ok_${m}.dat" ]; then
        msg=$(grep "^$scene,$m," validation/work-precision.csv | head -1 |
              sed 's/.*"failed: \([^"]*\)".*/\1/; s/ at t = .*//; s/bl_[a-z]*: //; s/ (exceeded.*)//')
        what=$(awk '{ printf("%srtol %s after %.0f s CPU", (NR > 1 ? "; " : ""), $3, $1) }' "$tmp/fail_${m}.dat")
        nl=$((nl + 2))
        labels="$labels
set label $((nl - 1)) \"$m: all runs failed\" at graph 0.01, first 2.5e4 left tc rgb '$col' font ',12'
set label $nl \"($what: $msg; the benchmark stops a method after a run over 20 s)\" at graph 0.01, first 5e3 left tc rgb '$col' font ',9'"
      fi
    fi
    if [ ! -s "$tmp/ok_${m}.dat" ] && [ ! -s "$tmp/fail_${m}.dat" ]; then missing="$missing $m"; fi
  done
  if [ -n "$missing" ]; then
    nl=$((nl + 1))
    labels="$labels
set label $nl \"not run on this scene:$missing\" at graph 0.01, first 1.8e-17 left font ',9'"
  fi
  if [ $anyfail = 1 ]; then
    band="set yrange [1e-17:1e5]
set object 1 rect from graph 0, first 3e2 to graph 1, first 1e5 fc rgb '#f4d6d6' fs solid 1.0 noborder behind
set label 90 'failed runs, at their CPU time' at graph 0.99, first 2.5e4 right font ',9'"
  else
    band="set yrange [1e-17:1e3]"
  fi
  gnuplot <<GP
set terminal $term
set output 'validation/fig/wp_${scene}.png'
set title 'work-precision: ${scene} (error: max of Q_off and the curves, against the reference)'
set logscale xy
set format x '1e%L'
set xlabel 'CPU time per run [s] (median)'
set ylabel 'relative error'
$band
set offsets graph 0.04, graph 0.06, 0, 0
set ytics ('1e-16' 1e-16, '1e-14' 1e-14, '1e-12' 1e-12, '1e-10' 1e-10, '1e-8' 1e-8, '1e-6' 1e-6, \
           '1e-4' 1e-4, '1e-2' 1e-2, '1' 1, '1e2' 1e2)
set grid
set object 2 rect from graph 0, first 1e-17 to graph 1, first 1e-16 fc rgb '#dde8f4' fs solid 1.0 noborder behind
set label 91 'exact: error < 1e-16' at graph 0.99, first 1.8e-17 right font ',9'
$labels
set key outside bottom center horizontal maxrows 3
plot $plot
GP
  echo "validation/fig/wp_${scene}.png" >&2
done

# ---- stability: one map over (eps1, rho) per method ----
# Each grid point is a marker at (eps1, rho), shifted sideways by pbar_c (three markers per cell,
# one shape per pbar_c) and coloured by its error against the CVODE reference, with the palette
# split at the tolerance 1e-6 (greens: met, reds: not met). A failed run is a black cross. The
# 20-term spectrum is the row rho = 0.01.
unquote validation/stability.csv | awk -F, 'NR > 1 {
  k = ($4 + 0 < 0.01) ? 0 : (($4 + 0 < 10) ? 1 : 2)
  x = $3 * 10 ^ (0.42 * (k - 1)); e = $6
  fail = ($9 == "failed" || e == "nan" || e == "") ? 1 : 0
  if (!fail) { if (e < 1e-14) e = 1e-14; le = log(e) / log(10) } else le = 0
  print $5, x, $2, k, le, fail }' > "$tmp/stab.dat"
gnuplot <<GP
set terminal ${term/900,650/1400,560}
set output 'validation/fig/stability.png'
set multiplot layout 1,3 title 'stability: error in t_inc, t_end, Q_off against the CVODE reference, per method (tolerance 1e-6)'
set logscale x
set logscale y
set xrange [2e-7:5e3]
set yrange [4e-4:40]
set xtics ('1e-6' 1e-6, '1e-3' 1e-3, '1' 1, '1e3' 1e3)
set ytics ('0.001' 1e-3, '0.01' 1e-2, '0.1' 0.1, '0.999' 0.999) nomirror
set xlabel 'eps1 = delta00/(V tau_R)'
set ylabel 'rho'
set grid
set cbrange [-14:1]
set palette defined (-14 '#00441b', -6 '#a1d99b', -6 '#fcbba1', 1 '#67000d')
set cbtics ('1e-14' -14, '1e-10' -10, '1e-6' -6, '1e-2' -2, '10' 1)
set cblabel 'error'
set key top center horizontal maxrows 2 samplen 1 font ',9'
set arrow 1 from 2e-7, 0.022 to 5e3, 0.022 nohead dt 3 lc rgb 'gray40'
set label 1 '20-term spectrum (12 decades)' at 1e-6, 0.0135 font ',9'
set label 2 'standard solid' at 1e-6, 0.17 font ',9'
do for [m in "ida explicit volterra"] {
  set title m.(m eq 'volterra' ? ' (N = 4096)' : ' (rtol 1e-8)')
  if (m eq 'volterra') { set colorbox } else { unset colorbox }
  if (m eq 'explicit') { set label 3 'all failed (GSL_EMAXITER, 2e5-step cap)' at 1e-6, 0.0062 font ',9' tc rgb '#b00000' } else { unset label 3 }
  plot for [k=0:2] '$tmp/stab.dat' using (strcol(1) eq m && \$4 == k && \$6 == 0 ? \$2 : 1/0):3:5 \
         with points pt (k == 0 ? 7 : (k == 1 ? 9 : 5)) ps 1.7 lc palette \
         title (k == 0 ? 'pbar_c = 1e-3' : (k == 1 ? 'pbar_c = 1' : 'pbar_c = 1e3')), \
       '$tmp/stab.dat' using (strcol(1) eq m && \$6 == 1 ? \$2 : 1/0):3 with points pt 2 ps 1.7 lw 2.5 \
         lc rgb 'black' title 'failed'
}
unset multiplot
GP
echo "validation/fig/stability.png" >&2
