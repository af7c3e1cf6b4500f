#!/usr/bin/env bash
# cli_json.sh: 'setae run --format json' read by an independent parser (jq): one JSON object
# whose keys are the text summary's keys in the same order, every number equal to the text
# value (%.10g there: relative 1e-9), null exactly where the text says nan, strings equal to the
# text. Also --help, --version and the refusals. Usage: cli_json.sh SETAE SRCDIR VERSION
set -u
SETAE=$1
SRC=$2
VERSION=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
command -v jq >/dev/null || { echo "FAIL: jq is not installed (.ci/deps.sh installs it)" >&2; exit 1; }

"$SETAE" --help | grep -q -- "--format text|json" || fail "setae --help does not list --format"
"$SETAE" run --help | grep -q -- "--format F" || fail "setae run --help does not explain --format"
[ "$("$SETAE" --version)" = "setae $VERSION" ] || fail "--version: '$("$SETAE" --version)', want 'setae $VERSION'"

# compare NAME ARGS...: the text and the JSON summary of the same run
compare() {
  local name=$1
  shift
  "$SETAE" run "$@" >"$T/$name.txt" 2>"$T/$name.err" || { fail "$name: text run failed: $(cat "$T/$name.err")"; return; }
  "$SETAE" run "$@" --format json >"$T/$name.json" 2>"$T/$name.err" || { fail "$name: json run failed: $(cat "$T/$name.err")"; return; }
  [ "$(wc -l <"$T/$name.json")" -eq 1 ] || fail "$name: JSON output is not one line"
  [ "$(jq -s 'length == 1 and (.[0] | type) == "object"' "$T/$name.json")" = true ] ||
    { fail "$name: not exactly one JSON object"; return; }
  # keys in order
  sed 's/ = .*//' "$T/$name.txt" >"$T/$name.tkeys"
  jq -r 'keys_unsorted[]' "$T/$name.json" >"$T/$name.jkeys"
  cmp -s "$T/$name.tkeys" "$T/$name.jkeys" ||
    fail "$name: keys differ from the text summary: $(diff "$T/$name.tkeys" "$T/$name.jkeys" | head -5 | tr '\n' ' ')"
  # key, type, value (jq's own number printing) against the text value
  jq -r 'to_entries[] | "\(.key)\t\(.value | type)\t\(if .value == null then "" else .value end)"' \
    "$T/$name.json" >"$T/$name.jvals"
  sed 's/ = /\t/' "$T/$name.txt" >"$T/$name.tvals"
  local bad
  bad=$(awk -F'\t' '
    NR == FNR { text[$1] = $2; next }
    {
      k = $1; t = $2; v = $3; want = text[k]
      if (!(k in text)) { print k ": not in the text summary"; next }
      if (t == "null") { if (want != "nan") print k ": null, text says " want; next }
      if (t == "string") { if (v != want) print k ": \"" v "\", text says " want; next }
      if (t != "number") { print k ": a JSON " t; next }
      if (want !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) { print k ": number " v ", text says " want; next }
      a = v + 0; b = want + 0; d = a - b; if (d < 0) d = -d
      m = (a < 0 ? -a : a); if ((b < 0 ? -b : b) > m) m = (b < 0 ? -b : b)
      if (d > 1e-9 * m) print k ": " v " but the text says " want
    }' "$T/$name.tvals" "$T/$name.jvals")
  [ -z "$bad" ] || fail "$name: $(echo "$bad" | head -5 | tr '\n' ';')"
  # the JSON of a number key never looks like an integer to a typed reader (1.0, not 1), an
  # integer key is digits: the raw text of R (a double, 5 in the scenes) and of steps
  grep -q '"R":5\.0[,}]\|"R":null' "$T/$name.json" || fail "$name: R is not written as a double"
  grep -q '"steps":[0-9]*[,}]' "$T/$name.json" || fail "$name: steps is not written as an integer"
  # (that every number reads back as the same double is test_summary_json's: the text has 10
  # digits only)
  local nk
  nk=$(jq '[.[] | numbers] | length' "$T/$name.json")
  [ "$nk" -gt 20 ] || fail "$name: only $nk numbers"
}

compare slp "$SRC/models/winkler_slp.ini" --out "$T/slp.csv"
compare none "$SRC/models/winkler_none.ini" --out "$T/none.csv"
compare fibrillar "$SRC/models/fibrillar_step.ini" --out "$T/fib.csv" \
  --pressure-at 5,12 --pressure-out "$T/fib_p.csv"
jq -e '.pressure_csv | endswith("fib_p.csv")' "$T/fibrillar.json" >/dev/null || fail "fibrillar: pressure_csv"
compare discrete "$SRC/models/discrete_flat_layer.ini" --out "$T/d.csv" \
  --pillars-at 1 --pillars-out "$T/d_p.csv"
jq -e '.foundation == "discrete" and (.pillars_csv | endswith("d_p.csv"))' "$T/discrete.json" >/dev/null ||
  fail "discrete: foundation, pillars_csv"
# nan <-> null where the text has nan (law none: no pull-off)
[ "$(jq -r '.t_inc, .Q_pulloff' "$T/none.json" | tr '\n' ' ')" = "null null " ] || fail "none: t_inc, Q_pulloff not null"
[ "$(jq -r '.incubation' "$T/none.json")" = nan ] || fail "none: the text value 'nan' of incubation"

# a scene file name with a tab and a byte that is not UTF-8: escaped as in the text, valid JSON
odd="$T/odd"$'\t'"name"$'\xff'".ini"
cp "$SRC/models/winkler_slp.ini" "$odd"
compare odd "$odd" --out "$T/odd.csv"
jq -e '.scene | endswith("odd\\tname\\xff.ini")' "$T/odd.json" >/dev/null || fail "odd: scene not escaped: $(jq .scene "$T/odd.json")"

# the refusals: one line, exit 2, nothing on stdout, no file
"$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/bad.csv" --format xml >"$T/bad.out" 2>"$T/bad.err"
rc=$?
[ $rc -eq 2 ] && [ ! -s "$T/bad.out" ] && [ ! -e "$T/bad.csv" ] && [ "$(wc -l <"$T/bad.err")" -eq 1 ] &&
  grep -q "expected 'text' or 'json', got 'xml'" "$T/bad.err" || fail "--format xml: rc $rc, $(cat "$T/bad.err")"
"$SETAE" run "$SRC/models/winkler_slp.ini" --out "$T/bad.csv" --format >"$T/bad.out" 2>"$T/bad.err"
[ $? -eq 2 ] && [ ! -s "$T/bad.out" ] && grep -q -- "--format needs a value" "$T/bad.err" || fail "--format without a value"
printf '[material]\nmodel = elastic\n' >"$T/broken.ini"
"$SETAE" run "$T/broken.ini" --out "$T/broken.csv" --format json >"$T/broken.out" 2>/dev/null
[ $? -eq 2 ] && [ ! -s "$T/broken.out" ] && [ ! -e "$T/broken.csv" ] || fail "a bad scene printed JSON or wrote the CSV"

if [ $fails -ne 0 ]; then
  echo "$fails check(s) failed" >&2
  exit 1
fi
echo "all checks passed"
