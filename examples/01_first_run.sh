#!/usr/bin/env bash
# 01_first_run.sh: the first run of a shipped scene. models/winkler_slp.ini is a sphere on a
# viscoelastic Winkler foundation, step-hold-retract, with the SLP detachment law; setae run
# writes the time history (CSV) and prints the summary. Checked: the CSV has its header and rows,
# Q_pulloff is finite and negative (a tension), and the incubation lasts exactly dl_max/V after
# the start of the retraction (Section 2 of the paper, eqs. 5 and 9: exact for law slp).
# Usage: SETAE=path/to/setae bash examples/01_first_run.sh   (default: setae on PATH)
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

"$SETAE" run "$SRC/models/winkler_slp.ini" --out history.csv >summary.txt
cat summary.txt
val() { sed -n "s/^$1 = //p" summary.txt; }

[ "$(head -1 history.csv)" = "t,delta,a,Q,phase" ] || { echo "unexpected CSV header" >&2; exit 1; }
[ "$(wc -l <history.csv)" -gt 100 ] || { echo "too few rows in the CSV" >&2; exit 1; }
awk -v q="$(val Q_pulloff)" 'BEGIN { exit !(q + 0 == q && q < 0) }' ||
  { echo "Q_pulloff = $(val Q_pulloff) is not a finite tension" >&2; exit 1; }
# eq. 9: t_inc - t_m = dl_max/V
awk -v d="$(val dt_inc)" -v l="$(val dl_max)" -v v="$(val V)" \
  'BEGIN { e = d - l / v; if (e < 0) e = -e; exit !(e <= 1e-9 * l / v) }' ||
  { echo "dt_inc = $(val dt_inc) is not dl_max/V = $(val dl_max)/$(val V)" >&2; exit 1; }
echo "ok: Q_pulloff = $(val Q_pulloff), dt_inc = dl_max/V"
