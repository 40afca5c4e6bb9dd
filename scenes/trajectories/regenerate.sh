#!/usr/bin/env bash
# Regenerates every scenes/trajectories/NAME.csv from NAME.waypoints with `superz record`
# (the virtual device, fixed seeds: the files come out bit for bit the same), in default.toml, or
# in scenes/SCENE.toml for a NAME that starts with SCENE_ (knee_large_sweep: knee_large.toml).
#   scenes/trajectories/regenerate.sh [path/to/superz]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
superz=${1:-$here/../../build/bin/superz}
for script in "$here"/*.waypoints; do
  name=$(basename "$script" .waypoints)
  scene="$here/../default.toml"
  for candidate in "$here"/../*.toml; do
    stem=$(basename "$candidate" .toml)
    if [[ $name == "${stem}"_* ]]; then scene=$candidate; fi
  done
  "$superz" record "$scene" --script "$script" --out "${script%.waypoints}.csv"
done
