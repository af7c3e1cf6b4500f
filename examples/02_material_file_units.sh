#!/usr/bin/env bash
# 02_material_file_units.sh: a scene that takes its material from a file and names its units.
# models/fibrillar_pdms_file.ini has [units] length = mm, force = N, time = s, and
# [material] file = materials/pdms_8term.ini (resolved relative to the scene), a material file
# in Pa and s. Checked: the summary names the units, the CSV header carries them, and the
# modulus of the material file (E_inf in Pa) reaches the scene converted to N/mm^2 (1 Pa =
# 1e-6 N/mm^2); the same values in --format json.
# Usage: SETAE=path/to/setae bash examples/02_material_file_units.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

SCENE=$SRC/models/fibrillar_pdms_file.ini
"$SETAE" run "$SCENE" --out history.csv >summary.txt
grep -E '^(unit_|foundation|E_inf|k_inf|Q_pulloff|rho) ' summary.txt
val() { sed -n "s/^$1 = //p" summary.txt; }

[ "$(val unit_length)" = mm ] && [ "$(val unit_force)" = N ] && [ "$(val unit_stress)" = "N/mm^2" ] ||
  { echo "the summary does not name the scene's units" >&2; exit 1; }
[ "$(head -1 history.csv)" = "t[s],delta[mm],a[mm],Q[N],phase" ] ||
  { echo "CSV header without units: $(head -1 history.csv)" >&2; exit 1; }
# the material file's E_inf in Pa, and the scene's in N/mm^2
Epa=$(sed -n 's/^E_inf *= *//p' "$SRC/models/materials/pdms_8term.ini")
awk -v a="$(val E_inf)" -v b="$Epa" 'BEGIN { e = a * 1e6 - b; if (e < 0) e = -e; exit !(e <= 1e-12 * b) }' ||
  { echo "E_inf = $(val E_inf) N/mm^2 is not the file's $Epa Pa" >&2; exit 1; }
"$SETAE" run "$SCENE" --out history.csv --format json >summary.json
if command -v jq >/dev/null; then
  [ "$(jq -r '.unit_length + " " + (.E_inf | tostring)' summary.json)" = "mm $(val E_inf)" ] ||
    { echo "JSON differs from the text summary: $(cat summary.json)" >&2; exit 1; }
fi
echo "ok: E_inf = $Epa Pa in the material file is $(val E_inf) N/mm^2 in the scene"
