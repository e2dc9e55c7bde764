#!/usr/bin/env bash
# tools/run-default.sh BUILD_DIR: what `make run` does after building: runs the default example and
# says where its results are.
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")/.." && pwd)
out="$here/out"
mkdir -p "$out"
model="$here/examples/two_inertias.json"
"$build/netdae" run "$model" -o "$out/two_inertias.csv" --stats
echo "make run: results of $(basename "$model") are in $out/two_inertias.csv"
echo "          (see examples/ for more models; 'build/netdae --help' for the commands)"
