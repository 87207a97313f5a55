find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary of every tests/test_*.cpp; each TEST becomes its own ctest entry.
file(GLOB ARMKIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(armkin_tests ${ARMKIN_TEST_SOURCES})
target_link_libraries(armkin_tests PRIVATE armkin::armkin fmt::fmt nlohmann_json::nlohmann_json
                                           GTest::gtest GTest::gtest_main)
target_compile_options(armkin_tests PRIVATE ${ARMKIN_WARNINGS})
target_include_directories(armkin_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers
target_compile_options(armkin_tests PRIVATE -fopenmp-simd)  # as the library, for src/detail
target_compile_definitions(armkin_tests PRIVATE
  ARMKIN_CLI="$<TARGET_FILE:armkin_cli>"
  ARMKIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(armkin_tests armkin_cli)
# The viewer's API handlers and SVG figures (cli/), tested in-process; the served page for the
# HTTP tests of test_api.cpp and the browser test below.
target_link_libraries(armkin_tests PRIVATE armkin_cli_core)
add_dependencies(armkin_tests armkin_viewer)
gtest_discover_tests(armkin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The entry points of the fuzz targets (fuzz/entry/): test_fuzz_regressions.cpp replays every file
# of tests/fuzz_regressions/<target>/ and fuzz/corpus/<target>/ through them without libFuzzer.
file(GLOB ARMKIN_FUZZ_ENTRY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/entry/*.cpp)
target_sources(armkin_tests PRIVATE ${ARMKIN_FUZZ_ENTRY_SOURCES})
target_include_directories(armkin_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

# The viewer end to end in headless Chromium (tests/browser/viewer.test.mjs, driven by
# playwright-core from viewer/node_modules); it skips (exit 77) when Chromium is absent, and this
# entry skips when node is. The last screenshot is left in the build folder.
find_program(ARMKIN_NODE NAMES node nodejs)
if(ARMKIN_NODE)
  add_test(NAME viewer.browser
           COMMAND ${ARMKIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer.test.mjs
                   $<TARGET_FILE:armkin_cli> ${CMAKE_BINARY_DIR}/viewer-screenshot.png)
  # Every built-in, DH files and URDFs (visuals, meshes), full-pose IK: tests/browser/models.test.mjs.
  add_test(NAME viewer.browser.models
           COMMAND ${ARMKIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/models.test.mjs
                   $<TARGET_FILE:armkin_cli>)
else()
  add_test(NAME viewer.browser COMMAND sh -c "echo 'SKIP: node not found (Debian: nodejs)'; exit 77")
  add_test(NAME viewer.browser.models COMMAND sh -c "echo 'SKIP: node not found (Debian: nodejs)'; exit 77")
endif()
set_tests_properties(viewer.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
set_tests_properties(viewer.browser.models PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
