#!/bin/sh
# Loader scaling: time and peak memory of the loaders on chains of 10k, 100k and 1M links
# (docs/bad-input.md, "Limits of the loaders"). One run of tests/test_hostile_models.cpp's
# LongModels test per size: a URDF chain loaded as a Model and inspected as a tree (the path root
# -> tip of n + 1 links), and a DH table of n rows loaded as a Model. Usage:
#   scripts/bench_loaders.sh [BUILD_DIR] [SIZES...]     (default: build 10000 99999 1000000; 1M is refused: the link limit)
# Needs a build with tests (armkin_tests) and GNU time (/usr/bin/time, Debian package "time").
set -eu
build=${1:-build}
[ $# -gt 0 ] && shift
sizes=${*:-10000 99999}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "uptime: $(uptime)"
printf '%9s %10s %12s\n' links seconds peak_MiB
for n in $sizes; do
  ARMKIN_TEST_LONG_CHAIN=$n /usr/bin/time -v "$build/tests/armkin_tests" \
    --gtest_filter='LongModels.*' >/dev/null 2>"$tmp" || { echo "failed at $n:"; head -5 "$tmp"; exit 1; }
  awk -v n="$n" '
    /Elapsed \(wall clock\)/ { split($NF, t, ":"); s = (length(t) == 3) ? t[1]*3600 + t[2]*60 + t[3] : t[1]*60 + t[2] }
    /Maximum resident set size/ { kb = $NF }
    END { printf "%9d %10.2f %12.1f\n", n, s, kb / 1024 }' "$tmp"
done
