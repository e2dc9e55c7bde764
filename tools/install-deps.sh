#!/usr/bin/env bash
# tools/install-deps.sh: installs the Debian 12 packages netdae builds and tests with, if missing.
# Idempotent: a machine that already has everything is left untouched (no apt-get update).
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libsundials-dev libsuitesparse-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev googletest libudunits2-dev libhdf5-dev graphviz
  python3-numpy python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
