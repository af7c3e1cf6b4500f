#!/usr/bin/env bash
# 05_sweep_heatmap.sh: a parameter map with a heat map. The pull-off of models/sweep_slp.ini
# against the retraction speed V and the dwell t_hold, a 5 x 4 grid (log spacing), with the
# figure where gnuplot is installed. Checked: the map has one row per point, every point ok,
# Q_pulloff finite and negative at each, and the SLP incubation exact at each point:
# t_inc - t_m = dl_max/V (eqs. 5, 9), so dt_inc * V = dl_max however V and t_hold vary.
# Usage: SETAE=path/to/setae bash examples/05_sweep_heatmap.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

plot=()
command -v gnuplot >/dev/null && plot=(--plot map.png)
"$SETAE" sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.002:0.2:5:log \
  --vary protocol.t_hold=0.1:100:4:log --threads 2 --out map.csv "${plot[@]}" | tee sweep.txt
grep -qx "points_done = 20" sweep.txt && grep -qx "points_failed = 0" sweep.txt ||
  { echo "not every point finished" >&2; exit 1; }
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  /^#/ { next }
  { n++; q = $c["Q_pulloff"]; d = $c["dt_inc"]; v = $c["protocol.V"]; l = $c["dl_max"]
    if ($c["status"] != "ok" || !(q + 0 == q && q < 0)) { print "row " n ": " $0 > "/dev/stderr"; bad = 1 }
    e = d * v - l; if (e < 0) e = -e
    if (!(e <= 1e-9 * l)) { print "row " n ": dt_inc V = " d * v ", dl_max = " l > "/dev/stderr"; bad = 1 } }
  END { if (n != 20) { print n " rows, want 20" > "/dev/stderr"; bad = 1 }; exit bad }' map.csv
[ ${#plot[@]} -eq 0 ] || [ -s map.png ] || { echo "no heat map written" >&2; exit 1; }
echo "ok: 20 points, Q_pulloff from $(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; next } !/^#/ { print $c }' map.csv | sort -g | sed -n '1p;$p' | tr '\n' ' ')"
