#!/usr/bin/env bash
# tools/run-default.sh BUILD_DIR: what `make run` does after building: runs the default experiment,
# the ASV walking machine's tripod gait (models/asv/tripod.json), plots it, and says where the
# results are.
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")/.." && pwd)
out="$here/out"
mkdir -p "$out"
model="$here/models/asv/tripod.json"
"$build/netdae" run "$model" -o "$out/tripod.csv" --stats
/usr/bin/python3 "$here/models/asv/plot_run.py" "$out/tripod.csv" "$out/tripod.png"
echo "make run: results of models/asv/tripod.json are in $out/tripod.csv, the plot in $out/tripod.png"
echo "          (models/asv/README.md explains the model and its experiments; examples/ has small models;"
echo "          'build/netdae --help' lists the commands)"
