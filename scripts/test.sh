#!/usr/bin/env bash
# Every test: install what is missing, build with tests, run the whole suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh -DARMKIN_BUILD_TESTS=ON -DARMKIN_BUILD_PYTHON=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"
