#!/usr/bin/env bash
# discrete_bench.sh: runs the discrete-engine benchmarks and figures (issue 10) from an existing
# build (it builds nothing) and draws the charts with gnuplot:
#   setae_discrete_bench -> validation/discrete_bench.csv, validation/fig/discrete_cost.png
#   setae_discrete_wp    -> validation/discrete_wp.csv,    validation/fig/discrete_wp.png
#   setae_discrete_figs  -> validation/discrete_{backing,pillars,edge,figs_summary}.csv,
#                           validation/fig/discrete_{backing,pulloff_map,edge}.png
# Usage: validation/bench/discrete_bench.sh [BUILD_DIR = build] [N_MAX = 1e4] [CAP_S = 180]
#   ONLY=bench|wp|figs runs one part; PLOT_ONLY=1 redraws from the CSVs.
# Build first: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
NMAX=${2:-1e4}
CAP=${3:-180}
BIN="$BUILD/validation/bench"
ONLY=${ONLY:-}
mkdir -p validation/fig
echo "machine: $(uname -m), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" >&2
if [ -z "${PLOT_ONLY:-}" ]; then
  if [ -z "$ONLY" ] || [ "$ONLY" = bench ]; then
    "$BIN/setae_discrete_bench" validation/discrete_bench.csv "$NMAX" "$CAP" 3 3000 0.3
  fi
  if [ -z "$ONLY" ] || [ "$ONLY" = wp ]; then
    "$BIN/setae_discrete_wp" validation/discrete_wp.csv 200 3
  fi
  if [ -z "$ONLY" ] || [ "$ONLY" = figs ]; then
    "$BIN/setae_discrete_figs" validation 500
  fi
fi
if [ -z "$ONLY" ] || [ "$ONLY" = bench ]; then
  gnuplot -e "csv='validation/discrete_bench.csv'; out='validation/fig/discrete_cost.png'" \
    validation/bench/discrete_cost.gp
  echo validation/fig/discrete_cost.png >&2
fi
if [ -z "$ONLY" ] || [ "$ONLY" = wp ]; then
  gnuplot -e "csv='validation/discrete_wp.csv'; out='validation/fig/discrete_wp.png'" \
    validation/bench/discrete_wp.gp
  echo validation/fig/discrete_wp.png >&2
fi
if [ -z "$ONLY" ] || [ "$ONLY" = figs ]; then
  gnuplot -e "dir='validation'" validation/bench/discrete_figs.gp
  echo validation/fig/discrete_backing.png validation/fig/discrete_pulloff_map.png \
    validation/fig/discrete_edge.png >&2
fi
