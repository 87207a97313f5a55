#!/usr/bin/env bash
# Configures and builds armkin in build/ (or $ARMKIN_BUILD_DIR), passing extra CMake arguments on.
# ARMKIN_BUILD_TARGETS="a b" builds only those targets (default: all). Compiles through ccache
# when it is installed (scripts/ccache.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${ARMKIN_BUILD_DIR:-build}
source scripts/ccache.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
targets=()
for t in ${ARMKIN_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j"$(nproc)" "${targets[@]}"
