#!/usr/bin/env bash
# The main job: install what is missing for the library and the armkin command only (no test
# libraries, KDL, Python, browser or clang: scripts/setup.sh --main), build the library and the
# command (no tests) in build/ (or $ARMKIN_BUILD_DIR), and recompute the seed homework's tables.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --main
ARMKIN_BUILD_TARGETS="armkin_cli armkin_viewer" scripts/build.sh -DARMKIN_BUILD_TESTS=OFF \
  -DARMKIN_BUILD_PYTHON=OFF
echo
"${ARMKIN_BUILD_DIR:-build}/armkin" table
