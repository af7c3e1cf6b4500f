#!/usr/bin/env bash
# bench.sh: build and run the work-precision benchmark; writes validation/work-precision.csv and
# the charts validation/fig/wp_<scene>.png. Usage: validation/bench/bench.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
REPS=${2:-5}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" --target setae_bench -j"$(nproc)" >/dev/null
echo "machine: $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores" >&2
"$BUILD/validation/bench/setae_bench" . validation/work-precision.csv "$REPS"
mkdir -p validation/fig
term="pngcairo size 900,650 noenhanced"
gnuplot -e "set terminal pngcairo" >/dev/null 2>&1 || term="png size 900,650"
for scene in $(awk -F, 'NR > 1 && $2 != "reference_selfconv" {print $1}' validation/work-precision.csv | sort -u); do
  for m in ida explicit volterra; do
    awk -F, -v s="$scene" -v m="$m" 'NR > 1 && $1 == s && $2 == m && $12 == "ok" && $4 != "nan" {
      e = $5; if ($7 > e) e = $7; if (e <= 0) e = 1e-17; print $8, e, $4, $7 }' \
      validation/work-precision.csv > "/tmp/wp_${scene}_${m}.dat"
  done
  gnuplot <<GP
set terminal $term
set output 'validation/fig/wp_${scene}.png'
set title 'work-precision: ${scene} (error = max of Q_off and curve errors)'
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'CPU time per run [s] (median)'
set ylabel 'relative error'
set grid
set key top right
plot '/tmp/wp_${scene}_ida.dat' using 1:2 with linespoints lw 2 pt 7 title 'ida (setae)', \
     '/tmp/wp_${scene}_explicit.dat' using 1:2 with linespoints lw 2 pt 5 title 'explicit (GSL rk8pd)', \
     '/tmp/wp_${scene}_volterra.dat' using 1:2 with linespoints lw 2 pt 9 title 'volterra (product trapezoidal, O(N^2))'
GP
  echo "validation/fig/wp_${scene}.png" >&2
done
