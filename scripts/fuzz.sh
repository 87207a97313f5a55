#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang-14 (ASan + UBSan) and runs each for a while.
#
#   scripts/fuzz.sh smoke            every target for 15 s (CI: about two minutes in all)
#   scripts/fuzz.sh SECONDS [NAME..] the named targets (default: all) for SECONDS each, one at a time
#   scripts/fuzz.sh build            build only
#
# Targets: urdf dh csv rrp_ik numeric_ik analytic_ik api urdf_tree http (fuzz/fuzz_targets.hpp). Each run starts from the seed
# corpus fuzz/corpus/NAME and the regression inputs tests/fuzz_regressions/NAME; what it learns
# goes to $build/corpus/NAME (kept between runs), and an input that breaks something is saved as
# $build/artifacts/NAME/crash-* (or timeout-*, oom-*): copy it into tests/fuzz_regressions/NAME/
# once fixed, where the test suite replays it. Exit status 1 when any target found something.
# Needs clang-14 and libclang-rt-14-dev (Debian). Build folder: $ARMKIN_FUZZ_BUILD_DIR or
# build-fuzz. Extra libFuzzer flags: $ARMKIN_FUZZ_FLAGS. ARMKIN_FUZZ_SKIP_BUILD=1 runs the programs
# already built there as they are (a long run on a tree that others keep editing).
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(urdf dh csv rrp_ik numeric_ik analytic_ik api urdf_tree http)
mode=${1:-smoke}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
case "$mode" in
  smoke) seconds=15 ;;
  build) seconds=0 ;;
  ''|*[!0-9]*) echo "usage: $0 smoke | build | SECONDS [TARGET...]" >&2; exit 2 ;;
  *) seconds=$mode ;;
esac
for t in "${targets[@]}"; do
  case " ${all_targets[*]} " in
    *" $t "*) ;;
    *) echo "fuzz.sh: unknown target '$t': expected one of ${all_targets[*]}" >&2; exit 2 ;;
  esac
done

cxx=${ARMKIN_FUZZ_CXX:-clang++-14}
if ! command -v "$cxx" >/dev/null; then
  echo "fuzz.sh: $cxx not found: apt-get install clang-14 libclang-rt-14-dev" >&2
  exit 2
fi
build=${ARMKIN_FUZZ_BUILD_DIR:-build-fuzz}
if [ "${ARMKIN_FUZZ_SKIP_BUILD:-0}" = 1 ]; then
  for t in "${targets[@]}"; do
    [ -x "$build/fuzz/fuzz_$t" ] || { echo "fuzz.sh: $build/fuzz/fuzz_$t not built" >&2; exit 2; }
  done
else
  source scripts/ccache.sh
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DARMKIN_BUILD_FUZZ=ON -DARMKIN_BUILD_TESTS=OFF -DARMKIN_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
fi
[ "$seconds" -eq 0 ] && exit 0

# Symbolized reports; stop at the first error; leaks count.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

found=0
summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  seeds=()
  for d in "fuzz/corpus/$t" "tests/fuzz_regressions/$t"; do [ -d "$d" ] && seeds+=("$d"); done
  flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
         -artifact_prefix="$artifacts/")
  case "$t" in
    urdf) flags+=(-dict=fuzz/dict/urdf.dict -max_len=16384) ;;
    dh) flags+=(-dict=fuzz/dict/dh.dict -max_len=4096) ;;
    api) flags+=(-dict=fuzz/dict/json.dict -max_len=4096) ;;
    csv) flags+=(-max_len=4096) ;;
    urdf_tree|http) flags+=(-max_len=512) ;;
    *) flags+=(-max_len=1024) ;;
  esac
  log="$build/fuzz_$t.log"
  echo "== fuzz_$t for ${seconds} s (log $log)"
  # shellcheck disable=SC2086
  if "$build/fuzz/fuzz_$t" "${flags[@]}" ${ARMKIN_FUZZ_FLAGS:-} "$corpus" "${seeds[@]}" \
       >"$log" 2>&1; then
    result=clean
  else
    result="FOUND SOMETHING (see $log and $artifacts)"
    found=1
    tail -n 40 "$log" >&2
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  summary+=("fuzz_$t: $result; $execs execs in ${seconds} s; last: $last")
done
printf '%s\n' "${summary[@]}"
exit "$found"
