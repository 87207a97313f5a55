#!/usr/bin/env bash
# Configures and builds armkin in build/ (or $ARMKIN_BUILD_DIR), passing extra CMake arguments on.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${ARMKIN_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
