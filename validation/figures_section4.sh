#!/usr/bin/env bash
# Section 4 of Argatov & Papangelo (homogenized fibrillar surface): force- and displacement-
# controlled loading (eqs. 27-36), non-adhesive unloading (eqs. 40-47) and the Fig. 9 radius
# history.
#
#   validation/figures_section4.sh [BUILD_DIR]      (default BUILD_DIR: <repo>/build)
#
# Runs BUILD_DIR/setae on models/fibrillar_{force_creep,force_slp,step,ramp,force_table}.ini into
# validation/out/sec4/ (scratch, ignored by git), evaluates the closed forms of the paper at
# sampled output rows with awk, writes the deviations to out/sec4/checks.csv, and renders
# validation/fig/sec4_*.png with validation/section4.gp.
# Progress goes to stderr; any failed run or check makes the script exit nonzero.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=${1:-$root/build}
[[ -d $build ]] && build=$(cd "$build" && pwd) # absolute: the script cd's to the repo root
setae=$build/setae
out=$here/out/sec4
fig=$here/fig

log() { printf 'figures_section4.sh: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

[[ -x $setae ]] || die "no executable $setae (build first: cmake -S . -B build && cmake --build build -j2)"
command -v gnuplot >/dev/null || die "gnuplot not found"
if gnuplot -e 'set terminal' 2>&1 | grep -qw pngcairo; then term=pngcairo; else term=png; fi
log "setae: $setae; gnuplot terminal: $term"

rm -rf "$out"
mkdir -p "$out/scenes" "$fig"
[[ -e $here/out/.gitignore ]] || printf '*\n' >"$here/out/.gitignore" # scratch stays out of git

# key VALUE from a 'key = value' summary file
get() { awk -F' = ' -v k="$1" '$1 == k { print $2; found = 1 } END { exit !found }' "$2" ||
  die "key '$1' missing in $2"; }

# set_key INI SECTION KEY VALUE > NEW_INI: replace (or add) KEY in [SECTION]
set_key() {
  awk -v want="$2" -v key="$3" -v val="$4" '
    function flush() { if (sec == want && !done) { print key " = " val; done = 1 } }
    /^[ \t]*\[/ { flush(); sec = $0; gsub(/[][ \t]/, "", sec) }
    sec == want && $1 == key && $2 == "=" { if (!done) print key " = " val; done = 1; next }
    { print }
    END { flush(); if (!done) { print "[" want "]"; print key " = " val } }' "$1"
}

# run INI OUT_CSV OUT_SUMMARY [EXTRA ARGS]
run() {
  local ini=$1 csv=$2 sum=$3 rc=0
  shift 3
  "$setae" run "$ini" --out "$csv" "$@" >"$sum" || rc=$?
  ((rc == 0)) || die "setae run $ini failed (exit $rc)"
}

# Scene NAME: a run of models/NAME.ini (its summary is the reference), then a rerun from a copy
# that differs only in [output] n, chosen so that ~500 rows fall in the unloading stage
# (t_m, t_end); the summary values must not change. Also writes NAME.dat (space separated,
# t delta a Q), with two rows at t = -1 and t = 0- (all zero) before a step at 0+.
scene() {
  local name=$1 ini=models/$1.ini n key
  shift
  log "run $name"
  run "$ini" "$out/$name.coarse.csv" "$out/$name.coarse.summary"
  n=$(awk -v te="$(get t_end "$out/$name.coarse.summary")" -v tl="$(get t_last "$out/$name.coarse.summary")" \
    -v tm="$(get t_m "$out/$name.coarse.summary")" \
    'BEGIN { n = int(500 * tl / (te - tm)) + 1; if (n < 601) n = 601; print n }')
  set_key "$ini" output n "$n" >"$out/scenes/$name.dense.ini"
  run "$out/scenes/$name.dense.ini" "$out/$name.csv" "$out/$name.summary" "$@"
  for key in c0bar k_inf delta_max Q_max t_m delta_m a_m Q_m t_inc t_pulloff Q_pulloff t_end delta_end; do
    [[ $(get "$key" "$out/$name.coarse.summary") == "$(get "$key" "$out/$name.summary")" ]] ||
      log "warning: $name: $key differs between n = 601 and n = $n runs"
  done
  rm -f "$out/$name.coarse.csv"
  awk -F, 'NR == 1 { print "# t delta a Q"; next }
    NR == 2 && $1 == 0 && $3 > 0 { print "-1 0 0 0"; print "0 0 0 0" }
    { printf "%s %s %s %s\n", $1, ($2 == "nan" ? "NaN" : $2), $3, $4 }' "$out/$name.csv" >"$out/$name.dat"
}

# Table points of a scene as "t:v t:v ..."
table_points() { sed -n 's/^[ \t]*points[ \t]*=[ \t]*//p' "$1" | sed 's/[ \t]*#.*//; s/,/ /g'; }

# Closed forms of the standard solid (rho, T = tau_R): Psi(t) = 1 + c exp(-t/T), c = (1-rho)/rho,
# Phi(t) = 1 - (1-rho) exp(-rho t/T), and their integrals over [al, be] against 1 or A + B s.
sls_awk='
  function abs(x) { return x < 0 ? -x : x }
  function Psi(t) { return 1 + (1 - rho) / rho * exp(-t / T) }
  function Phi(t) { return 1 - (1 - rho) * exp(-rho * t / T) }
  function G(t, al, be) { # int_al^be Psi(t - s) ds
    return be <= al ? 0 : (be - al) + (1 - rho) / rho * T * (exp(-(t - be) / T) - exp(-(t - al) / T)) }
  function F(t, al, be) { # int_al^be Phi(t - s) ds
    return be <= al ? 0 : (be - al) - (1 - rho) * T / rho * (exp(-rho * (t - be) / T) - exp(-rho * (t - al) / T)) }
  function GL(t, al, be, A, B) { # int_al^be Psi(t - s) (A + B s) ds
    if (be <= al) return 0
    return A * (be - al) + B * (be * be - al * al) / 2 + (1 - rho) / rho * T * \
      (exp(-(t - be) / T) * (A + B * be - B * T) - exp(-(t - al) / T) * (A + B * al - B * T)) }
  function min(x, y) { return x < y ? x : y }
  function max(x, y) { return x > y ? x : y }
  function table(s,  i, m, kv) { m = split(s, kv, " ")
    for (i = 1; i <= m; i++) { split(kv[i], tv, ":"); tk[i] = tv[1] + 0; vk[i] = tv[2] + 0 }
    return m }
  function sample(t) { # true at t = 0 and at the first row at or after each multiple of dt
    if (t < nxt - 1e-9 * dt) return 0
    while (nxt <= t + 1e-9 * dt) nxt += dt
    return 1 }
  function stat(x, ref, w) { # deviation x - ref; w = 1: a plotted point
    if (abs(x - ref) > eall) eall = abs(x - ref)
    if (abs(ref) > mall) mall = abs(ref)
    nall++
    if (!w) return
    if (abs(x - ref) > epts) epts = abs(x - ref)
    if (abs(ref) > mpts) mpts = abs(ref)
    npts++ }
  function report(name, qty, unit) { # relative: max |x - ref| over max |ref| of the same rows
    printf "%s,%s,%d,%.3g,%.3g,%d,%.3g,%.3g,%s\n", name, qty, npts, epts, (mpts ? epts / mpts : 0), nall, eall,
      (mall ? eall / mall : 0), unit >> checks
    npts = epts = mpts = nall = eall = mall = 0 }'

# awk -v options with the material/foundation constants of summary $1
consts() {
  local s=$1
  printf -- '-v rho=%s -v T=%s -v R=%s -v E=%s -v cb=%s -v tm=%s' "$(get rho "$s")" "$(get tau_R "$s")" \
    "$(get R "$s")" "$(get E_inf "$s")" "$(get c0bar "$s")" "$(get t_m "$s")"
}

cd "$root"
checks=$out/checks.csv
echo "check,quantity,plotted_points,max_abs_dev_plotted,max_abs_dev_over_max_ref_plotted,all_rows,max_abs_dev_all,max_abs_dev_over_max_ref_all,unit" \
  >"$checks"

ptimes_load="1 2 4 10 20"
ptimes_unload="20.5 21 22 24 26 27"
scene fibrillar_force_creep
scene fibrillar_force_slp
scene fibrillar_step
scene fibrillar_ramp --pressure-at "${ptimes_load// /,},${ptimes_unload// /,}" \
  --pressure-out "$out/fibrillar_ramp.p.csv"
scene fibrillar_force_table

# ---- 1. step-force creep: eqs. 32-33 at t in [0, t_m], a(0+) = a(t = 0 row), a(inf) ----
s=$out/fibrillar_force_creep.summary
q0=$(get Q_max "$s")
# shellcheck disable=SC2046
awk -F, $(consts "$s") -v Q0="$q0" -v dt=0.5 -v checks="$checks" "$sls_awk"'
  function d32(t) { return sqrt(cb * Q0 * Phi(t) / (3.14159265358979 * R * E)) }
  function a33(t) { return (4 * R * cb * Q0 * Phi(t) / (3.14159265358979 * E)) ^ 0.25 }
  NR == 1 { print "# t delta_cli a_cli delta_eq32 a_eq33"; next }
  $1 + 0 > tm + 1e-12 || (NR > 2 && $1 == prev) { next }
  { t = $1 + 0; prev = $1; w = sample(t); stat($2, d32(t), w); k++; a[k] = $3; ae[k] = a33(t); sw[k] = w
    if (w) printf "%.10g %s %s %.10g %.10g\n", t, $2, $3, d32(t), a33(t) }
  END { report("force_creep_eq32", "delta0", "mm")
    for (i = 1; i <= k; i++) stat(a[i], ae[i], sw[i])
    report("force_creep_eq33", "a", "mm") }' "$out/fibrillar_force_creep.csv" >"$out/creep_eq.dat"
# shellcheck disable=SC2046
awk $(consts "$s") -v Q0="$q0" -v a0="$(awk -F, 'NR == 2 { print $3 }' "$out/fibrillar_force_creep.csv")" \
  -v d0="$(awk -F, 'NR == 2 { print $2 }' "$out/fibrillar_force_creep.csv")" "$sls_awk"'
  BEGIN { pi = 3.14159265358979
    printf "a0plus_cli %.10g\na0plus_eq33 %.10g\na_inf_eq33 %.10g\n", a0, (4 * R * cb * Q0 * rho / (pi * E)) ^ 0.25,
      (4 * R * cb * Q0 / (pi * E)) ^ 0.25
    printf "delta0plus_cli %.10g\ndelta0plus_eq32 %.10g\ndelta_inf_eq32 %.10g\n", d0,
      sqrt(cb * Q0 * rho / (pi * R * E)), sqrt(cb * Q0 / (pi * R * E)) }' >"$out/creep_marks.txt"

# ---- 2. Q(t): displacement step (eq. 35, a = sqrt(2 R delta00), eq. 36) and ramp (eq. 27) ----
s=$out/fibrillar_step.summary
# shellcheck disable=SC2046
awk -F, $(consts "$s") -v d00="$(get delta_max "$s")" -v dt=0.5 -v checks="$checks" "$sls_awk"'
  function q35(t) { return 3.14159265358979 * R * E * d00 * d00 * Psi(t) / cb }
  NR == 1 { print "# t Q_cli Q_eq35"; next }
  $1 + 0 > tm + 1e-12 || (NR > 2 && $1 == prev) { next }
  { t = $1 + 0; prev = $1; w = sample(t); stat($4, q35(t), w); k++; a[k] = $3; sw[k] = w
    if (w) printf "%.10g %s %.10g\n", t, $4, q35(t) }
  END { report("step_eq35", "Q", "N")
    for (i = 1; i <= k; i++) stat(a[i], sqrt(2 * R * d00), sw[i])
    report("step_eq36", "a", "mm") }' "$out/fibrillar_step.csv" >"$out/step_eq.dat"
s=$out/fibrillar_ramp.summary
# eq. 27 with a piecewise-linear delta0 table: d(delta0^2)/ds = 2 s_k (v_k + s_k (s - t_k))
# shellcheck disable=SC2046
awk -F, $(consts "$s") -v pts="$(table_points models/fibrillar_ramp.ini)" -v dt=0.5 -v checks="$checks" \
  "$sls_awk"'
  function q27(t,  i, sl, q) { q = vk[1] * vk[1] * Psi(t)
    for (i = 1; i < m && tk[i] < t; i++) { sl = (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i])
      q += GL(t, tk[i], min(tk[i + 1], t), 2 * sl * (vk[i] - sl * tk[i]), 2 * sl * sl) }
    return 3.14159265358979 * R * E * q / cb }
  BEGIN { m = table(pts) }
  NR == 1 { print "# t Q_cli Q_eq27"; next }
  $1 + 0 > tm + 1e-12 || (NR > 2 && $1 == prev) { next }
  { t = $1 + 0; prev = $1; w = sample(t); stat($4, q27(t), w)
    if (w) printf "%.10g %s %.10g\n", t, $4, q27(t) }
  END { report("ramp_eq27", "Q", "N") }' "$out/fibrillar_ramp.csv" >"$out/ramp_eq.dat"

# ---- 3. pressure snapshots of the ramp: eqs. 30/40 for a piecewise-linear delta0 table ----
# (cb/E) p(r,t) = (v_1 - r^2/2R)_+ Psi(t) + sum over loading segments (s < t_m) of
#   s_k int Psi(t - s) ds from max(t_k, t*(r)) (delta0(t*) = r^2/2R), plus sum over unloading
#   segments (s > t_m) of s_k int Psi(t - s) ds; valid for r <= a(t).
te=$(get t_end "$s")
for t in $ptimes_load $ptimes_unload; do
  awk -v t="$t" -v te="$te" 'BEGIN { exit !(t < te) }' || die "pressure time $t is not before t_end = $te"
done
# shellcheck disable=SC2046
awk -F, $(consts "$s") -v pts="$(table_points models/fibrillar_ramp.ini)" -v checks="$checks" \
  -v eqf="$out/pressure_eq.dat" -v edge="$out/pressure_edge.dat" "$sls_awk"'
  function p40(r, t,  h, i, sl, lo, hi, q) { h = r * r / (2 * R); q = max(vk[1] - h, 0) * Psi(t)
    for (i = 1; i < m && tk[i] < t; i++) {
      sl = (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i])
      if (tk[i] < tm && sl > 0 && vk[i + 1] > h) { # loading: from the moment the edge passed r
        lo = vk[i] >= h ? tk[i] : tk[i] + (h - vk[i]) / sl
        q += sl * G(t, lo, min(min(tk[i + 1], t), tm)) }
      if (tk[i + 1] > tm && t > tm) q += sl * G(t, max(tk[i], tm), min(tk[i + 1], t)) }
    return E * q / cb }
  function flush() { if (nb) { printf "%.10g %.10g %.10g %.10g\n", tb, lr, lp, pc >> edge
      if (abs(lp) / pc > redge) redge = abs(lp) / pc } }
  BEGIN { m = table(pts); print "# t r p_cli p_eq40 (blocks per t)" > eqf
    print "# t a(t) p_cli(a) p_cli(0)" > edge }
  NR == 1 { print "# t r p_cli (blocks per t)"; next }
  $1 != tb { flush(); if (nb) { print ""; print ""; print "" >> eqf; print "" >> eqf }
    tb = $1; nb++; j = 0; pc = $3 }
  { j++; printf "%s %s %s\n", $1, $2, $3; e = p40($2 + 0, $1 + 0); stat($3, e, (j - 1) % 10 == 0)
    if (abs($3 - e) / pc > rsc) rsc = abs($3 - e) / pc
    if ((j - 1) % 10 == 0) printf "%s %s %s %.10g\n", $1, $2, $3, e >> eqf; lr = $2; lp = $3 }
  END { flush(); report("ramp_pressure_eq30_40", "p", "N/mm^2")
    printf "ramp_pressure_eq30_40,max_abs_dev_over_p(0;t),-,-,-,-,%.3g,-,-\n", rsc >> checks
    printf "ramp_pressure_edge,max_abs_p(a(t))_over_p(0;t),-,-,-,-,%.3g,-,-\n", redge >> checks }' \
  "$out/fibrillar_ramp.p.csv" >"$out/pressure.dat"

# ---- 4. Fig. 9: a(t) of the creep run: single maximum, a(0+), t_1 where a = a(0+) again ----
s=$out/fibrillar_force_creep.summary
awk -F, -v tm="$(get t_m "$s")" -v tend="$(get t_end "$s")" '
  NR == 1 { next }
  NR == 2 { a0 = $3 + 0; pa = a0; pt = $1 + 0; am = a0; tam = pt; next }
  { a = $3 + 0; t = $1 + 0
    if (a > am) { am = a; tam = t }
    d = a - pa
    if (d > 1e-12) { if (dir < 0) turns++; dir = 1 } else if (d < -1e-12) { if (dir > 0) { turns++; peaks++ }; dir = -1 }
    if (t > tm && !t1 && a < a0 && pa >= a0) t1 = pt + (a0 - pa) * (t - pt) / (a - pa)
    pa = a; pt = t }
  END { printf "a0plus %.10g\nt_max %.10g\na_max %.10g\nturns %d\nmaxima %d\nt1 %.10g\nt_end %.10g\n", \
    a0, tam, am, turns, peaks, t1, tend }' "$out/fibrillar_force_creep.csv" >"$out/fig9_marks.txt"
[[ $(awk '$1 == "maxima" { print $2 }' "$out/fig9_marks.txt") == 1 ]] ||
  die "fibrillar_force_creep: a(t) does not have a single maximum (see $out/fig9_marks.txt)"
s=$out/fibrillar_force_slp.summary
printf '%s %s %s\n%s %s %s\n%s 0 0\n' "$(get t_inc "$s")" "$(get a_inc "$s")" "$(get delta_inc "$s")" \
  "$(get t_pulloff "$s")" "$(get a_pulloff "$s")" "$(get delta_pulloff "$s")" "$(get t_end "$s")" \
  >"$out/slp_marks.dat"

# ---- 5. force table: eqs. 28-29 in the loading stage (piecewise-linear Q table) ----
s=$out/fibrillar_force_table.summary
# shellcheck disable=SC2046
awk -F, $(consts "$s") -v pts="$(table_points models/fibrillar_force_table.ini)" -v dt=0.5 \
  -v checks="$checks" "$sls_awk"'
  function d28(t,  i, sl, q) { q = vk[1] * Phi(t)
    for (i = 1; i < m && tk[i] < t; i++) { sl = (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i])
      q += sl * F(t, tk[i], min(tk[i + 1], t)) }
    return sqrt(cb * q / (3.14159265358979 * R * E)) }
  BEGIN { m = table(pts) }
  NR == 1 { print "# t delta_cli a_cli delta_eq28 a_eq29"; next }
  $1 + 0 > tm + 1e-12 || (NR > 2 && $1 == prev) { next }
  { t = $1 + 0; prev = $1; w = sample(t); d = d28(t); stat($2, d, w); a[++k] = $3; ae[k] = sqrt(2 * R * d)
    sw[k] = w; if (w) printf "%.10g %s %s %.10g %.10g\n", t, $2, $3, d, sqrt(2 * R * d) }
  END { report("force_table_eq28", "delta0", "mm")
    for (i = 1; i <= k; i++) if (ae[i] > 0.05) stat(a[i], ae[i], sw[i])
    report("force_table_eq29_a>0.05mm", "a", "mm") }' "$out/fibrillar_force_table.csv" >"$out/table_eq.dat"

log "checks (closed form vs CLI):"
column -t -s, "$checks" >&2 2>/dev/null || cat "$checks" >&2

# ---- render ----
log "render PNGs ($term)"
marks() { awk -v k="$2" '$1 == k { print $2 }' "$1"; }
gnuplot -e "term='$term'; out='$out'; fig='$fig'; \
  ptl='$ptimes_load'; ptu='$ptimes_unload'; \
  a0='$(marks "$out/creep_marks.txt" a0plus_cli)'; ainf='$(marks "$out/creep_marks.txt" a_inf_eq33)'; \
  d0='$(marks "$out/creep_marks.txt" delta0plus_cli)'; dinf='$(marks "$out/creep_marks.txt" delta_inf_eq32)'; \
  tmax='$(marks "$out/fig9_marks.txt" t_max)'; amax='$(marks "$out/fig9_marks.txt" a_max)'; \
  t1='$(marks "$out/fig9_marks.txt" t1)'; tend='$(marks "$out/fig9_marks.txt" t_end)'; \
  tendslp='$(get t_end "$out/fibrillar_force_slp.summary")'; \
  tendramp='$(get t_end "$out/fibrillar_ramp.summary")'; tendstep='$(get t_end "$out/fibrillar_step.summary")'; \
  tendtab='$(get t_end "$out/fibrillar_force_table.summary")'; \
  cb='$(get c0bar "$out/fibrillar_force_creep.summary")'; cbt='$(get c0bar "$out/fibrillar_force_table.summary")'" \
  "$here/section4.gp" || die "gnuplot failed"
for f in sec4_force_creep sec4_force_displacement_control sec4_pressure_loading sec4_pressure_unloading \
  sec4_fig9_radius sec4_force_table; do
  [[ -s $fig/$f.png ]] || die "missing $fig/$f.png"
done
log "done: $(cd "$fig" && printf '%s ' ./sec4_*.png)"
log "checks: $checks; marks: $out/creep_marks.txt $out/fig9_marks.txt; summaries: $out/*.summary"
