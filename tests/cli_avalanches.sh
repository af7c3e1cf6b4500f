#!/usr/bin/env bash
# cli_avalanches.sh: 'setae run --avalanches-out CSV' on a discrete scene (issue 20): the rows
# against the summary and the history, the size distribution's PNG beside the CSV, the keys of
# the text and JSON summaries; the refusals (missing value, a homogenized scene, bad paths: exit
# 2, one line, nothing written) and a SIGINT while the PNG is drawn (nothing left behind).
# Usage: cli_avalanches.sh SETAE SRCDIR
set -u
SETAE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SRC=$(cd "$2" && pwd)
SCENE=$SRC/tests/inputs/scene_discrete_halfspace.ini # a sphere on a half-space, 367 pillars
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
val() { echo "$out" | sed -n "s/^$1 = //p"; }

# ---- a good run
out=$("$SETAE" run "$SCENE" --out "$T/h.csv" --avalanches-out "$T/a.csv" 2>"$T/good.err")
rc=$?
[ $rc -eq 0 ] || fail "good run: exit $rc: $(cat "$T/good.err")"
[ "$(head -1 "$T/a.csv")" = "t,delta,Q_before,Q_after,size,r_min,r_max,clusters" ] ||
  fail "header: $(head -1 "$T/a.csv")"
rows=$(($(wc -l <"$T/a.csv") - 1))
[ "$rows" = "$(val detach_events)" ] || fail "$rows rows, detach_events = $(val detach_events)"
big=$(awk -F, 'NR > 1 && $5 + 0 > m { m = $5 + 0 } END { print m }' "$T/a.csv")
[ "$big" = "$(val largest_avalanche)" ] || fail "largest row $big, largest_avalanche = $(val largest_avalanche)"
# every pillar that was attached leaves once (no touch on the retraction): the sizes sum to the
# largest contact
sum=$(awk -F, 'NR > 1 { s += $5 } END { print s }' "$T/a.csv")
[ "$sum" = "$(val n_contact_max)" ] || fail "sizes sum to $sum, n_contact_max = $(val n_contact_max)"
# Q_before / Q_after are the history's first and last rows at the event's time (compared to 12
# digits: the history is written in shortest round-trip form since issue 21)
awk -F, 'NR == FNR { if (FNR > 1) { k = sprintf("%.12g", $1); if (!(k in first)) first[k] = $4; last[k] = $4 } next }
  FNR > 1 { t = sprintf("%.12g", $1); qb = sprintf("%.12g", $3); qa = sprintf("%.12g", $4)
            if (!(t in first) || sprintf("%.12g", first[t]) != qb || sprintf("%.12g", last[t]) != qa) {
              print "row " FNR ": t " t " Q " qb " -> " qa " not in the history" > "/dev/stderr"; bad = 1 } }
  END { exit bad }' "$T/h.csv" "$T/a.csv" || fail "Q_before/Q_after against the history"
[ "$(val avalanches_csv)" = "$T/a.csv" ] || fail "avalanches_csv = $(val avalanches_csv)"
if command -v gnuplot >/dev/null; then
  [ -s "$T/a.png" ] || fail "no size distribution PNG"
  [ "$(val avalanches_plot)" = "$T/a.png" ] || fail "avalanches_plot = $(val avalanches_plot)"
fi
# --format json: the same keys
out=$("$SETAE" run "$SCENE" --out "$T/h2.csv" --avalanches-out "$T/a2" --format json 2>/dev/null)
echo "$out" | grep -q "\"avalanches_csv\":\"$T/a2\"" || fail "json lacks avalanches_csv"
cmp -s "$T/a.csv" "$T/a2" || fail "the CSV of the json run differs"
if command -v gnuplot >/dev/null; then
  [ -s "$T/a2.png" ] || fail "no PNG beside a CSV without .csv (want NAME.png)"
fi
rm -f "$T"/*.csv "$T"/*.png "$T/a2" "$T/good.err"

# ---- refusals: exit 2, one line, nothing written, an old file untouched
refused() { # what, expected substring, scene, arguments...
  local what=$1 want=$2 scene=$3
  shift 3
  echo old >"$T/keep.csv"
  "$SETAE" run "$scene" --out "$T/o.csv" "$@" >"$T/r.out" 2>"$T/r.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, want 2"
  [ "$(wc -l <"$T/r.err")" -eq 1 ] || fail "$what: error is not one line: $(cat "$T/r.err")"
  grep -q -- "$want" "$T/r.err" || fail "$what: error '$(cat "$T/r.err")' lacks '$want'"
  [ ! -s "$T/r.out" ] || fail "$what: a summary printed"
  [ "$(ls "$T" | grep -v '^r\.\(out\|err\)$\|^keep\.csv$\|^dir\.png$\|^ln\.csv$')" = "" ] ||
    fail "$what: files left: $(ls "$T")"
  [ "$(cat "$T/keep.csv")" = old ] || fail "$what: keep.csv changed"
}
refused "missing value" "--avalanches-out needs a file name" "$SCENE" --avalanches-out
refused "homogenized scene" "--avalanches-out applies to discrete scenes only" \
  "$SRC/models/winkler_slp.ini" --avalanches-out "$T/a.csv"
refused "no such directory" "no/a.csv" "$SCENE" --avalanches-out "$T/no/a.csv"
refused "the scene itself" "scene_discrete_halfspace.ini" "$SCENE" --avalanches-out "$SCENE"
refused "the history itself" "o.csv" "$SCENE" --avalanches-out "$T/o.csv"
mkdir "$T/dir.png"
refused "the PNG is a directory" "dir.png" "$SCENE" --avalanches-out "$T/dir.csv"
rmdir "$T/dir.png"
ln -s "$T/keep.csv" "$T/ln.csv"
refused "a symbolic link" "ln.csv" "$SCENE" --avalanches-out "$T/ln.csv"
rm -f "$T/ln.csv"

# ---- SIGINT while the size distribution is drawn: nothing left behind
mkdir "$T/bin" "$T/o"
cat >"$T/bin/gnuplot" <<'GP'
#!/bin/sh
echo $$ >"$GP_PID"
exec sleep 60
GP
chmod +x "$T/bin/gnuplot"
if env --default-signal=INT true 2>/dev/null; then DFL=(env --default-signal=INT,TERM); else DFL=(); fi
GP_PID=$T/gp.pid PATH="$T/bin:$PATH" "${DFL[@]}" "$SETAE" run "$SCENE" --out "$T/o/h.csv" \
  --avalanches-out "$T/o/a.csv" >/dev/null 2>"$T/held.err" &
pid=$!
for k in $(seq 1 600); do
  [ -s "$T/gp.pid" ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
if [ -s "$T/gp.pid" ]; then
  kill -INT "$pid"
  wait "$pid" 2>/dev/null
  rc=$?
  [ $rc -eq 130 ] || fail "SIGINT: exit $rc, want 130 ($(cat "$T/held.err"))"
  gp=$(cat "$T/gp.pid")
  if kill -0 "$gp" 2>/dev/null; then
    fail "SIGINT: gnuplot (pid $gp) still runs"
    kill -KILL "$gp" 2>/dev/null
  fi
  left=$(cd "$T/o" && find . -mindepth 1 | tr '\n' ' ')
  [ -z "$left" ] || fail "SIGINT: left behind: $left"
else
  fail "SIGINT: gnuplot never started ($(cat "$T/held.err"))"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
fi

[ $fails -eq 0 ] && echo "cli_avalanches: all checks passed"
exit $fails
