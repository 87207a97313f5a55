#!/usr/bin/env bash
# Installs what armkin needs and is missing: Debian packages, then the viewer's npm packages.
# Usage: scripts/setup.sh [--main] [EXTRA_PACKAGE...]   (as root, or with sudo available)
#   --main   only what the library and the armkin command need (scripts/demo.sh): no test
#            libraries, no KDL, no Python, no Chromium, no clang; three.js without playwright-core
#   default  everything scripts/test.sh needs as well (clang-14 and libclang-rt-14-dev for the
#            libFuzzer targets of scripts/fuzz.sh, Chromium for the viewer's browser test)
set -euo pipefail
cd "$(dirname "$0")/.."

main_only=0
if [ "${1:-}" = --main ]; then
  main_only=1
  shift
fi

# The library and the armkin command; ccache makes rebuilds cheap (scripts/build.sh uses it).
packages=(
  build-essential cmake pkg-config git ccache
  libeigen3-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  liburdfdom-dev libcpp-httplib-dev
)
if [ "$main_only" = 0 ]; then
  packages+=(
    libgtest-dev libgmock-dev libbenchmark-dev
    liborocos-kdl-dev libkdl-parser-dev
    python3 python3-dev pybind11-dev python3-numpy python3-pytest
    chromium fonts-liberation
    clang-14 libclang-rt-14-dev
    dpkg-dev file
  )
fi
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm: any working install will do (a distribution's or NodeSource's, which bundles
# npm and conflicts with Debian's npm package), so only the missing commands are installed.
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
else
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# three.js for the viewer page (and, for the tests, playwright-core for its browser test).
if [ "$main_only" = 1 ]; then
  viewer/setup.sh --main
else
  viewer/setup.sh
fi
