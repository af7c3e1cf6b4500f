#!/usr/bin/env bash
# cli_summary_keys.sh (issue 21): every summary key is documented. Runs every shipped scene of
# models/ (homogenized and discrete, the discrete one with every --method), and setae fit,
# material fit, sweep, compare and formulas on shipped data, in text and in --format json, and
# collects the keys each prints. Fails on a key that the section of its command in
# docs/summary-keys.md does not list; and, the other way, on a documented key that no run printed
# and that no longer occurs in src/ (as "KEY" or "KEY = "): a key removed from the code must
# leave the reference too. A documented key marked "(issue 21)" that is in neither is only
# reported (WARN): it belongs to a branch not merged yet.
# Placeholders in the reference: KEY (a varied key of setae fit), N (a curve's number), X (the
# abscissa's column name of material fit). Usage: cli_summary_keys.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
DOC=$SRC/docs/summary-keys.md
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
[ -f "$DOC" ] || { echo "FAIL: no $DOC" >&2; exit 1; }
have_jq=0
command -v jq >/dev/null && have_jq=1

# the documented keys of each section: every `token` of a table row's first cell
awk -v dir="$T" '
  /^<!-- section: / { sec = $3; next }
  sec != "" && /^\| `/ {
    split($0, cell, "|"); c = cell[2]; i21 = index($0, "(issue 21)") > 0
    while (match(c, /`[^`]+`/)) {
      k = substr(c, RSTART + 1, RLENGTH - 2); c = substr(c, RSTART + RLENGTH)
      print k > (dir "/doc." sec); print sec " " k " " i21 > (dir "/doc.all")
    }
  }' "$DOC"
for s in run-homogenized run-discrete fit material-fit sweep compare formulas; do
  [ -s "$T/doc.$s" ] || fail "docs/summary-keys.md has no section '$s'"
done

# the keys of a text summary (key = value lines) and of a JSON object (top level, and one level
# down: the keys of an object value and of the objects of an array value, e.g. formulas' params
# and its blocks)
text_keys() { sed -n 's/^\([A-Za-z_][A-Za-z0-9_.]*\) = .*/\1/p'; }
json_keys() {
  [ $have_jq = 1 ] || return 0
  jq -r 'keys_unsorted[], (.[] | objects | keys_unsorted[]), (.[] | arrays | .[] | objects | keys_unsorted[])'
}
# collect SECTION LABEL -- ARGS...: runs setae ARGS, adds the printed keys to SECTION's list
collect() {
  local sec=$1 label=$2
  shift 3
  if ! "$SETAE" "$@" >"$T/out" 2>"$T/err"; then
    # TRY=1: a command that has no --format json yet is skipped (it has one after issue 21)
    if [ "${TRY:-0}" = 1 ] && grep -q -- "--format\|format" "$T/err"; then
      echo "note: $label: no --format json: $(head -1 "$T/err")" >&2
      return
    fi
    fail "$label: setae $*: $(head -3 "$T/err")"
    return
  fi
  if [ "${JSON:-0}" = 1 ]; then
    json_keys <"$T/out" >"$T/k" || fail "$label: not JSON: $(head -c 300 "$T/out")"
  else
    text_keys <"$T/out" >"$T/k"
  fi
  [ -s "$T/k" ] || [ "$sec" = formulas ] || fail "$label: no key printed"
  # placeholders: the varied keys of a fit, curve numbers, material fit's abscissa
  local norm=cat
  if [ -n "${VARY:-}" ]; then
    norm="sed"
    local v
    for v in $(echo "$VARY" | tr ',' '\n' | awk '{ print length, $0 }' | sort -rn | cut -d' ' -f2); do
      norm="$norm -e s/$(echo "$v" | sed 's/\./\\./g')/KEY/g"
    done
  fi
  $norm <"$T/k" | sed -e 's/^curve[0-9][0-9]*\./curveN./' -e 's/^worst_\(f\|omega\|t\)$/worst_X/' |
    sed "s/^/$sec\t$label\t/" >>"$T/seen"
}

# ---- setae run: every shipped scene, text and JSON ----
for f in "$SRC"/models/*.ini "$SRC"/models/curves/*.ini; do
  n=$(basename "$f" .ini)
  if grep -q '^type = discrete' "$f"; then sec=run-discrete; else sec=run-homogenized; fi
  collect $sec "run $n" -- run "$f" --out "$T/$n.csv"
  JSON=1 collect $sec "run $n (json)" -- run "$f" --out "$T/$n.csv" --format json
done
# the homogenized options that add keys
collect run-homogenized "run --pressure-out" -- run "$SRC/models/fibrillar_step.ini" --out "$T/p1.csv" \
  --pressure-at 5,10 --pressure-out "$T/pp.csv"
collect run-homogenized "run --summary-only" -- run "$SRC/models/schapery_standard_solid.ini" --summary-only
# the discrete engine: every method, snapshots and avalanches
D=$SRC/models/discrete_flat_layer.ini
for m in auto ida reduced recurrence; do
  collect run-discrete "run --method $m" -- run "$D" --out "$T/d.csv" --method "$m"
  JSON=1 collect run-discrete "run --method $m (json)" -- run "$D" --out "$T/d.csv" --method "$m" --format json
done
collect run-discrete "run --pillars-out --avalanches-out" -- run "$D" --out "$T/d.csv" --pillars-at 5,20 \
  --pillars-out "$T/pil.csv" --avalanches-out "$T/av.csv"
JSON=1 collect run-discrete "run --pillars-out (json)" -- run "$D" --out "$T/d.csv" --pillars-at 5 \
  --pillars-out "$T/pil.csv" --avalanches-out "$T/av.csv" --format json
# a discrete scene with [units]
{ printf '[units]\nlength = um\nforce = uN\ntime = s\n'; cat "$D"; } >"$T/du.ini"
collect run-discrete "run discrete [units]" -- run "$T/du.ini" --out "$T/du.csv"
# a Weibull-strength array (the strength keys with values)
sed '/^\[adhesion\]/a strength = weibull\nm = 5\nseed = 7' "$SRC/models/discrete_sphere_halfspace.ini" >"$T/weibull.ini"
collect run-discrete "run weibull" -- run "$T/weibull.ini" --out "$T/w.csv"

# ---- setae fit ----
C=$SRC/models/curves
VARY=adhesion.p_c collect fit "fit Q(t)" -- fit "$C/schapery_fast.ini" "$C/schapery_fast.csv" \
  --vary adhesion.p_c --start 0.05 --plot "$T/fit.png" --out "$T/fitted.ini"
VARY=adhesion.p_c JSON=1 TRY=1 collect fit "fit Q(t) (json)" -- fit "$C/schapery_fast.ini" "$C/schapery_fast.csv" \
  --vary adhesion.p_c --start 0.05 --format json
VARY=adhesion.p_c,material.rho collect fit "fit two keys" -- fit "$C/schapery_fast.ini" \
  "$C/schapery_fast.csv" --vary adhesion.p_c,material.rho --start 0.05,0.1
VARY=adhesion.p_c collect fit "fit two curves" -- fit "$C/schapery_slow.ini" "$C/schapery_slow.csv" \
  "$C/schapery_fast.ini" "$C/schapery_fast.csv" --vary adhesion.p_c --start 0.05
# a summary curve (Q_pulloff against V, made by a sweep of the shipped scene)
"$SETAE" sweep "$SRC/models/schapery_standard_solid.ini" --vary protocol.V=0.0005:0.05:4:log \
  --threads 1 --out "$T/vmap.csv" >/dev/null 2>&1 || fail "sweep for the summary curve"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; print "protocol.V,Q_pulloff"; next }
  !/^#/ { print $1 "," $c }' "$T/vmap.csv" >"$T/v.csv"
VARY=adhesion.p_c collect fit "fit summary curve" -- fit "$SRC/models/schapery_standard_solid.ini" \
  "$T/v.csv" --x protocol.V --y Q_pulloff --vary adhesion.p_c --start 0.04
# a discrete scene (est_run_seconds) and a random-strength one (random_strengths)
"$SETAE" run "$D" --out "$T/dh.csv" >/dev/null 2>&1 || fail "discrete run for the fit"
awk -F, 'NR == 1 { print "t,Q"; next } $1 > 0 && $1 <= 20 && !seen[$1]++ { print $1 "," $4 }' \
  "$T/dh.csv" >"$T/dq.csv"
VARY=foundation.E_inf collect fit "fit discrete" -- fit "$D" "$T/dq.csv" --vary foundation.E_inf --start 1.3
"$SETAE" sweep "$T/weibull.ini" --vary protocol.delta_max=0.3,0.4,0.5 --threads 1 --out "$T/wmap.csv" \
  >/dev/null 2>&1 || fail "sweep of the Weibull scene"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; print "protocol.delta_max,Q_pulloff"; next }
  !/^#/ { print $1 "," $c }' "$T/wmap.csv" >"$T/wd.csv"
head -1 "$T/wmap.csv" | tr ',' '\n' | sed -e '/^protocol\./d' -e '/^status$/d' -e '/^message$/d' |
  sed 's/^/run-discrete\tsweep map columns (discrete)\t/' >>"$T/seen"
VARY=adhesion.P_c collect fit "fit random strengths" -- fit "$T/weibull.ini" "$T/wd.csv" \
  --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c --start 0.04

# ---- setae material fit ----
collect material-fit "material fit DMA" -- material fit "$SRC/models/materials/dma_example.csv" \
  --out "$T/mat.ini" --plot "$T/mat.png"
JSON=1 TRY=1 collect material-fit "material fit DMA (json)" -- material fit \
  "$SRC/models/materials/dma_example.csv" --out "$T/mat.ini" --format json
# shear moduli with a units row, extra columns (the data of a 3-term spectrum)
{ printf "Temp;f;G';G'';tan_delta\nC;Hz;MPa;MPa;-\n"
  awk 'BEGIN { for (k = 24; k >= 0; k--) { f = 10 ^ (-2 + k / 4); w = 6.283185307179586 * f;
    s = 1e6; l = 0; split("3e7 5e6 1e6", E, " "); split("1e-4 1e-2 1", t, " ");
    for (i = 1; i <= 3; i++) { u = w * t[i]; s += E[i] * u * u / (1 + u * u); l += E[i] * u / (1 + u * u) }
    printf "25;%.6g;%.9g;%.9g;%.6g\n", f, s / 3e6, l / 3e6, l / s } }'; } >"$T/g.csv"
collect material-fit "material fit G'" -- material fit "$T/g.csv" --out "$T/g.ini" --nu 0.5
# a relaxation curve E(t) of the same spectrum
{ echo "t,E"; awk 'BEGIN { for (k = 0; k <= 30; k++) { t = 10 ^ (-5 + k / 5); e = 1e6;
    split("3e7 5e6 1e6", E, " "); split("1e-4 1e-2 1", s, " ");
    for (i = 1; i <= 3; i++) e += E[i] * exp(-t / s[i]); printf "%.6g,%.9g\n", t, e } }'; } >"$T/e.csv"
collect material-fit "material fit E(t)" -- material fit "$T/e.csv" --out "$T/e.ini"

# ---- setae sweep ----
collect sweep "sweep 1-D" -- sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.002:0.2:3:log \
  --threads 1 --out "$T/map1.csv" --plot "$T/map1.png"
JSON=1 TRY=1 collect sweep "sweep 1-D (json)" -- sweep "$SRC/models/sweep_slp.ini" \
  --vary protocol.V=0.002:0.2:3:log --threads 1 --out "$T/map1.csv" --format json
collect sweep "sweep 2-D" -- sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.002:0.2:3:log \
  --vary protocol.t_hold=0.1:100:3:log --threads 1 --out "$T/map2.csv"
# the map's columns are the varied keys, status, message and the run summary's keys
head -1 "$T/map2.csv" | tr ',' '\n' | sed -e '/^protocol\./d' -e '/^status$/d' -e '/^message$/d' |
  sed 's/^/run-homogenized\tsweep map columns\t/' >>"$T/seen"

# the map of a scene with [units] has the unit columns
"$SETAE" sweep "$SRC/models/fibrillar_pdms_file.ini" --vary protocol.V=0.001,0.002 --threads 1 \
  --out "$T/mapu.csv" >/dev/null 2>&1 || fail "sweep of a scene with [units]"
head -1 "$T/mapu.csv" | tr ',' '\n' | sed -e '/^protocol\./d' -e '/^status$/d' -e '/^message$/d' |
  sed 's/^/run-homogenized\tsweep map columns ([units])\t/' >>"$T/seen"

# ---- setae compare ----
collect compare "compare" -- compare "$SRC/models/fibrillar_pdms_file.ini" \
  "$SRC/models/materials/standard_solid.ini" "$SRC/models/materials/broad_20term.ini" --out-dir "$T/cmp"
# its table's header line (first: the JSON, where compare has one)
cp "$T/out" "$T/compare.out"
JSON=1 TRY=1 collect compare "compare (json)" -- compare "$SRC/models/fibrillar_pdms_file.ini" \
  "$SRC/models/materials/standard_solid.ini" --out-dir "$T/cmpj" --format json
cp "$T/compare.out" "$T/out"
grep -m1 '^material ' "$T/out" | tr -s ' ' '\n' | sed '/^$/d' | sed 's/^/compare\tcompare table\t/' >>"$T/seen"

# ---- setae formulas ----
for f in schapery_standard_solid winkler_slp winkler_none; do
  collect formulas "formulas $f" -- formulas "$SRC/models/$f.ini"
  JSON=1 collect formulas "formulas $f (json)" -- formulas "$SRC/models/$f.ini" --format json
done

# ---- every printed key documented in its command's section ----
sort -u "$T/seen" >"$T/seen.u"
while IFS=$'\t' read -r sec label key; do
  grep -qxF -- "$key" "$T/doc.$sec" 2>/dev/null ||
    fail "$label prints '$key', which docs/summary-keys.md does not list under '$sec'"
done < <(awk -F'\t' '!done[$1 " " $3]++' "$T/seen.u")

# ---- the other way: every documented key printed, or still in the sources ----
awk -F'\t' '{ print $1 " " $3 }' "$T/seen.u" | sort -u >"$T/seen.keys"
while read -r sec key i21; do
  case $key in KEY | *KEY* | *curveN* | worst_X) continue ;; esac
  grep -qxF -- "$sec $key" "$T/seen.keys" && continue
  if grep -rqF -e "\"$key\"" -e "$key = " "$SRC/src"; then continue; fi
  if [ "$i21" = 1 ]; then
    echo "WARN: '$key' ($sec) is documented as issue 21 work but neither printed nor in src/" >&2
  else
    fail "'$key' ($sec) is documented but no run printed it and src/ no longer has it"
  fi
done <"$T/doc.all"

n=$(wc -l <"$T/seen.keys")
# SUMMARY_KEYS_DUMP=FILE: the (section, key) pairs printed, for a look at what ran
[ -n "${SUMMARY_KEYS_DUMP:-}" ] && cp "$T/seen.keys" "$SUMMARY_KEYS_DUMP"
[ $have_jq = 1 ] || echo "note: jq not found, the JSON outputs were not checked" >&2
[ "$fails" -eq 0 ] && echo "cli_summary_keys: $n (section, key) pairs printed, all documented" && exit 0
echo "cli_summary_keys: $fails failure(s)" >&2
exit 1
