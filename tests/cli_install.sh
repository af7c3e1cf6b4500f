#!/usr/bin/env bash
# cli_install.sh: setae as a dependency. Installs the build into a scratch prefix
# (cmake --install), checks what is there (headers, libsetae.so.0 and libsetae.a, the CLI, the
# CMake package, setae.pc), then builds tests/consumer/main.c against the INSTALLED tree four
# ways and runs each on models/winkler_slp.ini (it checks the solver against closed forms):
#   find_package(setae) + setae::setae (shared), + setae::setae_static,
#   cc $(pkg-config --cflags --libs setae), and pkg-config --static against libsetae.a (the
#   README's lines).
# Usage: cli_install.sh CMAKE BUILD_DIR SRC_DIR CC PKG_CONFIG VERSION
set -u
CMAKE=$1
BUILD=$2
SRC=$3
CC=$4
PKG_CONFIG=$5
VERSION=$6
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
step() { echo "-- $*" >&2; }
P=$T/prefix
SCENE=$SRC/models/winkler_slp.ini

step "cmake --install $BUILD --prefix $P"
"$CMAKE" --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1 || { cat "$T/install.log" >&2; exit 1; }
lib=$(dirname "$(find "$P" -name setae.pc | head -1)")
lib=${lib%/pkgconfig}
[ -n "$lib" ] && [ -d "$lib" ] || { echo "FAIL: no setae.pc installed" >&2; exit 1; }
for h in "$SRC"/include/setae/*.h; do
  [ -f "$P/include/setae/$(basename "$h")" ] || fail "header $(basename "$h") not installed"
done
[ -f "$P/include/setae/version.h" ] || fail "setae/version.h not installed"
grep -q "#define SETAE_VERSION_STRING \"$VERSION\"" "$P/include/setae/version.h" || fail "version.h is not $VERSION"
[ -f "$lib/libsetae.a" ] || fail "libsetae.a not installed"
# issue 21: the man page, generated from the help text (help2man), installed with the program
if command -v help2man >/dev/null; then
  [ -f "$P/share/man/man1/setae.1" ] && grep -q "^\.SS setae run" "$P/share/man/man1/setae.1" ||
    fail "the man page share/man/man1/setae.1 is not installed (or has no COMMANDS section)"
fi
[ -f "$lib/libsetae.so.$VERSION" ] && [ -L "$lib/libsetae.so.${VERSION%%.*}" ] && [ -L "$lib/libsetae.so" ] ||
  fail "libsetae.so.$VERSION and its links not installed"
soname=$(readelf -d "$lib/libsetae.so" 2>/dev/null | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
[ "$soname" = "libsetae.so.${VERSION%%.*}" ] || fail "soname '$soname', want libsetae.so.${VERSION%%.*}"
# the shared library exports the setae_ names only
other=$(nm -D --defined-only "$lib/libsetae.so" | awk 'NF == 3 && $3 !~ /^setae_/ {print $3}' | head -3)
[ -z "$other" ] || fail "libsetae.so exports $other"
[ -x "$P/bin/setae" ] && [ "$("$P/bin/setae" --version)" = "setae $VERSION" ] || fail "the installed CLI"
[ -f "$lib/cmake/setae/setaeConfig.cmake" ] && [ -f "$lib/cmake/setae/setaeConfigVersion.cmake" ] ||
  fail "setaeConfig.cmake / setaeConfigVersion.cmake not installed"

# run NAME EXE [env...]: the consumer must pass (it prints its comparison)
run() {
  local name=$1 exe=$2
  shift 2
  if ! env "$@" "$exe" "$SCENE" >"$T/$name.out" 2>&1; then
    fail "$name: the consumer failed: $(cat "$T/$name.out")"
  elif ! grep -q "^libsetae $VERSION (headers $VERSION): Q_pulloff = " "$T/$name.out"; then
    fail "$name: unexpected output: $(cat "$T/$name.out")"
  else
    echo "$name: $(cat "$T/$name.out")"
  fi
}
# needs NAME EXE yes|no: whether EXE loads the installed libsetae.so
needs() {
  local dyn
  dyn=$(readelf -d "$2" | grep -c 'NEEDED.*libsetae\.so')
  if [ "$3" = yes ] && [ "$dyn" -ne 1 ]; then fail "$1: does not load libsetae.so"; fi
  if [ "$3" = no ] && [ "$dyn" -ne 0 ]; then fail "$1: loads libsetae.so, want libsetae.a"; fi
}

for kind in shared static; do
  step "find_package(setae), $kind"
  b=$T/cmake-$kind
  if "$CMAKE" -S "$SRC/tests/consumer" -B "$b" -DCMAKE_C_COMPILER="$CC" -DCMAKE_PREFIX_PATH="$P" \
      -DCONSUMER_STATIC=$([ $kind = static ] && echo ON || echo OFF) >"$T/cmake-$kind.log" 2>&1 &&
    "$CMAKE" --build "$b" >>"$T/cmake-$kind.log" 2>&1; then
    needs "cmake-$kind" "$b/consumer" $([ $kind = shared ] && echo yes || echo no)
    [ $kind = static ] || ldd "$b/consumer" | grep -q "libsetae.so.${VERSION%%.*} => $lib/" ||
      fail "cmake-$kind: libsetae.so is not the installed one: $(ldd "$b/consumer" | grep setae)"
    run "cmake-$kind" "$b/consumer"
  else
    fail "cmake-$kind: the consumer did not build: $(tail -20 "$T/cmake-$kind.log")"
  fi
done

# the version check (SameMajorVersion): the next major release is not this one
"$CMAKE" -S "$SRC/tests/consumer" -B "$T/cmake-v" -DCMAKE_C_COMPILER="$CC" -DCMAKE_PREFIX_PATH="$P" \
  -DCONSUMER_SETAE_VERSION=$((${VERSION%%.*} + 1)).0 >"$T/cmake-v.log" 2>&1 &&
  fail "find_package(setae $((${VERSION%%.*} + 1)).0) accepted version $VERSION"
grep -q "setaeConfig.cmake, version: $VERSION" "$T/cmake-v.log" ||
  fail "find_package(setae $((${VERSION%%.*} + 1)).0): $(tail -5 "$T/cmake-v.log")"

export PKG_CONFIG_PATH=$lib/pkgconfig
[ "$("$PKG_CONFIG" --modversion setae)" = "$VERSION" ] || fail "pkg-config --modversion setae"
step "cc \$(pkg-config --cflags --libs setae)"
# shellcheck disable=SC2046
if "$CC" -o "$T/pc-shared" "$SRC/tests/consumer/main.c" $("$PKG_CONFIG" --cflags --libs setae) \
    2>"$T/pc-shared.log"; then
  needs pc-shared "$T/pc-shared" yes
  run pc-shared "$T/pc-shared" LD_LIBRARY_PATH="$lib"
else
  fail "pkg-config: the consumer did not build: $(cat "$T/pc-shared.log")"
fi
step "cc \$(pkg-config --cflags --libs --static setae) against libsetae.a (README's line)"
# --no-as-needed: a libsetae.so that the link named would be loaded, and the check below sees it
# shellcheck disable=SC2046
if "$CC" -o "$T/pc-static" "$SRC/tests/consumer/main.c" -Wl,--no-as-needed \
    $("$PKG_CONFIG" --cflags setae) \
    $("$PKG_CONFIG" --libs --static setae | sed 's/-lsetae /-l:libsetae.a /') 2>"$T/pc-static.log"; then
  needs pc-static "$T/pc-static" no
  run pc-static "$T/pc-static"
else
  fail "pkg-config --static: the consumer did not build: $(cat "$T/pc-static.log")"
fi

# issue 23: the Python package, installed beside the library: a plain 'python3 -c "import setae"'
# with PYTHONPATH=PREFIX/lib/python3/dist-packages (the README's line) finds the installed
# libsetae.so through setae/_config.py, not the build's, and runs the scene. SETAE_TEST_PYTHON
# (tests/CMakeLists.txt) is a python3 with cffi and numpy; without one the check is skipped.
pkg=$(find "$P" -path '*/setae/__init__.py' | head -1)
if [ -z "$pkg" ]; then
  fail "the Python package setae is not installed"
elif [ -n "${SETAE_TEST_PYTHON:-}" ]; then
  pydir=$(dirname "$(dirname "$pkg")")
  [ "$pydir" = "$P/lib/python3/dist-packages" ] || fail "setae installed in $pydir, want $P/lib/python3/dist-packages"
  [ -f "$pydir/setae/_config.py" ] || fail "setae/_config.py not installed"
  step "PYTHONPATH=$pydir python3 -c 'import setae'"
  # a sanitizer build's library needs its runtimes preloaded into python3 (not Python's leaks)
  pre=()
  [ -z "${SETAE_TEST_PYTHON_PRELOAD:-}" ] ||
    pre=(LD_PRELOAD="$SETAE_TEST_PYTHON_PRELOAD" ASAN_OPTIONS=detect_leaks=0)
  if out=$(cd "$T" && env -u SETAE_LIBRARY "${pre[@]}" PYTHONPATH="$pydir" PYTHONDONTWRITEBYTECODE=1 \
      "$SETAE_TEST_PYTHON" -c "import setae; print(setae.LIBRARY, setae.LIBRARY_VERSION, setae.Scene.load('$SCENE').run().summary['Q_pulloff'])" 2>&1); then
    echo "python: $out"
    case "$out" in
      "$lib/libsetae.so.${VERSION%%.*} $VERSION "*) ;;
      *) fail "python: setae did not load the installed library: $out" ;;
    esac
  else
    fail "python: import setae from the installed prefix failed: $out"
  fi
fi

if [ $fails -ne 0 ]; then
  echo "$fails check(s) failed" >&2
  exit 1
fi
echo "all checks passed"
