#!/usr/bin/env bash
# The pull-off of the shipped 361-pillar sample (models/array_rect_361.ini: 19 x 19 square,
# half-space backing, rheometer plate) with lambda_s = punch (2b) and uniform (3 pi^2 b/16), for
# pillar heights l = 1, 2, 4, 8 b and the laws pc (P_c = 0.3) and slp (dl_max = 0.1).
# Usage: validation/lambda_s_table.sh [path/to/setae]   (prints a markdown table)
set -euo pipefail
SETAE=${1:-build/setae}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| law | l/b | c0 b (punch) | c0 b (uniform) | Q_pulloff punch | Q_pulloff uniform | change |"
echo "|---|---|---|---|---|---|---|"
for law in pc slp; do
  for l in 1 2 4 8; do
    q=()
    for ls in punch uniform; do
      sed -e "s/^l = 4/l = $l/" -e "s/^ny = 19/ny = 19\nlambda_s = $ls/" \
        "$here/models/array_rect_361.ini" > "$tmp/s.ini"
      if [ "$law" = slp ]; then
        sed -i -e 's/^law = pc/law = slp/' -e 's/^P_c = 0.3/dl_max = 0.1/' "$tmp/s.ini"
      fi
      q+=("$("$SETAE" run "$tmp/s.ini" | sed -n 's/^Q_pulloff = //p')")
    done
    awk -v law="$law" -v l="$l" -v a="${q[0]}" -v b="${q[1]}" 'BEGIN {
      pi = atan2(0, -1); lf = pi * 0.75 / l;
      printf "| %s | %s | %.4f | %.4f | %.6g | %.6g | %+.2f %% |\n", law, l, 1/lf + 1/2,
             1/lf + 16/(3*pi*pi), a, b, 100 * (b - a) / a }'
  done
done
