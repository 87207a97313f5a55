#!/usr/bin/env bash
# Every test: install what is missing, build with tests, run the whole suite with ctest; then the
# library and its tests again under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/,
# without the AVX2 clone of forward kinematics, so that its baseline build is tested too), then
# every libFuzzer target for 15 s (scripts/fuzz.sh smoke, build-fuzz/). Prints the time of each
# phase at the end. Compiles through ccache (scripts/setup.sh installs it; its cache outlives
# the build folders, so a second run recompiles only what changed).
#
# ARMKIN_SKIP_SANITIZERS=1 stops after the normal ctest (local quick runs; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."

phases=()
start_all=$(date +%s)
print_phases() {
  local status=$?
  echo
  echo "test.sh: time per phase"
  printf '  %-28s %5s s\n' "${phases[@]}" total $(( $(date +%s) - start_all ))
  return "$status"
}
trap print_phases EXIT
# phase NAME COMMAND...: runs COMMAND and records its wall time under NAME (a failure too).
phase() {
  local name=$1 t0 status=0
  shift
  t0=$(date +%s)
  "$@" || status=$?
  [ "$status" = 0 ] || name+=" (failed)"
  phases+=("$name" $(( $(date +%s) - t0 )))
  return "$status"
}

source scripts/ccache.sh
configure() { cmake -S . -B "$1" "${launcher[@]}" "${@:2}" >/dev/null; }
jobs=$(nproc)

phase setup scripts/setup.sh
phase "configure build" configure build -DCMAKE_BUILD_TYPE=Release -DARMKIN_BUILD_TESTS=ON \
  -DARMKIN_BUILD_PYTHON=ON -DARMKIN_WITH_KDL=ON
phase "build build" cmake --build build -j"$jobs"
phase "test build" ctest --test-dir build --output-on-failure -j"$jobs"

if [ "${ARMKIN_SKIP_SANITIZERS:-0}" = 1 ]; then
  echo "test.sh: ARMKIN_SKIP_SANITIZERS=1: sanitizer suite and fuzz smoke skipped"
  exit 0
fi

# The sanitizer pass: the library and its tests (armkin_tests, and the cli/ code it links)
# built with -fsanitize=address,undefined -fno-sanitize-recover=all, so that any UB report aborts
# the test, and any leak fails it. Only armkin_tests (and the armkin binary its CLI tests run) is
# built there. Left out: the suites that drive the armkin binary end to end and the examples
# (the first pass runs them; their code is the library's, tested here in-process), the Python
# module (an ASan-instrumented extension would need the ASan runtime preloaded into
# /usr/bin/python3), the install and package checks, and viewer.browser (headless Chromium driven
# by node, neither of them instrumented; the server's API handlers are tested in-process by
# test_api.cpp).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
asan_skip='^(Cli|CliBatch|CliDynamics|CliHostile|CliMessages|CliModels|CliRun|CliSolverChoice|CliTrajectory|RenderCli|ServeHttp|ServeLimits|IkFrontDoors|LongModels)\.|^HugeInput\.(MillionRow|Overlong)'
asan_skip+='|^(viewer|example|install|package|readme)\.'
# DynamicsKdl (the first pass runs it): vectors that KDL's library allocates (JntArray, built
# without the sanitizer) are freed by Eigen code built with it, which ASan reports as a
# heap-buffer-overflow inside Eigen's handmade_aligned_free; armkin's own code is not involved.
asan_skip+='|^DynamicsKdl\.'
phase "configure build-asan" configure build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DARMKIN_BUILD_TESTS=ON -DARMKIN_SANITIZE=ON -DARMKIN_BUILD_PYTHON=OFF -DARMKIN_CLONES=OFF
phase "build build-asan" cmake --build build-asan -j"$jobs" --target armkin_tests
phase "test build-asan" ctest --test-dir build-asan -E "$asan_skip" --output-on-failure -j"$jobs"

phase "fuzz smoke" scripts/fuzz.sh smoke
