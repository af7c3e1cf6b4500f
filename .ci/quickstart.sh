#!/usr/bin/env bash
# quickstart.sh: install what is missing, build, run the default scene, plot it if gnuplot is there.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
./build/setae run models/winkler_slp.ini --out winkler_slp.csv
if command -v gnuplot >/dev/null; then
  gnuplot -e "set terminal pngcairo size 900,600 noenhanced; set output 'winkler_slp.png';
    set datafile separator ','; set multiplot layout 2,1 title 'models/winkler_slp.ini';
    set ylabel 'a [mm]'; plot 'winkler_slp.csv' every ::1 using 1:3 with lines title 'a(t)';
    set xlabel 't [s]'; set ylabel 'Q [N]'; plot 'winkler_slp.csv' every ::1 using 1:4 with lines title 'Q(t)';
    unset multiplot" 2>/dev/null || gnuplot -e "set terminal png; set output 'winkler_slp.png';
    set datafile separator ','; plot 'winkler_slp.csv' every ::1 using 1:4 with lines title 'Q(t)'"
  echo "figure = winkler_slp.png"
fi
