#!/usr/bin/env bash
# 09_filippov2024.sh: the worked example on a measured 361-pillar array (Filippov et al., Front.
# Phys. 12, 1412352 (2024); validation/README.md, "A fit to a measured array"), its cheap half.
# The scene validation/scenes/filippov2024_s361.ini with the material fitted there to the 15 N
# hold (E_inf = 0.642, rho = 0.512, tau = 33 s), then the pillar strength P_c fitted to the
# measured pull-off forces at 10, 20, 30 N (validation/data/filippov2024/s361_pulloff.csv), a
# summary-curve fit (--x protocol.delta_max --y Q_pulloff). Checked: the fit converges, P_c is
# within one standard error of the 6.2e-4 N of validation/README.md (se 1.8e-4), chi2/dof is large (the
# model misses the preload trend: the pull-off under a flat plate does not depend on the
# preload), and a sweep at the fitted P_c over the measured preloads gives the same Q_pulloff at
# every one to 1e-9. About 10 s.
# Usage: SETAE=path/to/setae bash examples/09_filippov2024.sh
set -euo pipefail
SETAE=${SETAE:-setae}
case $SETAE in */*) SETAE=$(cd "$(dirname "$SETAE")" && pwd)/$(basename "$SETAE") ;; esac
SRC=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"

D=$SRC/validation/data/filippov2024
sed -e 's/^rho = 0.7$/rho = 0.512/' -e 's/^tau = 5$/tau = 33/' -e 's/^E_inf = 1$/E_inf = 0.642/' \
  "$SRC/validation/scenes/filippov2024_s361.ini" >hold.ini
grep -qx "tau = 33" hold.ini && grep -qx "E_inf = 0.642" hold.ini || { echo "scene not edited" >&2; exit 1; }
# the rows of 10, 20, 30 N (the 3rd, 5th and 7th data rows)
awk '/^#/ { next } { n++ } n == 1 || n == 4 || n == 6 || n == 8 { print }' "$D/s361_pulloff.csv" >fit.csv
"$SETAE" fit hold.ini fit.csv --x protocol.delta_max --y Q_pulloff --vary adhesion.P_c \
  --start 0.001 --rtol 1e-8 --threads 2 --out pc.ini >fit.txt
cat fit.txt
val() { sed -n "s/^$1 = //p" "$2"; }
case $(val status fit.txt) in converged*) ;; *) echo "the fit did not converge" >&2; exit 1 ;; esac
awk -v p="$(val adhesion.P_c fit.txt)" -v s="$(val adhesion.P_c.se fit.txt)" -v c="$(val chi2_dof fit.txt)" \
  'BEGIN { e = p - 6.2e-4; if (e < 0) e = -e; exit !(s > 1e-4 && s < 3e-4 && e <= s && c > 5) }' ||
  { echo "P_c, se or chi2/dof not those of validation/README.md" >&2; exit 1; }
dl=$(awk -F, '/^#/ || /^protocol/ { next } { printf "%s%s", s, $1; s = "," }' "$D/s361_pulloff.csv")
"$SETAE" sweep pc.ini --vary "protocol.delta_max=$dl" --rtol 1e-8 --threads 2 --out map.csv >/dev/null
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "Q_pulloff") c = i; next } /^#/ { next }
  { n++; q[n] = $c } END { for (i = 2; i <= n; i++) { e = q[i] - q[1]; if (e < 0) e = -e; if (!(e <= 1e-9 * -q[1])) bad = 1 }
    printf "model Q_pulloff at all %d preloads: %s N\n", n, q[1]; exit !(n == 8 && !bad && q[1] < 0) }' map.csv ||
  { echo "the model's pull-off depends on the preload" >&2; exit 1; }
echo "ok: P_c = $(val adhesion.P_c fit.txt) +- $(val adhesion.P_c.se fit.txt) N, chi2/dof = $(val chi2_dof fit.txt)"
