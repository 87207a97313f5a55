#!/usr/bin/env bash
# The speed figures of the README, measured on this machine: armkin against KDL in one run (FK,
# Jacobian, the RRP arm's closed form), the RRP batch kernels, threaded batches and numerical IK.
#
#   scripts/bench.sh [kdl|rrp|batch|ik|analytic|motion|dynamics|all]    (default: all)
#
# Optional peers, built from source trees you fetched (never vendored): ARMKIN_RUCKIG_DIR=<ruckig
# checkout> adds compare_ruckig to `motion`; ARMKIN_EAIK_DIR=<EAIK checkout with its ik-geo
# submodule, git clone --recursive> adds EAIK's solver to `analytic`; ARMKIN_PINOCCHIO_DIR=<Pinocchio
# checkout with its cmake submodule, git clone --recursive> adds its RNEA, CRBA and ABA to `dynamics`.
#
# Builds in build-bench/ (or $ARMKIN_BENCH_BUILD_DIR) with -DARMKIN_BUILD_BENCH=ON. Timings are
# medians of 5 repetitions of CPU time; run it on an otherwise idle machine, and name the CPU
# (printed first) and the compiler with any figure you quote.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
case "$what" in
  kdl|rrp|batch|ik|analytic|motion|dynamics|all) ;;
  *) echo "usage: $0 [kdl|rrp|batch|ik|analytic|motion|dynamics|all]" >&2; exit 2 ;;
esac
scripts/setup.sh
build=${ARMKIN_BENCH_BUILD_DIR:-build-bench}
ARMKIN_BUILD_DIR=$build scripts/build.sh -DARMKIN_BUILD_BENCH=ON -DARMKIN_BUILD_TESTS=OFF \
  -DARMKIN_BUILD_PYTHON=OFF "-DARMKIN_RUCKIG_DIR=${ARMKIN_RUCKIG_DIR:-}" \
  "-DARMKIN_EAIK_DIR=${ARMKIN_EAIK_DIR:-}" "-DARMKIN_PINOCCHIO_DIR=${ARMKIN_PINOCCHIO_DIR:-}"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores;" \
  "compiler: $(${CXX:-c++} --version | head -1)"
repeat=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
run() { echo; echo "== $*"; "$@"; }
if [ "$what" = kdl ] || [ "$what" = all ]; then run "$build/bench/compare_kdl" "${repeat[@]}"; fi
if [ "$what" = rrp ] || [ "$what" = all ]; then run "$build/bench/bench_rrp" "${repeat[@]}"; fi
if [ "$what" = batch ] || [ "$what" = all ]; then
  if [ -x "$build/bench/bench_batch" ]; then run "$build/bench/bench_batch" "${repeat[@]}"; fi
fi
if [ "$what" = ik ] || [ "$what" = all ]; then run "$build/bench/ik_eval" --count 2000; fi
if [ "$what" = analytic ] || [ "$what" = all ]; then run "$build/bench/compare_analytic" "${repeat[@]}"; fi
if [ "$what" = motion ] || [ "$what" = all ]; then
  run "$build/bench/bench_motion" "${repeat[@]}"
  if [ -x "$build/bench/compare_ruckig" ]; then run "$build/bench/compare_ruckig" "${repeat[@]}"; fi
fi
if [ "$what" = dynamics ] || [ "$what" = all ]; then run "$build/bench/dynamics_kdl" "${repeat[@]}"; fi
