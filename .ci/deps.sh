#!/usr/bin/env bash
# deps.sh: installs the Debian packages setae needs, if any is missing (run as root).
# With --dev also what the full test run needs: clang and its runtime (libFuzzer, sanitizers),
# and OpenMPI for the MPI build of setae sweep.
set -euo pipefail
pkgs=(cmake make gcc pkg-config libsundials-dev libgsl-dev libinih-dev libfftw3-dev libcjson-dev jq gnuplot-nox help2man)
# the Python binding (python/setae, cffi in ABI mode) and its tests (pytest)
pkgs+=(python3 python3-cffi python3-numpy python3-pytest python3-matplotlib)
if [ "${1:-}" = "--dev" ]; then pkgs+=(clang-14 libclang-rt-14-dev libopenmpi-dev openmpi-bin); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
