#!/usr/bin/env bash
# cli_discrete.sh: 'setae run' on a discrete pillar array: the time history, the summary keys, the
# pillar snapshots and their force map, and the one-line refusals (exit 2, nothing written).
# Usage: cli_discrete.sh SETAE SRCDIR
set -u
SETAE=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") # absolute: one check runs in another dir
SRC=$(cd "$2" && pwd)
SCENE=$SRC/tests/inputs/scene_discrete_slp.ini # 177 pillars, 51 output times
N=177
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
# key = value of the summary in $out
val() { echo "$out" | sed -n "s/^$1 = //p"; }

# ---- a good run with snapshots at three times
out=$("$SETAE" run "$SCENE" --out "$T/h.csv" --pillars-at 0.5,2.5,3.5 --pillars-out "$T/p.csv" \
  2>"$T/good.err")
rc=$?
[ $rc -eq 0 ] || fail "good run: exit $rc: $(cat "$T/good.err")"
[ "$(head -1 "$T/h.csv")" = "t,delta,a,Q,n_attached,phase" ] || fail "history header: $(head -1 "$T/h.csv")"
rows=$(($(wc -l <"$T/h.csv") - 1))
# 51 output times plus the event rows; every row has 6 fields (the phase last), t never decreases, and the last
# row is at t_last
[ "$rows" -ge 51 ] || fail "history rows: $rows, want >= 51"
# issue 21: the phase column: a step and a hold ("hold"), the retraction ("unloading"), and the row
# at full detachment "detached" (the last); a cyclic train repeats loading, hold, unloading
"$SETAE" run "$SRC/models/discrete_sphere_halfspace.ini" -o "$T/ph.csv" >/dev/null || fail "run for phases"
[ "$(tail -1 "$T/ph.csv" | cut -d, -f6)" = detached ] || fail "last row: $(tail -1 "$T/ph.csv")"
[ "$(cut -d, -f6 "$T/ph.csv" | sed 1d | uniq | tr '\n' ' ')" = "hold unloading detached " ] ||
  fail "phases: $(cut -d, -f6 "$T/ph.csv" | sed 1d | uniq | tr '\n' ' ')"
"$SETAE" run "$SRC/models/discrete_cyclic.ini" -o "$T/cy.csv" >"$T/cy.out" || fail "run cyclic"
grep -qx "protocol = cyclic" "$T/cy.out" || fail "cyclic summary: $(grep '^protocol' "$T/cy.out")"
rm -f "$T/cy.out"
[ "$(cut -d, -f6 "$T/cy.csv" | sed 1d | uniq | head -4 | tr '\n' ' ')" = "loading hold unloading detached " ] ||
  fail "cyclic phases: $(cut -d, -f6 "$T/cy.csv" | sed 1d | uniq | head -6 | tr '\n' ' ')"

awk -F, 'NR > 1 && (NF != 6 || $1 + 0 < prev) { bad = 1 } NR > 1 { prev = $1 + 0 }
         END { exit bad }' "$T/h.csv" || fail "history rows malformed or out of order"
last_t=$(tail -1 "$T/h.csv" | cut -d, -f1)
awk -v a="$last_t" -v b="$(val t_last)" 'BEGIN { exit !(a == b && a > 0) }' ||
  fail "last row at t = $last_t, t_last = $(val t_last)"
grep -q ',nan,\|inf' "$T/h.csv" && fail "non-finite values in a displacement-controlled history"
for k in foundation E_inf spacing lattice backing punch R rho control protocol law dl_max eps0 \
  eps1 t_m delta_m Q_m incubation t_inc delta_inc Q_inc t_pulloff Q_pulloff delta_pulloff \
  t_end delta_end detached force_jump t_jump Q_jump end t_last rtol n_pillars radius \
  radius_auto r_touch_max patch_limited n_contact_max touch_events detach_events largest_avalanche method \
  linalg unknowns steps residual_evals nonlin_iters err_test_fails nonlin_conv_fails \
  root_evals restarts lin_solves krylov_iters products; do
  echo "$out" | grep -q "^$k = " || fail "summary key $k missing"
done
[ "$(val foundation)" = discrete ] || fail "foundation = $(val foundation)"
[ "$(val n_pillars)" = "$N" ] || fail "n_pillars = $(val n_pillars), want $N"
[ "$(val radius_auto)" = 0 ] || fail "radius_auto = $(val radius_auto) for a given radius"
[ "$(val method)" = reduced ] && [ "$(val linalg)" = dense ] || fail "method/linalg: $(val method)/$(val linalg)"
[ "$(val detached)" = yes ] && [ "$(val force_jump)" = no ] && [ "$(val t_jump)" = nan ] ||
  fail "detached/force_jump/t_jump: $(val detached)/$(val force_jump)/$(val t_jump)"
# every number of the summary is finite: nan only where it does not apply, never inf
echo "$out" | grep -qi "= -\?inf" && fail "an infinite value in the summary"
for k in t_m Q_m t_inc Q_inc t_pulloff Q_pulloff t_end t_last radius; do
  [ "$(val $k)" != nan ] || fail "$k = nan where it applies"
done
[ "$(val pillars_csv)" = "$T/p.csv" ] || fail "pillars_csv = $(val pillars_csv)"

# the snapshots: N rows at each of the three times, in order, with the state names
[ "$(head -1 "$T/p.csv")" = "t,x,y,P,delta,state,strength" ] || fail "pillar header: $(head -1 "$T/p.csv")"
[ "$(($(wc -l <"$T/p.csv") - 1))" -eq $((3 * N)) ] || fail "pillar rows: $(wc -l <"$T/p.csv")"
for t in 0.5 2.5 3.5; do
  [ "$(awk -F, -v t=$t 'NR > 1 && $1 == t' "$T/p.csv" | wc -l)" -eq $N ] || fail "pillar rows at t = $t"
done
awk -F, 'NR > 1 && (NF != 7 || $6 !~ /^(free|attached|detached)$/) { bad = 1 } END { exit bad }' \
  "$T/p.csv" || fail "pillar rows malformed"
awk -F, 'NR > 1 && $1 == 0.5 && $6 == "attached" { n++ } END { exit !(n > 0) }' "$T/p.csv" ||
  fail "no attached pillar at t = 0.5"

# the force map beside it: a PNG (magic bytes), where gnuplot is installed
if command -v gnuplot >/dev/null 2>&1; then
  [ "$(val pillars_map)" = "$T/p.png" ] || fail "pillars_map = $(val pillars_map)"
  [ "$(head -c 8 "$T/p.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    fail "p.png is not a PNG"
else
  [ ! -e "$T/p.png" ] && grep -q "no pillar force map" "$T/good.err" || fail "no gnuplot: map or message wrong"
fi
ls "$T" | grep -q 'tmp\|old-' && fail "temporary files left: $(ls "$T")"
# without gnuplot: the CSVs, one line saying there is no map, no PNG, exit 0
out=$(env PATH=/nonexistent "$SETAE" run "$SCENE" --out "$T/ng.csv" --pillars-at 1 \
  --pillars-out "$T/ng_p.csv" 2>"$T/ng.err") || fail "run without gnuplot failed"
[ -s "$T/ng_p.csv" ] && [ ! -e "$T/ng_p.png" ] && [ "$(val pillars_map)" = "" ] &&
  [ "$(cat "$T/ng.err")" = "setae run: no pillar force map: gnuplot not found on PATH" ] ||
  fail "without gnuplot: $(cat "$T/ng.err")"
rm -f "$T/ng.err"

[ "$(val patch_limited)" = 0 ] || fail "patch_limited = $(val patch_limited): the test scene's patch is too small"
# --linalg fft, --method ida and --method recurrence pass through to the engine
out=$("$SETAE" run "$SCENE" --out "$T/fft.csv" --linalg fft --method ida 2>/dev/null) || fail "fft run"
[ "$(val linalg)" = fft ] && [ "$(val method)" = ida ] || fail "--linalg fft: linalg = $(val linalg)"
out=$("$SETAE" run "$SCENE" --out "$T/rec.csv" --method recurrence 2>"$T/rec.err") ||
  fail "recurrence run: $(cat "$T/rec.err")"
[ "$(val method)" = recurrence ] || fail "--method recurrence: method = $(val method)"
rm -f "$T/rec.err"
# issue 18, item 4: the recurrence prints the step it used, never a tolerance it did not use
printf '%s\n' "$out" | grep -q '^rtol = ' && fail "recurrence printed an rtol it does not use"
[ "$(val steps_per_scale)" = 20 ] || fail "recurrence steps_per_scale = $(val steps_per_scale)"
dt20=$(val dt)
out=$("$SETAE" run "$SCENE" --out "$T/rec.csv" --method recurrence --steps-per-scale 80 2>/dev/null) ||
  fail "recurrence run at --steps-per-scale 80"
[ "$(val steps_per_scale)" = 80 ] || fail "--steps-per-scale 80: steps_per_scale = $(val steps_per_scale)"
awk -v a="$dt20" -v b="$(val dt)" 'BEGIN { r = a / b; exit !(r > 3.999999 && r < 4.000001) }' ||
  fail "--steps-per-scale 80: dt = $(val dt), want dt(20)/4 = $dt20/4"
out=$("$SETAE" run "$SCENE" --out "$T/rec.csv" --method ida 2>/dev/null) || fail "ida run"
[ -n "$(val rtol)" ] && [ -z "$(val steps_per_scale)" ] && [ -z "$(val dt)" ] ||
  fail "ida run: rtol = '$(val rtol)', steps_per_scale = '$(val steps_per_scale)'"
# --fft-threads 2 on the FFT path: the same events and the pull-off to the solves' accuracy
o1=$("$SETAE" run "$SCENE" --out "$T/f1.csv" --linalg fft 2>/dev/null) || fail "fft run, 1 thread"
o2=$("$SETAE" run "$SCENE" --out "$T/f2.csv" --linalg fft --fft-threads 2 2>/dev/null) ||
  fail "fft run, --fft-threads 2"
k1=$(printf '%s\n' "$o1" | sed -n 's/^Q_pulloff = //p'); k2=$(printf '%s\n' "$o2" | sed -n 's/^Q_pulloff = //p')
e1=$(printf '%s\n' "$o1" | sed -n 's/^detach_events = //p'); e2=$(printf '%s\n' "$o2" | sed -n 's/^detach_events = //p')
awk -v a="$k1" -v b="$k2" 'BEGIN { d = a - b; if (d < 0) d = -d; m = a < 0 ? -a : a;
  exit !(a != "" && d <= 1e-9 * m) }' || fail "--fft-threads 2: Q_pulloff $k2 against $k1"
[ -n "$e1" ] && [ "$e1" = "$e2" ] || fail "--fft-threads 2: detach_events $e2 against $e1"
rm -f "$T/f1.csv" "$T/f2.csv"
# --fft-wisdom FILE: written after a run (FFTW's text), read by the next; runs with the same
# wisdom make the same plans, so their histories are byte-identical
"$SETAE" run "$SCENE" --out "$T/w1.csv" --linalg fft --fft-wisdom "$T/w.wis" >/dev/null 2>&1 ||
  fail "fft run writing --fft-wisdom"
head -c 10 "$T/w.wis" | grep -q '^(fftw-3' || fail "--fft-wisdom: $T/w.wis is not FFTW wisdom"
"$SETAE" run "$SCENE" --out "$T/w2.csv" --linalg fft --fft-wisdom "$T/w.wis" >/dev/null 2>&1 ||
  fail "fft run reading --fft-wisdom"
"$SETAE" run "$SCENE" --out "$T/w3.csv" --linalg fft --fft-wisdom "$T/w.wis" >/dev/null 2>&1 ||
  fail "fft run reading --fft-wisdom again"
cmp -s "$T/w2.csv" "$T/w3.csv" || fail "--fft-wisdom: two runs with the same wisdom differ"
rm -f "$T/w1.csv" "$T/w2.csv" "$T/w3.csv" "$T/w.wis"
# the default history name: the scene's base name .csv in the current directory
(cd "$T" && "$SETAE" run "$SCENE" >/dev/null 2>&1) && [ -s "$T/scene_discrete_slp.csv" ] ||
  fail "default CSV name"
rm -f "$T"/*.csv "$T"/*.png "$T/good.err"

# ---- refusals: exit 2, one line naming the problem, nothing written, an old file untouched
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
  [ "$(ls "$T" | grep -v '^r\.\(out\|err\)$\|^keep\.csv$\|\.ini$')" = "" ] ||
    fail "$what: files left: $(ls "$T")"
  [ "$(cat "$T/keep.csv")" = old ] || fail "$what: keep.csv changed"
}
P=(--pillars-out "$T/p.csv")
refused "pillars-at alone" "--pillars-at and --pillars-out go together" "$SCENE" --pillars-at 1
refused "pillars-out alone" "--pillars-at and --pillars-out go together" "$SCENE" "${P[@]}"
refused "pillars-at order" "--pillars-at: .*smaller than the time before it" "$SCENE" \
  --pillars-at 2,1 "${P[@]}"
refused "pillars-at negative" "--pillars-at: .*time 1 is '-1' (negative)" "$SCENE" --pillars-at -1 "${P[@]}"
refused "pillars-at hex" "--pillars-at: .*time 2 is '0x1'" "$SCENE" --pillars-at 1,0x1 "${P[@]}"
refused "method value" "--method: expected 'ida', 'recurrence', 'reduced' or 'auto', got 'rk4'" "$SCENE" --method rk4
refused "method missing" "--method needs a value" "$SCENE" --method
refused "rtol with the recurrence" "--rtol does not apply to --method recurrence" "$SCENE" \
  --method recurrence --rtol 1e-14
refused "rtol with the recurrence, either order" "--rtol does not apply to --method recurrence" \
  "$SCENE" --rtol 1e-3 --method recurrence
refused "steps-per-scale with ida" "--steps-per-scale sets the step of --method recurrence only" \
  "$SCENE" --steps-per-scale 40
refused "steps-per-scale value" "--steps-per-scale: expected one number in \[1, 1e9\], got '0.5'" \
  "$SCENE" --method recurrence --steps-per-scale 0.5
refused "steps-per-scale missing" "--steps-per-scale needs a value" "$SCENE" --method recurrence \
  --steps-per-scale
refused "fft-threads value" "--fft-threads: expected a whole number from 1 to 64, got '2.5'" \
  "$SCENE" --fft-threads 2.5
refused "fft-threads range" "--fft-threads: expected a whole number from 1 to 64, got '65'" \
  "$SCENE" --fft-threads 65
refused "fft-threads missing" "--fft-threads: expected a whole number from 1 to 64, got '' (no value)" \
  "$SCENE" --fft-threads
refused "fft-threads on homogenized" "--fft-threads applies to discrete scenes only" \
  "$SRC/models/winkler_slp.ini" --fft-threads 2
echo "not wisdom" >"$T/bad.wis.ini"
refused "fft-wisdom not wisdom" "--fft-wisdom .*bad.wis.ini: not FFTW wisdom" "$SCENE" \
  --fft-wisdom "$T/bad.wis.ini"
[ "$(cat "$T/bad.wis.ini")" = "not wisdom" ] || fail "a refused wisdom file was changed"
rm -f "$T/bad.wis.ini"
refused "fft-wisdom missing" "--fft-wisdom needs a file name" "$SCENE" --fft-wisdom
refused "linalg value" "--linalg: expected 'dense', 'fft' or 'auto', got 'sparse'" "$SCENE" --linalg sparse
refused "pressure on discrete" "--pressure-at applies to the homogenized engine only.*discrete" \
  "$SCENE" --pressure-at 1 --pressure-out "$T/pr.csv"
refused "pressure-points on discrete" "--pressure-points applies to the homogenized engine only" \
  "$SCENE" --pressure-points 5
HOM=$SRC/models/winkler_slp.ini
refused "method on homogenized" "--method applies to discrete scenes only" "$HOM" --method ida
refused "linalg on homogenized" "--linalg applies to discrete scenes only" "$HOM" --linalg fft
refused "pillars on homogenized" "--pillars-at applies to discrete scenes only" "$HOM" \
  --pillars-at 1 "${P[@]}"
refused "scene is the output" "scene_discrete_slp.ini" "$SCENE" --pillars-at 1 --pillars-out "$SCENE"
refused "map is the history" "o.png" "$SCENE" --out "$T/o.png" --pillars-at 1 --pillars-out "$T/o.csv"
# a scene that no pillar touches (the sphere's apex over the centre of a cell, approach below the
# nearest tip): the engine's message, exit 2
sed -e 's/^R = 5/R = 5\nx0 = 0.01\ny0 = 0.01/' -e 's/^delta_max = .*/delta_max = 0.00001/' \
  -e 's/^n = 51/n = 51\nt_stop = 10/' "$SCENE" >"$T/untouched.ini"
refused "no pillar touches" "no pillar touches the punch" "$T/untouched.ini"
# the engine's refusal of a scene (a flat punch that covers no pillar)
sed -e 's/^shape = sphere/shape = flat/' -e 's/^R = 5/radius_p = 0.005\nx0 = 0.01\ny0 = 0.01/' \
  "$SCENE" >"$T/uncovered.ini"
refused "no pillar under the punch" "no pillar lies under the punch" "$T/uncovered.ini"

[ $fails -eq 0 ] && echo "cli_discrete: all checks passed"
exit $fails
