# Sourced by the build scripts: compile through ccache when it is installed (scripts/setup.sh
# installs it). Sets `launcher` to the CMake argument that does it (empty without ccache, or
# when CMAKE_CXX_COMPILER_LAUNCHER is set already). The cache (~/.cache/ccache unless CCACHE_DIR
# says otherwise) outlives the build folders; paths are hashed relative to the repository, so a
# fresh clone elsewhere still finds what an earlier clone compiled.
launcher=()
if [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] && command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
  export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
fi
