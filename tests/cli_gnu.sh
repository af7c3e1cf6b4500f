#!/usr/bin/env bash
# cli_gnu.sh (issue 21): the GNU conventions of every command and one JSON style.
#  - --opt=VALUE as well as --opt VALUE, and -o FILE for the main output (compare: --out-dir);
#  - '-o -': the main output on stdout, byte for byte the file --out writes, the summary on
#    stderr; a failed run writes nothing to stdout;
#  - 'setae help COMMAND' prints 'setae COMMAND --help' (exit 0); an unknown command is one
#    line, exit 2;
#  - --format json of run, compare, fit, material fit, formulas and the sweep's summary: one
#    JSON object on one line (read with python3's json module), the text's keys in its order,
#    every value equal to the text's (to the text's digits), null exactly where the text says nan;
#  - compare writes DIR/compare.csv with the units in its header and the scene's own material
#    first, its numbers the JSON's exactly.
# Usage: cli_gnu.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
command -v python3 >/dev/null || { echo "FAIL: python3 is needed" >&2; exit 1; }
M=$SRC/models/winkler_slp.ini
SS=$SRC/models/materials/standard_solid.ini
DMA=$SRC/models/materials/dma_example.csv
FS=$SRC/models/curves/schapery_fast.ini
FD=$SRC/models/curves/schapery_fast.csv

# --- help COMMAND
for c in run compare material fit sweep formulas; do
  "$SETAE" help "$c" >"$T/h1" 2>&1 || fail "help $c: exit $?"
  "$SETAE" "$c" --help >"$T/h2" 2>&1
  cmp -s "$T/h1" "$T/h2" || fail "help $c differs from '$c --help'"
  [ -s "$T/h1" ] || fail "help $c: empty"
done
"$SETAE" help >"$T/h1" && "$SETAE" --help >"$T/h2" && cmp -s "$T/h1" "$T/h2" || fail "help: not --help"
"$SETAE" help nosuch >"$T/o" 2>"$T/e"
[ $? -eq 2 ] && [ ! -s "$T/o" ] && [ "$(wc -l <"$T/e")" -eq 1 ] && grep -q "nosuch" "$T/e" ||
  fail "help nosuch: $(cat "$T/e")"

# --- --opt=VALUE and -o: each the same output as --opt VALUE
"$SETAE" run "$M" --out "$T/a.csv" --rtol 1e-8 >"$T/a.txt" || fail "run --out"
"$SETAE" run "$M" --out="$T/b.csv" --rtol=1e-8 >/dev/null || fail "run --out=, --rtol="
"$SETAE" run "$M" -o "$T/c.csv" --rtol=1e-8 >/dev/null || fail "run -o"
cmp -s "$T/a.csv" "$T/b.csv" && cmp -s "$T/a.csv" "$T/c.csv" || fail "run: --out=, -o differ from --out"
"$SETAE" run "$M" --format=json --out="$T/d.csv" >/dev/null || fail "run --format=json"
"$SETAE" run "$M" --summary-only=yes >/dev/null 2>"$T/e"
[ $? -eq 2 ] && grep -q "takes no value" "$T/e" || fail "--summary-only=yes: $(cat "$T/e")"
"$SETAE" run "$M" --rtol= >/dev/null 2>"$T/e"
[ $? -eq 2 ] || fail "--rtol= (empty) accepted"
"$SETAE" compare "$M" "$SS" -o "$T/cmp1" >/dev/null 2>&1 || fail "compare -o"
"$SETAE" compare "$M" "$SS" --out-dir="$T/cmp2" >/dev/null 2>&1 || fail "compare --out-dir="
cmp -s "$T/cmp1/standard_solid.csv" "$T/cmp2/standard_solid.csv" || fail "compare -o, --out-dir= differ"
"$SETAE" compare "$M" "$SS" -o - >/dev/null 2>"$T/e"
[ $? -eq 2 ] && [ ! -e ./- ] || fail "compare -o - (several files) accepted"
"$SETAE" material fit "$DMA" -o "$T/m1.ini" >/dev/null || fail "material fit -o"
"$SETAE" material fit "$DMA" --out="$T/m2.ini" --terms=auto >/dev/null || fail "material fit --out="
cmp -s "$T/m1.ini" "$T/m2.ini" || fail "material fit: -o, --out= differ"
"$SETAE" fit "$FS" "$FD" --vary=adhesion.p_c -o "$T/f1.ini" >"$T/f1.txt" || fail "fit -o, --vary="
"$SETAE" fit "$FS" "$FD" --vary adhesion.p_c --out="$T/f2.ini" >/dev/null || fail "fit --out="
cmp -s "$T/f1.ini" "$T/f2.ini" || fail "fit: -o, --out= differ"
"$SETAE" sweep "$SRC/models/sweep_slp.ini" --vary=protocol.V=0.01:0.02:3 -o "$T/s1.csv" >"$T/s1.txt" ||
  fail "sweep -o, --vary="
"$SETAE" sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.01:0.02:3 --out="$T/s2.csv" >/dev/null ||
  fail "sweep --out="
cmp -s "$T/s1.csv" "$T/s2.csv" || fail "sweep: -o, --out= differ"
"$SETAE" sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.01:0.02:3 -o - >"$T/o" 2>"$T/e"
[ $? -eq 2 ] && [ ! -s "$T/o" ] || fail "sweep -o - accepted"
"$SETAE" formulas "$SRC/models/schapery_standard_solid.ini" --rtol=1e-9 --rtol-check=0 >"$T/fo1" ||
  fail "formulas --rtol="
"$SETAE" formulas "$SRC/models/schapery_standard_solid.ini" --rtol 1e-9 --rtol-check 0 >"$T/fo2"
cmp -s "$T/fo1" "$T/fo2" || fail "formulas: --rtol= differs from --rtol"

# --- '-o -': stdout is the file, the summary on stderr
"$SETAE" run "$M" -o - >"$T/so.csv" 2>"$T/so.txt" || fail "run -o -: exit $?"
cmp -s "$T/so.csv" "$T/a.csv" || fail "run -o -: stdout is not the CSV that --out writes"
grep -q '^Q_pulloff = ' "$T/so.txt" && grep -q '^csv = -$' "$T/so.txt" || fail "run -o -: no summary on stderr"
"$SETAE" run "$M" -o - --format json >"$T/so2.csv" 2>"$T/so2.json" || fail "run -o - --format json"
cmp -s "$T/so2.csv" "$T/a.csv" || fail "run -o - --format json: stdout"
python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$T/so2.json" || fail "run -o -: the JSON on stderr"
# a failed output transaction: nothing on stdout, exit 2
"$SETAE" run "$M" -o - --pressure-at 1 --pressure-out "$T/nodir/p.csv" >"$T/so3" 2>"$T/e"
[ $? -eq 2 ] && [ ! -s "$T/so3" ] || fail "run -o - with a failing second output: stdout $(wc -c <"$T/so3") bytes"
# a failed run (bad scene): nothing on stdout
printf '[punch]\nR = -1\n' >"$T/bad.ini"
"$SETAE" run "$T/bad.ini" -o - >"$T/so4" 2>/dev/null
[ $? -eq 2 ] && [ ! -s "$T/so4" ] || fail "run -o - on a bad scene wrote to stdout"
"$SETAE" run "$SRC/models/discrete_flat_layer.ini" -o - >"$T/so5" 2>"$T/e"
[ $? -eq 2 ] && [ ! -s "$T/so5" ] || fail "run -o - on a discrete scene: $(cat "$T/e")"
"$SETAE" material fit "$DMA" -o - >"$T/m3.ini" 2>"$T/m3.txt" || fail "material fit -o -"
cmp -s "$T/m3.ini" "$T/m1.ini" || fail "material fit -o -: stdout is not the material file"
grep -q '^E_inf = ' "$T/m3.txt" || fail "material fit -o -: no summary on stderr"
"$SETAE" fit "$FS" "$FD" --vary adhesion.p_c -o - >"$T/f3.ini" 2>"$T/f3.txt" || fail "fit -o -"
cmp -s "$T/f3.ini" "$T/f1.ini" || fail "fit -o -: stdout is not the fitted scene"
grep -q '^status = converged' "$T/f3.txt" || fail "fit -o -: no summary on stderr"
ls -d "${TMPDIR:-/tmp}"/setae-stdout-* >/dev/null 2>&1 && fail "'-o -' left a temporary directory"

# --- JSON: one object on one line, the text's keys and values
# kvcheck TEXT JSON: key = value lines against the JSON object
kvcheck() {
  python3 - "$1" "$2" <<'PY' || fail "$3: JSON differs from the text"
import json, math, sys
text = [l.rstrip("\n") for l in open(sys.argv[1]) if l.strip()]
raw = open(sys.argv[2]).read()
assert raw.count("\n") == 1 and raw.endswith("\n"), "not one line"
obj = json.loads(raw, object_pairs_hook=lambda p: p)  # keep every key, in order
tk = [l.split(" = ", 1) for l in text]
assert [k for k, _ in tk] == [k for k, _ in obj], ([k for k, _ in tk], [k for k, _ in obj])
for (k, tv), (_, jv) in zip(tk, obj):
    if jv is None:
        assert tv == "nan", (k, tv)
    elif isinstance(jv, str):
        assert jv == tv, (k, jv, tv)
    elif isinstance(jv, bool):
        raise AssertionError((k, jv))
    elif isinstance(jv, int):
        assert str(jv) == tv, (k, jv, tv)
    else:
        t = float(tv)
        digits = len(tv.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")) or 1
        assert abs(jv - t) <= 10 ** (1 - digits) * abs(t) + 1e-300, (k, jv, tv)
PY
}
"$SETAE" material fit "$DMA" -o "$T/m4.ini" >"$T/mt.txt" && "$SETAE" material fit "$DMA" -o "$T/m4.ini" --format json >"$T/mt.json" ||
  fail "material fit --format json"
kvcheck "$T/mt.txt" "$T/mt.json" "material fit"
"$SETAE" fit "$FS" "$FD" --vary adhesion.p_c >"$T/ft.txt" && "$SETAE" fit "$FS" "$FD" --vary adhesion.p_c --format json >"$T/ft.json" ||
  fail "fit --format json"
kvcheck "$T/ft.txt" "$T/ft.json" "fit"
"$SETAE" sweep "$SRC/models/sweep_slp.ini" --vary protocol.V=0.01:0.02:3 -o "$T/s3.csv" --format json >"$T/st.json" ||
  fail "sweep --format json"
kvcheck "$T/s1.txt" <(sed "s#$T/s3.csv#$T/s1.csv#" "$T/st.json") "sweep"
"$SETAE" run "$M" -o "$T/r.csv" >"$T/rt.txt" && "$SETAE" run "$M" -o "$T/r.csv" --format json >"$T/rt.json" || fail "run json"
kvcheck "$T/rt.txt" "$T/rt.json" "run"

# formulas: the top keys, the parameters and each block's keys in the text's order
F=$SRC/models/schapery_standard_solid.ini
"$SETAE" formulas "$F" --rtol-check 0 >"$T/fo.txt" && "$SETAE" formulas "$F" --rtol-check 0 --format json >"$T/fo.json" ||
  fail "formulas json"
python3 - "$T/fo.txt" "$T/fo.json" <<'PY' || fail "formulas: JSON differs from the text"
import json, sys
blocks = open(sys.argv[1]).read().strip().split("\n\n")
raw = open(sys.argv[2]).read()
assert raw.count("\n") == 1, "not one line"
o = json.loads(raw)
head = [l.split(" = ", 1) for l in blocks[0].split("\n")]
assert [k for k, _ in head[:4]] == list(o)[:4] and list(o)[4:] == ["params", "formulas"], list(o)
assert [k for k, _ in head[4:]] == list(o["params"]), "params"
for k, v in head[4:]:
    j = o["params"][k]
    assert (j is None and v == "nan") or abs(j - float(v)) <= 1e-9 * abs(float(v)), (k, j, v)
assert len(o["formulas"]) == len(blocks) - 1
for b, f in zip(blocks[1:], o["formulas"]):
    kv = [l.split(" = ", 1) for l in b.split("\n")]
    assert [k for k, _ in kv] == list(f), ([k for k, _ in kv], list(f))
    d = dict(kv)
    assert f["formula"] == d["formula"] and f["verdict"] == d["verdict"] and f["reason"] == d["reason"]
    for k in ("value", "converged", "check"):
        assert (f[k] is None and d[k] == "nan") or abs(f[k] - float(d[k])) <= 1e-9 * abs(float(d[k])) + 1e-300, k
    assert all(type(f[k]) is float or f[k] is None for k in ("value", "rel_diff", "predicted_error"))
PY
grep -q '"rtol":1e-10' "$T/fo.json" && ! grep -q '": *[0-9]*[,}]' "$T/fo.json" ||
  fail "formulas: a number without a fraction or an exponent"

# compare: text, JSON and compare.csv (units in its header, the scene's own row first)
P=$SRC/models/fibrillar_pdms_file.ini
"$SETAE" compare "$P" "$SS" -o "$T/cp" >"$T/cp.txt" 2>/dev/null || fail "compare: exit $?"
"$SETAE" compare "$P" "$SS" -o "$T/cp" --format json >"$T/cp.json" 2>/dev/null || fail "compare json: exit $?"
[ "$(head -1 "$T/cp/compare.csv")" = "material,source,rho,t_inc[s],Q_pulloff[N],t_pulloff[s],t_end[s],kind,steps" ] ||
  fail "compare.csv header: $(head -1 "$T/cp/compare.csv")"
python3 - "$T/cp.txt" "$T/cp.json" "$T/cp/compare.csv" <<'PY' || fail "compare: text, JSON and CSV disagree"
import csv, json, sys
lines = open(sys.argv[1]).read().strip().split("\n")
raw = open(sys.argv[2]).read()
assert raw.count("\n") == 1, "not one line"
o = json.loads(raw)
assert list(o) == ["scene", "out_dir", "table", "rows"] + (["figure"] if "figure" in o else []), list(o)
head = dict(l.split(" = ", 1) for l in lines[:3])
assert head == {k: o[k] for k in ("scene", "out_dir", "table")}, head
cols = lines[3].split()
rows = [l.split() for l in lines[4:] if " = " not in l]
assert len(rows) == 2 and len(o["rows"]) == 2
assert rows[0][0] == "fibrillar_pdms_file" and rows[0][1] == "scene" and rows[1][:2] == ["standard_solid", "material"]
tab = list(csv.reader(open(sys.argv[3])))
assert [c.split("[")[0] for c in tab[0]] == cols
for t, j, c in zip(rows, o["rows"], tab[1:]):
    assert list(j) == cols, list(j)
    for k, tv, cv in zip(cols, t, c):
        jv = j[k]
        if isinstance(jv, str): assert jv == tv == cv, (k, jv, tv, cv)
        elif jv is None: assert tv == cv == "nan", k
        elif isinstance(jv, int): assert str(jv) == tv == cv
        else:
            assert float(cv) == jv, (k, cv, jv)  # the CSV reads back as the same double
            assert abs(float(tv) - jv) <= 1e-8 * abs(jv), (k, tv, jv)
# the scene's own material: rho of pdms_8term differs from the standard solid's
assert o["rows"][0]["rho"] != o["rows"][1]["rho"]
PY

# setae help keys: every key sweep and fit vary (the issue-21 keys among them), one a line, and
# each one a key the editor knows (a sweep over it is refused only as "does not apply", never as
# an unknown key)
"$SETAE" help keys >"$T/keys" 2>"$T/e" || fail "help keys: exit $?"
for k in punch.R adhesion.Gc foundation.spacing foundation.b foundation.l foundation.E_inf protocol.V; do
  grep -qx "  $k" "$T/keys" || fail "help keys: no $k"
done
while read -r k; do
  out=$("$SETAE" sweep "$SRC/models/winkler_slp.ini" --vary "$k=1,2" --out "$T/k.csv" 2>&1)
  echo "$out" | grep -q "unknown key" && fail "help keys lists $k, which sweep calls unknown: $out"
done < <(sed -n 's/^  \([a-z_]*\.[A-Za-z_]*\)$/\1/p' "$T/keys")

[ $fails -eq 0 ] && echo "cli_gnu: all checks passed"
exit $fails
