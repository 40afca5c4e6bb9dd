#!/bin/sh
# ctest's peers_vtk_smoke: vtk_peer.py on a tiny scene (32³ solids at 64², a few repetitions).
# Exit 77 (ctest: skipped) when no Python here imports vtk or xvfb-run is missing.
# usage: smoke_test.sh SUPERZ SCENE
set -eu
superz=$1
scene=$2
here=$(dirname "$0")
python=
for candidate in ${SUPERZ_PEER_PYTHON:-} python3 /usr/bin/python3; do
  if "$candidate" -c "import vtk" 2>/dev/null; then python=$candidate; break; fi
done
if [ -z "$python" ]; then echo "skipped: no python3 with vtk (Debian: python3-vtk9)"; exit 77; fi
if ! command -v xvfb-run >/dev/null; then echo "skipped: no xvfb-run (Debian: xvfb)"; exit 77; fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
xvfb-run -a "$python" "$here/vtk_peer.py" "$scene" --superz "$superz" --out "$out" \
  --set 'volume.size=[32,32,32]' --set render.width=64 --set render.height=64 \
  --full-repeats 2 --probe-moves 3 --bench-frames 4
# The table's numbers are in peer.json; both images are there.
"$python" - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
r = json.load(open(os.path.join(out, "peer.json")))
assert r["width"] == 64 and r["height"] == 64, r
assert r["vtk_full_frame_ms"]["median"] > 0 and r["superz_probe_frame_ms"]["median"] > 0, r
assert r["ratios"]["superz_build_over_vtk_full_frame"] > 0, r
assert r["images"]["coverage_disagreement"] < 0.1, r["images"]
for name in ("vtk.png", "superz.png"):
    assert os.path.getsize(os.path.join(out, name)) > 0, name
PY
