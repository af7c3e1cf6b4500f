#!/usr/bin/env bash
# 03_material_fit.sh: from DMA data to a material file, and the material in a scene.
# models/materials/dma_example.csv holds E'(f), E''(f) in MPa (units in the header) made from a
# known 5-term Prony spectrum: E_inf = 1 MPa, E_0 = 416.5 MPa. 'setae material fit' writes a
# material file (Pa, s); a copy of models/fibrillar_pdms_file.ini then takes it with
# [material] file = .... Checked: the fit recovers E_inf and E_0 to 0.1 %, every tau_i lies in
# the stated window, and the scene runs on the fitted material with E_inf in N/mm^2.
# Usage: SETAE=path/to/setae bash examples/03_material_fit.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

"$SETAE" material fit "$SRC/models/materials/dma_example.csv" --out fitted.ini >fit.txt
cat fit.txt
val() { sed -n "s/^$1 = //p" "$2"; }
close() { awk -v a="$1" -v b="$2" -v r="$3" 'BEGIN { e = a - b; if (e < 0) e = -e; exit !(a + 0 == a && e <= r * b) }'; }
close "$(val E_inf fit.txt)" 1e6 1e-3 || { echo "E_inf = $(val E_inf fit.txt), want 1e6 Pa" >&2; exit 1; }
close "$(val E_0 fit.txt)" 4.165e8 1e-3 || { echo "E_0 = $(val E_0 fit.txt), want 4.165e8 Pa" >&2; exit 1; }
lo=$(val tau_window fit.txt | sed 's/\.\..*//'); hi=$(val tau_window fit.txt | sed 's/.*\.\.//')
sed -n 's/^tau = //p' fitted.ini | tr ',' '\n' |
  awk -v lo="$lo" -v hi="$hi" '{ if (!($1 >= lo && $1 <= hi)) bad = 1 } END { exit bad }' ||
  { echo "a fitted tau lies outside the window $lo..$hi s" >&2; exit 1; }

# the fitted material in a scene (mm, N, s)
sed 's|^file = .*|file = fitted.ini|' "$SRC/models/fibrillar_pdms_file.ini" >scene.ini
"$SETAE" run scene.ini --out history.csv >run.txt
close "$(val E_inf run.txt)" "$(awk -v e="$(val E_inf fit.txt)" 'BEGIN { printf "%.17g", e / 1e6 }')" 1e-9 ||
  { echo "the scene's E_inf $(val E_inf run.txt) N/mm^2 is not the fit's" >&2; exit 1; }
echo "ok: E_inf = $(val E_inf fit.txt) Pa, E_0 = $(val E_0 fit.txt) Pa; the scene runs on it"
