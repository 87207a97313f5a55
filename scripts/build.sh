#!/usr/bin/env bash
# Configures and builds armkin in build/ (or $ARMKIN_BUILD_DIR), passing extra CMake arguments on.
# ARMKIN_BUILD_TARGETS="a b" builds only those targets (default: all). Compiles through ccache
# when it is installed (its cache, ~/.cache/ccache by default, outlives the build folders).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${ARMKIN_BUILD_DIR:-build}
launcher=()
if [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] && command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
targets=()
for t in ${ARMKIN_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j"$(nproc)" "${targets[@]}"
