#!/usr/bin/env bash
# Installs what superz needs from Debian 12, builds it, then runs the main job or the tests.
#   tools/setup.sh run    build, then `superz run` on the default scene into out/
#   tools/setup.sh test   build, then the whole test suite (ctest); the installed package checked
#                         as a consumer sees it (tests/install/check.sh: every public header alone,
#                         both examples built against it and run); then the same build and tests
#                         with Clang 14 into build-clang/ (SUPERZ_CLANG=OFF skips Clang)
# Run as root or through sudo (apt-get installs only the packages that are missing).
set -euo pipefail

action=${1:-run}
case "$action" in
  run | test) ;;
  *)
    echo "usage: $0 run|test" >&2
    exit 2
    ;;
esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SUPERZ_BUILD_DIR:-$root/build}
jobs=${SUPERZ_JOBS:-$(nproc)}

packages=(
  build-essential cmake pkg-config ccache clang libclang-rt-14-dev
  libeigen3-dev libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libglfw3-dev libosmesa6-dev libgl-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libnifti2-dev libteem-dev libopenexr-dev zlib1g-dev libpng-dev
  libcairo2-dev fonts-dejavu-core libgif-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
  libplplot-dev plplot-driver-cairo
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "superz setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
fi

# configure_and_build BUILD_DIR [CMAKE_ARGS...]
configure_and_build() {
  local dir=$1
  shift
  local args=(-S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@")
  command -v ccache >/dev/null && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  [ "${CI:-}" = "true" ] && args+=(-DSUPERZ_WARNINGS_AS_ERRORS=ON)
  cmake "${args[@]}"
  local start
  start=$(date +%s)
  cmake --build "$dir" -j "$jobs"
  echo "superz setup: build of $dir took $(($(date +%s) - start)) s on $jobs cores"
}
run_tests() {
  local start
  start=$(date +%s)
  ctest --test-dir "$1" --output-on-failure -j "$jobs" --timeout 600
  echo "superz setup: tests of $1 took $(($(date +%s) - start)) s"
}

configure_and_build "$build"
if [ "$action" = "run" ]; then
  mkdir -p "$root/out"
  "$build/bin/superz" run "$root/scenes/default.toml" --out "$root/out" --force  # the job's own folder
else
  run_tests "$build"
  bash "$root/tests/install/check.sh" "$build"
  if [ "${SUPERZ_CLANG:-ON}" != "OFF" ]; then
    clang_build=${SUPERZ_CLANG_BUILD_DIR:-$build-clang}
    configure_and_build "$clang_build" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
    run_tests "$clang_build"
  fi
fi
