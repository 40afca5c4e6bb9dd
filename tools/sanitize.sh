#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer (Clang 14; any
# report ends the test that made it), then the libFuzzer targets from the same build, which is
# also instrumented for them (SUPERZ_FUZZ), so that CI compiles superz once for both:
#   tools/sanitize.sh [FUZZ_SECONDS_PER_TARGET]   default 30; 0 runs the tests alone
# Builds into build-sanitize/ (SUPERZ_SANITIZE_BUILD_DIR to change) with SUPERZ_JOBS cores. Needs
# what tools/setup.sh installs (libclang-rt-14-dev is libFuzzer's and the sanitizers' runtime).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SUPERZ_SANITIZE_BUILD_DIR:-$root/build-sanitize}
jobs=${SUPERZ_JOBS:-$(nproc)}
fuzz_seconds=${1:-30}

args=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSUPERZ_SANITIZE=ON -DSUPERZ_FUZZ=ON
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
command -v ccache >/dev/null && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
[ "${CI:-}" = "true" ] && args+=(-DSUPERZ_WARNINGS_AS_ERRORS=ON)
cmake "${args[@]}"
start=$(date +%s)
cmake --build "$build" -j "$jobs"
echo "superz sanitize: build of $build took $(($(date +%s) - start)) s on $jobs cores"

export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1:check_initialization_order=1
export LSAN_OPTIONS=suppressions=$root/tools/lsan.supp:print_suppressions=0  # system libraries
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900 || status=$?
echo "superz sanitize: tests of $build (ASan + UBSan) took $(($(date +%s) - start)) s"
if [ "$fuzz_seconds" != 0 ]; then
  start=$(date +%s)
  SUPERZ_FUZZ_BUILD_DIR=$build bash "$root/fuzz/run.sh" "$fuzz_seconds" || status=$?
  echo "superz sanitize: fuzzing took $(($(date +%s) - start)) s"
fi
exit $status
