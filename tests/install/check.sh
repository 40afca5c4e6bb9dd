#!/usr/bin/env bash
# The installed package as a consumer sees it: installs BUILD_DIR into a temporary prefix, checks
# that no internal/ header is installed, compiles every installed header alone against the prefix
# (tests/install/headers), then builds examples/custom_device and examples/recomposite against it
# (find_package(superz), no source-tree include path) and runs both.
#   tests/install/check.sh BUILD_DIR [WORK_DIR]     (WORK_DIR: a new temporary folder, removed
#                                                    after a pass; kept, and named, on failure)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(cd "${1:?usage: $0 BUILD_DIR [WORK_DIR]}" && pwd)
work=${2:-$(mktemp -d "${TMPDIR:-/tmp}/superz-install.XXXXXX")}
jobs=${SUPERZ_JOBS:-$(nproc)}
prefix=$work/prefix
mkdir -p "$work"
trap 'echo "install check: FAILED (its files are in $work)" >&2' ERR

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
internal=$(find "$prefix/include" -path '*/internal/*' -print)
if [ -n "$internal" ]; then
  echo "install check: internal headers were installed: $internal" >&2
  false
fi

# The consumers use the build's compiler (and ccache when the build did).
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
cc=$(sed -n 's/^CMAKE_C_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
launcher=$(sed -n 's/^CMAKE_CXX_COMPILER_LAUNCHER:[A-Z]*=//p' "$build/CMakeCache.txt")
consumer() {  # consumer NAME SOURCE_DIR: configure and build it against the prefix
  cmake -S "$2" -B "$work/$1" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
    ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} >"$work/$1.configure.log"
  cmake --build "$work/$1" -j "$jobs" >"$work/$1.build.log" ||
    { cat "$work/$1.build.log" >&2; return 1; }
}

start=$(date +%s)
consumer headers "$root/tests/install/headers"
echo "install check: $(ls "$work/headers/units" | wc -l) installed headers compile alone"
consumer custom_device "$root/examples/custom_device"
consumer recomposite "$root/examples/recomposite"
"$work/custom_device/custom_device" "$root/scenes/spheres.toml" | tail -n 3
"$work/recomposite/recomposite" "$work/images"
test -s "$work/images/before.png" && test -s "$work/images/after.png"
echo "install check: passed in $(($(date +%s) - start)) s (examples built and ran against $prefix)"
[ -n "${2:-}" ] || rm -rf "$work"
