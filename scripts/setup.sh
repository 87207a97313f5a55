#!/usr/bin/env bash
# Installs what armkin needs and is missing: Debian packages (clang-14 and libclang-rt-14-dev for
# the libFuzzer targets of scripts/fuzz.sh), then the viewer's npm packages.
# Usage: scripts/setup.sh [EXTRA_PACKAGE...]   (as root, or with sudo available)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  liburdfdom-dev libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libkdl-parser-dev
  python3 python3-dev pybind11-dev python3-numpy python3-pytest
  chromium fonts-liberation
  clang-14 libclang-rt-14-dev
)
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

# three.js for the viewer page and playwright-core for its browser test (npm registry).
viewer/setup.sh
