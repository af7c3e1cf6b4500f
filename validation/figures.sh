#!/usr/bin/env bash
# Regenerates the Fig. 2-4 reproductions of Argatov & Papangelo (Section 2, Winkler/SLP).
#
#   validation/figures.sh [BUILD_DIR]      (default BUILD_DIR: <repo>/build)
#
# Runs BUILD_DIR/setae on models/fig2_eps1_*.ini, models/fig3_eps0_*.ini and
# validation/scenes/*.ini, plus a generated (eps0, eps1) sweep, into validation/out/
# (scratch, ignored by git), and renders validation/fig/*.png with validation/figures.gp.
# Progress goes to stderr; any failed run makes the script exit nonzero.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=${1:-$root/build}
[[ -d $build ]] && build=$(cd "$build" && pwd) # absolute: the script cd's to the repo root
setae=$build/setae
out=$here/out
fig=$here/fig

log() { printf 'figures.sh: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

[[ -x $setae ]] || die "no executable $setae (build first: cmake -S . -B build && cmake --build build -j2)"
command -v gnuplot >/dev/null || die "gnuplot not found"
if gnuplot -e 'set terminal' 2>&1 | grep -qw pngcairo; then term=pngcairo; else term=png; fi
log "setae: $setae; gnuplot terminal: $term"

rm -rf "$out"
mkdir -p "$out/scenes" "$out/sweep" "$fig"
printf '*\n' >"$out/.gitignore" # keep the scratch directory out of git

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

# run INI OUT_CSV OUT_SUMMARY
run() {
  local rc=0
  "$setae" run "$1" --out "$2" >"$3" || rc=$?
  ((rc == 0)) || die "setae run $1 failed (exit $rc)"
}

# Dimensionless history (eq. 7): tbar, sbar = tbar - tbar_m, deltabar, abar, Qbar, phase.
dimless() {
  local s=$1 csv=$2
  awk -F, -v tau="$(get tau_R "$s")" -v tm="$(get t_m "$s")" -v d0="$(get delta_m "$s")" \
    -v R="$(get R "$s")" -v k="$(get k_inf "$s")" '
    BEGIN { am = sqrt(2 * R * d0); qs = 2 * 3.14159265358979 * R * d0 * d0 * k
            print "# tbar sbar deltabar abar Qbar phase" }
    NR > 1 { printf "%.12g %.12g %.12g %.12g %.12g %s\n", $1 / tau, ($1 - tm) / tau, $2 / d0, $3 / am, $4 / qs, $5 }' "$csv"
}

sum_header="eps0,eps1,t_inc,Q_inc,t_pulloff,Q_pulloff,pulloff_kind,t_end,delta_end"
sum_header+=",rho,V,dl_max,t_m,delta00,Qbar_inc,Qbar_pulloff,t_inc_eq,t_end_eq,delta_end_eq,scene"
sum_keys="eps0 eps1 t_inc Q_inc t_pulloff Q_pulloff pulloff_kind t_end delta_end rho V dl_max t_m delta_m R k_inf tau_R"

# One summary row; *_eq are the closed forms t_inc = t_m + dl_max/V,
# t_end = t_m + (dl_max + delta00)/V, delta0(t_end) = -dl_max.
sum_row() {
  local s=$1 name=$2 vals="" key
  for key in $sum_keys; do vals+="$(get "$key" "$s") "; done
  awk -v name="$name" -v vals="$vals" 'BEGIN {
    split(vals, v, " "); e0 = v[1]; e1 = v[2]; ti = v[3]; qi = v[4]; tp = v[5]; qp = v[6]; kind = v[7]
    te = v[8]; de = v[9]; rho = v[10]; V = v[11]; dl = v[12]; tm = v[13]; d0 = v[14]; R = v[15]; k = v[16]
    qs = 2 * 3.14159265358979 * R * d0 * d0 * k
    printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n",
      e0, e1, ti, qi, tp, qp, kind, te, de, rho, V, dl, tm, d0, qi / qs, qp / qs,
      tm + dl / V, tm + (dl + d0) / V, -dl, name }'
}

# Marker row (dimensionless): eps0 eps1 tbar_inc Qbar_inc abar_inc deltabar_inc
#   tbar_pull Qbar_pull abar_pull deltabar_pull tbar_m tbar_end rho
marker_row() {
  local s=$1 vals="" key
  for key in eps0 eps1 t_inc Q_inc a_inc delta_inc t_pulloff Q_pulloff a_pulloff delta_pulloff \
    t_m t_end rho tau_R delta_m R k_inf; do vals+="$(get "$key" "$s") "; done
  awk -v vals="$vals" 'BEGIN {
    split(vals, v, " "); tau = v[14]; d0 = v[15]; R = v[16]; k = v[17]
    am = sqrt(2 * R * d0); qs = 2 * 3.14159265358979 * R * d0 * d0 * k
    printf "%s %s %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %s\n", v[1], v[2],
      v[3] / tau, v[4] / qs, v[5] / am, v[6] / d0, v[7] / tau, v[8] / qs, v[9] / am, v[10] / d0,
      v[11] / tau, v[12] / tau, v[13] }'
}

# Figure scene: coarse run (its summary is the reference), then a rerun with enough output
# rows (n) that the unloading stage alone has ~500 of them (the scenes' n = 401 spans
# [0, t_end]; for eps1 = 0.1 that leaves ~6 rows after t_m). Physics is unchanged.
fig_scene() {
  local ini=$1 name
  name=$(basename "$ini" .ini)
  log "run $name"
  run "$ini" "$out/$name.csv" "$out/$name.summary"
  local n
  n=$(awk -v te="$(get t_end "$out/$name.summary")" -v tm="$(get t_m "$out/$name.summary")" \
    'BEGIN { n = int(500 * te / (te - tm)) + 1; if (n < 401) n = 401; print n }')
  set_key "$ini" output n "$n" >"$out/scenes/$name.dense.ini"
  run "$out/scenes/$name.dense.ini" "$out/$name.csv" "$out/$name.dense.summary"
  local key
  for key in t_inc Q_inc t_pulloff Q_pulloff pulloff_kind t_end delta_end; do
    [[ $(get "$key" "$out/$name.summary") == "$(get "$key" "$out/$name.dense.summary")" ]] ||
      log "warning: $name: $key differs between n = 401 and n = $n runs"
  done
  dimless "$out/$name.summary" "$out/$name.csv" >"$out/$name.dat"
}

# One-sided slopes dQbar/ddeltabar of the force-displacement curve at t_inc, from the rows
# next to the t_inc event row (first-order differences on the dense output).
kink_slopes() {
  local name=$1 s=$out/$1.summary
  awk -v name="$name" -v ti="$(awk -v t="$(get t_inc "$s")" -v tau="$(get tau_R "$s")" 'BEGIN { printf "%.12g", t / tau }')" \
    -v e0="$(get eps0 "$s")" -v e1="$(get eps1 "$s")" '
    function abs(x) { return x < 0 ? -x : x }
    /^#/ { next }
    { t = $1 + 0 }
    abs(t - ti) < 1e-8 * (1 + ti) { if (!hit) { d0 = $3; q0 = $5; hit = 1 }; next }
    !hit { dl = $3; ql = $5; next }
    hit && !done { dr = $3; qr = $5; done = 1 }
    END { if (!hit || !done) { print "no t_inc row in " name > "/dev/stderr"; exit 1 }
      printf "%s,%s,%s,%.4g,%.4g\n", name, e0, e1, (q0 - ql) / (d0 - dl), (qr - q0) / (dr - d0) }' \
    "$out/$name.dat"
}

group() { # group TAG SCENE...
  local tag=$1 ini name
  shift
  echo "$sum_header" >"$out/summary_$tag.csv"
  : >"$out/markers_$tag.dat"
  for ini in "$@"; do
    name=$(basename "$ini" .ini)
    fig_scene "$ini"
    sum_row "$out/$name.summary" "$name" >>"$out/summary_$tag.csv"
    marker_row "$out/$name.summary" >>"$out/markers_$tag.dat"
    kink_slopes "$name" >>"$out/kink_slopes.csv" || die "kink slopes of $name"
  done
}

cd "$root"
echo "scene,eps0,eps1,dQbar_ddeltabar_before_t_inc,dQbar_ddeltabar_after_t_inc" >"$out/kink_slopes.csv"
group fig2 models/fig2_eps1_{0.1,1,5,20,100}.ini
group fig3 models/fig3_eps0_{0.5,1,1.5,3,10}.ini
group rho models/fig2_eps1_5.ini validation/scenes/fig2_eps1_5_rho0.5.ini
awk -F, '!seen[$1]++' "$out/kink_slopes.csv" >"$out/kink_slopes.tmp" # fig2_eps1_5 ran twice
mv "$out/kink_slopes.tmp" "$out/kink_slopes.csv"

# Eq. (6) check: same V, rho = 0.1 vs 0.5, compared with each other at the common output
# times (event rows differ) and each with eq. (6) at every row.
log "check a(t) independence of rho"
awk -F, -v V="$(get V "$out/fig2_eps1_5.summary")" -v d0="$(get delta_m "$out/fig2_eps1_5.summary")" \
  -v am="$(get a_m "$out/fig2_eps1_5.summary")" -v ti="$(get t_inc "$out/fig2_eps1_5.summary")" '
  function abs(x) { return x < 0 ? -x : x }
  function eq6(t,  r) { r = t > ti ? 1 - V * (t - ti) / d0 : 1; return am * sqrt(r > 0 ? r : 0) }
  FNR == 1 { file++; next }
  file == 1 { a1[$1] = $3; q1[$1] = $4; if (abs($3 - eq6($1)) > e1) e1 = abs($3 - eq6($1)); next }
  { if (abs($3 - eq6($1)) > e2) e2 = abs($3 - eq6($1))
    if ($1 in a1) { common++
      if (abs($3 - a1[$1]) > da) da = abs($3 - a1[$1])
      if (abs($4 - q1[$1]) > dq) dq = abs($4 - q1[$1]) } }
  END { if (common < 100) { print "too few common output times" > "/dev/stderr"; exit 1 }
    print "common_rows,max_abs_a_rho0.1_minus_a_rho0.5_mm,max_abs_a_rho0.1_minus_eq6_mm,max_abs_a_rho0.5_minus_eq6_mm,max_abs_Q_rho0.1_minus_Q_rho0.5_N"
    printf "%d,%.3g,%.3g,%.3g,%.6g\n", common, da, e1, e2, dq }' \
  "$out/fig2_eps1_5.csv" "$out/fig2_eps1_5_rho0.5.csv" >"$out/check_radius_rho.csv" ||
  die "radius check failed"

# (eps0, eps1) sweep of the pull-off kind, generated from models/fig2_eps1_5.ini by setting
# dl_max = delta00/eps0 and V = delta00/(eps1 tau_R) (eq. 10); only summaries are kept.
base=models/fig2_eps1_5.ini
d0=$(get delta_m "$out/fig2_eps1_5.summary")
tau=$(get tau_R "$out/fig2_eps1_5.summary")
echo "$sum_header" >"$out/summary_sweep.csv"
sweep() { # sweep EPS0 EPS1...
  local e0=$1 e1 name dl V
  shift
  log "sweep eps0 = $e0: eps1 = $*"
  for e1 in "$@"; do
    name=sweep_eps0_${e0}_eps1_$e1
    dl=$(awk -v d0="$d0" -v e="$e0" 'BEGIN { printf "%.12g", d0 / e }')
    V=$(awk -v d0="$d0" -v e="$e1" -v tau="$tau" 'BEGIN { printf "%.12g", d0 / (e * tau) }')
    set_key "$base" protocol V "$V" | set_key /dev/stdin adhesion dl_max "$dl" >"$out/sweep/$name.ini"
    run "$out/sweep/$name.ini" "$out/sweep/$name.csv" "$out/sweep/$name.summary"
    sum_row "$out/sweep/$name.summary" "$name" >>"$out/summary_sweep.csv"
  done
}
eps1_list=(0.1 0.3 1 3 5 10 20 50 100 300 1000)
for e0 in 0.5 0.9 1.1 3; do sweep "$e0" "${eps1_list[@]}"; done
sweep 1.5 "${eps1_list[@]}" 1.3 1.35 1.4 1.45 1.5 2 25 26 27 27.5 28 30
rm -f "$out"/sweep/*.csv

# sorted copy (eps0, then eps1) for plotting
{ head -n1 "$out/summary_sweep.csv"; tail -n +2 "$out/summary_sweep.csv" | sort -t, -k1,1g -k2,2g; } \
  >"$out/summary_sweep_sorted.csv"

# Closed-form cross-check of the pull-off kind (standard solid, one relaxation time): the right
# derivative of Qbar (eq. 8-9) at t_inc+, with c = (1 - rho)/rho, s = eps1/eps0, t = tbar_m + s:
#   Qbar'(t_inc+) = -(H - Psi)/eps1 + H' - Psi'/2,  Psi = 1 + c e^-t,
#   H = Psi - (s + c (1 - e^-s))/eps1,  H' = Psi' - (1 + c e^-s)/eps1.
# A kink pull-off needs Qbar'(t_inc+) >= 0. Writes the sign per sweep point and the eps1 edges.
exact_awk='
  function slope(e0, e1, s, t, P, dP, H, dH) {
    s = e1 / e0; t = tm + s; P = 1 + c * exp(-t); dP = -c * exp(-t)
    H = P - (s + c * (1 - exp(-s))) / e1; dH = dP - (1 + c * exp(-s)) / e1
    return -(H - P) / e1 + dH - dP / 2 }'
rho0=$(get rho "$out/fig2_eps1_5.summary")
tm0=$(awk -v t="$(get t_m "$out/fig2_eps1_5.summary")" -v tau="$tau" 'BEGIN { print t / tau }')
tail -n +2 "$out/summary_sweep_sorted.csv" | awk -F, -v c="$(awk -v r="$rho0" 'BEGIN { print (1 - r) / r }')" \
  -v tm="$tm0" "$exact_awk"'
  BEGIN { print "eps0,eps1,pulloff_kind,slope_inc_exact,exact_kind,agree" }
  { d = slope($1, $2); k = d >= 0 ? "kink" : "smooth"
    printf "%s,%s,%s,%.6g,%s,%s\n", $1, $2, $7, d, k, (k == $7 ? "yes" : "no") }' >"$out/sweep_check.csv"
awk -v c="$(awk -v r="$rho0" 'BEGIN { print (1 - r) / r }')" -v tm="$tm0" "$exact_awk"'
  function edge(e0, a, b,  i, m, fa) { fa = slope(e0, a)
    for (i = 0; i < 200; i++) { m = (a + b) / 2; if ((slope(e0, m) >= 0) == (fa >= 0)) a = m; else b = m }
    return (a + b) / 2 }
  BEGIN { print "eps0,kink_eps1_from,kink_eps1_to,upper_edge_limit_(1-rho)eps0/(rho(eps0-1))"
    split("0.5 0.9 1.1 1.5 2 3", E, " ")
    for (j = 1; j <= 6; j++) { e0 = E[j]; lo = "none"; hi = "none"; n = 6000
      for (i = 0; i < n; i++) { a = 10 ^ (-2 + 6 * i / n); b = 10 ^ (-2 + 6 * (i + 1) / n)
        if ((slope(e0, a) >= 0) != (slope(e0, b) >= 0)) {
          x = sprintf("%.4g", edge(e0, a, b)); if (slope(e0, b) >= 0) lo = x; else hi = x } }
      if (lo == "none" && hi == "none" && slope(e0, 1) >= 0) { lo = "all"; hi = "all" }
      up = (e0 > 1) ? sprintf("%.4g", c * e0 / (e0 - 1)) : "-"
      printf "%s,%s,%s,%s\n", e0, lo, hi, up } }' \
  >"$out/kink_window_exact.csv"
if grep -q ',no$' "$out/sweep_check.csv"; then
  log "warning: CLI pull-off kind differs from the closed-form sign at (eps0,eps1):" \
    "$(grep ',no$' "$out/sweep_check.csv" | cut -d, -f1,2 | tr '\n' ' ')"
fi

log "render PNGs ($term)"
gnuplot -e "term='$term'; out='$out'; fig='$fig'" "$here/figures.gp" ||
  die "gnuplot failed"
for f in fig2a_radius fig2b_force fig3a_radius fig3b_force fig4a_force_displacement \
  fig4b_force_displacement fig_radius_rho fig_kink_window; do
  [[ -s $fig/$f.png ]] || die "missing $fig/$f.png"
done
log "done: $(cd "$fig" && printf '%s ' ./*.png)"
log "summaries: $out/summary_fig2.csv $out/summary_fig3.csv $out/summary_sweep.csv $out/check_radius_rho.csv $out/kink_slopes.csv $out/kink_window_exact.csv"
