#!/usr/bin/env bash
# check_instrumented.sh: fails unless every object of libsetae in a SETAE_FUZZ=ON build carries
# libFuzzer's coverage instrumentation (references to __sanitizer_cov_* / __sancov_*) and
# AddressSanitizer's (__asan_*): each object of the object library setae_objects, one per source
# file of src/lib, and each member of libsetae.a. Without them the fuzzers see only their harness
# (coverage stays at a few dozen edges) and memory errors in the library go unnoticed.
# Usage: tests/fuzz/check_instrumented.sh BUILD_DIR [SOURCE_DIR]
# Exit status: 0 when all are instrumented, 1 when one is not, 2 on a usage error.
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [SOURCE_DIR]" >&2
  exit 2
fi
BUILD=$1
SRC=${2:-$(cd "$(dirname "$0")/../.." && pwd)}
NM=${NM:-nm}
command -v "$NM" >/dev/null || { echo "$0: $NM not found" >&2; exit 2; }
objdir="$BUILD/CMakeFiles/setae_objects.dir"
lib="$BUILD/libsetae.a"
[ -d "$objdir" ] || { echo "$0: no $objdir (not a setae build directory)" >&2; exit 2; }
[ -f "$lib" ] || { echo "$0: no $lib (build the target setae first)" >&2; exit 2; }

# report LISTING NAMES...: for each NAME (the FILE part of nm -A's "FILE: ... SYMBOL" lines in
# the file LISTING), a line "NOT INSTRUMENTED" unless it references both kinds of symbol
report() {
  local listing=$1
  shift
  printf '%s\n' "$@" | awk -v listing="$listing" '
    BEGIN {
      while ((getline l < listing) > 0) {
        i = index(l, ": "); if (i == 0) continue
        f = substr(l, 1, i - 1); sym = l; sub(/.*[ \t]/, "", sym)
        if (sym ~ /^(__sanitizer_cov_|__sancov_)/) cov[f] = 1
        if (sym ~ /^__asan_/) asan[f] = 1
      }
    }
    {
      miss = ""
      if (!($0 in cov)) miss = "sanitizer coverage (__sanitizer_cov_*, __sancov_*)"
      if (!($0 in asan)) miss = miss (miss == "" ? "" : " and ") "AddressSanitizer (__asan_*)"
      if (miss != "") print "NOT INSTRUMENTED " $0 ": no " miss " symbols"
    }'
}

tmp=$(mktemp "${TMPDIR:-/tmp}/setae_nm.XXXXXX")
trap 'rm -f "$tmp"' EXIT
bad=0
nsrc=$(find "$SRC/src/lib" -name '*.c' | wc -l)

# the objects of setae_objects, one per source file
mapfile -t objs < <(find "$objdir" -name '*.o' | sort)
if [ "${#objs[@]}" -ne "$nsrc" ]; then
  echo "NOT INSTRUMENTED: ${#objs[@]} objects in $objdir for $nsrc sources in src/lib"
  bad=$((bad + 1))
fi
if [ "${#objs[@]}" -gt 0 ]; then
  "$NM" -A "${objs[@]}" >"$tmp" 2>/dev/null
  out=$(report "$tmp" "${objs[@]}")
  [ -n "$out" ] && { echo "$out"; bad=$((bad + $(wc -l <<<"$out"))); }
fi

# the archive the fuzz targets link: each member on its own
mapfile -t members < <(ar t "$lib" | sort)
if [ "${#members[@]}" -ne "$nsrc" ]; then
  echo "NOT INSTRUMENTED: ${#members[@]} members in libsetae.a for $nsrc sources in src/lib"
  bad=$((bad + 1))
fi
"$NM" -A "$lib" 2>/dev/null | sed "s|^$lib:||" >"$tmp"
out=$(report "$tmp" "${members[@]}")
[ -n "$out" ] && { echo "$out" | sed 's/^NOT INSTRUMENTED /NOT INSTRUMENTED libsetae.a:/'; bad=$((bad + $(wc -l <<<"$out"))); }

if [ $bad -ne 0 ]; then
  echo "FAIL: $bad problem(s): libsetae is not built with the fuzz instrumentation (the options must sit on setae_objects, which compiles the sources)"
  exit 1
fi
echo "ok: ${#objs[@]} objects and ${#members[@]} members of libsetae.a carry sanitizer coverage and ASan instrumentation"
