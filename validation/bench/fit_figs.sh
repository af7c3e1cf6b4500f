#!/usr/bin/env bash
# fit_figs.sh: the scene-fit benchmark and the Section 6 worked example (issue 11) from an
# existing build (it builds nothing), with their charts:
#   setae_fit_bench    -> validation/fit_bench.csv,    validation/fig/fit_bench.png
#   setae_fit_section6 -> validation/fit_section6.csv (+ .scan.csv), validation/fit_section6_curves.csv,
#                         validation/fig/fit_section6.png, models/curves/schapery_{slow,fast}.csv
# Usage: validation/bench/fit_figs.sh [BUILD_DIR = build]
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
BIN="$BUILD/validation/bench"
mkdir -p validation/fig models/curves
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
"$BIN/setae_fit_bench" models validation/fit_bench.csv 5
gnuplot -e "csv='validation/fit_bench.csv'; out='validation/fig/fit_bench.png'" validation/bench/fit_bench.gp
"$BIN/setae_fit_section6" models validation/fit_section6.csv validation/fit_section6_curves.csv models/curves
gnuplot -e "csv='validation/fit_section6_curves.csv'; out='validation/fig/fit_section6.png'" validation/bench/fit_section6.gp
echo "written: validation/fit_bench.csv validation/fit_section6.csv validation/fig/fit_{bench,section6}.png" >&2
