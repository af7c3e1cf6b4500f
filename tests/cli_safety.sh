#!/usr/bin/env bash
# cli_safety.sh: the setae program runs no shell, commits all its outputs or none, never replaces
# a special file or an input, and compare keeps every material. Usage: cli_safety.sh SETAE SRCDIR
set -u
SETAE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") # the tests change directory
SRC=$(cd "$2" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
M=$SRC/models/winkler_slp.ini
SS=$SRC/models/materials/standard_solid.ini
PD=$SRC/models/materials/pdms_8term.ini
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1
# files in a directory other than the expected ones (temporary files left behind)
only() { # dir, expected names...
  local d=$1
  shift
  local got want
  got=$(cd "$d" && ls -A | LC_ALL=C sort)
  want=$(printf '%s\n' "$@" | LC_ALL=C sort)
  [ "$got" = "$want" ] || fail "files in $d: got [$got], want [$want]"
}
oneline() { # file with stderr, what it is about
  [ "$(wc -l <"$1")" -eq 1 ] || fail "$2: stderr is not one line: $(cat "$1")"
}

# --- item 9: no shell. The default out dir comes from the scene's name.
mkdir "$T/inj"
cp "$SRC/models/schapery_winkler.ini" "$T/inj/s';touch INJECTED;'.ini"
(cd "$T/inj" && "$SETAE" compare "s';touch INJECTED;'.ini" "$SS" "$PD" >out 2>err) ||
  fail "compare of s';touch INJECTED;'.ini: exit $? ($(cat "$T/inj/err"))"
[ -z "$(find "$T" -name 'INJECTED*')" ] || fail "compare ran a shell: INJECTED was created"
D="$T/inj/compare_s';touch INJECTED;'"
[ -s "$D/standard_solid.csv" ] && [ -s "$D/pdms_8term.csv" ] || fail "inj: CSVs"
grep -qF "set output './compare_s'';touch INJECTED;''/compare.png'" "$D/compare.gp" ||
  fail "inj: the script does not quote the out dir: $(grep 'set output' "$D/compare.gp")"
grep -qF "title 's'';touch INJECTED;''.ini'" "$D/compare.gp" || fail "inj: the script's title"
if [ $have_gnuplot -eq 1 ]; then
  [ -s "$D/compare.png" ] || fail "inj: no figure ($(cat "$T/inj/err"))"
  grep -q "^figure = " "$T/inj/out" || fail "inj: no figure line"
  # the kept script runs as it is, from where compare ran, and runs nothing else either
  (cd "$T/inj" && rm -f "$D/compare.png" && gnuplot "$D/compare.gp" 2>/dev/null) &&
    [ -s "$D/compare.png" ] || fail "inj: gnuplot cannot run the kept compare.gp"
  [ -z "$(find "$T" -name 'INJECTED*')" ] || fail "gnuplot on compare.gp ran a shell"
fi
only "$D" standard_solid.csv pdms_8term.csv compare.csv compare.gp $([ $have_gnuplot -eq 1 ] && echo compare.png)

# material names with ", $, backquotes, a newline, and an out dir that gnuplot would take for a
# command ('<...') if it were not written as ./<...
mkdir "$T/names"
nl=$'\n'
for n in 'q"uote' 'd$HOME' 'b`touch BQ`' "new${nl}line" 'x;touch SEMI'; do
  cp "$SS" "$T/names/$n.ini"
done
(cd "$T/names" && "$SETAE" compare "$M" 'q"uote.ini' 'd$HOME.ini' 'b`touch BQ`.ini' "new${nl}line.ini" \
  'x;touch SEMI.ini' --out-dir '<touch LT' >out 2>err) || fail "names: exit $? ($(cat "$T/names/err"))"
D="$T/names/<touch LT"
[ -z "$(find "$T" -name 'BQ*' -o -name 'SEMI*' -o -name 'LT*')" ] || fail "names: a command ran"
for n in 'q"uote' 'd$HOME' 'b`touch BQ`' "new${nl}line" 'x;touch SEMI'; do
  [ -s "$D/$n.csv" ] || fail "names: no CSV for '$n'"
done
[ "$(wc -l <"$T/names/out")" -eq $((10 + have_gnuplot)) ] || fail "names: the table is not one line per material: $(cat "$T/names/out")"
grep -q '^new\\nline ' "$T/names/out" || fail "names: the newline is not shown as \\n"
grep -qF '"./\074touch LT/new\012line.csv"' "$D/compare.gp" || fail "names: newline name in the script"
grep -qF "'./<touch LT/b\`touch BQ\`.csv'" "$D/compare.gp" || fail "names: backquote name in the script"
if [ $have_gnuplot -eq 1 ]; then
  [ -s "$D/compare.png" ] || fail "names: no figure ($(cat "$T/names/err"))"
fi

# without gnuplot on PATH: no figure, a note, the rest as usual
PATH=/nonexistent "$SETAE" compare "$M" "$SS" --out-dir "$T/nogp" >"$T/nogp.out" 2>"$T/nogp.err" ||
  fail "no gnuplot: exit $?"
grep -q "no figure: gnuplot not found" "$T/nogp.err" || fail "no gnuplot: $(cat "$T/nogp.err")"
grep -q "^figure" "$T/nogp.out" && fail "no gnuplot: a figure line"
only "$T/nogp" standard_solid.csv compare.csv compare.gp

# --- item 10: all outputs of a run commit together, or none
echo old >"$T/keep.csv"
"$SETAE" run "$M" --out "$T/keep.csv" --pressure-at 1,2 --pressure-out "$T/nodir/p.csv" \
  >/dev/null 2>"$T/e10"
[ $? -eq 2 ] || fail "failing --pressure-out: exit code"
[ "$(cat "$T/keep.csv")" = old ] || fail "failing --pressure-out destroyed the existing --out file"
grep -q "nodir/p.csv" "$T/e10" || fail "failing --pressure-out: message $(cat "$T/e10")"
oneline "$T/e10" "failing --pressure-out"
mkfifo "$T/pfifo"
echo old >"$T/p.csv"
"$SETAE" run "$M" --out "$T/keep.csv" --pressure-at 1,2 --pressure-out "$T/pfifo" >/dev/null 2>"$T/e10b"
[ $? -eq 2 ] && [ "$(cat "$T/keep.csv")" = old ] && [ -p "$T/pfifo" ] ||
  fail "--pressure-out on a FIFO: $(cat "$T/e10b")"
"$SETAE" run "$M" --out "$T/keep.csv" --pressure-at 1,2 --pressure-out "$T/p.csv" >/dev/null ||
  fail "a good run with both outputs"
[ "$(head -1 "$T/keep.csv")" = t,delta,a,Q,phase ] && [ "$(head -1 "$T/p.csv")" = t,r,p ] ||
  fail "both outputs written"
rm -f "$T/keep.csv" "$T/p.csv" "$T/pfifo"

# compare: one target that cannot be replaced stops every other file
mkdir "$T/cmpx"
echo old >"$T/cmpx/standard_solid.csv"
mkfifo "$T/cmpx/pdms_8term.csv"
"$SETAE" compare "$M" "$SS" "$PD" --out-dir "$T/cmpx" >/dev/null 2>"$T/ecx"
[ $? -eq 2 ] || fail "compare onto a FIFO: exit code"
grep -q "pdms_8term.csv: is a FIFO" "$T/ecx" || fail "compare onto a FIFO: $(cat "$T/ecx")"
[ "$(cat "$T/cmpx/standard_solid.csv")" = old ] || fail "compare replaced a CSV though another failed"
only "$T/cmpx" standard_solid.csv pdms_8term.csv
# a failed compare leaves no directory it made
printf '[material]\nmodel = prony\ng = 1, -2\ntau = 1, 2\n' >"$T/badmat.ini"
"$SETAE" compare "$M" "$SS" "$T/badmat.ini" --out-dir "$T/cmpy" >/dev/null 2>&1
[ $? -eq 2 ] && [ ! -e "$T/cmpy" ] || fail "compare with a bad material left its directory"
echo x >"$T/notadir"
"$SETAE" compare "$M" "$SS" --out-dir "$T/notadir" >/dev/null 2>"$T/end"
[ $? -eq 2 ] && grep -q "notadir" "$T/end" || fail "--out-dir naming a file: $(cat "$T/end")"

# --- item 11: special files, PATH.tmp, output = input
mkdir "$T/sp"
cd "$T/sp" || exit 1
mkfifo fifo
echo kept >pointee
ln -s pointee link
ln -s nowhere dangling
mkdir dir
for t in fifo link dangling dir; do
  "$SETAE" run "$M" --out "$t" >/dev/null 2>"$T/e11"
  rc=$?
  [ $rc -eq 2 ] || fail "--out $t: exit $rc"
  grep -q "^setae: $t: is a" "$T/e11" || fail "--out $t: message $(cat "$T/e11")"
  oneline "$T/e11" "--out $t"
done
[ -p fifo ] && [ -L link ] && [ -L dangling ] && [ -d dir ] && [ "$(cat pointee)" = kept ] ||
  fail "a special file was replaced"
# bad outputs are refused before the run (a scene that would fail to solve shows it: exit 2, not 3)
sed 's/^p_c = .*/p_c = 1e20/' "$SRC/models/schapery_winkler.ini" >huge.ini
"$SETAE" run huge.ini --out fifo >/dev/null 2>"$T/e11"
[ $? -eq 2 ] && grep -q "fifo: is a FIFO" "$T/e11" || fail "bad --out not refused before the run: $(cat "$T/e11")"
rm -f huge.ini
# a device: never /dev/null itself (the old code, run as root, replaced it); one of our own
if mknod null c 1 3 2>/dev/null; then
  "$SETAE" run "$M" --out null >/dev/null 2>"$T/e11"
  [ $? -eq 2 ] && [ -c null ] && grep -q "character device" "$T/e11" || fail "--out device: $(cat "$T/e11")"
  rm -f null
fi
echo precious >out.csv.tmp
"$SETAE" run "$M" --out out.csv >/dev/null || fail "run beside an existing out.csv.tmp"
[ "$(cat out.csv.tmp)" = precious ] || fail "an existing PATH.tmp was clobbered"
only . fifo pointee link dangling dir out.csv.tmp out.csv
# the scene named scene.csv: its default output is itself
cp "$M" scene.csv
"$SETAE" run scene.csv >/dev/null 2>"$T/e11"
[ $? -eq 2 ] && cmp -s scene.csv "$M" && grep -q "scene.csv: is the input file" "$T/e11" ||
  fail "scene.csv overwritten by its own output: $(cat "$T/e11")"
ln scene.csv hard.csv
"$SETAE" run scene.csv --out ./hard.csv >/dev/null 2>&1
[ $? -eq 2 ] && cmp -s scene.csv "$M" || fail "--out a hard link of the scene"
cp "$M" scene.csv # each case on its own, whatever the one before did
"$SETAE" run scene.csv --out a.csv --pressure-at 1 --pressure-out ./a.csv >/dev/null 2>"$T/e11"
[ $? -eq 2 ] && grep -q "named twice" "$T/e11" && [ ! -e a.csv ] || fail "one file named twice: $(cat "$T/e11")"
# compare: a material's CSV must not replace a material or the scene
cp "$M" scene.csv
cp "$SS" mat.csv
"$SETAE" compare scene.csv mat.csv "$PD" --out-dir . >/dev/null 2>"$T/e11"
[ $? -eq 2 ] && cmp -s mat.csv "$SS" && grep -q "mat.csv: is the input file" "$T/e11" ||
  fail "compare overwrote a material file: $(cat "$T/e11")"
cd "$T" || exit 1

# --- item 16: compare keeps every material and gives each its own CSV
mkdir "$T/dup" "$T/dup/a" "$T/dup/b"
cp "$SS" "$T/dup/a/mat.ini"
cp "$PD" "$T/dup/b/mat.ini"
cp "$SS" "$T/dup/b/MAT.ini"
"$SETAE" compare "$M" "$T/dup/a/mat.ini" "$T/dup/b/mat.ini" "$T/dup/b/MAT.ini" --out-dir "$T/dup/out" \
  >"$T/dup.out" 2>"$T/dup.err" || fail "compare with equal base names: exit $?"
[ -s "$T/dup/out/mat.csv" ] && [ -s "$T/dup/out/mat-2.csv" ] && [ -s "$T/dup/out/MAT-3.csv" ] ||
  fail "equal base names: CSVs $(ls "$T/dup/out")"
cmp -s "$T/dup/out/mat.csv" "$T/dup/out/mat-2.csv" && fail "equal base names: one CSV overwrote the other"
grep -q "^mat-2 " "$T/dup.out" && grep -q "^MAT-3 " "$T/dup.out" || fail "equal base names: table $(cat "$T/dup.out")"
grep -q "b/mat.ini has the base name of .*a/mat.ini; its CSV is mat-2.csv" "$T/dup.err" ||
  fail "equal base names: no note ($(cat "$T/dup.err"))"
# more than 256 materials: all of them
args=()
for i in $(seq 1 260); do args+=("$SS"); done
PATH=/nonexistent "$SETAE" compare "$M" "${args[@]}" --out-dir "$T/many" >"$T/many.out" 2>/dev/null ||
  fail "260 materials: exit $?"
[ "$(grep -c '^standard_solid' "$T/many.out")" -eq 260 ] || fail "260 materials: $(grep -c '^standard_solid' "$T/many.out") rows"
# 260 material CSVs and compare.csv (issue 21)
[ "$(ls "$T/many" | grep -c '\.csv$')" -eq 261 ] && [ -s "$T/many/standard_solid-260.csv" ] ||
  fail "260 materials: CSVs"

[ $fails -eq 0 ] && echo "cli_safety: all checks passed"
exit $fails
