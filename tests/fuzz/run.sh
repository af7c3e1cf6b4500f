#!/usr/bin/env bash
# run.sh: runs every fuzz target of a SETAE_FUZZ=ON build for SECONDS each (default 60), seeded
# with models/ and tests/inputs/ from the source tree. New corpus entries and crash, leak and
# timeout artifacts go to a scratch directory (SETAE_FUZZ_DIR, default a new temporary one).
# Prints each target's final coverage (libFuzzer's last "cov:" status line and its stat:: lines).
# Exit status: 0 when no target found anything, 1 otherwise, 2 on a usage error.
# Usage: tests/fuzz/run.sh BUILD_DIR [SECONDS]
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [SECONDS]" >&2
  exit 2
fi
BUILD=$1
SECS=${2:-60}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${SETAE_FUZZ_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/setae_fuzz.XXXXXX")}
targets=$(find "$BUILD/tests/fuzz" -maxdepth 1 -type f -name 'fuzz_*' -perm -u+x 2>/dev/null | sort)
if [ -z "$targets" ]; then
  echo "$0: no fuzz targets in $BUILD/tests/fuzz (configure with -DSETAE_FUZZ=ON and clang)" >&2
  exit 2
fi
fails=0
for t in $targets; do
  name=$(basename "$t")
  dir="$OUT/$name"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  dict=()
  [ -f "$SRC/tests/fuzz/$name.dict" ] && dict=("-dict=$SRC/tests/fuzz/$name.dict")
  "$t" "$dir/corpus" "$SRC/models" "$SRC/tests/inputs" "${dict[@]}" \
    -max_total_time="$SECS" -timeout="${SETAE_FUZZ_TIMEOUT:-10}" -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/" >"$dir/log" 2>&1
  rc=$?
  found=$(find "$dir/artifacts" -type f | wc -l)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  # the final coverage: libFuzzer's last status line (cov: edges, ft: features, corp: entries)
  # and its -print_final_stats lines, in the log of the run
  last=$(grep -E '^#[0-9]+' "$dir/log" | grep -E ' cov: ' | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  echo "cov  $name: cov ${cov:-?} ft ${ft:-?} after ${execs:-?} inputs (${last:-no status line})"
  grep -E '^stat::' "$dir/log" | sed "s/^/     $name /"
  if [ $rc -ne 0 ] || [ "$found" -gt 0 ]; then
    echo "FAIL $name: exit $rc, $found artifact(s) in $dir/artifacts (log: $dir/log)"
    grep -m 20 -E "ERROR|SUMMARY|fuzz_scene:|runtime error" "$dir/log"
    fails=$((fails + 1))
  else
    echo "ok   $name: cov ${cov:-?}, ${execs:-?} inputs in ${SECS} s, corpus $(find "$dir/corpus" -type f | wc -l) (in $dir)"
  fi
done
[ $fails -eq 0 ]
