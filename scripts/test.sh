#!/usr/bin/env bash
# Every test: install what is missing, build with tests, run the whole suite with ctest; then the
# same suite again under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/, and without
# the AVX2 clone of forward kinematics, so that its baseline build is tested too), then every
# libFuzzer target for 15 s (scripts/fuzz.sh smoke, build-fuzz/).
#
# ARMKIN_SKIP_SANITIZERS=1 stops after the normal ctest (local quick runs; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh -DARMKIN_BUILD_TESTS=ON -DARMKIN_BUILD_PYTHON=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"

if [ "${ARMKIN_SKIP_SANITIZERS:-0}" = 1 ]; then
  echo "test.sh: ARMKIN_SKIP_SANITIZERS=1: sanitizer suite and fuzz smoke skipped"
  exit 0
fi

# The sanitizer pass: the whole C++ suite (every gtest, the CLI end to end, the C++ examples) built
# with -fsanitize=address,undefined -fno-sanitize-recover=all, so that any UB report aborts the
# test, and any leak fails it. Left out, because they cannot run under ASan: the Python module and
# its tests and Python examples (ARMKIN_BUILD_PYTHON=OFF: an ASan-instrumented extension would need
# the ASan runtime preloaded into /usr/bin/python3), and viewer.browser* (headless Chromium driven by
# node, neither of them instrumented; it only exercises the page, the server's API handlers are
# tested in-process by test_api.cpp).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ARMKIN_BUILD_DIR=build-asan scripts/build.sh -DARMKIN_BUILD_TESTS=ON -DARMKIN_SANITIZE=ON \
  -DARMKIN_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARMKIN_CLONES=OFF
ctest --test-dir build-asan -E '^viewer\.browser' --output-on-failure -j"$(nproc)"

scripts/fuzz.sh smoke
