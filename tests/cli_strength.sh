#!/usr/bin/env bash
# cli_strength.sh: [adhesion] strength (issue 20) from the command line: the summary names the
# law, shape and seed; --pillars-out has the strength column (P_c times the sample); a sweep over
# adhesion.seed gives the same map on 1 and 2 threads (and different pull-offs per seed); bad
# input is one FILE:LINE line naming the key, exit 2, no output file.
# Usage: cli_strength.sh SETAE SRCDIR
set -u
SETAE=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

cat >"$T/s.ini" <<'INI'
[material]
model = standard-solid
rho = 0.999999
tau = 1

[foundation]
type = discrete
E_inf = 1
nu = 0.5
b = 1
l = 4
spacing = 4
lattice = square
backing = none
patch = rectangle
nx = 6
ny = 6

[punch]
shape = flat
radius_p = 100

[protocol]
type = step-hold-retract
control = displacement
delta_max = 0.5
t_hold = 1
V = 0.5

[adhesion]
law = pc
P_c = 0.3
strength = weibull
m = 5
seed = 7

[output]
n = 21
INI

out=$("$SETAE" run "$T/s.ini" --out "$T/o.csv" --pillars-at 0 --pillars-out "$T/p.csv" 2>"$T/err")
[ $? -eq 0 ] || fail "good run: $(cat "$T/err")"
echo "$out" | grep -q "^strength = weibull$" || fail "summary strength"
echo "$out" | grep -q "^strength_m = 5$" || fail "summary strength_m"
echo "$out" | grep -q "^strength_seed = 7$" || fail "summary strength_seed"
[ "$(head -1 "$T/p.csv")" = "t,x,y,P,delta,state,strength" ] || fail "pillar header"
# 36 strengths, all positive, not all equal
[ "$(awk -F, 'NR > 1 && $7 > 0' "$T/p.csv" | cut -d, -f7 | sort -u | wc -l)" -eq 36 ] ||
  fail "36 distinct positive strengths"
# the same run again: the same strengths, bit for bit (17 digits)
"$SETAE" run "$T/s.ini" --out "$T/o2.csv" --pillars-at 0 --pillars-out "$T/p2.csv" >/dev/null 2>&1
cmp -s "$T/p.csv" "$T/p2.csv" || fail "the same seed gave different pillars"

# a sweep over seeds: 1 and 2 threads give the same map; the seeds differ in Q_pulloff
for k in 1 2; do
  "$SETAE" sweep "$T/s.ini" --vary adhesion.seed=1,2,3,4 --out "$T/m$k.csv" --threads $k \
    >/dev/null 2>"$T/err" || fail "sweep on $k threads: $(cat "$T/err")"
done
cmp -s "$T/m1.csv" "$T/m2.csv" || fail "the sweep on 1 and 2 threads differs"
col=$(head -1 "$T/m1.csv" | tr ',' '\n' | grep -n '^Q_pulloff$' | cut -d: -f1)
[ "$(tail -4 "$T/m1.csv" | cut -d, -f"$col" | sort -u | wc -l)" -eq 4 ] || fail "four seeds, four pull-offs"

# bad input
bad() { # sed expression, expected line:message substring
  sed "$1" "$T/s.ini" >"$T/b.ini"
  rm -f "$T/b.csv"
  "$SETAE" run "$T/b.ini" --out "$T/b.csv" >/dev/null 2>"$T/b.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc"
  [ "$(wc -l <"$T/b.err")" -eq 1 ] || fail "$1: not one line: $(cat "$T/b.err")"
  grep -qF "$2" "$T/b.err" || fail "$1: want '$2', got: $(cat "$T/b.err")"
  [ -e "$T/b.csv" ] && fail "$1: output written"
}
bad 's/^m = 5$//' "b.ini:30: [adhesion] m: missing required key for strength = weibull"
bad 's/^m = 5$/m = 0/' "b.ini:34: [adhesion] m: expected a number > 0, got '0'"
bad 's/^m = 5$/m = -2/' "b.ini:34: [adhesion] m: expected a number > 0"
bad 's/^m = 5$/cv = 0.2/' "b.ini:34: [adhesion] cv: key not used by strength = weibull"
bad 's/^m = 5$/cv = -1/; s/^strength = weibull$/strength = normal/' \
  "b.ini:34: [adhesion] cv: expected a number in [0, 1e60], got '-1'"
bad 's/^m = 5$//; s/^strength = weibull$/strength = lognormal/' \
  "b.ini:30: [adhesion] cv: missing required key for strength = lognormal"
bad 's/^seed = 7$/seed = 1.5/' "b.ini:35: [adhesion] seed: expected an integer in [0, 4294967295], got '1.5'"
bad 's/^seed = 7$/seed = 4294967296/' "b.ini:35: [adhesion] seed: expected an integer"
bad 's/^seed = 7$/seed = abc/' "b.ini:35: [adhesion] seed: expected an integer"
bad 's/^strength = weibull$/strength = gamma/' "b.ini:33: [adhesion] strength: expected 'uniform', 'weibull'"
bad 's/^strength = weibull$//' "b.ini:34: [adhesion] m: key not used without strength"
bad 's/^strength = weibull$/strength = uniform/' "b.ini:34: [adhesion] m: key not used by strength = uniform"
bad 's/^law = pc$/law = none/; s/^P_c = 0.3$//' "b.ini:33: [adhesion] strength: a strength law other than uniform needs an adhesion law with a strength"
bad 's/^type = discrete$/type = fibrillar/; /^backing/d; /^patch/d; /^nx/d; /^ny/d; s/^shape = flat$/shape = sphere\nR = 100/; /^radius_p/d; s/^P_c = 0.3$/p_c = 0.01/' \
  "[adhesion] strength: strength statistics (a strength law other than uniform) need [foundation] type = discrete"
# a modulus so small that a sample leaves the scale range: refused before any step
bad 's/^m = 5$/m = 0.01/' "the strength of pillar"

[ $fails -eq 0 ] && echo "cli_strength: all checks passed"
exit $((fails > 0))
