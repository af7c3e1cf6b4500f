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
term="pngcairo size 900,650 noenhanced"
gnuplot -e "set terminal pngcairo" >/dev/null 2>&1 || term="png size 900,650"
for scene in $(awk -F, 'NR > 1 && $2 != "reference_selfconv" {print $1}' validation/work-precision.csv | sort -u); do
  plot=""
  for spec in "ida|7|ida (setae default)" "ida_nomerge|6|ida, no Prony merging" \
              "ida_moments|4|ida, internal variables (moment states)" "explicit|5|explicit (GSL rk8pd)" \
              "volterra|9|volterra (product trapezoidal, O(N^2))"; do
    IFS='|' read -r m pt title <<< "$spec"
    awk -F, -v s="$scene" -v m="$m" 'NR > 1 && $1 == s && $2 == m && $12 == "ok" && $4 != "nan" {
      e = $5; if ($7 > e) e = $7; if (e <= 1e-16) e = 1e-16; print $8, e, $4, $7 }' \
      validation/work-precision.csv > "/tmp/wp_${scene}_${m}.dat"
    [ -s "/tmp/wp_${scene}_${m}.dat" ] || continue
    plot="${plot:+$plot, }'/tmp/wp_${scene}_${m}.dat' using 1:2 with linespoints lw 2 pt $pt title '$title'"
  done
  gnuplot <<GP
set terminal $term
set output 'validation/fig/wp_${scene}.png'
set title 'work-precision: ${scene} (error: max of Q_off, curves; exact at 1e-16)'
set logscale xy
set format x '%.0e'
set format y '%.0e'
set xlabel 'CPU time per run [s] (median)'
set ylabel 'relative error'
set grid
set key top right
plot $plot
GP
  echo "validation/fig/wp_${scene}.png" >&2
done

# stability: the error of each method at each grid point (tolerance 1e-6), failures on top
awk -F, 'NR > 1 { n[$5]++; x = n[$5]; e = $6; if (e == "nan" || e == "") e = 1e3; if (e < 1e-16) e = 1e-16;
  print $5, x, e, $9 }' validation/stability.csv > /tmp/stab.dat
gnuplot <<GP
set terminal $term
set output 'validation/fig/stability.png'
set title 'stability grid: error against the CVODE reference at each grid point (failed runs at 1e3)'
set logscale y
set format y '%.0e'
set xlabel 'grid point (standard solid: rho x eps1 x pbar_c, then the 20-term spectrum)'
set ylabel 'max error in t_inc, t_end, Q_off'
set grid
set key outside bottom center horizontal
plot 1e-6 with lines dt 2 lc rgb 'black' title 'tolerance 1e-6', \
     '< grep "^ida" /tmp/stab.dat' using 2:3 with points pt 7 ps 1.2 title 'ida', \
     '< grep "^explicit" /tmp/stab.dat' using 2:3 with points pt 5 ps 1.0 title 'explicit', \
     '< grep "^volterra" /tmp/stab.dat' using 2:3 with points pt 9 ps 1.0 title 'volterra N = 4096'
GP
echo "validation/fig/stability.png" >&2
