#!/usr/bin/env bash
# Builds the libFuzzer targets (Clang 14, SUPERZ_FUZZ=ON) and runs each for a bounded time from
# its seed corpus (fuzz/corpus/NAME) with its dictionary (fuzz/dict/NAME.dict); prints per
# target the executions, the coverage reached (libFuzzer's cov and ft) and what it found.
#   fuzz/run.sh [SECONDS_PER_TARGET [TARGET...]]     default 30 s, every *_fuzz.cpp
# SUPERZ_FUZZ_BUILD_DIR (default build-fuzz) is the build folder: an existing one keeps its other
# options (tools/sanitize.sh's build-sanitize serves the sanitized tests and the fuzzers alike).
# Findings of the last run are kept as BUILD/fuzz-findings/TARGET-crash-*, -timeout-*, -oom-*, -leak-*; replay
# one with `BUILD/fuzz/TARGET FILE`. Exits 1 when any target found something. One fuzzer runs at
# a time (libFuzzer uses one core).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SUPERZ_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${SUPERZ_JOBS:-$(nproc)}
seconds=${1:-30}
shift || true
# A fixed seed makes a run reproducible: the same build and time explore the same inputs, and a
# shorter run explores a prefix of a longer one (CI's 10 s of what a 30 s run here checked).
seed=${SUPERZ_FUZZ_SEED:-1}

args=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DSUPERZ_FUZZ=ON
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)
[ -f "$build/CMakeCache.txt" ] || args+=(-DSUPERZ_BUILD_TESTS=OFF -DSUPERZ_BUILD_BENCHMARKS=OFF)
command -v ccache >/dev/null && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake "${args[@]}" >/dev/null
start=$(date +%s)
cmake --build "$build" --target superz_fuzzers -j "$jobs"
echo "fuzz: build of the targets took $(($(date +%s) - start)) s on $jobs cores"

targets=("$@")
if ((${#targets[@]} == 0)); then
  for source in "$root"/fuzz/*_fuzz.cpp; do targets+=("$(basename "$source" .cpp)"); done
fi
# Leaks inside system libraries, documented there.
export LSAN_OPTIONS=suppressions=$root/tools/lsan.supp:print_suppressions=0
findings=$build/fuzz-findings
mkdir -p "$findings"
total_execs=0
found_any=0
rows=()
for target in "${targets[@]}"; do
  name=${target%_fuzz}
  corpus=$build/fuzz-corpus/$name  # grows here; the seeds in the repository stay as they are
  mkdir -p "$corpus"
  log=$build/fuzz-logs/$target.log
  mkdir -p "$(dirname "$log")"
  options=(-seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512
    -print_final_stats=1 -close_fd_mask=3 -artifact_prefix="$findings/$target-")
  [ -f "$root/fuzz/dict/$name.dict" ] && options+=(-dict="$root/fuzz/dict/$name.dict")
  rm -f "$findings/$target"-*  # what an earlier run found; the counts are this run's
  set +e
  timeout $((seconds + 120)) "$build/fuzz/$target" "${options[@]}" "$corpus" \
    "$root/fuzz/corpus/$name" >"$log" 2>&1 &
  pid=$!
  wait $pid
  status=$?
  set -e
  rm -rf "/dev/shm/superz-fuzz-$pid"  # the target's scratch folder, left behind by a crash
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  coverage=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  count() { find "$findings" -name "$target-$1-*" | wc -l; }
  crashes=$(($(count crash) + $(count deadly_signal)))
  hangs=$(count timeout)
  ooms=$(($(count oom) + $(count malloc_limit)))
  leaks=$(count leak)
  if ((status != 0 || crashes + hangs + ooms + leaks > 0)); then
    found_any=1
    echo "fuzz: $target stopped (exit $status); the end of $log:"
    tail -n 40 "$log"
  fi
  total_execs=$((total_execs + ${execs:-0}))
  rows+=("$(printf '%-22s %10s execs  %-20s crashes %s  hangs %s  ooms %s  leaks %s' \
    "$target" "${execs:-?}" "${coverage:-cov: ?}" "$crashes" "$hangs" "$ooms" "$leaks")")
done
echo "fuzz: ${#targets[@]} targets, $seconds s each, $total_execs executions in all"
printf 'fuzz: %s\n' "${rows[@]}"
exit $found_any
