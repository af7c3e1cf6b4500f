#!/usr/bin/env bash
# cli_summary_only.sh: 'setae run --summary-only': the same summary as a run with rows, no CSV
# written, refused with --out and on a discrete scene. Usage: cli_summary_only.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

M="$SRC/models/schapery_standard_solid.ini"
(cd "$T" && "$SETAE" run "$M" --summary-only >"$T/so.txt") || fail "summary-only exit code"
[ -z "$(ls "$T" | grep -v '^so.txt$')" ] || fail "summary-only wrote a file: $(ls "$T")"
"$SETAE" run "$M" --out "$T/rows.csv" | grep -v '^csv = ' >"$T/rows.txt" || fail "run with rows"
cmp -s "$T/so.txt" "$T/rows.txt" || fail "summaries differ: $(diff "$T/so.txt" "$T/rows.txt")"
grep -q '^t_end = ' "$T/so.txt" && ! grep -q '^csv = ' "$T/so.txt" || fail "summary-only keys"
"$SETAE" run "$M" --summary-only --out "$T/x.csv" 2>"$T/err" >/dev/null
[ $? -eq 2 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && [ ! -e "$T/x.csv" ] || fail "--out refused"
"$SETAE" run "$SRC/models/discrete_flat_layer.ini" --summary-only 2>"$T/err" >/dev/null
[ $? -eq 2 ] && grep -q "homogenized engine only" "$T/err" || fail "discrete refused"

[ $fails -eq 0 ] && echo "cli summary-only: all checks passed"
exit $fails
