#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, builds a small outside
# project against it with find_package(echorig), runs that project's programs,
# then runs the installed bin/echorig on the paper scenario (natively and,
# when the firmware is installed, in the emulated ATmega162).
#
#   install_test.sh CMAKE NINJA BUILD_DIR SOURCE_DIR
set -euo pipefail
CMAKE=$1 NINJA=$2 BUILD=$3 SRC=$4
TMP=$(mktemp -d "${TMPDIR:-/tmp}/echorig-install.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
PREFIX=$TMP/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

"$CMAKE" --install "$BUILD" --prefix "$PREFIX" >"$TMP/install.log" \
  || { cat "$TMP/install.log"; fail "cmake --install failed"; }
for f in bin/echorig libexec/echorig/echorig-sim libexec/echorig/echorig-controller \
         include/echorig/sonar_t.hpp include/echorig/echorig_sonar_t.h \
         include/echorig/control/wallfollow.h share/echorig/lcm_types/mission_t.lcm \
         lib/cmake/echorig/echorigConfig.cmake lib/cmake/echorig/echorigConfigVersion.cmake; do
  [ -e "$PREFIX/$f" ] || fail "not installed: $f"
done

# A consumer of libraries built with sanitizers (ECHORIG_PRESET=debug-asan)
# must link their runtime: it gets the build tree's compile and link flags.
cache_flag() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt" | head -1; }
FLAGS=(-DCMAKE_C_FLAGS="$(cache_flag CMAKE_C_FLAGS)" -DCMAKE_CXX_FLAGS="$(cache_flag CMAKE_CXX_FLAGS)"
       -DCMAKE_EXE_LINKER_FLAGS="$(cache_flag CMAKE_EXE_LINKER_FLAGS)")

# The outside project sees only the prefix (no package registry, no build tree).
"$CMAKE" -S "$SRC/tests/install/consumer" -B "$TMP/consumer" -G Ninja "${FLAGS[@]}" \
  -DCMAKE_MAKE_PROGRAM="$NINJA" -DCMAKE_PREFIX_PATH="$PREFIX" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE=Release >"$TMP/configure.log" \
  || { cat "$TMP/configure.log"; fail "consumer: configure failed"; }
"$CMAKE" --build "$TMP/consumer" >"$TMP/build.log" \
  || { cat "$TMP/build.log"; fail "consumer: build failed"; }
"$TMP/consumer/consumer_cpp" | tee "$TMP/cpp.out"
grep -q '^cpp ok step=1 ' "$TMP/cpp.out" || fail "consumer_cpp: unexpected output"
"$TMP/consumer/consumer_c" | grep -q '^c ok tick=3$' || fail "consumer_c: unexpected output"
# The C example controller builds against the prefix alone, too.
"$CMAKE" -S "$SRC/examples/c" -B "$TMP/example-c" -G Ninja "${FLAGS[@]}" -DCMAKE_MAKE_PROGRAM="$NINJA" \
  -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$TMP/example-c.log" \
  && "$CMAKE" --build "$TMP/example-c" >>"$TMP/example-c.log" \
  || { cat "$TMP/example-c.log"; fail "examples/c: build against the prefix failed"; }
while read -r p; do
  case "$p" in "$PREFIX"/*) [ -e "$p" ] || fail "package variable names a missing path: $p" ;;
                *) fail "package variable outside the prefix: $p" ;; esac
done <"$TMP/consumer/package_vars.txt"

# The installed runner, started from the outside project's directory, with
# nothing but the prefix to find its programs in.
cd "$TMP/consumer"
unset ECHORIG_SIM_BIN ECHORIG_CONTROLLER_BIN ECHORIG_HIL_BIN ECHORIG_AVR_BIN ECHORIG_FIRMWARE_ELF
status=0
"$PREFIX/bin/echorig" run --out "$TMP/run" --quiet >"$TMP/run.out" 2>&1 || status=$?
[ "$status" -eq 0 ] || { cat "$TMP/run.out"; fail "installed echorig run: exit $status"; }
grep -q '"success": *true' "$TMP/run/summary.json" || fail "summary.json: no success"
[ -f "$TMP/run/replay.html" ] || fail "the installed echorig wrote no replay.html"
# The firmware, when installed, is found in share/echorig/firmware/.
if [ -f "$PREFIX/share/echorig/firmware/echorig-fw.elf" ]; then
  status=0
  "$PREFIX/bin/echorig" run --controller firmware --out "$TMP/fw" --quiet >"$TMP/fw.out" 2>&1 \
    || status=$?
  [ "$status" -eq 0 ] || { cat "$TMP/fw.out"; fail "installed echorig run --controller firmware: exit $status"; }
  grep -q '"controller": *"firmware"' "$TMP/fw/summary.json" || fail "firmware run: wrong controller"
fi
echo "install_test: ok"
