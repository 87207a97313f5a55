cmake_minimum_required(VERSION 3.22)
project(armkin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
# Release when armkin is built on its own and no type is given; a project that includes armkin
# (add_subdirectory, FetchContent) keeps its own choice.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The library alone is what a project that includes armkin gets by default.
option(ARMKIN_BUILD_CLI "Build the armkin command (needs CLI11, nlohmann-json, cpp-httplib)"
       ${PROJECT_IS_TOP_LEVEL})
option(ARMKIN_BUILD_TESTS "Build the GoogleTest suite (needs ARMKIN_BUILD_CLI)" ${PROJECT_IS_TOP_LEVEL})
option(ARMKIN_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(ARMKIN_INSTALL "Install rules and the CMake package (armkinConfig.cmake)" ${PROJECT_IS_TOP_LEVEL})
# Optional: when KDL is missing, the tests that compare against it skip and say so.
option(ARMKIN_WITH_KDL "Check FK and Jacobians against KDL (tests, bench; needs liborocos-kdl-dev, libkdl-parser-dev)" ON)
if(ARMKIN_BUILD_TESTS AND NOT ARMKIN_BUILD_CLI)
  message(FATAL_ERROR "ARMKIN_BUILD_TESTS=ON needs ARMKIN_BUILD_CLI=ON (the tests run the armkin "
                      "command and link its code)")
endif()
option(ARMKIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# OFF: forward kinematics without its AVX2 + FMA clone (src/detail/lanes.hpp), so that a test run
# on a machine with AVX2 exercises the baseline build too (scripts/test.sh does, under ASan).
option(ARMKIN_CLONES "Compile forward kinematics and dynamics for x86-64-v3 as well, picked at load time" ON)

if(ARMKIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets under fuzz/ (scripts/fuzz.sh): clang only; everything is instrumented for
# coverage and built with AddressSanitizer and UndefinedBehaviorSanitizer.
option(ARMKIN_BUILD_FUZZ "Build the libFuzzer targets under fuzz/ (needs clang and libclang-rt-dev)" OFF)
if(ARMKIN_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARMKIN_BUILD_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14), "
                        "got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)  # the batch APIs' worker threads (armkin/parallel.hpp)
include(${PROJECT_SOURCE_DIR}/cmake/urdfdom.cmake)

set(ARMKIN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The library (static by default; -DBUILD_SHARED_LIBS=ON makes it shared). One file per line,
# sorted.
set(ARMKIN_SOURCES
  src/batch.cpp
  src/data.cpp
  src/detail/dynamics_plan.cpp
  src/detail/kinematic_plan.cpp
  src/dynamics/algorithms.cpp
  src/dynamics/data.cpp
  src/dynamics/inertia.cpp
  src/dynamics/payload.cpp
  src/dynamics/simulation.cpp
  src/ik/analytic/branch_residuals.cpp
  src/ik/analytic/detect.cpp
  src/ik/analytic/families.cpp
  src/ik/analytic/solution_set.cpp
  src/ik/analytic/solve.cpp
  src/ik/analytic/batch_kernels.cpp
  src/ik/analytic/parallel_lanes.cpp
  src/ik/analytic/solve_intersecting.cpp
  src/ik/analytic/subproblems.cpp
  src/ik/analytic/wrist_lanes.cpp
  src/ik/joint_lock.cpp
  src/ik/numeric.cpp
  src/ik/numeric_chain.cpp
  src/ik/numeric_lm.cpp
  src/ik/result.cpp
  src/ik/rrp.cpp
  src/ik/rrp_batch.cpp
  src/ik/rrp_batch_kernels.cpp
  src/ik/rrp_batch_parallel.cpp
  src/ik/rrp_detect.cpp
  src/ik/rrp_pose.cpp
  src/ik/solver.cpp
  src/io/csv.cpp
  src/io/dh_file.cpp
  src/io/dh_model.cpp
  src/io/mesh_path.cpp
  src/io/text_file.cpp
  src/io/urdf.cpp
  src/io/urdf_checks.cpp
  src/io/urdf_limits.cpp
  src/io/urdf_parse.cpp
  src/io/urdf_tree.cpp
  src/io/urdf_visuals.cpp
  src/jacobian.cpp
  src/kinematics.cpp
  src/manipulability.cpp
  src/message_text.cpp
  src/model.cpp
  src/motion/cartesian_path.cpp
  src/motion/path_geometry.cpp
  src/motion/joint_trajectory.cpp
  src/motion/limits.cpp
  src/motion/profile.cpp
  src/parallel.cpp
  src/pose.cpp
  src/robots/dh_arms.cpp
  src/robots/planar.cpp
  src/robots/registry.cpp
  src/robots/rrp.cpp
  src/robots/scara.cpp
)
add_library(armkin ${ARMKIN_SOURCES})
add_library(armkin::armkin ALIAS armkin)
# Position-independent in every build, so that the Python module or a consumer's shared library
# can link the static library, and turning the module on does not recompile the library.
# -fno-semantic-interposition keeps calls within the library inlinable, as without -fPIC.
set_target_properties(armkin PROPERTIES VERSION ${PROJECT_VERSION}
                                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                                        POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(armkin PRIVATE -fno-semantic-interposition)
endif()
target_compile_features(armkin PUBLIC cxx_std_20)
target_include_directories(armkin PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(armkin PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fmt::fmt)
# URDF parsing (src/io/urdf*.cpp) is urdfdom's; it stays out of armkin's public headers.
target_link_libraries(armkin PRIVATE urdfdom::urdfdom_model)
target_compile_options(armkin PRIVATE ${ARMKIN_WARNINGS} -fopenmp-simd)  # `omp simd` loops, no runtime
# The RRP batch kernels: std::sqrt vectorises only when it need not set errno (same results);
# no FMA contraction (g++ contracts by default in C++, even with -std=c++20 and an AVX-512 target)
# so that their instruction-set variants give the same bits (they call std::fma explicitly).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ik/rrp_batch_kernels.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# The closed forms' lane kernels: std::sqrt vectorises only when it need not set errno (the same
# results; their arguments are never negative).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ik/analytic/branch_residuals.cpp
                            ${PROJECT_SOURCE_DIR}/src/ik/analytic/batch_kernels.cpp
                            ${PROJECT_SOURCE_DIR}/src/ik/analytic/parallel_lanes.cpp
                            ${PROJECT_SOURCE_DIR}/src/ik/analytic/wrist_lanes.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# The closed forms' batch kernels, also compiled for x86-64-v3 and v4 and picked at run time
# (src/ik/analytic/parallel_batch_kernel.hpp).
if(ARMKIN_CLONES AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
   CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(armkin PRIVATE src/ik/analytic/batch_kernels_v3.cpp
                                src/ik/analytic/batch_kernels_v4.cpp)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ik/analytic/batch_kernels_v3.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3;-fno-math-errno")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ik/analytic/batch_kernels_v4.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=x86-64-v4;-fno-math-errno")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/ik/analytic/batch_kernels.cpp
                              PROPERTIES COMPILE_DEFINITIONS ARMKIN_BATCH_VARIANTS=1)
endif()
if(NOT ARMKIN_CLONES)
  target_compile_definitions(armkin PRIVATE ARMKIN_NO_CLONES)
endif()

if(ARMKIN_BUILD_CLI)
# The command-line tool: main plus one file per subcommand under cli/. The subcommands form a
# static library, armkin_cli_core, that the tests link too (the viewer's API handlers live there).
# `armkin serve` uses cpp-httplib (Debian's libcpp-httplib-dev: a header plus libcpp-httplib.so).
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# Every cli/*.cpp but main.cpp, one per line, sorted.
set(ARMKIN_CLI_SOURCES
  cli/api.cpp
  cli/api_trajectory.cpp
  cli/batch_io.cpp
  cli/cmd_dynamics.cpp
  cli/cmd_fk.cpp
  cli/cmd_ik.cpp
  cli/cmd_info.cpp
  cli/cmd_jacobian.cpp
  cli/cmd_plot.cpp
  cli/cmd_render.cpp
  cli/cmd_robots.cpp
  cli/cmd_serve.cpp
  cli/cmd_simulate.cpp
  cli/cmd_table.cpp
  cli/cmd_trajectory.cpp
  cli/common.cpp
  cli/dynamics_options.cpp
  cli/http_server.cpp
  cli/ik_output.cpp
  cli/joint_plan.cpp
  cli/json_request.cpp
  cli/output.cpp
  cli/plot_svg.cpp
  cli/robot_options.cpp
  cli/skeleton.cpp
  cli/suggest.cpp
  cli/svg.cpp
  cli/trajectory_input.cpp
  cli/trajectory_log.cpp
  cli/units.cpp
  cli/viewer_assets.cpp
  cli/viewer_meshes.cpp
)
add_library(armkin_cli_core STATIC ${ARMKIN_CLI_SOURCES})
target_include_directories(armkin_cli_core PUBLIC ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(armkin_cli_core PUBLIC armkin::armkin fmt::fmt nlohmann_json::nlohmann_json
                                             CLI11::CLI11 PkgConfig::HTTPLIB Threads::Threads)
target_compile_options(armkin_cli_core PRIVATE ${ARMKIN_WARNINGS})
add_executable(armkin_cli ${PROJECT_SOURCE_DIR}/cli/main.cpp)
set_target_properties(armkin_cli PROPERTIES OUTPUT_NAME armkin)
target_link_libraries(armkin_cli PRIVATE armkin_cli_core)
target_compile_options(armkin_cli PRIVATE ${ARMKIN_WARNINGS})
target_compile_definitions(armkin_cli PRIVATE ARMKIN_VERSION="${PROJECT_VERSION}")
# The page of `armkin serve`, copied next to the binary (<build>/viewer) at every build; three.js
# comes from viewer/node_modules, which `npm ci` in viewer/ installs (viewer/setup.sh).
add_custom_target(armkin_viewer ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/viewer
          -DOUT=$<TARGET_FILE_DIR:armkin_cli>/viewer -P ${PROJECT_SOURCE_DIR}/viewer/copy_assets.cmake
  COMMENT "Copying the viewer page and three.js next to armkin"
  VERBATIM)
endif()

if(ARMKIN_WITH_KDL AND (ARMKIN_BUILD_TESTS OR ARMKIN_BUILD_BENCH))
  include(${PROJECT_SOURCE_DIR}/cmake/kdl.cmake)
endif()
if(ARMKIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TARGET armkin_kdl_oracle)
    target_link_libraries(armkin_tests PRIVATE armkin_kdl_oracle)
  endif()
  add_subdirectory(examples)
endif()
if(ARMKIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ARMKIN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# The Python package armkin (pybind11, numpy): see docs/python.md.
option(ARMKIN_BUILD_PYTHON "Build the Python module armkin (needs pybind11-dev, python3-numpy)" OFF)
if(ARMKIN_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# `cmake --install`: the library, its headers and CMake package, the armkin command and its data
# (cmake/install.cmake); `cpack -G DEB` makes a Debian package of them (cmake/package.cmake).
if(ARMKIN_INSTALL)
  include(${PROJECT_SOURCE_DIR}/cmake/install.cmake)
  include(${PROJECT_SOURCE_DIR}/cmake/package.cmake)
endif()
