#!/usr/bin/env bash
# The main job: install what is missing, build, and recompute the seed homework's tables.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
echo
./build/armkin table
