#!/usr/bin/env bash
# tools/run-default.sh BUILD_DIR: what `make run` does after building: runs the default example.
set -euo pipefail
build=${1:-build}
"$build/netdae" --version
