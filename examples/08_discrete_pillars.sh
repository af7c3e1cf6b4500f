#!/usr/bin/env bash
# 08_discrete_pillars.sh: a discrete pillar array, pillar snapshots and avalanches.
# models/discrete_flat_layer.ini: a flat punch on a square array of pillars on a backing layer,
# law pc, pressed and pulled off. The run writes the history, every pillar at t = 5 and 30
# (--pillars-at, --pillars-out) and one row per detachment event (--avalanches-out). Checked:
# n_pillars rows per snapshot time; at each snapshot the pillar forces sum to the history's Q
# (Q = sum P_j); the avalanche rows number detach_events, their largest is largest_avalanche,
# and their sizes sum to the pillars that left (the 'detached' pillars after full detachment).
# Usage: SETAE=path/to/setae bash examples/08_discrete_pillars.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

"$SETAE" run "$SRC/models/discrete_flat_layer.ini" --out history.csv --pillars-at 5,30 \
  --pillars-out pillars.csv --avalanches-out avalanches.csv >summary.txt
grep -E '^(n_pillars|n_contact_max|Q_pulloff|detach_events|largest_avalanche|method|end) ' summary.txt
val() { sed -n "s/^$1 = //p" summary.txt; }
np=$(val n_pillars)
for t in 5 30; do
  n=$(awk -F, -v t="$t" 'NR > 1 && $1 == t { n++ } END { print n + 0 }' pillars.csv)
  [ "$n" = "$np" ] || { echo "t = $t: $n pillar rows, want n_pillars = $np" >&2; exit 1; }
  P=$(awk -F, -v t="$t" 'NR > 1 && $1 == t { s += $4 } END { printf "%.17g", s }' pillars.csv)
  Q=$(awk -F, -v t="$t" 'NR > 1 && $1 == t { q = $4 } END { printf "%.17g", q }' history.csv)
  awk -v p="$P" -v q="$Q" 'BEGIN { e = p - q; if (e < 0) e = -e; s = q < 0 ? -q : q; exit !(e <= 1e-9 * (s + 1)) }' ||
    { echo "t = $t: sum P_j = $P, history Q = $Q" >&2; exit 1; }
done
[ "$(head -1 avalanches.csv)" = "t,delta,Q_before,Q_after,size,r_min,r_max,clusters" ] ||
  { echo "avalanche header: $(head -1 avalanches.csv)" >&2; exit 1; }
awk -F, -v ev="$(val detach_events)" -v big="$(val largest_avalanche)" \
  'NR > 1 { n++; s += $5; if ($5 > m) m = $5 } END { print s > "sum"; exit !(n == ev && m == big) }' avalanches.csv ||
  { echo "avalanches.csv does not match detach_events/largest_avalanche" >&2; exit 1; }
[ "$(val detached)" = yes ] || { echo "the array did not detach" >&2; exit 1; }
# after full detachment every pillar that touched has left: the 'detached' pillars at t = 30
# (after t_end) are the pillars the avalanches count
awk -v te="$(val t_end)" 'BEGIN { exit !(te < 30) }' || { echo "t_end = $(val t_end) is not before 30" >&2; exit 1; }
nd=$(awk -F, 'NR > 1 && $1 == 30 && $6 == "detached" { n++ } END { print n + 0 }' pillars.csv)
[ "$nd" = "$(cat sum)" ] || { echo "$nd pillars detached, the avalanches sum to $(cat sum)" >&2; exit 1; }
echo "ok: $np pillars, sum P_j = Q at each snapshot, $(val detach_events) avalanches of $(cat sum) pillars"
