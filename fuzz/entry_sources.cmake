# The entry points of the fuzz targets (fuzz/entry/), one per line, sorted: linked into the
# libFuzzer programs (fuzz/CMakeLists.txt) and into armkin_tests, which replays the regression
# inputs through them (tests/CMakeLists.txt).
set(ARMKIN_FUZZ_ENTRY_SOURCES
  analytic_ik.cpp
  api.cpp
  csv.cpp
  dh.cpp
  http.cpp
  ik_checks.cpp
  model_checks.cpp
  numeric_ik.cpp
  rrp_ik.cpp
  targets.cpp
  urdf.cpp
  urdf_tree.cpp
)
list(TRANSFORM ARMKIN_FUZZ_ENTRY_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/entry/)
