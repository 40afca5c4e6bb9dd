#!/usr/bin/env bash
# Regenerates every scenes/trajectories/NAME.csv from NAME.waypoints with `superz record`
# (the virtual device, fixed seeds: the files come out bit for bit the same).
#   scenes/trajectories/regenerate.sh [path/to/superz]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
superz=${1:-$here/../../build/bin/superz}
for script in "$here"/*.waypoints; do
  "$superz" record "$here/../default.toml" --script "$script" --out "${script%.waypoints}.csv"
done
