#!/usr/bin/env bash
# test.sh: install what is missing, then
#   1. a Release build with warnings as errors and every test;
#   1b. the setae program built with MPI (-DSETAE_MPI=ON): a 2-rank sweep equals the serial one;
#   2. the same suite built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc);
#   3. each libFuzzer target (clang) for SETAE_FUZZ_SECONDS (default 60) from the shipped scenes,
#      after a check that the library is instrumented; each target's final coverage is printed.
# Progress goes to stderr; any failure stops the run with a nonzero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/deps.sh --dev
jobs=$(nproc)
stage() { echo "== $* ($(date -u +%T))" >&2; }

stage "release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSETAE_WERROR=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

stage "MPI build of setae sweep: 2 ranks against the serial map"
cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=Release -DSETAE_WERROR=ON -DSETAE_MPI=ON >/dev/null
cmake --build build-mpi -j"$jobs" --target setae_cli
bash tests/cli_sweep_mpi.sh build-mpi/setae build/setae .

stage "sanitizer build (ASan + UBSan) and tests"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSETAE_SANITIZE=ON -DSETAE_WERROR=ON >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs"

if [ -f tests/fuzz/run.sh ]; then
  stage "fuzz targets, ${SETAE_FUZZ_SECONDS:-60} s each"
  CC=clang-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSETAE_FUZZ=ON >/dev/null
  cmake --build build-fuzz -j"$jobs"
  # every object of libsetae must carry the coverage counters and ASan, or the fuzzers are blind
  bash tests/fuzz/check_instrumented.sh build-fuzz .
  ctest --test-dir build-fuzz --output-on-failure -j"$jobs" -L fuzz
  bash tests/fuzz/run.sh build-fuzz "${SETAE_FUZZ_SECONDS:-60}"
fi
stage "done"
