find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary of every tests/test_*.cpp; each TEST becomes its own ctest entry. One file per
# line, sorted.
set(ARMKIN_TEST_SOURCES
  test_allocations.cpp
  test_api.cpp
  test_api_trajectory.cpp
  test_atan2.cpp
  test_bad_input.cpp
  test_batch.cpp
  test_cli.cpp
  test_cli_batch.cpp
  test_cli_dynamics.cpp
  test_cli_hostile.cpp
  test_cli_messages.cpp
  test_cli_models.cpp
  test_cli_options.cpp
  test_cli_lock.cpp
  test_cli_run.cpp
  test_cli_solver_choice.cpp
  test_cli_trajectory.cpp
  test_csv.cpp
  test_data_model.cpp
  test_dh.cpp
  test_dynamics.cpp
  test_dynamics_kdl.cpp
  test_fuzz_regressions.cpp
  test_hostile_models.cpp
  test_huge_input.cpp
  test_ik_analytic.cpp
  test_ik_batch_lanes.cpp
  test_ik_lanes.cpp
  test_ik_lock.cpp
  test_ik_reversed.cpp
  test_ik_budgets.cpp
  test_ik_front_doors.cpp
  test_ik_numeric.cpp
  test_ik_solver.cpp
  test_jacobian.cpp
  test_kdl_oracle.cpp
  test_manipulability.cpp
  test_model.cpp
  test_motion_arcs.cpp
  test_motion_cartesian.cpp
  test_motion_joint.cpp
  test_motion_properties.cpp
  test_paths.cpp
  test_render.cpp
  test_rrp.cpp
  test_rrp_batch.cpp
  test_rrp_edges.cpp
  test_serve_limits.cpp
  test_simulation.cpp
  test_sincos.cpp
  test_skeleton.cpp
  test_solution_set.cpp
  test_urdf.cpp
)
add_executable(armkin_tests ${ARMKIN_TEST_SOURCES})
target_link_libraries(armkin_tests PRIVATE armkin::armkin fmt::fmt nlohmann_json::nlohmann_json
                                           GTest::gtest GTest::gtest_main)
target_compile_options(armkin_tests PRIVATE ${ARMKIN_WARNINGS})
target_include_directories(armkin_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers
target_compile_options(armkin_tests PRIVATE -fopenmp-simd)  # as the library, for src/detail
# ARMKIN_CLI and ARMKIN_SOURCE_DIR (test_paths.hpp, in every test source) are paths compiled into
# test_paths.cpp only.
target_compile_options(armkin_tests PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.hpp)
set_source_files_properties(test_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "ARMKIN_TEST_CLI_PATH=\"$<TARGET_FILE:armkin_cli>\";ARMKIN_TEST_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
# test_ik_front_doors.cpp runs the Python module of this build, when there is one.
set_source_files_properties(test_ik_front_doors.cpp PROPERTIES COMPILE_DEFINITIONS
  "ARMKIN_PYTHON_BUILD_DIR=\"${CMAKE_BINARY_DIR}/python\"")
add_dependencies(armkin_tests armkin_cli)
# The viewer's API handlers and SVG figures (cli/), tested in-process; the served page for the
# HTTP tests of test_api.cpp and the browser test below.
target_link_libraries(armkin_tests PRIVATE armkin_cli_core)
add_dependencies(armkin_tests armkin_viewer)
gtest_discover_tests(armkin_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The entry points of the fuzz targets (fuzz/entry/): test_fuzz_regressions.cpp replays every file
# of tests/fuzz_regressions/<target>/ and fuzz/corpus/<target>/ through them without libFuzzer.
include(${PROJECT_SOURCE_DIR}/fuzz/entry_sources.cmake)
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
  # The trajectory player (serve --trajectory, a trajectory planned on the page) on the RRP, a DH
  # file and the UR5 URDF: tests/browser/player.test.mjs (~35 s); screenshots left in the build.
  add_test(NAME viewer.browser.player
           COMMAND ${ARMKIN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/player.test.mjs
                   $<TARGET_FILE:armkin_cli> ${CMAKE_BINARY_DIR}/player-screenshots)
else()
  add_test(NAME viewer.browser COMMAND sh -c "echo 'SKIP: node not found (Debian: nodejs)'; exit 77")
  add_test(NAME viewer.browser.models COMMAND sh -c "echo 'SKIP: node not found (Debian: nodejs)'; exit 77")
  add_test(NAME viewer.browser.player COMMAND sh -c "echo 'SKIP: node not found (Debian: nodejs)'; exit 77")
endif()
set_tests_properties(viewer.browser.player PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
set_tests_properties(viewer.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)

# The README's batch commands, as written (tests/readme_commands.sh; ~1 s).
add_test(NAME readme.batch_commands
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:armkin_cli> ${CMAKE_BINARY_DIR}/test-readme)
set_tests_properties(readme.batch_commands PROPERTIES TIMEOUT 120)
set_tests_properties(viewer.browser.models PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
