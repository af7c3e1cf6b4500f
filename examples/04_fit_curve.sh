#!/usr/bin/env bash
# 04_fit_curve.sh: fitting a scene to a measured force curve. models/curves/schapery_fast.csv is a
# synthetic probe-tack experiment (Q(t), 200 points with 0.5 % noise and its sigma column) made
# with the Schapery scene models/curves/schapery_fast.ini at p_c = 0.02802495608. The fit starts
# 1.8x off (p_c = 0.05), writes the fitted scene and runs it. Checked: the estimate is within 3
# standard errors of the p_c the data were made with, chi2/dof is near 1 (the residual is the
# noise), and the fitted scene runs and carries the fitted value.
# Usage: SETAE=path/to/setae bash examples/04_fit_curve.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

C=$SRC/models/curves
"$SETAE" fit "$C/schapery_fast.ini" "$C/schapery_fast.csv" --vary adhesion.p_c --start 0.05 \
  --out fitted.ini >fit.txt
cat fit.txt
val() { sed -n "s/^$1 = //p" "$2"; }
pc=$(val adhesion.p_c fit.txt)
se=$(val adhesion.p_c.se fit.txt)
awk -v p="$pc" -v s="$se" 'BEGIN { e = p - 0.02802495608; if (e < 0) e = -e; exit !(s > 0 && e <= 3 * s) }' ||
  { echo "p_c = $pc +- $se does not recover 0.02802495608" >&2; exit 1; }
awk -v c="$(val chi2_dof fit.txt)" 'BEGIN { exit !(c > 0.7 && c < 1.4) }' ||
  { echo "chi2_dof = $(val chi2_dof fit.txt), want about 1" >&2; exit 1; }
"$SETAE" run fitted.ini --out fitted.csv >run.txt
awk -v a="$(val p_c run.txt)" -v b="$pc" 'BEGIN { e = a - b; if (e < 0) e = -e; exit !(e <= 1e-9 * b) }' ||
  { echo "the fitted scene has p_c = $(val p_c run.txt), not $pc" >&2; exit 1; }
echo "ok: p_c = $pc +- $se (truth 0.02802495608), chi2/dof = $(val chi2_dof fit.txt)"
