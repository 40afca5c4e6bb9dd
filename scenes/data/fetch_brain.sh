#!/usr/bin/env bash
# Fetches the brain MRI (T1, 8-bit) and its 6-class k-means segmentation that Debian 12 ships in
# the insighttoolkit5-examples package, into scenes/data/cache/brain/. Idempotent: quiet and quick
# when both files are already there. Runs as root, or as a user through sudo (for apt-get update).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="${here}/cache"
brain="${cache}/brain"
files=(KmeansTest_T1UCharRaw.nii.gz KmeansTest_T1KmeansPrelimSegmentation.nii.gz)
package=insighttoolkit5-examples

have_all() {
  local f
  for f in "${files[@]}"; do [[ -s "${brain}/${f}" ]] || return 1; done
}
have_all && exit 0

sudo_cmd=()
if [[ "$(id -u)" -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "fetch_brain.sh: need root or sudo for apt-get" >&2; exit 1; }
  sudo_cmd=(sudo)
fi

# apt-get download needs the package in the lists; refresh them once when it is unknown.
if ! apt-cache show "${package}" >/dev/null 2>&1; then
  echo "fetch_brain.sh: ${package} unknown to apt; running apt-get update" >&2
  "${sudo_cmd[@]}" apt-get update -qq
fi

mkdir -p "${brain}"
work="$(mktemp -d "${cache}/fetch.XXXXXX")"
chmod 0755 "${work}"  # apt-get download hands the file to the _apt user
trap 'rm -rf "${work}"' EXIT
# apt-get download writes into the current directory and needs no root. Stale lists can name a
# version the mirror no longer has: refresh them once and retry.
if ! (cd "${work}" && apt-get download -qq "${package}" 2>/dev/null); then
  echo "fetch_brain.sh: apt-get download failed; running apt-get update and retrying" >&2
  "${sudo_cmd[@]}" apt-get update -qq
  (cd "${work}" && apt-get download -qq "${package}")
fi
deb="$(ls "${work}"/${package}_*.deb | head -n 1)"
dpkg -x "${deb}" "${work}/root"

for f in "${files[@]}"; do
  found="$(find "${work}/root" -type f -name "${f}" | head -n 1)"
  if [[ -z "${found}" ]]; then
    echo "fetch_brain.sh: ${f} not found in ${deb##*/}" >&2
    exit 1
  fi
  install -m 0644 "${found}" "${brain}/${f}"
done
echo "fetch_brain.sh: brain MRI and segmentation in ${brain}"
