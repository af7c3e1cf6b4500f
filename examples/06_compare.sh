#!/usr/bin/env bash
# 06_compare.sh: one scene, several materials. 'setae compare' runs the Schapery scene of
# models/schapery_standard_solid.ini once per material file and writes one CSV per material and
# a chart. Checked: one table row and one CSV per material, each row's rho is the rho of its
# material file (standard_solid.ini states it; for a Prony file rho = 1/(1 + sum g_i)), every
# t_inc is finite and every Q_pulloff a tension.
# Usage: SETAE=path/to/setae bash examples/06_compare.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

M=$SRC/models/materials
"$SETAE" compare "$SRC/models/schapery_standard_solid.ini" "$M/standard_solid.ini" "$M/pdms_8term.ini" \
  "$M/acrylic_psa_10term.ini" --out-dir cmp | tee compare.txt
for m in standard_solid pdms_8term acrylic_psa_10term; do
  [ -s "cmp/$m.csv" ] || { echo "no cmp/$m.csv" >&2; exit 1; }
  row=$(grep "^$m " compare.txt) || { echo "no row for $m" >&2; exit 1; }
  rho=$(echo "$row" | awk '{ print $3 }')
  # the material's own rho: given (standard solid) or 1/(1 + sum g) (Prony)
  want=$(awk '/^rho *=/ { sub(/^rho *= */, ""); print; exit }' "$M/$m.ini")
  [ -n "$want" ] || want=$(awk '/^g *=/ { on = 1; sub(/^g *= */, "") } on && /^[a-z_]+ *=/ && !/^g *=/ { on = 0 }
    on { n = split($0, f, ","); for (i = 1; i <= n; i++) if (f[i] ~ /[0-9]/) s += f[i] } END { printf "%.10g", 1 / (1 + s) }' "$M/$m.ini")
  awk -v a="$rho" -v b="$want" 'BEGIN { e = a - b; if (e < 0) e = -e; exit !(e <= 1e-6 * b) }' ||
    { echo "$m: rho = $rho, its file gives $want" >&2; exit 1; }
  echo "$row" | awk '{ exit !($4 ~ /^[0-9.e+-]+$/ && $5 ~ /^-[0-9.e+-]+$/) }' ||
    { echo "$m: t_inc = $(echo "$row" | awk '{ print $4 }') not finite or Q_pulloff not a tension" >&2; exit 1; }
done
echo "ok: 3 materials, each rho that of its file"
