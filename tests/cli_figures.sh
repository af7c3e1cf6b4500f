#!/usr/bin/env bash
# cli_figures.sh (issue 21, figures): --plot writes the format its extension names (.png, .pdf,
# .svg: checked by their magic bytes); any other extension is refused before any run (one line,
# exit 2, nothing written); a 2-D sweep map with failed points says "partial" in its title and
# marks them; the axis labels carry the units of a scene with [units]; the fit's title gives the
# estimate +- se; more than 6 pillar snapshots give the pages NAME-1.png, NAME-2.png (and no
# NAME.png). The scripts are read through SETAE_FIGURE_SCRIPT (a copy of the last one drawn).
# The parts that draw are skipped, with a message, where gnuplot is missing.
# Usage: cli_figures.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
M=$SRC/models
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# a scene with [units]
{ printf '[units]\nlength = mm\nforce = N\ntime = s\n'; cat "$M/winkler_slp.ini"; } >"$T/u.ini"

# bad extensions: refused before any run, one line naming the option and the file, exit 2,
# nothing written
refused() { # what, file that must not exist, command...
  local what=$1 out=$2
  shift 2
  "$@" >"$T/bad.out" 2>"$T/bad.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, want 2"
  [ "$(wc -l <"$T/bad.err")" -eq 1 ] || fail "$what: not one line: $(cat "$T/bad.err")"
  grep -q -- "--plot .*map.jpg\|--plot .*fit.gif\|--plot .*mat.eps" "$T/bad.err" &&
    grep -q "\.png, \.pdf or \.svg" "$T/bad.err" || fail "$what: message: $(cat "$T/bad.err")"
  [ -s "$T/bad.out" ] && fail "$what: output on stdout"
  [ -e "$out" ] && fail "$what: $out written"
  [ "$(ls "$T" | grep -c 'tmp-')" -eq 0 ] || fail "$what: a temporary file left"
}
refused "sweep --plot map.jpg" "$T/bad.csv" \
  "$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01,0.02 --out "$T/bad.csv" --plot "$T/map.jpg"
"$SETAE" run "$M/schapery_standard_solid.ini" --rtol 1e-9 --out "$T/run.csv" >/dev/null 2>&1 ||
  fail "run for the fit data"
awk -F, 'NR > 1 && $1 > 20.0001 && $1 > last { print $1 "," $4; last = $1 }
  BEGIN { print "t,Q" }' "$T/run.csv" >"$T/q.csv"
refused "fit --plot fit.gif" "$T/bad_fitted.ini" \
  "$SETAE" fit "$M/schapery_standard_solid.ini" "$T/q.csv" --vary adhesion.p_c --start 0.08 \
  --plot "$T/fit.gif" --out "$T/bad_fitted.ini"
refused "material fit --plot mat.eps" "$T/bad_mat.ini" \
  "$SETAE" material fit "$M/materials/dma_example.csv" --out "$T/bad_mat.ini" --plot "$T/mat.eps"
[ -e "$T/map.jpg" ] || [ -e "$T/fit.gif" ] || [ -e "$T/mat.eps" ] && fail "a refused figure exists"

if ! command -v gnuplot >/dev/null 2>&1; then
  echo "cli_figures: gnuplot not found on PATH: only the refusals were checked"
  [ $fails -eq 0 ] && exit 0 || exit 1
fi

magic() { # file, format
  case $2 in
  png) [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ;;
  pdf) [ "$(head -c 5 "$1")" = "%PDF-" ] ;;
  svg) head -c 5 "$1" | grep -q '^<?xml\|^<svg' ;;
  esac
}

# each extension: the file has that format's magic bytes (a 1-D sweep, the material fit)
for ext in png pdf svg; do
  "$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01:0.04:3:log --out "$T/one_$ext.csv" \
    --plot "$T/one.$ext" >/dev/null 2>"$T/err" || fail "1-D sweep .$ext: $(cat "$T/err")"
  magic "$T/one.$ext" $ext || fail "sweep --plot one.$ext: not a $ext file ($(head -c 16 "$T/one.$ext" | od -c | head -1))"
  "$SETAE" material fit "$M/materials/dma_example.csv" --out "$T/mat_$ext.ini" \
    --plot "$T/mat.$ext" >/dev/null 2>"$T/err" || fail "material fit .$ext: $(cat "$T/err")"
  magic "$T/mat.$ext" $ext || fail "material fit --plot mat.$ext: not a $ext file"
done
# a .PDF in capitals is a PDF too
"$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01,0.02 --out "$T/cap.csv" --plot "$T/cap.PDF" \
  >/dev/null 2>&1 && magic "$T/cap.PDF" pdf || fail "--plot cap.PDF: not a PDF"

# a 2-D map with failed points (t_hold = 1e-70 fails): "partial" in its title with the counts,
# the failed points in the key, one cell per point (boxes), the viridis palette, labelled
# contours, and the axes in the scene's units
SETAE_FIGURE_SCRIPT=$T/map.gp "$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01:0.04:3:log \
  --vary protocol.t_hold=5,1e-70,10 --out "$T/map.csv" --plot "$T/map.png" --threads 2 \
  >/dev/null 2>"$T/err" || fail "2-D sweep: $(cat "$T/err")"
magic "$T/map.png" png || fail "2-D map: not a PNG"
grep -q "^set title 'Q_pulloff: partial map, 3 of 9 points without a value (3 failed, 0 missing)'" \
  "$T/map.gp" || fail "partial map title: $(grep '^set title' "$T/map.gp")"
grep -q "title 'failed point'" "$T/map.gp" || fail "failed points not in the key"
grep -q "with boxxyerror lc palette" "$T/map.gp" || fail "map: not one cell per point"
grep -q "^set palette defined (0 '#440154'" "$T/map.gp" || fail "map: not the viridis palette"
grep -q "with labels" "$T/map.gp" || fail "map: contours not labelled"
grep -q "^set xlabel 'protocol.V \[mm/s\]'" "$T/map.gp" || fail "map x label: $(grep xlabel "$T/map.gp")"
grep -q "^set ylabel 'protocol.t_hold \[s\]'" "$T/map.gp" || fail "map y label: $(grep ylabel "$T/map.gp")"
grep -q "^set cblabel 'Q_pulloff \[N\]'" "$T/map.gp" || fail "map colour label"
grep -q "^set key below" "$T/map.gp" || fail "map: the key is not below the data"
# a complete map does not say partial
SETAE_FIGURE_SCRIPT=$T/full.gp "$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01,0.02 \
  --vary protocol.t_hold=5,10 --out "$T/full.csv" --plot "$T/full.png" >/dev/null 2>&1
grep -q "^set title 'Q_pulloff: 4 points'" "$T/full.gp" || fail "full map title: $(grep '^set title' "$T/full.gp")"

# the 1-D figure: units on both axes, margins (offsets), the key below
SETAE_FIGURE_SCRIPT=$T/one.gp "$SETAE" sweep "$T/u.ini" --vary protocol.V=0.01:0.04:3:log \
  --out "$T/one2.csv" --plot "$T/one2.png" >/dev/null 2>&1
grep -q "^set ylabel 'Q_pulloff \[N\]'" "$T/one.gp" && grep -q "^set ylabel 't_inc \[s\]'" "$T/one.gp" ||
  fail "1-D y labels: $(grep ylabel "$T/one.gp" | tr '\n' ' ')"
grep -q "^set offsets graph" "$T/one.gp" || fail "1-D: no margins"

# the fit: the estimate +- se in the title, the axes in the scene's units
{ printf '[units]\nlength = mm\nforce = N\ntime = s\n'; cat "$M/schapery_standard_solid.ini"; } >"$T/f.ini"
SETAE_FIGURE_SCRIPT=$T/fit.gp "$SETAE" fit "$T/f.ini" "$T/q.csv" --vary adhesion.p_c --start 0.08 \
  --plot "$T/fit.svg" >"$T/fit.out" 2>"$T/err" || fail "fit: $(cat "$T/err")"
magic "$T/fit.svg" svg || fail "fit --plot fit.svg: not an SVG"
grep -q "title 'adhesion.p_c \[N/mm^2\] = 0.0280[0-9]* +- [0-9.e+-]*[;']" "$T/fit.gp" ||
  fail "fit title: $(grep 'multiplot' "$T/fit.gp")"
grep -q "^set xlabel 't \[s\]'" "$T/fit.gp" && grep -q "^set ylabel 'Q \[N\]'" "$T/fit.gp" ||
  fail "fit labels: $(grep label "$T/fit.gp" | tr '\n' ' ')"
grep -q "^set key outside" "$T/fit.gp" || fail "fit: the key is not outside the data"
# the material fit: E_inf and rho with their standard errors
SETAE_FIGURE_SCRIPT=$T/mat.gp "$SETAE" material fit "$M/materials/dma_example.csv" \
  --out "$T/mat2.ini" --plot "$T/mat2.png" >/dev/null 2>&1
grep -q "E_inf = [0-9.e+]* +- [0-9.e+-]* Pa, rho = E_inf/E_0 = [0-9.e+-]* +- " "$T/mat.gp" ||
  fail "material fit title: $(grep multiplot "$T/mat.gp")"

# compare's chart: margins and the key below (its script is kept as compare.gp)
"$SETAE" compare "$T/u.ini" "$M/materials/standard_solid.ini" --out-dir "$T/cmp" >/dev/null 2>&1 ||
  fail "compare"
grep -q "^set key below" "$T/cmp/compare.gp" && grep -q "^set offsets graph" "$T/cmp/compare.gp" ||
  fail "compare chart: key or margins"

# more than 6 pillar snapshots: pages p-1.png (6 panels) and p-2.png (2), no p.png, said on stderr
# and in the summary; the panels' times in the scene's unit
{ printf '[units]\nlength = um\nforce = uN\ntime = s\n'; cat "$M/discrete_flat_layer.ini"; } >"$T/d.ini"
out=$("$SETAE" run "$T/d.ini" --out "$T/d.csv" --pillars-at 0.5,1,1.5,2,2.5,3,3.5,4 \
  --pillars-out "$T/p.csv" 2>"$T/err") || fail "discrete run: $(cat "$T/err")"
magic "$T/p-1.png" png && magic "$T/p-2.png" png || fail "pillar pages p-1.png, p-2.png: $(ls "$T")"
[ -e "$T/p.png" ] && fail "p.png written beside the pages"
[ -e "$T/p-3.png" ] && fail "a third page"
echo "$out" | grep -qx "pillars_map = $T/p-1.png,$T/p-2.png" || fail "summary: $(echo "$out" | grep pillars_map)"
grep -q "8 snapshots: the pillar force map is in 2 pages of at most 6 panels" "$T/err" ||
  fail "no note on stderr: $(cat "$T/err")"
# 6 or fewer: one map, p6.png
out=$("$SETAE" run "$T/d.ini" --out "$T/d6.csv" --pillars-at 0.5,1,1.5 --pillars-out "$T/p6.csv" 2>/dev/null)
magic "$T/p6.png" png || fail "3 snapshots: no p6.png"
[ -e "$T/p6-1.png" ] && fail "3 snapshots: pages"

[ $fails -eq 0 ] && echo "cli_figures: all checks passed"
[ $fails -eq 0 ]
