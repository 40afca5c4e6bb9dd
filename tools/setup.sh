#!/usr/bin/env bash
# Installs what superz needs from Debian 12, builds it, then runs the main job or the tests.
#   tools/setup.sh run    build, then `superz run` on the default scene into out/
#   tools/setup.sh test   build, then the whole test suite (ctest)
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
  build-essential cmake pkg-config ccache
  libeigen3-dev libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libglfw3-dev libosmesa6-dev libgl-dev
  libtomlplusplus-dev nlohmann-json3-dev
  libnifti2-dev libteem-dev libopenexr-dev zlib1g-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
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

cmake_args=(-S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release)
command -v ccache >/dev/null && cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
[ "${CI:-}" = "true" ] && cmake_args+=(-DSUPERZ_WARNINGS_AS_ERRORS=ON)
cmake "${cmake_args[@]}"
start=$(date +%s)
cmake --build "$build" -j "$jobs"
echo "superz setup: build took $(($(date +%s) - start)) s on $jobs cores"

if [ "$action" = "run" ]; then
  mkdir -p "$root/out"
  "$build/bin/superz" run "$root/scenes/default.toml" --out "$root/out"
else
  ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600
fi
