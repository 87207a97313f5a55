#!/usr/bin/env bash
# The Python package armkin, for Debian's python3 (/usr/bin/python3, with apt's numpy).
# Usage:
#   scripts/python.sh install [DIR]   install what is missing, build the module, install the armkin
#                                     package into DIR (default: the user site-packages,
#                                     `python3 -m site --user-site`). An existing build folder is
#                                     reused as it is: only the module is compiled.
#   scripts/python.sh test            build with tests and run the Python tests and examples (ctest)
#   scripts/python.sh bench           build and time batch IK from Python (ns per point)
# Environment: ARMKIN_BUILD_DIR (default build), ARMKIN_PYTHON (default /usr/bin/python3).
set -euo pipefail
cd "$(dirname "$0")/.."

command=${1:-install}
build_dir=${ARMKIN_BUILD_DIR:-build}
python=${ARMKIN_PYTHON:-/usr/bin/python3}
if [ ! -x "$python" ]; then python=$(command -v python3); fi

if [ "$command" = test ]; then
  scripts/setup.sh
else
  scripts/setup.sh --main python3 python3-dev pybind11-dev python3-numpy
fi

source scripts/ccache.sh
# Turns the module on in the build folder and keeps every other setting it has (the library's
# flags do not depend on the module: it is position-independent either way), so that a build
# made by scripts/demo.sh or scripts/test.sh is reused. A new folder is a Release build.
configure() {
  local type=()
  [ -f "$build_dir/CMakeCache.txt" ] || type=(-DCMAKE_BUILD_TYPE=Release)
  cmake -S . -B "$build_dir" "${type[@]}" "${launcher[@]}" -DARMKIN_BUILD_PYTHON=ON \
    -DPython3_EXECUTABLE="$python" "$@" >/dev/null
}

case "$command" in
  install)
    site=${2:-$("$python" -m site --user-site)}
    configure -DARMKIN_PYTHON_INSTALL_DIR="$site"
    cmake --build "$build_dir" --target armkin_python -j"$(nproc)"
    cmake --install "$build_dir" --component python
    # Import from elsewhere than the repository, as a user would.
    path=${2:-}
    if [ -z "$path" ] && [ "$("$python" -c 'import site; print(site.ENABLE_USER_SITE)')" != True ]; then
      echo "note: $python ignores the user site-packages here; add $site to PYTHONPATH" >&2
      path=$site
    fi
    (cd / && PYTHONPATH="$path" "$python" -c 'import armkin; print("armkin installed:", armkin.__file__)')
    ;;
  test)
    configure -DARMKIN_BUILD_TESTS=ON
    cmake --build "$build_dir" --target armkin_python -j"$(nproc)"
    ctest --test-dir "$build_dir" --output-on-failure -R '^(python|example\.py)\.'
    ;;
  bench)
    configure
    cmake --build "$build_dir" --target armkin_python -j"$(nproc)"
    PYTHONPATH="$build_dir/python" "$python" python/bench/bench_ik_batch.py "${@:2}"
    ;;
  *)
    echo "usage: scripts/python.sh install [DIR] | test | bench [points] [repeats]" >&2
    exit 2
    ;;
esac
