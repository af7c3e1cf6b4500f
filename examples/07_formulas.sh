#!/usr/bin/env bash
# 07_formulas.sh: the paper's closed forms next to the converged answer. 'setae formulas' on the
# SLP scene (models/winkler_slp.ini: Section 2, exact) and on the Schapery scene
# (models/schapery_standard_solid.ini: Section 5, fast-unloading asymptotics, here outside their
# regime at eps1 = 5). Checked: every SLP row holds to rounding (rel_diff <= 1e-12); on the
# Schapery scene the exact eq. 61 holds, and no verdict is better than its measured difference
# (holds: rel_diff <= 1 %, rough: <= 10 %), read from --format json.
# Usage: SETAE=path/to/setae bash examples/07_formulas.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

"$SETAE" formulas "$SRC/models/winkler_slp.ini" >slp.txt
grep -E '^(formula|value|converged|rel_diff|verdict) ' slp.txt | paste - - - - -
awk '/^formula = / { n++ } /^verdict = / && $3 != "holds" { bad = 1 }
  /^rel_diff = / && !($3 + 0 <= 1e-12) { bad = 1 }
  END { exit !(n >= 5 && !bad) }' slp.txt || { echo "an SLP row does not hold to rounding" >&2; exit 1; }

"$SETAE" formulas "$SRC/models/schapery_standard_solid.ini" >sch.txt
grep -E '^(formula|rel_diff|predicted_error|verdict) ' sch.txt | paste - - - -
awk '/^formula = / { f = $3 } /^rel_diff = / { d = $3 + 0 } /^verdict = / {
    v = substr($0, 11)
    if (f == "61" && (v != "holds" || d > 1e-8)) bad = 1
    if ((v == "holds" && d > 1e-2) || (v == "rough" && d > 1e-1)) { print "formula " f ": " v " at rel_diff " d > "/dev/stderr"; bad = 1 } }
  END { exit bad }' sch.txt || { echo "a Schapery verdict is better than its true error" >&2; exit 1; }
if command -v jq >/dev/null; then
  "$SETAE" formulas "$SRC/models/schapery_standard_solid.ini" --format json >sch.json
  [ "$(jq '[.formulas[] | select((.verdict == "holds" and .rel_diff > 1e-2) or (.verdict == "rough" and .rel_diff > 0.1))] | length' sch.json)" = 0 ] ||
    { echo "JSON: a verdict better than its true error" >&2; exit 1; }
fi
echo "ok: Section 2 exact to rounding; no Section 5 verdict better than its true error"
